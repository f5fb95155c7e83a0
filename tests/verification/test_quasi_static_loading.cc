// Quasi-static loading by damage events (Loading/hold after break): once a bond breaks the grip
// stops at once and stays still until no bond has broken for the hold time, so each damage event
// runs its course at a fixed grip. Checked on a small holed plate with the paper's strengths:
//  - the grip does not move while a hold lasts, and moves again after it (the control does what
//    it says);
//  - after a hold the grip speeds up linearly to full speed over the restart ramp;
//  - the peak does not depend on the loading rate: halving the grip speed moves it by less than
//    1 % (the quasi-static criterion), where a grip that keeps moving at the full rate
//    overshoots by more.
#include "dem/bonded_particle_simulation.h"
#include "dem/plate_lattice.h"
#include "dem/plate_tension_test.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace fdem;
using namespace fdem::dem;

namespace {

struct PullResult {
  TensionTestResult result;
  double transit_steps = 0.0; // one wave transit of the specimen, in steps
  double dt = 0.0;            // the time step
};

// How a plate is pulled: the grip's speed and control, and (for the equilibrium reading) a plate
// that cannot break, the local damping and the start-up ramp.
struct Pull {
  double grip_velocity = 0.5;
  double hold_after_break = 1.0;
  double stop_load_fraction = 0.5;
  double restart_ramp = 0.0;
  double stop_travel_after_peak = 0.0;
  bool breakable = true;              // false: every strength 1e10 Pa
  double local_damping = 0.7;         // PFC's alpha
  double ramp_time = 0.0;             // s; 0: five wave transits
  double max_grip_displacement = 0.0; // m; 0: 5 % of the free length
};

// A 60 x 12 mm plate, 3 ball layers (R = 0.64 mm), a 4 mm central hole, the paper's Table 3
// strengths, end-face grips: it breaks across the hole in a few hundred steps per millimetre.
PullResult pull(const Pull& how) {
  const auto material = test_materials::extren500();
  const double R = 0.64e-3;
  LatticeSpec spec;
  spec.layers = 3;
  spec.laminae = 3;
  const PlateGeometry g{0.06, 0.012, 6 * R, 0.004};
  auto lattice = build_plate_lattice(g, spec, 1800.0);
  const auto k = calibrate_contact_stiffness(material, {LatticeKind::paper, R, 1.0});
  BondStrengths s;
  s.by_class[0] = {330e6, 1e10, 0.0};
  s.by_class[1] = {55e6, 1e10, 0.0};
  s.by_class[3] = {50e6, 1e10, 0.0};
  s.by_class[2] = s.by_class[4] = s.by_class[5] = {1e10, 1e10, 0.0};
  s.interlaminar = {60e6, 100e6, 0.0};
  if (!how.breakable) {
    for (auto& c : s.by_class)
      c = {1e10, 1e10, 0.0};
    s.interlaminar = {1e10, 1e10, 0.0};
  }
  const auto types = make_bond_types(k, s);
  const double kn_c = types[bond_type_index(BondClass::yy, false)].kn_area;
  SimulationSettings ss;
  ss.time_step =
      0.8 *
      compute_stable_time_step(lattice.particles, lattice.bonds, types, kn_c, 0.5 * kn_c).critical;
  ss.contact = LinearContactCoefficients{kn_c, 0.5 * kn_c, 0.5};
  ss.verlet_skin = 0.2 * R;
  ss.local_damping = how.local_damping;
  BondedParticleSimulation sim(lattice.particles, lattice.bonds, types, ss);
  TensionTestSettings ts;
  ts.grip_length = 0.0;
  ts.grip_velocity = how.grip_velocity;
  ts.ramp_time = how.ramp_time;
  ts.gauge_length = 0.02;
  ts.max_grip_displacement = how.max_grip_displacement;
  ts.equilibrium_ratio = 0.0;
  ts.hold_after_break = how.hold_after_break;
  ts.restart_ramp = how.restart_ramp;
  ts.stop_travel_after_peak = how.stop_travel_after_peak;
  ts.stop_load_fraction = how.stop_load_fraction;
  ts.max_steps = 60000;
  ts.curve_points = 1000000; // every step: the holds are checked row by row
  PlateTensionTest test(sim, lattice, g, ts);
  PullResult run;
  run.result = test.run();
  run.transit_steps = test.wave_transit_time() / ss.time_step;
  run.dt = ss.time_step;
  return run;
}

PullResult pull_holed_plate(double grip_velocity,
                            double hold_after_break,
                            double stop_load_fraction = 0.5,
                            double restart_ramp = 0.0,
                            double stop_travel_after_peak = 0.0) {
  Pull how;
  how.grip_velocity = grip_velocity;
  how.hold_after_break = hold_after_break;
  how.stop_load_fraction = stop_load_fraction;
  how.restart_ramp = restart_ramp;
  how.stop_travel_after_peak = stop_travel_after_peak;
  return pull(how);
}

} // namespace

