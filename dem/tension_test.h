#pragma once

#include "dem/bonded_particle_simulation.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fdem::dem {

/// How the grips hold the specimen.
///  - clamped: every degree of freedom of the grip balls is prescribed (the moving grip translates
///    along x, nothing rotates). Holds back the Poisson contraction under the grips.
///  - axial: only the x velocity of the grip balls is prescribed; they slide freely across and
///    rotate (a frictionless wedge grip). The plate contracts freely.
enum class GripMode { clamped, axial };
GripMode grip_mode_from_string(const std::string& s);
const char* name(GripMode m);

struct TensionTestSettings {
  GripMode grip_mode = GripMode::axial;
  double grip_length = 0.05;       ///< m at each end; 0: the end layer of balls only
  double grip_velocity = 0.5;      ///< m/s of the moving grip (x = length end)
  double ramp_time = 0.0;          ///< s over which the grip speeds up smoothly; 0: 5 wave transits
  double gauge_length = 0.05;      ///< m between the two surface target points, centred
  double stop_load_fraction = 0.5; ///< stop once the load falls below this fraction of the peak
  double max_grip_displacement = 0.0; ///< m; 0: 5 % of the free length
  /// Stop once bonds have broken and the grip has moved this far (m) past the peak without a new
  /// one; 0: off. Ends a joint whose load levels off after its peak instead of falling.
  double stop_travel_after_peak = 0.0;
  std::uint64_t max_steps = 0;     ///< 0: no limit
  std::size_t curve_points = 2000; ///< about this many rows in the load-displacement curve
  /// Quasi-static control by damage events (the default): once a bond breaks the grip stops at
  /// once and stays still until no bond has broken for this many wave transits of the specimen,
  /// then speeds up again over `restart_ramp`. Each damage event so runs its course at a fixed
  /// grip, and a crack that runs away is not loaded further while it runs. 0: no hold.
  double hold_after_break = 1.0;
  /// Wave transits over which the grip speeds up again after a hold (linearly, 0 to full speed);
  /// 0 (the default): at the start-up ramp's rate. A short restart saves steps but pulls on the
  /// damage before it has settled (README, Quasi-static).
  double restart_ramp = 0.0;
  /// The older control by kinetic energy, once bonds have started to break: the grip slows, to a
  /// stop if need be, while the kinetic energy exceeds this fraction of the work done on the plate.
  /// It counts the specimen's steady motion too, so at small ratios it acts as a speed limit
  /// (README, Quasi-static). 0: off (the default).
  double equilibrium_ratio = 0.0;
  std::uint64_t check_every = 10; ///< steps between checks of the kinetic energy while damaged
};

struct CurvePoint {
  std::uint64_t step = 0;
  double time = 0.0;
  double grip_displacement = 0.0;
  double gauge_displacement = 0.0;
  double load = 0.0;            ///< reaction of the moving grip, N (tension positive)
  double load_fixed_grip = 0.0; ///< reaction of the held grip
  std::size_t broken_bonds = 0;
};

/// A bond that broke during the test, with the load at that step.
struct BrokenBondRecord {
  std::size_t bond = 0;
  std::uint64_t step = 0;
  BondState mode = BondState::intact;
  double load = 0.0;
  double x = 0.0, y = 0.0, z = 0.0; ///< bond midpoint, undeformed
};

