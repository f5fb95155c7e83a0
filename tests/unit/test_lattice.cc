#include "dem/bonds.h"
#include "dem/lattice.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace fdem::dem;

TEST(Lattice, PaperLatticeHasTheFaceAndInPlaneDiagonalNeighbours) {
  const auto nb = neighbour_offsets(LatticeKind::paper);
  ASSERT_EQ(nb.size(), 10u); // Fig. 4: 6 face + 4 xy diagonals
  std::map<BondClass, int> count;
  for (const auto& n : nb)
    ++count[n.bond_class];
  EXPECT_EQ(count[BondClass::xx], 2);
  EXPECT_EQ(count[BondClass::yy], 2);
  EXPECT_EQ(count[BondClass::zz], 2);
  EXPECT_EQ(count[BondClass::xy], 4);
  EXPECT_EQ(count.count(BondClass::xz), 0u);
}

TEST(Lattice, FullLatticeIsThe19BallUnit) {
  const auto nb = neighbour_offsets(LatticeKind::full);
  ASSERT_EQ(nb.size(), 18u); // 27-ball cube minus the centre and the 8 corners
  for (const auto& n : nb) {
    const int nonzero = (n.offset[0] != 0) + (n.offset[1] != 0) + (n.offset[2] != 0);
    EXPECT_EQ(nonzero == 1, is_face_bond(n.bond_class));
    // the class names the axes the offset spans
    const std::string cls = name(n.bond_class);
    const std::string axes = "xyz";
    std::string spanned;
    for (int a = 0; a < 3; ++a)
      if (n.offset[a] != 0)
        spanned += axes[a];
    if (spanned.size() == 1)
      spanned += spanned;
    EXPECT_EQ(cls, spanned);
  }
}

TEST(Lattice, ForwardHalfCreatesEachBondOnce) {
  for (auto kind : {LatticeKind::paper, LatticeKind::full}) {
    const auto all = neighbour_offsets(kind);
    const auto fwd = forward_neighbour_offsets(kind);
    ASSERT_EQ(2 * fwd.size(), all.size());
    std::set<std::array<int, 3>> seen;
    for (const auto& n : fwd) {
      seen.insert(n.offset);
      seen.insert({-n.offset[0], -n.offset[1], -n.offset[2]});
    }
    EXPECT_EQ(seen.size(), all.size());
  }
}

TEST(Bonds, ABondsClassAndSideAreItsTypes) {
  Bonds b;
  b.add(0, 1, 3, BondClass::xy, false, 1e-3);
  b.add(1, 2, 0, BondClass::xx, true, 1e-3);
  b.add(2, 3, 3, BondClass::xy, false, 1e-3);
  EXPECT_EQ(b.bond_class(0), BondClass::xy);
  EXPECT_FALSE(b.is_interlaminar(0));
  EXPECT_EQ(b.bond_class(1), BondClass::xx);
  EXPECT_TRUE(b.is_interlaminar(1));
  EXPECT_EQ(b.bond_class(2), BondClass::xy);
  // the order is the bonds' own: a type follows its bond when they are reordered
  b.reorder({1, 2, 0});
  EXPECT_EQ(b.bond_class(0), BondClass::xx);
  EXPECT_TRUE(b.is_interlaminar(0));
  EXPECT_EQ(b.bond_class(2), BondClass::xy);
  // one type, one class on one side: another class or side for type 3 is refused, naming both
  try {
    b.add(3, 4, 3, BondClass::yy, false, 1e-3);
    FAIL() << "a second class for type 3 was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bond type 3 is xy, not yy"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(b.add(3, 4, 3, BondClass::xy, true, 1e-3), std::invalid_argument);
  EXPECT_EQ(b.size(), 3u); // nothing added by the refused bonds
}
