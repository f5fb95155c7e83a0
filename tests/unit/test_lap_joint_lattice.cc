// The lap joint's lattice: two plates in place, one hole through both, bonded within each plate and
// touching (unbonded) across the lap.
#include "common/errors.h"
#include "dem/lap_joint_lattice.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace fdem::dem;

namespace {

TEST(LapJointLattice, TwoPlatesInPlaceWithOneHoleThroughBoth) {
  const LapJointGeometry g; // 40 mm wide, 50 mm overlap, F = 86 mm
  LatticeSpec spec;
  spec.layers = 2; // R = 1.6 mm: coarse, fast
  const LapJointLattice j = build_lap_joint_lattice(g, spec, 1800.0);
  const double R = j.radius, T = g.thickness;
  ASSERT_NEAR(R, T / 4.0, 1e-15);
  ASSERT_EQ(j.plate.size(), j.particles.size());
  const auto& x = j.particles.x;
  double lower_x_max = 0.0, upper_x_min = 1.0;
  for (std::size_t q = 0; q < j.particles.size(); ++q) {
    const double px = x[3 * q], py = x[3 * q + 1], pz = x[3 * q + 2];
    const bool upper = j.plate[q] == 1;
    EXPECT_EQ(upper, q >= j.n_lower);
    // each plate in its own thickness
    EXPECT_TRUE(upper ? (pz > T && pz < 2 * T) : (pz > 0 && pz < T)) << "ball " << q;
    // no ball centre in the hole of either plate
    EXPECT_GE(std::hypot(px - j.bolt_axis.x, py - j.bolt_axis.y), 0.5 * g.hole_diameter);
    (upper ? upper_x_min : lower_x_max) =
        upper ? std::min(upper_x_min, px) : std::max(lower_x_max, px);
  }
  // The plates overlap over the lap: lower up to F + E, upper from F, ball centres R inside (the
  // lattice is centred in its plate, and the upper one moved by whole spacings: within 2R).
  EXPECT_NEAR(lower_x_max, g.free_length + g.lap_length - R, 2 * R);
  EXPECT_NEAR(upper_x_min, g.free_length + R, 2 * R);
  EXPECT_NEAR(j.bolt_axis.x, g.free_length + 0.5 * g.lap_length, 1e-15);
  // Bonds join balls of one plate only.
  for (std::size_t k = 0; k < j.bonds.size(); ++k)
    EXPECT_EQ(j.plate[j.bonds.i[k]], j.plate[j.bonds.j[k]]) << "bond " << k;
  // Across the lap, the lower plate's top balls and the upper plate's bottom balls touch: some pair
  // lies exactly 2R apart through the thickness, unbonded.
  std::size_t touching = 0;
  for (std::size_t q = 0; q < j.n_lower; ++q)
    if (std::abs(x[3 * q + 2] - (T - R)) < 1e-12)
      for (std::size_t r = j.n_lower; r < j.particles.size(); ++r)
        if (std::abs(x[3 * r] - x[3 * q]) < 1e-12 &&
            std::abs(x[3 * r + 1] - x[3 * q + 1]) < 1e-12 &&
            std::abs(x[3 * r + 2] - x[3 * q + 2] - 2 * R) < 1e-12)
          ++touching;
  EXPECT_GT(touching, 0u);
}

TEST(LapJointLattice, HoleLargerThanTheLapIsRefusedByName) {
  LapJointGeometry g;
  g.lap_length = 0.008; // shorter than the 10 mm hole
  try {
    build_lap_joint_lattice(g, {}, 1800.0);
    FAIL() << "a hole longer than the lap was accepted";
  } catch (const fdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lap length"), std::string::npos) << e.what();
  }
}

// Broken-bond records for the bonds of `plate` and class `cls` whose midpoints pass `pick`.
template <typename Pick>
std::vector<BrokenBondRecord>
break_bonds(const LapJointLattice& j, int plate, BondClass cls, Pick pick) {
  std::vector<BrokenBondRecord> out;
  const auto& x0 = j.particles.x0;
  for (std::size_t k = 0; k < j.bonds.size(); ++k) {
    const auto a = j.bonds.i[k], b = j.bonds.j[k];
    const double mx = 0.5 * (x0[3 * a] + x0[3 * b]), my = 0.5 * (x0[3 * a + 1] + x0[3 * b + 1]);
    if (j.plate[a] == plate && j.bonds.bond_class(k) == cls && pick(mx, my)) {
      BrokenBondRecord r;
      r.bond = k;
      r.mode = static_cast<std::uint8_t>(BondState::broken_tension);
      r.x = mx;
      r.y = my;
      out.push_back(r);
    }
  }
  return out;
}

TEST(LapJointLattice, CleavageSplitCountsTheColumnsFromTheHoleToTheBearingEnd) {
  const LapJointGeometry g; // 40 mm wide, 50 mm overlap: 20 mm from the hole's edge to the end
  LatticeSpec spec;
  spec.layers = 2;
  const LapJointLattice j = build_lap_joint_lattice(g, spec, 1800.0);
  const double R = j.radius, a = 0.5 * g.hole_diameter, xc = j.bolt_axis.x, yc = j.bolt_axis.y;
  const double end = g.free_length + g.lap_length; // the lower plate's free end
  // The yy bonds of the row nearest the bolt's axis (their midpoints lie between two ball rows).
  const auto near_axis = [&](double y) { return std::abs(y - yc) < R * (1.0 + 1e-9); };
  const auto whole = break_bonds(j, 0, BondClass::yy,
                                 [&](double x, double y) { return x > xc + a && near_axis(y); });
  ASSERT_FALSE(whole.empty());

  const CleavageSplit none = cleavage_split(j, g.hole_diameter, 0, j.bonds, {});
  // One column per ball spacing between the hole's edge and the end (within one at each end).
  EXPECT_NEAR(double(none.columns), (end - (xc + a)) / (2 * R), 1.0);
  EXPECT_EQ(none.split, 0u);
  EXPECT_EQ(none.fraction(), 0.0);

  const CleavageSplit full = cleavage_split(j, g.hole_diameter, 0, j.bonds, whole);
  EXPECT_EQ(full.columns, none.columns);
  EXPECT_EQ(full.split, full.columns); // the split reaches the end
  EXPECT_EQ(full.fraction(), 1.0);
  EXPECT_EQ(full.yy_broken, whole.size());

  // Half way from the hole's edge to the end: half the columns.
  const auto half = break_bonds(j, 0, BondClass::yy, [&](double x, double y) {
    return x > xc + a && x < 0.5 * (xc + a + end) && near_axis(y);
  });
  EXPECT_NEAR(cleavage_split(j, g.hole_diameter, 0, j.bonds, half).fraction(), 0.5,
              1.0 / double(none.columns));

  // Not a cleavage split: the same bonds counted for the other plate; xx bonds (a crack across
  // the load) in the strip; yy bonds on the side the bolt does not bear on; yy bonds outside the
  // hole's half width.
  EXPECT_EQ(cleavage_split(j, g.hole_diameter, 1, j.bonds, whole).split, 0u);
  const auto xx = break_bonds(
      j, 0, BondClass::xx, [&](double x, double y) { return x > xc + a && std::abs(y - yc) < a; });
  ASSERT_FALSE(xx.empty());
  EXPECT_EQ(cleavage_split(j, g.hole_diameter, 0, j.bonds, xx).split, 0u);
  const auto behind = break_bonds(j, 0, BondClass::yy,
                                  [&](double x, double y) { return x < xc - a && near_axis(y); });
  ASSERT_FALSE(behind.empty());
  EXPECT_EQ(cleavage_split(j, g.hole_diameter, 0, j.bonds, behind).split, 0u);
  const auto aside = break_bonds(j, 0, BondClass::yy, [&](double x, double y) {
    return x > xc + a && std::abs(y - yc) > a + R;
  });
  ASSERT_FALSE(aside.empty());
  EXPECT_EQ(cleavage_split(j, g.hole_diameter, 0, j.bonds, aside).split, 0u);

  // The upper plate bears on the bolt's other side: its split runs towards x = F.
  const auto upper = break_bonds(j, 1, BondClass::yy,
                                 [&](double x, double y) { return x < xc - a && near_axis(y); });
  const CleavageSplit up = cleavage_split(j, g.hole_diameter, 1, j.bonds, upper);
  EXPECT_GT(up.columns, 0u);
  EXPECT_EQ(up.split, up.columns);
}

} // namespace
