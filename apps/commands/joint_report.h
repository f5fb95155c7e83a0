#pragma once

// The lap joint's part of a run's results, the same for the particle model and the hybrid.

#include "apps/input/scene_parameters.h"
#include "common/tension_loading.h"
#include "dem/bolt_assembly.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/lap_joint_lattice.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <mpi.h>
#include <string>
#include <utility>
#include <vector>

namespace fdem::app {

/// The scene's joint (Geometry and Joint): plates, lap and bolt pattern.
dem::LapJointGeometry joint_geometry(const input::SceneParameters& scene);

/// A joint's bolts watched over a run: each bolt's load (the x force the pulled, upper plate puts
/// on it: the load it carries from plate to plate), tilt and displacement at the peak, and its
/// load at every point of the curve (bolt_loads.csv).
/// With the bolts spread over processes (a particle patch per process, spread()), each holds its
/// own and at_peak() and record() gather every bolt's values onto every process (collective).
class BoltWatch {
public:
  /// `axes`: every bolt's, in the joint's order; `bolts`: those this process holds (all of them
  /// unless spread()).
  BoltWatch(std::vector<const dem::BoltAssembly*> bolts, std::vector<dem::Vec3> axes);
  /// This process's bolts are the joint's `ids` (increasing); the others are elsewhere on `comm`.
  void spread(std::vector<std::size_t> ids, MPI_Comm comm);
  /// Hooked to the test's on_new_peak and on_record.
  void at_peak();
  void record(const CurvePoint& p);

  std::size_t size() const { return axes_.size(); } ///< the joint's bolts
  /// The joint's first bolt (its pattern's first axis), which the process that writes holds.
  const dem::BoltAssembly& first_bolt() const;
  double tilt_at_peak(std::size_t k) const { return tilt_[k]; }
  const dem::Vec3& shift_at_peak(std::size_t k) const { return shift_[k]; }
  double load_at_peak(std::size_t k) const { return load_[k]; }
  /// bolt_loads.csv: step, grip_displacement_m, load_N, then bolt_<k>_N per bolt.
  void write_csv(const std::filesystem::path& file) const;
  /// What it has watched so far, for a checkpoint, under `prefix`; and its restoration.
  void save_state(StateArchive& a, const std::string& prefix) const;
  void restore_state(const StateArchive& a, const std::string& prefix);

private:
  /// Per bolt of the joint: tilt, load, shift (x, y, z), now (gathered when spread).
  std::vector<double> values_now() const;
  std::vector<const dem::BoltAssembly*> bolts_;
  std::vector<dem::Vec3> axes_;
  std::vector<std::size_t> ids_; ///< per bolt held here, its index in the joint
  MPI_Comm comm_ = MPI_COMM_SELF;
  bool spread_ = false;
  std::vector<double> tilt_, load_;
  std::vector<dem::Vec3> shift_;
  std::vector<std::pair<CurvePoint, std::vector<double>>> history_;
};

/// summary.json's `joint` (the bolt, or the bolts with their loads and shares at the peak, broken
/// bonds by plate and by section, each plate's cleavage split) from the joint's balls `lap` (the
/// whole joint, or the hybrid's particle region: the breaks all lie in it), and
/// particles_final.csv with each ball's plate and bolt_loads.csv. `bonds`, `particles`: the
/// simulation's (or, with the particles on several processes, the whole run's gathered in the
/// one-process run's order), the balls `lap`'s. Adds the joint's lengths to `geometry`.
nlohmann::json joint_results(const input::SceneParameters& scene,
                             const dem::LapJointLattice& lap,
                             const BoltWatch& bolts,
                             double bolt_mass_scale,
                             const dem::Bonds& bonds,
                             const dem::Particles& particles,
                             const TensionTestResult& result,
                             nlohmann::json& geometry,
                             const std::filesystem::path& out);

/// The console report's joint lines: delamination and the bolt's tilt, and with more than one bolt
/// each bolt's load and share at the peak.
std::vector<std::string> joint_report_lines(const nlohmann::json& summary);

} // namespace fdem::app