TEST(QuasiStaticLoading, GripHoldsStillAfterEachBreakUntilTheDamageHasSettled) {
  const double hold = 2.0;
  // Pulled on until the load is down to 2 % of the peak, so that the grip has to move on after
  // holds.
  const PullResult run = pull_holed_plate(0.5, hold, 0.02);
  const auto& r = run.result;
  ASSERT_FALSE(r.broken.empty());
  ASSERT_GT(r.curve.size(), 100u);
  const auto hold_steps = static_cast<std::uint64_t>(hold * run.transit_steps);
  // Each row is one step; from the first row after a break, the grip stands still for the hold.
  std::size_t checked = 0;
  for (const auto& br : r.broken) {
    for (std::size_t i = 1; i < r.curve.size(); ++i) {
      const auto& c = r.curve[i];
      if (c.step <= br.step + 1 || c.step > br.step + hold_steps)
        continue;
      // A later break restarts the hold; it is covered by that break's own rows.
      EXPECT_EQ(c.grip_displacement, r.curve[i - 1].grip_displacement)
          << "the grip moved at step " << c.step << ", " << (c.step - br.step)
          << " steps after a break (hold " << hold_steps << " steps)";
      ++checked;
    }
  }
  EXPECT_GT(checked, hold_steps);
  // And it moves on once a hold is over: the test does not stall at its first break.
  double u_first_break = 0.0;
  for (const auto& c : r.curve)
    if (c.step <= r.broken.front().step)
      u_first_break = c.grip_displacement;
  EXPECT_GT(r.curve.back().grip_displacement, u_first_break);
  EXPECT_EQ(r.stop_reason, "failure: load fell below the stop fraction of the peak");
  EXPECT_GT(r.held_steps, hold_steps);
  EXPECT_GT(r.holds, 0u);
  EXPECT_LE(r.holds, r.broken.size());
}

TEST(QuasiStaticLoading, HalvingTheGripSpeedMovesThePeakByLessThanOnePercent) {
  const PullResult fast = pull_holed_plate(0.5, 1.0);
  const PullResult slow = pull_holed_plate(0.25, 1.0);
  const PullResult unheld = pull_holed_plate(0.5, 0.0);
  const double change = slow.result.peak_load / fast.result.peak_load - 1.0;
  std::printf("peak %.4g kN at 0.5 m/s, %.4g kN at 0.25 m/s (%+.2f %%); without the hold %.4g kN "
              "(%+.2f %%); steps %llu, %llu, %llu\n",
              fast.result.peak_load / 1e3, slow.result.peak_load / 1e3, 100.0 * change,
              unheld.result.peak_load / 1e3,
              100.0 * (unheld.result.peak_load / fast.result.peak_load - 1.0),
              static_cast<unsigned long long>(fast.result.steps),
              static_cast<unsigned long long>(slow.result.steps),
              static_cast<unsigned long long>(unheld.result.steps));
  ASSERT_FALSE(fast.result.broken.empty());
  ASSERT_FALSE(slow.result.broken.empty());
  EXPECT_LT(std::abs(change), 0.01);
  // And so is the equilibrium reading, which stays within the hold's own error of the peak (it
  // averages over one transit, across the drop at the break).
  const double eq_change =
      slow.result.equilibrium_peak_load / fast.result.equilibrium_peak_load - 1.0;
  std::printf("equilibrium peak %.4g kN at 0.5 m/s, %.4g kN at 0.25 m/s (%+.2f %%)\n",
              fast.result.equilibrium_peak_load / 1e3, slow.result.equilibrium_peak_load / 1e3,
              100.0 * eq_change);
  EXPECT_LT(std::abs(eq_change), 0.01);
  EXPECT_NEAR(fast.result.equilibrium_peak_load / fast.result.peak_load, 1.0, 0.02);
  // The hold only ever lowers the peak: a grip that keeps moving loads the plate further while a
  // crack runs.
  EXPECT_GE(unheld.result.peak_load, fast.result.peak_load * 0.999);
}

