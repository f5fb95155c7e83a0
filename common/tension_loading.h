#pragma once

// The quasi-static loading of a specimen between two grips, whatever model it is in: the grip's
// motion (ramp, the hold after a break, the restart), the equilibrium reading, the stop rules and
// the curve. A model takes part through GrippedSpecimen (the particle model's in dem/, the hybrid
// model's in coupling/).

#include "common/state_archive.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fdem {

/// How the moving grip is driven and when the test ends (subsection Loading).
struct LoadingControl {
  double grip_velocity = 0.5;      ///< m/s of the moving grip (x = length end)
  double ramp_time = 0.0;          ///< s over which the grip speeds up smoothly; 0: 5 wave transits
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
  /// damage before it has settled (docs/validation/quasi_static.md).
  double restart_ramp = 0.0;
  /// The older control by kinetic energy, once bonds have started to break: the grip slows, to a
  /// stop if need be, while the kinetic energy exceeds this fraction of the work done on the
  /// plate. It counts the specimen's steady motion too, so at small ratios it acts as a speed limit
  /// (docs/validation/quasi_static.md). 0: off (the default).
  double equilibrium_ratio = 0.0;
  std::uint64_t check_every = 10; ///< steps between checks of the kinetic energy while damaged
};

/// A bond that broke in the last step, and where (its undeformed midpoint).
struct DamageEvent {
  std::size_t bond = 0;
  std::uint64_t step = 0;
  std::uint8_t mode = 0; ///< 1 tension, 2 shear (dem::BondState)
  double x = 0.0, y = 0.0, z = 0.0;
};

/// What the loading control drives: a specimen between a held grip and a grip moved along x.
class GrippedSpecimen {
public:
  virtual ~GrippedSpecimen() = default;
  /// One time step with the moving grip at velocity v (m/s, along x).
  virtual void step(double v) = 0;
  /// The moving grip's reaction (N, tension positive) and the held grip's, from the forces of the
  /// last step (at the positions before its update).
  virtual double moving_grip_load() const = 0;
  virtual double held_grip_load() const = 0;
  /// The deformation between the gauge's two target points along x (m).
  virtual double gauge_displacement() const = 0;
  virtual double time_step() const = 0;
  virtual std::uint64_t steps_done() const = 0;
  /// For the kinetic-energy control (LoadingControl::equilibrium_ratio).
  virtual double kinetic_energy() const = 0;
  virtual std::size_t broken_count() const = 0;
  /// The bonds that broke in the last step, in bond order.
  virtual const std::vector<DamageEvent>& new_damage() const = 0;
  /// The time a wave needs to run the specimen's length (the control's time scale), s.
  virtual double wave_transit_time() const = 0;
  /// Between the grips, m (the default displacement limit: 5 %).
  virtual double free_length() const = 0;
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
  std::uint8_t mode = 0; ///< 1 tension, 2 shear (dem::BondState)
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
  /// specimen (docs/validation/quasi_static.md). 0 if the run ended within one window.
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
  /// Stopped by TensionLoading::interrupt_requested (a signal) after a checkpoint, not by a stop
  /// rule: the run can go on from that checkpoint.
  bool interrupted = false;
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

/// A tension test: one grip held, the other moved along x at a set velocity after a smooth ramp;
/// the load is the moving grip's reaction, the deformation the gauge's. Runs until the load has
/// dropped below a fraction of its peak (failure), or a displacement or step limit.
class TensionLoading {
public:
  TensionLoading(GrippedSpecimen& specimen, const LoadingControl& control);

  /// Called every `progress_every` steps and at the end.
  std::function<void(const TensionTestProgress&)> on_progress;
  std::uint64_t progress_every = 2000;
  /// Called at `snapshot_count` evenly spaced grip displacements (up to the limit), at the start
  /// and at the end.
  std::function<void()> on_snapshot;
  std::size_t snapshot_count = 0;
  /// Called at each step that sets a new peak load.
  std::function<void()> on_new_peak;
  /// Called with each point as it is added to the curve (TensionTestResult::curve).
  std::function<void(const CurvePoint&)> on_record;

  /// Checkpoints. After every step, at a point where the loop's state is whole, the loop asks
  /// `interrupt_requested` (a signal came) and then `checkpoint_due`; either calls `on_checkpoint`,
  /// which writes the run's state (the loading's part from save_state). An interrupt then ends the
  /// test (TensionTestResult::interrupted, no stop rule met, no last snapshot).
  std::function<bool()> checkpoint_due;
  std::function<bool()> interrupt_requested;
  std::function<void()> on_checkpoint;

  /// Runs the test to its end, or from the state restore_state() read to the end.
  TensionTestResult run();

  /// The loading's state between two steps (the loop's, the result so far), under `prefix`.
  void save_state(StateArchive& a, const std::string& prefix) const;
  /// Before run(): the state save_state() wrote, the specimen's own restored beside it. Throws
  /// StateMismatch if it does not fit this test (another time step or wave transit).
  void restore_state(const StateArchive& a, const std::string& prefix);

  double max_grip_displacement() const { return max_displacement_; }

private:
  /// What the loop carries from step to step (besides the result it fills).
  struct LoopState {
    double dt = 0.0, transit = 0.0, ramp = 0.0;
    std::uint64_t record_every = 1; ///< steps between curve rows
    std::size_t next_snapshot = 1;
    double grip_u = 0.0;     ///< the moving grip's displacement
    double work = 0.0;       ///< work done by the moving grip on the specimen
    double v = 0.0;          ///< grip speed now
    double v_target = 0.0;   ///< what the quasi-static control asks for
    double dv_max = 0.0;     ///< the start-up ramp's change of speed per step
    double dv_restart = 0.0; ///< the change of speed per step after a hold
    bool restarting = false; ///< speeding up after a hold
    double hold_steps = 0.0;
    double last_break_step = -1e300; ///< the loop's step at which a bond last broke
    bool was_holding = false;
    /// The equilibrium reading: a ring of the last `window` steps' mean grip reaction and
    /// displacements, and their running sum.
    struct Reading {
      double mean_load, grip_u, gauge;
    };
    std::size_t window = 1;
    std::vector<Reading> ring;
    double ring_sum = 0.0;
  };

  void begin(TensionTestResult& r);
  /// The grip's speed for loop step s (the hold after a break, the ramps, the kinetic-energy
  /// control).
  void set_grip_speed(std::uint64_t s, TensionTestResult& r);
  /// The equilibrium reading's window after loop step s.
  void read_equilibrium(std::uint64_t s, double load, double load_fixed, TensionTestResult& r);
  void track_peak(double load, double load_fixed, TensionTestResult& r);
  /// The stop rules after a step; empty while the test goes on.
  std::string stop_reason(double load, const TensionTestResult& r) const;
  void record(
      std::uint64_t s, double load, double load_fixed, bool last, bool broke, TensionTestResult& r);

  GrippedSpecimen& specimen_;
  LoadingControl control_;
  double max_displacement_ = 0.0;
  LoopState st_;
  TensionTestResult r_;      ///< the result so far
  std::uint64_t next_s_ = 0; ///< the loop step to do next
  bool restored_ = false;    ///< restore_state() was called: run() goes on from there
};

/// Least-squares slope of load against gauge displacement between 10 and 40 % of the peak, before
/// the peak (N/m); 0 with fewer than two such points.
double initial_stiffness_of(const std::vector<CurvePoint>& curve,
                            double peak_load,
                            std::uint64_t peak_step);

} // namespace fdem
