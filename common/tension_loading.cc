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

void TensionLoading::begin(TensionTestResult& r) {
  GrippedSpecimen& sp = specimen_;
  LoopState& st = st_;
  st = LoopState{};
  st.dt = sp.time_step();
  st.transit = sp.wave_transit_time();
  st.ramp = control_.ramp_time > 0.0 ? control_.ramp_time : 5.0 * st.transit;
  const double V = control_.grip_velocity;
  // Expected steps to the displacement limit, to space the curve rows and the snapshots.
  const double t_end = st.ramp / 2.0 + max_displacement_ / V;
  const auto expected_steps = static_cast<std::uint64_t>(t_end / st.dt) + 1;
  st.record_every =
      std::max<std::uint64_t>(1, expected_steps / std::max<std::size_t>(1, control_.curve_points));
  st.v_target = V;
  st.dv_max = V * st.dt / st.ramp; // no faster change of speed than the initial ramp's
  // After a hold the grip speeds up again over `restart_ramp` transits (0: at the start's rate,
  // which costs each hold 2.5 transits of lost travel on top of the hold itself).
  st.dv_restart =
      control_.restart_ramp > 0.0 ? V * st.dt / (control_.restart_ramp * st.transit) : st.dv_max;
  st.hold_steps = control_.hold_after_break * st.transit / st.dt;
  st.window = static_cast<std::size_t>(std::max(1.0, std::round(st.transit / st.dt)));
  st.ring.assign(st.window, {});
  r.equilibrium_window_steps = st.window;
}

void TensionLoading::set_grip_speed(std::uint64_t s, TensionTestResult& r) {
  GrippedSpecimen& sp = specimen_;
  LoopState& st = st_;
  const double V = control_.grip_velocity;
  // The kinetic-energy control (off by default): once bonds break, the grip slows down (to a
  // stop) while the kinetic energy is above `equilibrium_ratio` times the work done, and speeds
  // up again when it has settled; speed changes are as gentle as the start-up ramp.
  if (control_.equilibrium_ratio > 0.0 && sp.broken_count() > 0 && s % control_.check_every == 0) {
    const double excess = sp.kinetic_energy() / (control_.equilibrium_ratio * st.work);
    st.v_target = V * std::clamp(2.0 - excess, 0.0, 1.0);
  }
  // The hold after a break: the grip stops at once (the stop sends an unloading wave through the
  // specimen, a dip in the load), stays still until no bond has broken for `hold_after_break`
  // wave transits, then speeds up over the ramp. Stopping over a ramp instead lets the grip pull
  // on a running crack (docs/theory.md, Quasi-static loading).
  const bool holding = static_cast<double>(s) - st.last_break_step < st.hold_steps;
  if (holding) {
    st.v = 0.0;
    st.restarting = true;
    if (!st.was_holding)
      ++r.holds;
  } else {
    const double dv = st.restarting && st.v < st.v_target ? st.dv_restart : st.dv_max;
    st.v += std::clamp(st.v_target - st.v, -st.dv_max, dv);
    if (st.v >= st.v_target)
      st.restarting = false;
  }
  st.was_holding = holding;
  if (st.v < 0.5 * V && (st.v_target < V || holding))
    ++r.held_steps;
}

void TensionLoading::read_equilibrium(std::uint64_t s,
                                      double load,
                                      double load_fixed,
                                      TensionTestResult& r) {
  LoopState& st = st_;
  const std::size_t window = st.window;
  LoopState::Reading& slot = st.ring[s % window];
  st.ring_sum -= s >= window ? slot.mean_load : 0.0;
  slot = {0.5 * (load + load_fixed), st.grip_u, specimen_.gauge_displacement()};
  st.ring_sum += slot.mean_load;
  // Once full, the ring's mean is the reading centred on its middle step.
  if (s + 1 >= window && st.ring_sum / static_cast<double>(window) > r.equilibrium_peak_load) {
    const LoopState::Reading& centre = st.ring[(s + window - window / 2) % window];
    r.equilibrium_peak_load = st.ring_sum / static_cast<double>(window);
    r.grip_displacement_at_equilibrium_peak = centre.grip_u;
    r.gauge_displacement_at_equilibrium_peak = centre.gauge;
  }
}