struct TensionTestResult {
  std::vector<CurvePoint> curve;
  std::vector<BrokenBondRecord> broken; ///< in the order they broke
  double peak_load = 0.0;
  double gauge_displacement_at_peak = 0.0;
  double grip_displacement_at_peak = 0.0;
  std::uint64_t peak_step = 0;
  double initial_stiffness = 0.0; ///< N/m, load over gauge displacement, 10-40 % of the peak
  /// The equilibrium reading: the mean of the two grips' reactions averaged over a window of one
  /// wave transit (`equilibrium_window_steps`) centred on each step, its largest value and the
  /// displacements at the centre of that window. For an elastic bar held at both ends it removes
  /// every free vibration mode: the mean of the two ends cancels the odd modes, whose end forces
  /// are opposite, and a window of one transit holds whole periods of the even ones. What is left
  /// is the load the specimen carries in equilibrium, the reading of a load cell slower than the
  /// specimen (README, Quasi-static). 0 if the run ended within one window.
  double equilibrium_peak_load = 0.0;
  double grip_displacement_at_equilibrium_peak = 0.0;
  double gauge_displacement_at_equilibrium_peak = 0.0;
  std::uint64_t equilibrium_window_steps = 0;
  /// (moving - held grip's reaction) / moving grip's reaction at the peak: 0 in equilibrium.
  double grip_imbalance_at_peak = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t held_steps = 0; ///< steps the grip stood or ran below half speed for equilibrium
  std::uint64_t holds = 0;      ///< damage events the grip stopped for (hold_after_break)
  std::string stop_reason;
  std::array<std::size_t, 2> gauge_particles{};
};

/// Progress of a running test, for a progress line.
struct TensionTestProgress {
  std::uint64_t step = 0;
  double load = 0.0;
  double peak_load = 0.0;
  std::size_t broken_bonds = 0;
  double grip_displacement = 0.0;
  double max_grip_displacement = 0.0;
};

/// What a tension test needs of its specimen: the balls of the two grips, how they are held, the
/// two gauge target points, and the sizes that set the loading's time scale.
struct TensionSpecimen {
  std::vector<std::uint32_t> fixed_grip, moving_grip;
  std::uint8_t grip_dofs = prescribe_vx;
  std::array<std::size_t, 2> gauge{}; ///< deformation = u_x(gauge[1]) - u_x(gauge[0])
  double length = 0.0;                ///< end to end along x, m (for the wave transit time)
  double free_length = 0.0; ///< between the grips, m (the default displacement limit: 5 %)
  double spacing = 0.0;     ///< ball spacing 2R, m
};

/// Grips of a specimen: the balls within `grip_length` of each end (x0 < lo + g and x0 > hi - g),
/// held as `mode` says. Throws InputError if a grip has no ball.
std::array<std::vector<std::uint32_t>, 2>
end_grips(const Particles& p, double lo, double hi, double grip_length);
std::uint8_t grip_dofs(GripMode mode);
/// A gauge target point: of the balls `accept` admits, the one whose reference position is nearest
/// to (x, y) in plan.
std::size_t nearest_ball_in_plan(const Particles& p,
                                 double x,
                                 double y,
                                 const std::function<bool(std::size_t)>& accept);

/// A tension test: one grip held, the other moved along x at a set velocity after a smooth ramp;
/// the load is the moving grip's reaction, the deformation the change of distance along x between
/// the two gauge target points (the paper's video gauge). Runs until the load has dropped below a
/// fraction of its peak (failure), or a displacement or step limit. Specimens (a plate, a lap
/// joint) say where their grips and gauge points are.
class TensionTest {
public:
  TensionTest(BondedParticleSimulation& sim,
              const TensionSpecimen& specimen,
              const TensionTestSettings& settings);

  /// Called every `progress_every` steps and at the end.
  std::function<void(const TensionTestProgress&)> on_progress;
  std::uint64_t progress_every = 2000;
  /// Called at `snapshot_count` evenly spaced grip displacements (up to the limit) and at the end.
  std::function<void(const BondedParticleSimulation&)> on_snapshot;
  std::size_t snapshot_count = 0;
  /// Called at each step that sets a new peak load.
  std::function<void()> on_new_peak;

  TensionTestResult run();

  double max_grip_displacement() const { return max_displacement_; }
  double wave_transit_time() const { return transit_; }

private:
  BondedParticleSimulation& sim_;
  TensionSpecimen specimen_;
  TensionTestSettings settings_;
  std::size_t fixed_group_ = 0, moving_group_ = 0;
  double max_displacement_ = 0.0;
  double transit_ = 0.0;
};

} // namespace fdem::dem
