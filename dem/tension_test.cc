#include "dem/tension_test.h"

#include "common/errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace fdem::dem {

GripMode grip_mode_from_string(const std::string& s) {
  if (s == "clamped")
    return GripMode::clamped;
  if (s == "axial")
    return GripMode::axial;
  throw InputError("grip mode '" + s + "' is not known: use clamped or axial");
}

const char* name(GripMode m) {
  return m == GripMode::clamped ? "clamped" : "axial";
}

std::uint8_t grip_dofs(GripMode mode) {
  return mode == GripMode::clamped ? std::uint8_t(prescribe_all) : std::uint8_t(prescribe_vx);
}

std::size_t nearest_ball_in_plan(const Particles& p,
                                 double x,
                                 double y,
                                 const std::function<bool(std::size_t)>& accept) {
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::max();
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (!accept(q))
      continue;
    const double d2 = std::pow(p.x0[3 * q] - x, 2) + std::pow(p.x0[3 * q + 1] - y, 2);
    if (d2 < best) {
      best = d2;
      nearest = q;
    }
  }
  return nearest;
}

std::array<std::vector<std::uint32_t>, 2>
end_grips(const Particles& p, double lo, double hi, double grip_length) {
  std::array<std::vector<std::uint32_t>, 2> g;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double x = p.x0[3 * q];
    if (x < lo + grip_length)
      g[0].push_back(static_cast<std::uint32_t>(q));
    else if (x > hi - grip_length)
      g[1].push_back(static_cast<std::uint32_t>(q));
  }
  if (g[0].empty() || g[1].empty()) {
    std::ostringstream msg;
    msg << "Loading/grip length = " << grip_length << " m leaves a grip without balls";
    throw InputError(msg.str());
  }
  return g;
}

TensionTest::TensionTest(BondedParticleSimulation& sim,
                         const TensionSpecimen& specimen,
                         const TensionTestSettings& settings)
    : sim_(sim)
    , specimen_(specimen)
    , settings_(settings) {
  fixed_group_ = sim_.add_boundary_group({specimen_.fixed_grip, specimen_.grip_dofs, {}, {}});
  moving_group_ = sim_.add_boundary_group({specimen_.moving_grip, specimen_.grip_dofs, {}, {}});
  max_displacement_ = settings_.max_grip_displacement > 0.0 ? settings_.max_grip_displacement
                                                            : 0.05 * specimen_.free_length;
}

