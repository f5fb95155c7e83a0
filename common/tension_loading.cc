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
  TensionTestResult& r = r_;
  if (!restored_) {
    r = TensionTestResult{};
    begin(r);
    next_s_ = 0;
    if (on_snapshot && snapshot_count > 0)
      on_snapshot();
  }
  restored_ = false;
  for (std::uint64_t s = next_s_;; ++s) {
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
    // The state is whole here: the next step is s + 1.
    next_s_ = s + 1;
    if (interrupt_requested && interrupt_requested()) {
      if (on_checkpoint)
        on_checkpoint();
      r.stop_reason = "interrupted";
      r.interrupted = true;
      break;
    }
    if (checkpoint_due && on_checkpoint && checkpoint_due())
      on_checkpoint();
  }
  if (on_snapshot && snapshot_count > 0 && !r.interrupted)
    on_snapshot();
  r.steps = sp.steps_done();
  r.initial_stiffness = initial_stiffness_of(r.curve, r.peak_load, r.peak_step);
  return std::move(r);
}

namespace {

/// The loading's arrays are named <prefix>.<name>.
struct Named {
  const std::string& prefix;
  std::string operator()(const char* name) const { return prefix + "." + name; }
};

} // namespace

void TensionLoading::save_state(StateArchive& a, const std::string& prefix) const {
  const Named n{prefix};
  const LoopState& st = st_;
  a.put(n("loop"), std::vector<double>{st.dt, st.transit, st.ramp, st.grip_u, st.work, st.v,
                                       st.v_target, st.dv_max, st.dv_restart, st.hold_steps,
                                       st.last_break_step, st.ring_sum});
  a.put(n("loop_counts"),
        std::vector<std::uint64_t>{st.record_every, st.next_snapshot, st.restarting ? 1u : 0u,
                                   st.was_holding ? 1u : 0u, st.window, next_s_});
  std::vector<double> ring;
  ring.reserve(3 * st.ring.size());
  for (const auto& e : st.ring)
    ring.insert(ring.end(), {e.mean_load, e.grip_u, e.gauge});
  a.put(n("ring"), ring);

  const TensionTestResult& r = r_;
  std::vector<double> curve;
  std::vector<std::uint64_t> curve_counts;
  for (const CurvePoint& c : r.curve) {
    curve.insert(curve.end(),
                 {c.time, c.grip_displacement, c.gauge_displacement, c.load, c.load_fixed_grip});
    curve_counts.insert(curve_counts.end(), {c.step, c.broken_bonds});
  }
  a.put(n("curve"), curve);
  a.put(n("curve_counts"), curve_counts);
  std::vector<double> broken;
  std::vector<std::uint64_t> broken_counts;
  for (const BrokenBondRecord& b : r.broken) {
    broken.insert(broken.end(), {b.load, b.x, b.y, b.z});
    broken_counts.insert(broken_counts.end(), {b.bond, b.step, b.mode});
  }
  a.put(n("broken"), broken);
  a.put(n("broken_counts"), broken_counts);
  a.put(n("result"),
        std::vector<double>{r.peak_load, r.gauge_displacement_at_peak, r.grip_displacement_at_peak,
                            r.equilibrium_peak_load, r.grip_displacement_at_equilibrium_peak,
                            r.gauge_displacement_at_equilibrium_peak, r.grip_imbalance_at_peak});
  a.put(n("result_counts"),
        std::vector<std::uint64_t>{r.peak_step, r.equilibrium_window_steps, r.held_steps, r.holds});
}

void TensionLoading::restore_state(const StateArchive& a, const std::string& prefix) {
  const Named n{prefix};
  std::vector<double> loop;
  std::vector<std::uint64_t> counts;
  a.get(n("loop"), loop, 12);
  a.get(n("loop_counts"), counts, 6);
  LoopState& st = st_;
  st = LoopState{};
  st.dt = loop[0];
  st.transit = loop[1];
  if (st.dt != specimen_.time_step() || st.transit != specimen_.wave_transit_time())
    throw StateMismatch("checkpoint: the loading's time step and wave transit (" +
                        std::to_string(st.dt) + " s, " + std::to_string(st.transit) +
                        " s) are not this run's (" + std::to_string(specimen_.time_step()) +
                        " s, " + std::to_string(specimen_.wave_transit_time()) + " s)");
  st.ramp = loop[2];
  st.grip_u = loop[3];
  st.work = loop[4];
  st.v = loop[5];
  st.v_target = loop[6];
  st.dv_max = loop[7];
  st.dv_restart = loop[8];
  st.hold_steps = loop[9];
  st.last_break_step = loop[10];
  st.ring_sum = loop[11];
  st.record_every = counts[0];
  st.next_snapshot = counts[1];
  st.restarting = counts[2] != 0;
  st.was_holding = counts[3] != 0;
  st.window = counts[4];
  next_s_ = counts[5];
  std::vector<double> ring;
  a.get(n("ring"), ring, 3 * st.window);
  st.ring.resize(st.window);
  for (std::size_t k = 0; k < st.window; ++k)
    st.ring[k] = {ring[3 * k], ring[3 * k + 1], ring[3 * k + 2]};

  TensionTestResult r;
  const auto& curve = a.get<double>(n("curve"));
  const auto& curve_counts = a.get<std::uint64_t>(n("curve_counts"));
  if (curve.size() % 5 != 0 || curve_counts.size() != 2 * (curve.size() / 5))
    throw StateMismatch("checkpoint: the curve's arrays do not fit together");
  for (std::size_t k = 0; k < curve.size() / 5; ++k)
    r.curve.push_back({curve_counts[2 * k], curve[5 * k], curve[5 * k + 1], curve[5 * k + 2],
                       curve[5 * k + 3], curve[5 * k + 4],
                       static_cast<std::size_t>(curve_counts[2 * k + 1])});
  const auto& broken = a.get<double>(n("broken"));
  const auto& broken_counts = a.get<std::uint64_t>(n("broken_counts"));
  if (broken.size() % 4 != 0 || broken_counts.size() != 3 * (broken.size() / 4))
    throw StateMismatch("checkpoint: the broken bonds' arrays do not fit together");
  for (std::size_t k = 0; k < broken.size() / 4; ++k)
    r.broken.push_back({static_cast<std::size_t>(broken_counts[3 * k]), broken_counts[3 * k + 1],
                        static_cast<std::uint8_t>(broken_counts[3 * k + 2]), broken[4 * k],
                        broken[4 * k + 1], broken[4 * k + 2], broken[4 * k + 3]});
  std::vector<double> res;
  std::vector<std::uint64_t> res_counts;
  a.get(n("result"), res, 7);
  a.get(n("result_counts"), res_counts, 4);
  r.peak_load = res[0];
  r.gauge_displacement_at_peak = res[1];
  r.grip_displacement_at_peak = res[2];
  r.equilibrium_peak_load = res[3];
  r.grip_displacement_at_equilibrium_peak = res[4];
  r.gauge_displacement_at_equilibrium_peak = res[5];
  r.grip_imbalance_at_peak = res[6];
  r.peak_step = res_counts[0];
  r.equilibrium_window_steps = res_counts[1];
  r.held_steps = res_counts[2];
  r.holds = res_counts[3];
  r_ = std::move(r);
  restored_ = true;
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
