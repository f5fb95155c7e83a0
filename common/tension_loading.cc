#include "common/tension_loading.h"

#include <algorithm>
#include <cmath>

namespace fdem {

TensionLoading::TensionLoading(GrippedSpecimen& specimen, const LoadingControl& control)
    : specimen_(specimen)
    , control_(control) {
  max_displacement_ = control_.max_grip_displacement > 0.0 ? control_.max_grip_displacement
                                                           : 0.05 * specimen_.free_length();
}

TensionTestResult TensionLoading::run() {
  GrippedSpecimen& sp = specimen_;
  const double dt = sp.time_step();
  const double transit = sp.wave_transit_time();
  const double ramp = control_.ramp_time > 0.0 ? control_.ramp_time : 5.0 * transit;
  const double V = control_.grip_velocity;

  // Expected steps to the displacement limit, to space the curve rows and the snapshots.
  const double t_end = ramp / 2.0 + max_displacement_ / V;
  const auto expected_steps = static_cast<std::uint64_t>(t_end / dt) + 1;
  const std::uint64_t record_every =
      std::max<std::uint64_t>(1, expected_steps / std::max<std::size_t>(1, control_.curve_points));
  std::size_t next_snapshot = 1;

  TensionTestResult r;
  double grip_u = 0.0;
  const auto gauge = [&] { return sp.gauge_displacement(); };
  if (on_snapshot && snapshot_count > 0)
    on_snapshot();

  double work = 0.0;                   // work done by the moving grip on the plate
  double v = 0.0;                      // grip speed now
  double v_target = V;                 // what the quasi-static control asks for
  const double dv_max = V * dt / ramp; // no faster change of speed than the initial ramp's
  // After a hold the grip speeds up again over `restart_ramp` transits (0: at the start's rate,
  // which costs each hold 2.5 transits of lost travel on top of the hold itself).
  const double dv_restart =
      control_.restart_ramp > 0.0 ? V * dt / (control_.restart_ramp * transit) : dv_max;
  bool restarting = false; // speeding up after a hold
  const double hold_steps = control_.hold_after_break * transit / dt;
  double last_break_step = -1e300; // the loop's step at which a bond last broke
  bool was_holding = false;
  // The equilibrium reading (TensionTestResult::equilibrium_peak_load): a ring of the last
  // `window` steps' mean grip reaction and displacements, and their running sum.
  struct Reading {
    double mean_load, grip_u, gauge;
  };
  const auto window = static_cast<std::size_t>(std::max(1.0, std::round(transit / dt)));
  r.equilibrium_window_steps = window;
  std::vector<Reading> ring(window);
  double ring_sum = 0.0;
  for (std::uint64_t s = 0;; ++s) {
    // The kinetic-energy control (off by default): once bonds break, the grip slows down (to a
    // stop) while the kinetic energy is above `equilibrium_ratio` times the work done, and speeds
    // up again when it has settled; speed changes are as gentle as the start-up ramp.
    if (control_.equilibrium_ratio > 0.0 && sp.broken_count() > 0 &&
        s % control_.check_every == 0) {
      const double excess = sp.kinetic_energy() / (control_.equilibrium_ratio * work);
      v_target = V * std::clamp(2.0 - excess, 0.0, 1.0);
    }
    // The hold after a break: the grip stops at once (the stop sends an unloading wave through
    // the specimen, a dip in the load), stays still until no bond has broken for
    // `hold_after_break` wave transits, then speeds up over the ramp. Stopping over a ramp instead
    // lets the grip pull on a running crack: the holed plate then peaks 4 % higher (README,
    // Quasi-static).
    const bool holding = static_cast<double>(s) - last_break_step < hold_steps;
    if (holding) {
      v = 0.0;
      restarting = true;
      if (!was_holding)
        ++r.holds;
    } else {
      const double dv = restarting && v < v_target ? dv_restart : dv_max;
      v += std::clamp(v_target - v, -dv_max, dv);
      if (v >= v_target)
        restarting = false;
    }
    was_holding = holding;
    if (v < 0.5 * V && (v_target < V || holding))
      ++r.held_steps;
    sp.step(v);
    grip_u += v * dt;
    // The forces of this step act at the positions before the update.
    const double load = sp.moving_grip_load();
    work += load * v * dt;
    const double load_fixed = sp.held_grip_load();
    const std::vector<DamageEvent>& damage = sp.new_damage();
    if (!damage.empty())
      last_break_step = static_cast<double>(s);
    for (const auto& br : damage)
      r.broken.push_back({br.bond, br.step, br.mode, load, br.x, br.y, br.z});
    {
      Reading& slot = ring[s % window];
      ring_sum -= s >= window ? slot.mean_load : 0.0;
      slot = {0.5 * (load + load_fixed), grip_u, gauge()};
      ring_sum += slot.mean_load;
      // Once full, the ring's mean is the reading centred on its middle step.
      if (s + 1 >= window && ring_sum / static_cast<double>(window) > r.equilibrium_peak_load) {
        const Reading& centre = ring[(s + window - window / 2) % window];
        r.equilibrium_peak_load = ring_sum / static_cast<double>(window);
        r.grip_displacement_at_equilibrium_peak = centre.grip_u;
        r.gauge_displacement_at_equilibrium_peak = centre.gauge;
      }
    }
    if (load > r.peak_load) {
      r.peak_load = load;
      r.grip_imbalance_at_peak = (load - load_fixed) / load;
      r.peak_step = sp.steps_done();
      r.gauge_displacement_at_peak = gauge();
      r.grip_displacement_at_peak = grip_u;
      if (on_new_peak)
        on_new_peak();
    }
    const bool failed =
        !r.broken.empty() && r.peak_load > 0.0 && load < control_.stop_load_fraction * r.peak_load;
    const bool at_limit = grip_u >= max_displacement_;
    const bool out_of_steps = control_.max_steps > 0 && sp.steps_done() >= control_.max_steps;
    const bool past_peak = control_.stop_travel_after_peak > 0.0 && !r.broken.empty() &&
                           grip_u - r.grip_displacement_at_peak > control_.stop_travel_after_peak;
    const bool last = failed || at_limit || out_of_steps || past_peak;
    if (s % record_every == 0 || last || !damage.empty()) {
      r.curve.push_back({sp.steps_done(), static_cast<double>(sp.steps_done()) * dt, grip_u,
                         gauge(), load, load_fixed, sp.broken_count()});
      if (on_record)
        on_record(r.curve.back());
    }
    if (on_snapshot && snapshot_count > 0 && next_snapshot < snapshot_count &&
        grip_u >= max_displacement_ * next_snapshot / snapshot_count) {
      on_snapshot();
      ++next_snapshot;
    }
    if (on_progress && (s % progress_every == 0 || last))
      on_progress(TensionTestProgress{sp.steps_done(), load, r.peak_load, sp.broken_count(), grip_u,
                                      max_displacement_});
    if (last) {
      r.stop_reason = failed      ? "failure: load fell below the stop fraction of the peak"
                      : past_peak ? "the grip moved the stop travel past the peak without a new one"
                      : at_limit  ? "grip displacement limit reached"
                                  : "step limit reached";
      break;
    }
  }
  if (on_snapshot && snapshot_count > 0)
    on_snapshot();
  r.steps = sp.steps_done();

  // Initial stiffness: least-squares slope of load against gauge displacement, 10-40 % of peak,
  // before the peak.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& c : r.curve) {
    if (c.step > r.peak_step)
      break;
    if (c.load < 0.1 * r.peak_load || c.load > 0.4 * r.peak_load)
      continue;
    sx += c.gauge_displacement;
    sy += c.load;
    sxx += c.gauge_displacement * c.gauge_displacement;
    sxy += c.gauge_displacement * c.load;
    ++n;
  }
  if (n >= 2 && n * sxx - sx * sx > 0.0)
    r.initial_stiffness = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return r;
}

} // namespace fdem
