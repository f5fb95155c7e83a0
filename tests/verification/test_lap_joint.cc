// A lap joint whose bonds cannot break, pulled a little: its response is linear (contacts that stay
// closed and friction that sticks are linear springs) and, loaded symmetrically about its centre
// line, symmetric: the mirror image of every ball moves as its mirror image.
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/lap_joint_model.h"
#include "dem/tension_test.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

using namespace fdem;
using namespace fdem::dem;

namespace {

struct PulledJoint {
  LapJointModel model;
  TensionTestResult result;
  std::vector<double> x, x0; ///< final and reference positions
};

PulledJoint
pull_joint(double grip_displacement, double velocity, bool breakable, std::uint64_t max_steps = 0) {
  const LapJointGeometry g{0.040, 0.0064, 0.010, 0.050, 0.086};
  LatticeSpec spec;
  spec.layers = 2;
  spec.laminae = 2;
  const double R = g.thickness / (2.0 * spec.layers);
  const auto k =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  BondStrengths s;
  for (auto& c : s.by_class)
    c = {1e15, 1e15, 0.0};
  s.interlaminar = {1e15, 1e15, 0.0};
  if (breakable) { // the paper's Table 3 and Section 4.2
    s.by_class[0].tensile_strength = 330e6;
    s.by_class[1].tensile_strength = 55e6;
    s.by_class[3].tensile_strength = 50e6;
    s.interlaminar = {60e6, 100e6, 0.0};
  }
  const auto types = make_bond_types(k, s);
  const double kn_c = types[bond_type_index(BondClass::zz, false)].kn_area;
  const LinearContactCoefficients contact{kn_c, 0.5 * kn_c, 0.5};
  PulledJoint j{
      build_lap_joint_model(g, spec, 1800.0, types, contact, {0.02, 0.03, 0.5}), {}, {}, {}};
  SimulationSettings ss;
  ss.time_step = 0.8 * j.model.stable.critical;
  ss.contact = contact;
  ss.verlet_skin = 0.2 * R;
  ss.beta = 0.0;
  BondedParticleSimulation sim(j.model.lattice.particles, j.model.lattice.bonds, types, ss);
  sim.add_body(j.model.bolts[0].get());
  TensionTestSettings ts;
  ts.grip_mode = GripMode::clamped;
  ts.grip_length = 0.05;
  ts.gauge_length = 0.07;
  ts.grip_velocity = velocity;
  ts.max_grip_displacement = grip_displacement;
  ts.max_steps = max_steps;
  if (max_steps > 0) { // run the full count, no quasi-static hold
    ts.stop_load_fraction = -1e30;
    ts.hold_after_break = 0.0;
  }
  TensionTest test(sim, lap_joint_specimen(j.model.lattice, g, ts), ts);
  j.result = test.run();
  j.x = sim.particles().x;
  j.x0 = sim.particles().x0;
  return j;
}

TEST(LapJoint, UnbreakableJointRespondsLinearly) {
  const PulledJoint j = pull_joint(0.2e-3, 0.1, false);
  ASSERT_EQ(j.result.broken.size(), 0u);
  ASSERT_GT(j.result.peak_load, 0.0);
  // Secant stiffness (load over gauge displacement) at half and at full displacement.
  const auto& c = j.result.curve;
  const double u_end = c.back().gauge_displacement;
  ASSERT_GT(u_end, 0.0);
  const CurvePoint* half = nullptr;
  for (const auto& p : c)
    if (p.gauge_displacement >= 0.5 * u_end) {
      half = &p;
      break;
    }
  ASSERT_NE(half, nullptr);
  const double k_half = half->load / half->gauge_displacement, k_end = c.back().load / u_end;
  std::printf("unbreakable joint: %.3f kN at %.4f mm, secant stiffness %.4g (half) %.4g (end) "
              "N/m, bolt tilt %.3f deg\n",
              c.back().load / 1e3, u_end * 1e3, k_half, k_end,
              j.model.bolts[0]->tilt() * 180.0 / M_PI);
  // Linear to 2 %: pulled at 0.1 m/s, so that the joint's bending (its slowest mode, a period of
  // a few milliseconds) keeps up with the load; at the plates' 0.5 m/s it lags, and the secant
  // stiffness at half way is 24 % above the final one.
  EXPECT_NEAR(k_half / k_end, 1.0, 0.02);
  // The grips hold the two plates' ends in their planes: the load's eccentricity turns the bolt.
  EXPECT_GT(j.model.bolts[0]->tilt(), 0.0);
}

TEST(LapJoint, SymmetricLoadingGivesASymmetricResponse) {
  const PulledJoint j = pull_joint(0.1e-3, 0.05, false);
  const double W = 0.040;
  // Every ball's mirror image about y = W/2, found by its reference position.
  std::map<std::tuple<long, long, long>, std::size_t> at;
  const auto key = [&](double x, double y, double z) {
    return std::make_tuple(std::lround(x * 1e7), std::lround(y * 1e7), std::lround(z * 1e7));
  };
  const std::size_t N = j.x0.size() / 3;
  for (std::size_t q = 0; q < N; ++q)
    at[key(j.x0[3 * q], j.x0[3 * q + 1], j.x0[3 * q + 2])] = q;
  double umax = 0.0, asym = 0.0;
  std::size_t paired = 0;
  for (std::size_t q = 0; q < N; ++q) {
    const auto it = at.find(key(j.x0[3 * q], W - j.x0[3 * q + 1], j.x0[3 * q + 2]));
    ASSERT_NE(it, at.end()) << "ball " << q << " has no mirror image";
    const std::size_t m = it->second;
    ++paired;
    const double u[3] = {j.x[3 * q] - j.x0[3 * q], j.x[3 * q + 1] - j.x0[3 * q + 1],
                         j.x[3 * q + 2] - j.x0[3 * q + 2]};
    const double v[3] = {j.x[3 * m] - j.x0[3 * m], j.x[3 * m + 1] - j.x0[3 * m + 1],
                         j.x[3 * m + 2] - j.x0[3 * m + 2]};
    umax = std::max({umax, std::abs(u[0]), std::abs(u[1]), std::abs(u[2])});
    asym = std::max({asym, std::abs(u[0] - v[0]), std::abs(u[1] + v[1]), std::abs(u[2] - v[2])});
  }
  EXPECT_EQ(paired, N);
  ASSERT_GT(umax, 0.0);
  std::printf("symmetry: largest displacement %.4g m, largest mirror mismatch %.3g m\n", umax,
              asym);
  // Not to rounding: the plates' facing balls touch at exactly zero overlap at the start, and
  // whether a pair counts as touching in the first steps depends on the last bit; mirror pairs
  // then differ by a little. An asymmetric model (bolt, washers, grips, lattice) would be off by
  // a good fraction of the displacement.
  EXPECT_LT(asym, 1e-3 * umax);
  // The bolt moves along the load only.
  const Vec3 c = j.model.bolts[0]->bolt().centre - j.model.lattice.bolt_axis;
  EXPECT_LT(std::abs(c.y), 1e-4 * std::abs(c.x));
}

TEST(LapJoint, JointPulledAHundredTimesFasterStaysFinite) {
  // 50 m/s, a hundred times the scenes' rate, with breakable bonds: the joint tears apart, the
  // bolt is knocked about; nothing may go non-finite, and nothing may move much faster than the
  // grip (all the energy comes from it).
  PulledJoint j;
  ASSERT_NO_THROW(j = pull_joint(1.0, 50.0, true, 4000));
  EXPECT_EQ(j.result.steps, 4000u);
  EXPECT_GT(j.result.broken.size(), 0u);
  const double v_bolt = j.model.bolts[0]->bolt().velocity.norm();
  std::printf("50 m/s: %zu bonds broken, peak %.3g kN, bolt at %.3g m/s, tilt %.2f deg\n",
              j.result.broken.size(), j.result.peak_load / 1e3, v_bolt,
              j.model.bolts[0]->tilt() * 180.0 / M_PI);
  EXPECT_TRUE(std::isfinite(v_bolt));
  EXPECT_LT(v_bolt, 5.0 * 50.0);
  for (double x : j.x)
    ASSERT_TRUE(std::isfinite(x));
}

} // namespace