TensionTestResult TensionTest::run() {
  const auto& p = sim_.particles();
  const double dt = sim_.settings().time_step;
  // Wave transit along the specimen with the stiffest bond (an upper bound on the wave speed).
  double cmax = 0.0;
  for (const auto& t : sim_.bond_types())
    cmax = std::max(cmax, t.kn_area);
  const double m = p.mass.empty() ? 1.0 : p.mass[0];
  transit_ = specimen_.length / (specimen_.spacing * std::sqrt(cmax / m));
  const double ramp = settings_.ramp_time > 0.0 ? settings_.ramp_time : 5.0 * transit_;
  const double V = settings_.grip_velocity;

  // Expected steps to the displacement limit, to space the curve rows and the snapshots.
  const double t_end = ramp / 2.0 + max_displacement_ / V;
  const auto expected_steps = static_cast<std::uint64_t>(t_end / dt) + 1;
  const std::uint64_t record_every =
      std::max<std::uint64_t>(1, expected_steps / std::max<std::size_t>(1, settings_.curve_points));
  std::size_t next_snapshot = 1;

  TensionTestResult r;
  r.gauge_particles = specimen_.gauge;
  double grip_u = 0.0;
  const auto gauge = [&] {
    const auto a = specimen_.gauge[0], b = specimen_.gauge[1];
    return (p.x[3 * b] - p.x0[3 * b]) - (p.x[3 * a] - p.x0[3 * a]);
  };
  const auto bond_midpoint = [&](std::size_t k, BrokenBondRecord& rec) {
    const auto i = sim_.bonds().i[k], j = sim_.bonds().j[k];
    rec.x = 0.5 * (p.x0[3 * i] + p.x0[3 * j]);
    rec.y = 0.5 * (p.x0[3 * i + 1] + p.x0[3 * j + 1]);
    rec.z = 0.5 * (p.x0[3 * i + 2] + p.x0[3 * j + 2]);
  };
  if (on_snapshot && snapshot_count > 0)
    on_snapshot(sim_);

  double work = 0.0;                   // work done by the moving grip on the plate
  double v = 0.0;                      // grip speed now
  double v_target = V;                 // what the quasi-static control asks for
  const double dv_max = V * dt / ramp; // no faster change of speed than the initial ramp's
  // After a hold the grip speeds up again over `restart_ramp` transits (0: at the start's rate,
  // which costs each hold 2.5 transits of lost travel on top of the hold itself).
  const double dv_restart =
      settings_.restart_ramp > 0.0 ? V * dt / (settings_.restart_ramp * transit_) : dv_max;
  bool restarting = false; // speeding up after a hold
  const double hold_steps = settings_.hold_after_break * transit_ / dt;
  double last_break_step = -1e300; // the loop's step at which a bond last broke
  bool was_holding = false;
  // The equilibrium reading (TensionTestResult::equilibrium_peak_load): a ring of the last
  // `window` steps' mean grip reaction and displacements, and their running sum.
  struct Reading {
    double mean_load, grip_u, gauge;
  };
  const auto window = static_cast<std::size_t>(std::max(1.0, std::round(transit_ / dt)));
  r.equilibrium_window_steps = window;
  std::vector<Reading> ring(window);
  double ring_sum = 0.0;
  for (std::uint64_t s = 0;; ++s) {
    // The kinetic-energy control (off by default): once bonds break, the grip slows down (to a
    // stop) while the kinetic energy is above `equilibrium_ratio` times the work done, and speeds
    // up again when it has settled; speed changes are as gentle as the start-up ramp.
    if (settings_.equilibrium_ratio > 0.0 && sim_.broken_bond_count() > 0 &&
        s % settings_.check_every == 0) {
      const double excess = sim_.kinetic_energy() / (settings_.equilibrium_ratio * work);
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
    sim_.boundary_group(moving_group_).velocity = {v, 0.0, 0.0};
    sim_.step();
    grip_u += v * dt;
    // The forces of this step act at the positions before the update: the reaction is the
    // negative of the internal force on the grip balls.
    const double load = -sim_.internal_force_on(moving_group_).x;
    work += load * v * dt;
    const double load_fixed = sim_.internal_force_on(fixed_group_).x;
    if (!sim_.new_breaks().empty())
      last_break_step = static_cast<double>(s);
    for (const auto& br : sim_.new_breaks()) {
      BrokenBondRecord rec;
      rec.bond = br.bond;
      rec.step = br.step;
      rec.mode = br.mode;
      rec.load = load;
      bond_midpoint(br.bond, rec);
      r.broken.push_back(rec);
    }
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
      r.peak_step = sim_.steps_done();
      r.gauge_displacement_at_peak = gauge();
      r.grip_displacement_at_peak = grip_u;
      if (on_new_peak)
        on_new_peak();
    }
    const bool failed =
        !r.broken.empty() && r.peak_load > 0.0 && load < settings_.stop_load_fraction * r.peak_load;
    const bool at_limit = grip_u >= max_displacement_;
    const bool out_of_steps = settings_.max_steps > 0 && sim_.steps_done() >= settings_.max_steps;
    const bool past_peak = settings_.stop_travel_after_peak > 0.0 && !r.broken.empty() &&
                           grip_u - r.grip_displacement_at_peak > settings_.stop_travel_after_peak;
    const bool last = failed || at_limit || out_of_steps || past_peak;
    if (s % record_every == 0 || last || !sim_.new_breaks().empty())
      r.curve.push_back({sim_.steps_done(), sim_.time(), grip_u, gauge(), load, load_fixed,
                         sim_.broken_bond_count()});
    if (on_snapshot && snapshot_count > 0 && next_snapshot < snapshot_count &&
        grip_u >= max_displacement_ * next_snapshot / snapshot_count) {
      on_snapshot(sim_);
      ++next_snapshot;
    }
    if (on_progress && (s % progress_every == 0 || last))
      on_progress(TensionTestProgress{sim_.steps_done(), load, r.peak_load,
                                      sim_.broken_bond_count(), grip_u, max_displacement_});
    if (last) {
      r.stop_reason = failed      ? "failure: load fell below the stop fraction of the peak"
                      : past_peak ? "the grip moved the stop travel past the peak without a new one"
                      : at_limit  ? "grip displacement limit reached"
                                  : "step limit reached";
      break;
    }
  }
  if (on_snapshot && snapshot_count > 0)
    on_snapshot(sim_);
  r.steps = sim_.steps_done();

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

} // namespace fdem::dem
