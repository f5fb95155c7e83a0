#pragma once

#include "apps/commands/particle_setup.h"
#include "apps/commands/run_checkpoints.h"
#include "apps/input/scene_parameters.h"
#include "common/particle_snapshot.h"
#include "common/tension_loading.h"
#include "coupling/handshake.h"
#include "coupling/hybrid_model.h"
#include "coupling/hybrid_plate.h"
#include "coupling/hybrid_tension.h"
#include "coupling/particle_patches.h"
#include "fem/distributed_mesh.h"
#include "fem/elasticity_solver.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fdem::app {

/// What the hybrid model takes from a scene beyond the particle model's: the continuum's
/// constants (both sets), the plate's particle region, overlap and mesh, the handshake's kind.
struct HybridSetup {
  OrthotropicElasticConstants lattice_constants;   ///< what the lattice delivers (virtual test)
  OrthotropicElasticConstants input_constants;     ///< the Material section's, in the plate's axes
  OrthotropicElasticConstants continuum_constants; ///< the far field's (Coupling/continuum ...)
  coupling::HybridPlateSpec plate;
  coupling::MultiplierKind kind = coupling::MultiplierKind::full;
  coupling::OverlapRotations rotations = coupling::OverlapRotations::free;
};

/// Reads the Coupling section (all but the constants).
HybridSetup hybrid_setup(const input::SceneParameters& scene, const ParticleSetup& particles);
/// The constants the lattice delivers (dem::delivered_elastic_constants) and the
/// continuum's (Coupling/continuum constants). Throws InputError naming the entry for constants
/// that are not admissible.
void choose_continuum_constants(HybridSetup& h,
                                const input::SceneParameters& scene,
                                const ParticleSetup& particles);

/// The continuum's settings on a hybrid specimen: FE_Q(Mesh/degree), the domain's weight and, with
/// Coupling/continuum constants = lattice, each plate's surface rows (coupling::lattice_continuum;
/// `plates`: the grids of the plates, bottom one first, a point's plate told by its height).
fem::ElasticitySettings continuum_settings(const HybridSetup& h,
                                           const input::SceneParameters& scene,
                                           const ParticleSetup& particles,
                                           const coupling::BridgingDomain& domain,
                                           const std::vector<const dem::PlateLattice*>& plates);

/// Solver/time step, or the safety factor times the coupled pair's stable step (damped where
/// Solver/local damping > 0). Throws InputError naming the entry for a step above that limit.
double hybrid_time_step(const input::SceneParameters& scene,
                        const coupling::CoupledStepBound& bound);

/// The continuum's x dofs that its grips prescribe.
struct FeGripDofs {
  std::vector<dealii::types::global_dof_index> moving, fixed;
};
/// What a continuum grip holds within Loading/grip length of its end: the nodes of the jaws'
/// faces, or every node (as the particle model's grip holds every ball there).
enum class FeGripHold { jaw_faces, every_node };
/// The continuum's grips: its end faces (boundary ids plate_fixed_end at x = 0, plate_loaded_end
/// at x = length) and, with a Loading/grip length, the nodes within it of each end (`hold`: those
/// of the jaws' faces, z at one of `jaw_heights`, or all), held along x (Loading/grip mode =
/// axial) or in every direction (clamped); the moving one at 1 m/s (the loading scales it).
FeGripDofs set_fe_grips(fem::ElasticitySolver& fe,
                        const input::SceneParameters& scene,
                        double length,
                        const std::vector<double>& jaw_heights,
                        FeGripHold hold = FeGripHold::jaw_faces);

/// The loading's wave transit along `length`: the stiffest bond's wave speed in balls of the
/// unweighted `ball_mass` (as the particle model's).
double wave_transit(const ParticleSetup& setup, double length, double spacing, double ball_mass);

/// The particle model's sizes over every process (collective: each process holds its patches).
struct ParticleTotals {
  std::size_t particles = 0, bonds = 0, overlap = 0;
};
ParticleTotals particle_totals(const coupling::HybridModel& model);

/// The start line on stderr.
void print_hybrid_start(const input::SceneParameters& scene,
                        const coupling::HybridModel& model,
                        const ParticleTotals& totals,
                        std::size_t n_cells,
                        const coupling::CoupledStepBound& bound);

/// The overlap's damage warning, the snapshots (Output/snapshots: particles and mesh) and the
/// progress lines. Returns the snapshot series the test writes to (null without snapshots).
std::unique_ptr<ParticleSnapshotSeries>
wire_hybrid_test(TensionLoading& test,
                 coupling::HybridGrippedSpecimen& specimen,
                 const input::SceneParameters& scene,
                 const std::filesystem::path& out,
                 bool quiet,
                 std::chrono::steady_clock::time_point start);

class BoltWatch;

