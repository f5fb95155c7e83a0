// The parallel bond against its closed-form strength: a pair of balls, one bond, driven by
// prescribed motion until the bond breaks.
#include "common/errors.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/stable_time_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace fdem::dem;

namespace {
constexpr double R = 0.5e-3;
constexpr double kn = 1.5e13, ks = 1.0e12; // Pa/m, Table 2 magnitudes

struct Pair {
  BondedParticleSimulation sim;
  std::size_t left, right;
  BondType type;
};

Pair make_pair(const BondStrength& strength, double beta, double dt_fraction = 0.5) {
  Particles p;
  const double m = 1800.0 * 8 * R * R * R;
  p.add(0.0, 0.0, 0.0, R, m, 0.4 * m * R * R, 0);
  p.add(2 * R, 0.0, 0.0, R, m, 0.4 * m * R * R, 0);
  Bonds b;
  b.add(0, 1, 0, BondClass::xx, false, 2 * R);
  const BondType t = BondType::make(kn, ks, R, strength);
  const double dt = dt_fraction * compute_stable_time_step(p, b, {t}, 0.0, 0.0).critical;
  SimulationSettings s;
  s.time_step = dt;
  s.local_damping = 0.0;
  s.beta = beta;
  Pair pair{BondedParticleSimulation(p, b, {t}, s), 0, 0, t};
  pair.left = pair.sim.add_boundary_group({{0}, prescribe_all, {}, {}});
  pair.right = pair.sim.add_boundary_group({{1}, prescribe_all, {}, {}});
  return pair;
}

// Runs until the bond breaks; returns the largest value of `measure` seen while intact.
template <class Measure>
double run_to_break(Pair& pair, Measure measure, std::size_t max_steps = 200000) {
  double last = 0.0;
  for (std::size_t s = 0; s < max_steps; ++s) {
    pair.sim.step();
    if (pair.sim.broken_bond_count() > 0)
      return last;
    last = measure();
  }
  ADD_FAILURE() << "bond did not break in " << max_steps << " steps";
  return last;
}
} // namespace

TEST(ParallelBond, BreaksInTensionAtStrengthTimesArea) {
  const double sigma_c = 330e6;
  Pair pair = make_pair({sigma_c, 1e12, 0.0}, 1.0);
  const double v = 0.1; // m/s (both balls prescribed: no dynamics, any rate will do)
  pair.sim.boundary_group(pair.right).velocity = {v, 0, 0};
  const double Fmax = run_to_break(pair, [&] { return pair.sim.internal_force_on(pair.left).x; });
  const double A = M_PI * R * R;
  // One step moves the force by kn A v dt: the resolution of the measurement.
  const double resolution = kn * A * v * pair.sim.settings().time_step;
  EXPECT_NEAR(Fmax, sigma_c * A, resolution + 1e-9 * sigma_c * A);
  EXPECT_EQ(pair.sim.bonds().state[0], BondState::broken_tension);
  // after the break nothing is transmitted
  pair.sim.step();
  EXPECT_EQ(pair.sim.internal_force_on(pair.left).x, 0.0);
}

TEST(ParallelBond, PureBendingBreaksAtSigmaITimesOneOverBetaRb) {
  const double sigma_c = 100e6;
  for (double beta : {1.0, 0.5}) {
    Pair pair = make_pair({sigma_c, 1e12, 0.0}, beta);
    // Equal and opposite rotation about y: relative rotation without shear at the contact point.
    const double w = 50.0; // rad/s
    pair.sim.boundary_group(pair.left).angular_velocity = {0, -w, 0};
    pair.sim.boundary_group(pair.right).angular_velocity = {0, w, 0};
    const double I = 0.25 * M_PI * R * R * R * R;
    const double Mmax =
        run_to_break(pair, [&] { return std::abs(pair.sim.particles().t[3 * pair.right + 1]); });
    const double expected = sigma_c * I / (beta * R);
    const double resolution = kn * I * 2 * w * pair.sim.settings().time_step;
    EXPECT_NEAR(Mmax, expected, resolution + 1e-9 * expected) << "beta " << beta;
    EXPECT_EQ(pair.sim.bonds().state[0], BondState::broken_tension) << "beta " << beta;
    EXPECT_NEAR(pair.sim.bonds().fs[0], 0.0, 0.0); // no shear force arose
  }
}