void TensionLoading::track_peak(double load, double load_fixed, TensionTestResult& r) {
  if (load <= r.peak_load)
    return;
  r.peak_load = load;
  r.grip_imbalance_at_peak = (load - load_fixed) / load;
  r.peak_step = specimen_.steps_done();
  r.gauge_displacement_at_peak = specimen_.gauge_displacement();
  r.grip_displacement_at_peak = st_.grip_u;
  if (on_new_peak)
    on_new_peak();
}

std::string TensionLoading::stop_reason(double load, const TensionTestResult& r) const {
  const double grip_u = st_.grip_u;
  if (!r.broken.empty() && r.peak_load > 0.0 && load < control_.stop_load_fraction * r.peak_load)
    return "failure: load fell below the stop fraction of the peak";
  if (control_.stop_travel_after_peak > 0.0 && !r.broken.empty() &&
      grip_u - r.grip_displacement_at_peak > control_.stop_travel_after_peak)
    return "the grip moved the stop travel past the peak without a new one";
  if (grip_u >= max_displacement_)
    return "grip displacement limit reached";
  if (control_.max_steps > 0 && specimen_.steps_done() >= control_.max_steps)
    return "step limit reached";
  return {};
}

void TensionLoading::record(
    std::uint64_t s, double load, double load_fixed, bool last, bool broke, TensionTestResult& r) {
  GrippedSpecimen& sp = specimen_;
  LoopState& st = st_;
  if (s % st.record_every == 0 || last || broke) {
    r.curve.push_back({sp.steps_done(), static_cast<double>(sp.steps_done()) * st.dt, st.grip_u,
                       sp.gauge_displacement(), load, load_fixed, sp.broken_count()});
    if (on_record)
      on_record(r.curve.back());
  }
  if (on_snapshot && snapshot_count > 0 && st.next_snapshot < snapshot_count &&
      st.grip_u >= max_displacement_ * st.next_snapshot / snapshot_count) {
    on_snapshot();
    ++st.next_snapshot;
  }
  if (on_progress && (s % progress_every == 0 || last))
    on_progress(TensionTestProgress{sp.steps_done(), load, r.peak_load, sp.broken_count(),
                                    st.grip_u, max_displacement_});
}

TensionTestResult TensionLoading::run() {
  GrippedSpecimen& sp = specimen_;
  TensionTestResult r;
  begin(r);
  if (on_snapshot && snapshot_count > 0)
    on_snapshot();
  for (std::uint64_t s = 0;; ++s) {
    set_grip_speed(s, r);
    sp.step(st_.v);
    st_.grip_u += st_.v * st_.dt;
    // The forces of this step act at the positions before the update.
    const double load = sp.moving_grip_load();
    st_.work += load * st_.v * st_.dt;
    const double load_fixed = sp.held_grip_load();
    const std::vector<DamageEvent>& damage = sp.new_damage();
    if (!damage.empty())
      st_.last_break_step = static_cast<double>(s);
    for (const auto& br : damage)
      r.broken.push_back({br.bond, br.step, br.mode, load, br.x, br.y, br.z});
    read_equilibrium(s, load, load_fixed, r);
    track_peak(load, load_fixed, r);
    std::string reason = stop_reason(load, r);
    const bool last = !reason.empty();
    record(s, load, load_fixed, last, !damage.empty(), r);
    if (last) {
      r.stop_reason = std::move(reason);
      break;
    }
  }
  if (on_snapshot && snapshot_count > 0)
    on_snapshot();
  r.steps = sp.steps_done();
  r.initial_stiffness = initial_stiffness_of(r.curve, r.peak_load, r.peak_step);
  return r;
}

double initial_stiffness_of(const std::vector<CurvePoint>& curve,
                            double peak_load,
                            std::uint64_t peak_step) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& c : curve) {
    if (c.step > peak_step)
      break;
    if (c.load < 0.1 * peak_load || c.load > 0.4 * peak_load)
      continue;
    sx += c.gauge_displacement;
    sy += c.load;
    sxx += c.gauge_displacement * c.gauge_displacement;
    sxy += c.gauge_displacement * c.load;
    ++n;
  }
  if (n >= 2 && n * sxx - sx * sx > 0.0)
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return 0.0;
}

} // namespace fdem