/// The hybrid test's run with its checkpoints (RunCheckpoints::run): the specimen (both models
/// and its own sums), the loading, the bolt watch (a joint's; else null) and the snapshot series
/// (null without snapshots) are its state.
TensionRun run_hybrid_test(RunCheckpoints& checkpoints,
                           TensionLoading& test,
                           coupling::HybridGrippedSpecimen& specimen,
                           BoltWatch* watch,
                           ParticleSnapshotSeries* series,
                           bool quiet,
                           std::chrono::steady_clock::time_point start);

/// Whether this process writes the run's results (process 0 of the continuum's communicator,
/// which holds the particles; every process on one).
bool writes_results(const coupling::HybridModel& model);

/// Per overlap ball, the active cells (active_cell_index) of `serial` that hold it, found with a
/// straight-sided mapping (a ball on a face or an edge is in each cell there; a ball outside the
/// mesh in none), and each active cell by its index.
struct OverlapCells {
  std::vector<std::vector<unsigned>> holding;
  std::vector<dealii::Triangulation<3>::active_cell_iterator> cell;
};
OverlapCells overlap_cells(const dealii::Triangulation<3>& serial,
                           const dem::Particles& balls,
                           const std::vector<std::uint32_t>& overlap);

/// A hybrid model's mesh over the processes of `world`: the cells that hold an overlap ball
/// (`cells`, or found here: overlap_cells) on the process that holds the ball (its patch's,
/// `patches`; null: process 0 holds every particle), then the cells that share a vertex with
/// one, the rest in slabs along x, each process's share less its particles' work. A ball counts
/// as one cell: per step a ball and a trilinear cell (about one node, three unknowns) cost
/// within a factor of two of each other (docs/validation/distributed_scaling.md, c_ball and
/// c_dof). Process 0's `balls`, `overlap`, `patches` and `cells` decide (the others' are not
/// read); null on one process. Collective.
std::unique_ptr<dealii::parallel::fullydistributed::Triangulation<3>>
distribute_hybrid_mesh(const dealii::Triangulation<3>& serial,
                       const dem::Particles& balls,
                       const std::vector<std::uint32_t>& overlap,
                       MPI_Comm world,
                       const coupling::ParticlePatches* patches = nullptr,
                       const OverlapCells* cells = nullptr);

/// The pairs of bolt axes (coupling::ParticlePatches::of_axis; each patch's first) whose patches'
/// overlap balls (`overlap`, their cells `cells`) lie in cells that share a vertex: the
/// handshake's rows of the two would touch the same continuum dofs, so that the multipliers'
/// solve couples them, and they must be one patch (find_particle_patches' `joined`). Of the
/// serial mesh, by its vertices.
std::vector<std::pair<std::uint32_t, std::uint32_t>>
patches_meeting_in_cells(const dealii::Triangulation<3>& serial,
                         const OverlapCells& cells,
                         const std::vector<std::uint32_t>& overlap,
                         const coupling::ParticlePatches& patches);

/// The hybrid model's part of summary.json (collective on several processes): sizes, overlap
/// breaks, the time step and its bound, performance, the Coupling section as built with the
/// handshake's residuals, the energy balance.
nlohmann::json hybrid_summary(const input::SceneParameters& scene,
                              const HybridSetup& hs,
                              const coupling::BridgingDomainSpec& built,
                              double element_size,
                              coupling::HybridModel& model,
                              const coupling::Handshake& handshake,
                              const coupling::HybridGrippedSpecimen& specimen,
                              const coupling::CoupledStepBound& bound,
                              const TensionTestResult& result,
                              std::size_t n_cells,
                              double wall,
                              double loop_wall,
                              const RunCheckpoints& checkpoints);

/// The console report's hybrid line.
std::string hybrid_report_line(const coupling::HybridModel& model,
                               const coupling::HybridGrippedSpecimen& specimen,
                               const ParticleTotals& totals,
                               double loop_wall);

/// Scene/model = hybrid, Scene/specimen = lap joint (hybrid_joint_run.cc).
int run_hybrid_lap_joint(const input::SceneParameters& scene,
                         const std::filesystem::path& out,
                         bool quiet,
                         std::chrono::steady_clock::time_point start,
                         bool resume);

/// Scene/model = hybrid: a plate's tension test (Scene/specimen = plate), a lap joint's or the wave
/// test (Scene/specimen = wave) with particles in the Coupling region and elements elsewhere.
/// Writes the results to `out`; returns the exit status (exit_status()). `resume`: a tension test
/// goes on from out/checkpoint/.
int run_hybrid(const input::SceneParameters& scene,
               const std::filesystem::path& out,
               bool quiet,
               std::chrono::steady_clock::time_point start,
               bool resume = false);

} // namespace fdem::app