TEST(ParallelBond, ShearStrengthGrowsWithCompressionAsMohrCoulomb) {
  const double c = 40e6, phi = 30.0 * M_PI / 180.0;
  const double A = M_PI * R * R;
  for (double sigma_n : {0.0, -20e6, -60e6}) {
    Pair pair = make_pair({500e6, c, phi}, 1.0);
    // 1. compress to sigma_n (exactly: set the pair's distance)
    const double gap = sigma_n / kn; // L - L0
    auto& x = pair.sim.particles().x;
    x[3] = 2 * R + gap;
    // 2. slide the right ball around the left one (on the circle of the compressed distance, so
    //    that sliding does not change the normal stress), rotations held at zero; measure the
    //    tangential part of the bond force.
    const double v = 0.1;
    auto& sim = pair.sim;
    const auto tangential_force = [&] {
      const auto& px = sim.particles().x;
      const Vec3 n = (Vec3::load(&px[3]) - Vec3::load(&px[0])) * (1.0 / (2 * R + gap));
      const Vec3 F = sim.internal_force_on(pair.left);
      return (F - n * F.dot(n)).norm();
    };
    double Fs = 0.0;
    for (int s = 0; s < 200000 && sim.broken_bond_count() == 0; ++s) {
      const auto& px = sim.particles().x;
      const double dx = px[3] - px[0], dy = px[4] - px[1], L = std::hypot(dx, dy);
      sim.boundary_group(pair.right).velocity = {-v * dy / L, v * dx / L, 0};
      sim.step();
      if (sim.broken_bond_count() == 0)
        Fs = tangential_force();
    }
    const double expected = (c - sigma_n * std::tan(phi)) * A;
    const double resolution = ks * A * v * pair.sim.settings().time_step;
    EXPECT_NEAR(Fs, expected, resolution + 1e-5 * expected) << "sigma_n " << sigma_n;
    EXPECT_EQ(pair.sim.bonds().state[0], BondState::broken_shear);
  }
}

TEST(ParallelBond, ShearStrengthUnderTensionIsCappedAtTheTensileStrength) {
  // Mohr-Coulomb under tension lowers the shear strength, but no further than at sigma = sigma_c.
  const BondType t = BondType::make(kn, ks, R, {10e6, 40e6, 60.0 * M_PI / 180.0});
  ParallelBondModel model(1.0);
  Vec3 fs, mb;
  double mt = 0.0, damage = 0.0;
  const double L0 = 2 * R;
  // stretch to just below sigma_c
  const double stretch = 0.999 * 10e6 / kn;
  const auto u =
      model.update(t, L0, PairState{{0, 0, 0}, {L0 + stretch, 0, 0}, R, R, {}, {}, {}, {}}, 1e-9,
                   fs, mt, mb, damage);
  EXPECT_EQ(u.state, BondState::intact);
  EXPECT_NEAR(u.shear_strength, 40e6 - 0.999 * 10e6 * std::tan(60.0 * M_PI / 180.0), 1e-3);
  EXPECT_GT(u.shear_strength, 40e6 - 10e6 * std::tan(60.0 * M_PI / 180.0));
}

