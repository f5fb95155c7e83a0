// A bolt's failure mode from the broken bonds: each mode's crack path broken through gives that
// mode, a partial path with damage in front of the hole gives bearing, nothing broken intact; the
// paths stop at the next hole in the bolt's row.
#include "dem/bolt_failure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace fdem;
using namespace fdem::dem;

namespace {

LapJointLattice single_bolt() {
  return build_lap_joint_lattice(LapJointGeometry{}, {LatticeKind::paper, 3, 1.0, 5}, 1800.0);
}

// Every bond of `plate` whose midpoint satisfies `pick`, as broken.
std::vector<BrokenBondRecord> breaks(const LapJointLattice& j,
                                     int plate,
                                     const std::function<bool(BondClass, double, double)>& pick) {
  std::vector<BrokenBondRecord> out;
  const auto& b = j.bonds;
  const auto& x0 = j.particles.x0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (j.plate[b.i[k]] != plate || b.is_interlaminar(k))
      continue;
    const double x = 0.5 * (x0[3 * b.i[k]] + x0[3 * b.j[k]]);
    const double y = 0.5 * (x0[3 * b.i[k] + 1] + x0[3 * b.j[k] + 1]);
    if (pick(b.bond_class(k), x, y)) {
      BrokenBondRecord r;
      r.bond = k;
      r.x = x;
      r.y = y;
      out.push_back(r);
    }
  }
  return out;
}

} // namespace

TEST(BoltFailure, EachModesPathBrokenThroughGivesThatMode) {
  const LapJointLattice j = single_bolt();
  const double D = LapJointGeometry{}.hole_diameter, a = 0.5 * D, h = 2.0 * j.radius;
  const Vec3 c = j.bolt_axes[0];
  // The lower plate: the bolt bears towards +x.
  const auto cleavage = breaks(j, 0, [&](BondClass k, double x, double y) {
    return k == BondClass::yy && std::abs(y - c.y) < a && x > c.x + a;
  });
  BoltFailure f = bolt_failure(j, D, 0, 0, j.bonds, cleavage);
  EXPECT_EQ(f.mode, BoltFailureMode::cleavage);
  EXPECT_DOUBLE_EQ(f.cleavage, 1.0);
  EXPECT_LT(f.net_tension, 0.2);
  const auto shear_out = breaks(j, 0, [&](BondClass k, double x, double y) {
    return k == BondClass::xy && x > c.x && std::abs(std::abs(y - c.y) - a) < h;
  });
  f = bolt_failure(j, D, 0, 0, j.bonds, shear_out);
  EXPECT_EQ(f.mode, BoltFailureMode::shear_out);
  EXPECT_DOUBLE_EQ(f.shear_out, 1.0);
  EXPECT_EQ(f.cleavage, 0.0);
  const auto net = breaks(j, 0, [&](BondClass k, double x, double y) {
    return k == BondClass::xx && std::abs(x - c.x) < a && std::abs(y - c.y) > a;
  });
  f = bolt_failure(j, D, 0, 0, j.bonds, net);
  EXPECT_EQ(f.mode, BoltFailureMode::net_tension);
  EXPECT_DOUBLE_EQ(f.net_tension, 1.0);
  // One ligament only: the lesser side reads nothing, the section still carries load.
  const auto one_side = breaks(j, 0, [&](BondClass k, double x, double y) {
    return k == BondClass::xx && std::abs(x - c.x) < a && y - c.y > a;
  });
  EXPECT_EQ(bolt_failure(j, D, 0, 0, j.bonds, one_side).net_tension, 0.0);
  // The upper plate's modes lie on the other side: the lower plate's cleavage is not its.
  EXPECT_EQ(bolt_failure(j, D, 1, 0, j.bonds, cleavage).mode, BoltFailureMode::intact);
}

TEST(BoltFailure, DamageInFrontOfTheHoleWithoutAThroughCrackIsBearing) {
  const LapJointLattice j = single_bolt();
  const double D = LapJointGeometry{}.hole_diameter, a = 0.5 * D;
  const Vec3 c = j.bolt_axes[0];
  EXPECT_EQ(bolt_failure(j, D, 0, 0, j.bonds, {}).mode, BoltFailureMode::intact);
  // The upper plate bears towards -x: a crushed zone in front of its hole, a split half way.
  const auto crushed = breaks(j, 1, [&](BondClass k, double x, double y) {
    return k == BondClass::yy && std::abs(y - c.y) < a && x < c.x - a &&
           x > c.x - a - 0.5 * (c.x - a - j.upper_shift);
  });
  const BoltFailure f = bolt_failure(j, D, 1, 0, j.bonds, crushed);
  EXPECT_EQ(f.mode, BoltFailureMode::bearing);
  EXPECT_GT(f.bearing_broken, 0u);
  EXPECT_NEAR(f.cleavage, 0.5, 0.1);
}

TEST(BoltFailure, APathStopsAtTheNextHoleInTheRow) {
  LapJointGeometry g;
  g.lap_length = 0.08;
  g.bolt_columns = 2;
  g.pitch = 0.03;
  const LapJointLattice j = build_lap_joint_lattice(g, {LatticeKind::paper, 3, 1.0, 5}, 1800.0);
  const double a = 0.5 * g.hole_diameter;
  const Vec3 c0 = j.bolt_axes[0], c1 = j.bolt_axes[1];
  // The lower plate's first bolt splits to the second bolt's hole only: through for bolt 0.
  const auto split = breaks(j, 0, [&](BondClass k, double x, double y) {
    return k == BondClass::yy && std::abs(y - c0.y) < a && x > c0.x + a && x < c1.x - a;
  });
  EXPECT_EQ(bolt_failure(j, g.hole_diameter, 0, 0, j.bonds, split).mode, BoltFailureMode::cleavage);
  EXPECT_EQ(bolt_failure(j, g.hole_diameter, 0, 1, j.bonds, split).cleavage, 0.0);
  EXPECT_EQ(nearest_bolt(j, c1.x + 0.001, c1.y), 1u);
}
