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