// Softening bonds (a fracture energy G): the bond reaches its strength as before, then its force
// falls linearly with the stretch to zero, so that breaking it takes the work G per unit section.
namespace {
// One bond, stretched along x by prescribed distances: the quasi-static force-stretch curve.
struct StretchedBond {
  BondType t;
  ParallelBondModel model{0.0};
  Vec3 fs, mb;
  double mt = 0.0, damage = 0.0;
  BondUpdate at(double stretch) {
    const double L0 = 2 * R;
    return model.update(t, L0, PairState{{0, 0, 0}, {L0 + stretch, 0, 0}, R, R, {}, {}, {}, {}},
                        1e-9, fs, mt, mb, damage);
  }
};
} // namespace

TEST(ParallelBond, SofteningBondDoesItsFractureEnergyOfWorkBeforeBreaking) {
  const double sigma_c = 330e6, A = M_PI * R * R;
  const double brittle = sigma_c * sigma_c / (2 * kn); // J/m^2: the brittle bond's work
  const double G = 4 * brittle;
  StretchedBond b;
  b.t = BondType::make(kn, ks, R, {sigma_c, 1e12, 0.0, G, 0.0});
  ASSERT_TRUE(b.t.softens);
  EXPECT_DOUBLE_EQ(b.t.softening_tension, 3.0);
  const double delta0 = sigma_c / kn, step = delta0 / 2000;
  double work = 0.0, peak = 0.0, last = 0.0, stretch = 0.0;
  for (int s = 1; s < 100000; ++s) {
    stretch = s * step;
    const BondUpdate u = b.at(stretch);
    if (u.state != BondState::intact) {
      EXPECT_EQ(u.state, BondState::broken_tension);
      EXPECT_EQ(u.force_i.x, 0.0);
      break;
    }
    const double F = u.force_i.x; // on i, towards j: tension positive
    work += 0.5 * (F + last) * step;
    peak = std::max(peak, F);
    last = F;
  }
  // the peak is the brittle bond's; the bond breaks at (1 + s) times its stretch there, having
  // taken G A of work (the last trapezoid, from the last intact force to zero, is left out:
  // at most one step of force)
  EXPECT_NEAR(peak, sigma_c * A, kn * A * step);
  EXPECT_NEAR(stretch, 4 * delta0, 1.01 * step);
  EXPECT_NEAR(work, G * A, 1e-3 * G * A);
  EXPECT_EQ(b.damage, 1.0);
}

TEST(ParallelBond, SofteningBondUnloadsAlongTheSecantBearsInCompressionAndDoesNotHeal) {
  const double sigma_c = 100e6, A = M_PI * R * R;
  const double G = 3 * sigma_c * sigma_c / (2 * kn); // s = 2: breaks at three times delta0
  StretchedBond b;
  b.t = BondType::make(kn, ks, R, {sigma_c, 1e12, 0.0, G, 0.0});
  const double delta0 = sigma_c / kn;
  b.at(0.5 * delta0);
  EXPECT_EQ(b.damage, 0.0);
  // half way down the softening branch: force (1 - d) kn A 2 delta0 = sigma_c A / 2
  const BondUpdate top = b.at(2 * delta0);
  EXPECT_NEAR(top.force_i.x, 0.5 * sigma_c * A, 1e-9 * sigma_c * A);
  const double d = b.damage;
  EXPECT_NEAR(d, 0.75, 1e-12); // 1 - (1 + s - r) / (s r) at r = 2, s = 2
  // unloading is secant: the force is proportional to the stretch, the damage stays
  EXPECT_NEAR(b.at(delta0).force_i.x, (1 - d) * kn * A * delta0, 1e-9 * sigma_c * A);
  EXPECT_EQ(b.damage, d);
  // a crack closes: in compression the bond bears with its whole stiffness
  EXPECT_NEAR(b.at(-0.5 * delta0).force_i.x, -kn * A * 0.5 * delta0, 1e-9 * sigma_c * A);
  // back to the largest stretch seen: the same force, no new damage
  EXPECT_NEAR(b.at(2 * delta0).force_i.x, top.force_i.x, 1e-9 * sigma_c * A);
  EXPECT_EQ(b.damage, d);
  // and on: it breaks at 3 delta0
  EXPECT_EQ(b.at(2.999 * delta0).state, BondState::intact);
  EXPECT_EQ(b.at(3.001 * delta0).state, BondState::broken_tension);
}

