#pragma once

// The results every tension test writes, in whichever model it ran: the curve and the broken
// bonds (CSV), the summary's common part, the console report, the snapshots' particle part, the
// progress line and the plots.

#include "apps/input/scene_parameters.h"
#include "common/particle_snapshot.h"
#include "common/tension_loading.h"
#include "dem/bonded_particle_simulation.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>

namespace fdem::app {

std::string format_duration(double seconds);
double seconds_since(std::chrono::steady_clock::time_point t0);
/// The process's peak resident memory so far (bytes; getrusage's ru_maxrss).
double peak_memory_bytes();

/// A tension test run: its result, "completed" or "aborted" (a std::runtime_error, its message
/// in `error`: a non-finite state), and the wall time of the loop, s.
struct TensionRun {
  TensionTestResult result;
  std::string status = "completed";
  std::string error;
  double loop_s = 0.0;
};
TensionRun run_tension_test(const std::function<TensionTestResult()>& run);

/// "tension" or "shear" (BrokenBondRecord::mode), "intact" otherwise.
const char* break_mode_name(std::uint8_t mode);

/// The particles and bonds of the particle model now, for the snapshot series.
ParticleSnapshot snapshot_of(const dem::BondedParticleSimulation& sim);

/// The progress line on stderr: step, load, peak, broken bonds, grip travel and time left.
std::function<void(const TensionTestProgress&)>
progress_printer(std::chrono::steady_clock::time_point start);

/// load_displacement.csv: step,time_s,grip_displacement_m,gauge_displacement_m,load_N,stress_Pa,
/// load_fixed_grip_N,broken_bonds.
void write_load_displacement(const std::filesystem::path& out,
                             const TensionTestResult& result,
                             double area);

/// Broken bonds by class and mode, and the interlaminar ones.
struct BrokenBondTally {
  nlohmann::json by_class = nlohmann::json::object();
  nlohmann::json by_mode = {{"tension", 0}, {"shear", 0}};
  std::size_t interlaminar = 0;
};
/// broken_bonds.csv (step,x_m,y_m,z_m,class,mode,interlaminar,load_N,plate), with `plate` the
/// plate of a bond's first ball (empty: 0), and the tally.
BrokenBondTally write_broken_bonds(const std::filesystem::path& out,
                                   const TensionTestResult& result,
                                   const dem::Bonds& bonds,
                                   const std::function<int(std::size_t bond)>& plate = {});

/// particles_final.csv (x0_m,y0_m,z0_m,ux_m,uy_m,uz_m,plate): every ball's reference position and
/// final displacement, with its plate (empty: 0).
void write_particles_final(const std::filesystem::path& out,
                           const dem::Particles& p,
                           const std::function<int(std::size_t particle)>& plate = {});

/// The first bond to break (null if none): where, class, mode, interlaminar, load, step.
nlohmann::json first_break_json(const TensionTestResult& result, const dem::Bonds& bonds);

/// The summary's part every tension run has: scene, model, status, the peaks and the equilibrium
/// reading, stiffness and gauge modulus, steps and holds, broken bonds, first break, the
/// comparison with the scene's Reference, and every input as read. A run adds its own keys.
nlohmann::json tension_summary(const input::SceneParameters& scene,
                               const std::string& model,
                               const std::string& status,
                               const std::string& error,
                               const TensionTestResult& result,
                               const BrokenBondTally& tally,
                               const nlohmann::json& first_break,
                               std::size_t softening_at_end);

/// The report on stdout: status, peak and the test's, equilibrium peak, gauge modulus, broken bonds
/// and the first, then `extra` lines (each without the leading indentation), steps, size, wall
/// time and where the results are.
void print_tension_report(const input::SceneParameters& scene,
                          const nlohmann::json& summary,
                          const std::vector<std::string>& extra,
                          const std::string& size,
                          const std::filesystem::path& out,
                          const std::string& plots);

/// Runs apps/scripts/plot_run.py on the results directory (Output/plots); false, with a warning on
/// stderr, if it failed.
bool write_plots(const std::filesystem::path& out);

} // namespace fdem::app
