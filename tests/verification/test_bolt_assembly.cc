// The bolt as a free rigid body: what its contacts give and take balances (momentum), and the
// Gershgorin row a contact adds to the stable-step bound is an upper bound on the true row sums.
#include "dem/bolt_assembly.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace fdem::dem;

namespace {

constexpr double R = 0.64e-3, kn = 2e7, ks = 1e7, mu = 0.5;

TEST(BoltAssembly, BallThrownAtAFreeBoltConservesMomentum) {
  // One ball flies radially at the resting shank, bounces off; no damping. The contact force is
  // equal and opposite on ball and bolt at every step, so the total momentum stays what the ball
  // brought, and the energy comes back (a linear spring, central differences: to O(dt^2)).
  Particles p;
  const double m = 1800.0 * std::pow(2.0 * R, 3);
  p.add(5e-3 + R + 1e-6, 0.0, 3.2e-3, R, m, 0.4 * m * R * R, 0);
  const double v0 = -0.2;
  p.v[0] = v0;
  RigidBolt shank{{0.0, 0.0, 3.2e-3}, 5e-3, 3.2e-3, {}, {}};
  const double M = 50.0 * m; // light enough to move visibly
  BoltAssembly bolt(shank, {M, 0.5 * M * 25e-6, M * (75e-6 + 41e-6) / 12.0}, {kn, ks, mu}, p);
  const double dt = 0.05 * std::sqrt(m / kn);
  bool touched = false;
  for (int n = 0; n < 4000; ++n) {
    std::fill(p.f.begin(), p.f.end(), 0.0);
    std::fill(p.t.begin(), p.t.end(), 0.0);
    bolt.add_contact_forces(p, dt);
    touched = touched || bolt.touching_shank() > 0;
    for (int d = 0; d < 3; ++d) {
      p.v[d] += dt * p.f[d] / m;
      p.x[d] += dt * p.v[d];
    }
    bolt.advance(dt, 0.0);
    const double px = m * p.v[0] + M * bolt.bolt().velocity.x;
    ASSERT_NEAR(px, m * v0, 1e-12 * m * std::abs(v0)) << "step " << n;
  }
  ASSERT_TRUE(touched);
  EXPECT_GT(p.v[0], 0.0); // bounced
  const double e = 0.5 * m * p.v[0] * p.v[0] + bolt.kinetic_energy();
  EXPECT_NEAR(e, 0.5 * m * v0 * v0, 2e-3 * 0.5 * m * v0 * v0);
  // The contact force was radial (along x) and level with the centre: no turn.
  EXPECT_NEAR(bolt.tilt(), 0.0, 1e-12);
}

TEST(BoltAssembly, GershgorinRowOfAContactBoundsTheTrueRowSums) {
  // K = sum over the normal and two shear springs of k a a^T with a = [t, r_i x t, -t, -r_j x t];
  // the row sums of |M^-1/2 K M^-1/2| for body i's six degrees of freedom may not exceed the bound.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto random_unit = [&] {
    Vec3 v{u(rng), u(rng), u(rng)};
    return v * (1.0 / v.norm());
  };
  for (int trial = 0; trial < 200; ++trial) {
    const double m_i = 1e-5 * (1.5 + u(rng)), I_i = 1e-12 * (1.5 + u(rng)), r_i = 1e-3;
    const double m_j = 1e-2 * (1.5 + u(rng)), I_j = 1e-7 * (1.5 + u(rng)), r_j = 1e-2;
    const Vec3 n = random_unit();
    Vec3 t1 = n.cross(random_unit());
    t1 = t1 * (1.0 / t1.norm());
    const Vec3 t2 = n.cross(t1);
    const Vec3 arm_i = random_unit() * r_i, arm_j = random_unit() * r_j;
    double K[12][12] = {};
    const double k[3] = {kn, ks, ks};
    const Vec3 dirs[3] = {n, t1, t2};
    for (int s = 0; s < 3; ++s) {
      const Vec3 t = dirs[s], ri = arm_i.cross(t), rj = arm_j.cross(t);
      const double a[12] = {t.x, t.y, t.z, ri.x, ri.y, ri.z, -t.x, -t.y, -t.z, -rj.x, -rj.y, -rj.z};
      for (int r = 0; r < 12; ++r)
        for (int c = 0; c < 12; ++c)
          K[r][c] += k[s] * a[r] * a[c];
    }
    const double M[12] = {m_i, m_i, m_i, I_i, I_i, I_i, m_j, m_j, m_j, I_j, I_j, I_j};
    double row_i = 0.0;
    for (int r = 0; r < 6; ++r) {
      double sum = 0.0;
      for (int c = 0; c < 12; ++c)
        sum += std::abs(K[r][c]) / std::sqrt(M[r] * M[c]);
      row_i = std::max(row_i, sum);
    }
    const double bound = contact_gershgorin_row(kn, ks, m_i, I_i, r_i, m_j, I_j, r_j);
    EXPECT_LE(row_i, bound * (1.0 + 1e-12)) << "trial " << trial;
    EXPECT_GT(row_i, 0.05 * bound) << "trial " << trial; // and not absurdly loose
  }
}

} // namespace