TEST(ParallelBond, ShearSofteningDoesItsShearFractureEnergyOfWork) {
  const double c = 40e6, A = M_PI * R * R;
  const double Gs = 5 * c * c / (2 * ks);
  const BondType t = BondType::make(kn, ks, R, {1e12, c, 0.0, 0.0, Gs});
  EXPECT_DOUBLE_EQ(t.softening_shear, 4.0);
  EXPECT_DOUBLE_EQ(t.softening_tension, 0.0);
  ParallelBondModel model(0.0);
  Vec3 fs, mb;
  double mt = 0.0, damage = 0.0;
  const double L0 = 2 * R, dt = 1e-9;
  // ball j slides along y at v: the shear spring grows by ks A v dt a step, the balls stay put
  const double delta0 = c / ks, v = delta0 / 2000 / dt;
  double work = 0.0, peak = 0.0, last = 0.0;
  int steps = 0;
  for (; steps < 100000; ++steps) {
    const BondUpdate u =
        model.update(t, L0, PairState{{0, 0, 0}, {L0, 0, 0}, R, R, {}, {0, v, 0}, {}, {}}, dt, fs,
                     mt, mb, damage);
    if (u.state != BondState::intact) {
      EXPECT_EQ(u.state, BondState::broken_shear);
      break;
    }
    const double F = std::abs(u.force_i.y);
    work += 0.5 * (F + last) * v * dt;
    peak = std::max(peak, F);
    last = F;
  }
  EXPECT_NEAR(peak, c * A, ks * A * v * dt);
  EXPECT_NEAR(steps, 5 * 2000, 2);
  EXPECT_NEAR(work, Gs * A, 1e-3 * Gs * A);
}

TEST(ParallelBond, FractureEnergyBelowTheBrittleBondsWorkIsRefused) {
  const double sigma_c = 330e6, brittle = sigma_c * sigma_c / (2 * kn);
  try {
    BondType::make(kn, ks, R, {sigma_c, 1e12, 0.0, 0.5 * brittle, 0.0});
    FAIL() << "a fracture energy below the brittle bond's work was accepted";
  } catch (const fdem::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fracture energy"), std::string::npos) << what;
    EXPECT_NE(what.find("snap back"), std::string::npos) << what;
  }
  // exactly the brittle work is the brittle bond; 0 too
  EXPECT_FALSE(BondType::make(kn, ks, R, {sigma_c, 1e12, 0.0, brittle, 0.0}).softens);
  EXPECT_FALSE(BondType::make(kn, ks, R, {sigma_c, 1e12, 0.0, 0.0, 0.0}).softens);
}

// A ball's group is kept in two bytes: the 65 535th group is refused, not wrapped onto another.
TEST(ParallelBond, AGroupPastTheLastOneIsRefused) {
  Pair pair = make_pair({330e6, 1e12, 0.0}, 1.0);
  for (std::size_t k = 2; k < 65535; ++k)
    EXPECT_EQ(pair.sim.add_boundary_group({{0}, 0, {}, {}}), k);
  EXPECT_THROW(pair.sim.add_boundary_group({{0}, 0, {}, {}}), std::invalid_argument);
  // ball 0 is in the last group taken, with its dofs (none): it moves freely, ball 1 stays held
  pair.sim.boundary_group(pair.right).velocity = {1.0, 0.0, 0.0};
  pair.sim.step(); // ball 1 moves away
  pair.sim.step(); // the stretched bond pulls ball 0
  EXPECT_EQ(pair.sim.particles().v[3], 1.0);
  EXPECT_NE(pair.sim.particles().v[0], 0.0);
}