TEST(QuasiStaticLoading, GripSpeedsUpOverTheRestartRampAfterAHold) {
  const double restart = 2.0;
  const double V = 0.5;
  const PullResult run = pull_holed_plate(V, 1.0, 0.02, restart);
  const auto& r = run.result;
  ASSERT_FALSE(r.broken.empty());
  const double dt = run.dt;
  const double ramp_steps = restart * run.transit_steps;
  // Every restart not cut short by a break: the grip's step rises by V dt / ramp_steps per step,
  // from rest to V dt, and is reached after ramp_steps steps.
  std::size_t restarts = 0;
  for (std::size_t i = 2; i + 1 < r.curve.size(); ++i) {
    const double du_prev = r.curve[i - 1].grip_displacement - r.curve[i - 2].grip_displacement;
    const double du = r.curve[i].grip_displacement - r.curve[i - 1].grip_displacement;
    if (!(du_prev == 0.0 && du > 0.0))
      continue; // not the first step after a hold
    std::size_t k = i;
    bool broke = false;
    while (k + 1 < r.curve.size() &&
           r.curve[k].grip_displacement - r.curve[k - 1].grip_displacement < V * dt * (1 - 1e-9)) {
      broke = broke || r.curve[k].broken_bonds != r.curve[k - 1].broken_bonds;
      ++k;
    }
    if (broke || k + 1 == r.curve.size())
      continue;
    ++restarts;
    const double steps_to_full_speed = static_cast<double>(r.curve[k].step - r.curve[i].step) + 1;
    EXPECT_NEAR(steps_to_full_speed, ramp_steps, 2.0) << "restart at step " << r.curve[i].step;
    EXPECT_NEAR(du, V * dt / ramp_steps, 1e-6 * V * dt) << "restart at step " << r.curve[i].step;
  }
  EXPECT_GT(restarts, 0u);
}

TEST(QuasiStaticLoading, StopsOnceTheGripHasMovedTheStopTravelPastThePeak) {
  const double travel = 0.02e-3;
  // No stop by the load (fraction 0): only the travel past the peak ends the test.
  const PullResult run = pull_holed_plate(0.5, 1.0, 0.0, 0.0, travel);
  const auto& r = run.result;
  ASSERT_FALSE(r.broken.empty());
  EXPECT_EQ(r.stop_reason, "the grip moved the stop travel past the peak without a new one");
  const auto& last = r.curve.back();
  const double dt = run.dt;
  EXPECT_GT(last.grip_displacement - r.grip_displacement_at_peak, travel);
  EXPECT_LE(last.grip_displacement - r.grip_displacement_at_peak, travel + 0.5 * dt * 1.000001);
  // The peak is the whole run's: no row after it carries more.
  for (const auto& c : r.curve)
    EXPECT_LE(c.load, r.peak_load);
}

// The equilibrium reading (TensionTestResult::equilibrium_peak_load). A plate that cannot break,
// without damping, started abruptly (a ramp of a fifth of a transit): its grips' reactions carry
// the plate's free vibration on top of the static load K u, for good, as nothing damps it. For a
// grip at constant speed that static load is the whole forced response (u = V t x / L has no
// acceleration), so the reading, the mean of both grips over one transit, must give K u at the
// centre of its window while the moving grip alone does not. K: the same plate pulled slowly
// with PFC's damping, where both grips agree.
TEST(EquilibriumReading, RemovesThePlatesFreeVibrationAndKeepsItsStaticLoad) {
  const double u_max = 0.03e-3;
  Pull slow;
  slow.breakable = false;
  slow.grip_velocity = 0.05;
  slow.max_grip_displacement = u_max;
  const PullResult reference = pull(slow);
  const auto& rs = reference.result;
  ASSERT_TRUE(rs.broken.empty());
  const auto& end = rs.curve.back();
  const double K = end.load / end.grip_displacement;
  // Quasi-static: the two grips agree, and the reading is K u.
  EXPECT_NEAR(end.load_fixed_grip / end.load, 1.0, 0.002);
  EXPECT_NEAR(rs.equilibrium_peak_load / (K * rs.grip_displacement_at_equilibrium_peak), 1.0,
              0.002);

  Pull fast = slow;
  fast.grip_velocity = 0.5;
  fast.local_damping = 0.0;
  fast.ramp_time = 0.2 * reference.transit_steps * reference.dt;
  const PullResult shaken = pull(fast);
  const auto& r = shaken.result;
  ASSERT_TRUE(r.broken.empty());
  EXPECT_NEAR(static_cast<double>(r.equilibrium_window_steps), shaken.transit_steps, 1.0);
  // The moving grip's reaction swings about K u: by more than 5 % somewhere past the ramp.
  double swing = 0.0;
  for (const auto& c : r.curve)
    if (c.grip_displacement > 0.3 * u_max)
      swing = std::max(swing, std::abs(c.load / (K * c.grip_displacement) - 1.0));
  const double reading = r.equilibrium_peak_load / (K * r.grip_displacement_at_equilibrium_peak);
  std::printf("undamped at 0.5 m/s: the moving grip swings %.1f %% about K u, the reading is "
              "%+.2f %% off K u; grips differ by %.1f %% at the last step\n",
              100 * swing, 100 * (reading - 1.0),
              100 * (r.curve.back().load / r.curve.back().load_fixed_grip - 1.0));
  EXPECT_GT(swing, 0.05);
  EXPECT_NEAR(reading, 1.0, 0.01);
}
