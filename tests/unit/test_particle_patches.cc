// The particle patches a hybrid run spreads over processes: a band is one patch; discs round the
// axes are one patch each unless their overlaps come within reach, every ball belongs to its
// nearest axis's patch; patch 0 goes to process 0 and the others largest first to the least
// loaded process. A process's part of a lap joint (select_balls) keeps exactly the bonds between
// its balls, in their order; and the simulation's bond order for a patch alone is its order among
// all the patches (the colouring is greedy in bond order), which makes a run with its patches on
// several processes the one-process run.
#include "coupling/particle_patches.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/lap_joint_lattice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

using namespace fdem;
using namespace fdem::coupling;

namespace {

dem::Particles balls_at(const std::vector<std::array<double, 2>>& xy) {
  dem::Particles p;
  for (const auto& [x, y] : xy)
    p.add(x, y, 0.0, 0.001, 1.0, 1.0, 0);
  return p;
}

} // namespace

TEST(ParticlePatches, ABandIsOnePatchOnProcessZero) {
  BridgingDomainSpec d;
  d.region = RegionKind::band;
  const ParticlePatches p = find_particle_patches(d, 0.0, balls_at({{0, 0}, {1, 0}, {2, 0}}), 3);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.balls[0], 3u);
  EXPECT_EQ(p.process[0], 0u);
  EXPECT_EQ(p.of_ball, (std::vector<std::uint32_t>{0, 0, 0}));
  EXPECT_EQ(balls_of_process(p, 0), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_TRUE(balls_of_process(p, 1).empty());
}

TEST(ParticlePatches, DiscsWithinReachAreOnePatchAndEachBallGoesToItsNearestAxis) {
  // Discs of 10 + 2 mm round x = 0, 30 and 100 mm: the first two 30 mm apart, less than
  // 2 x 12 + 7 = 31 mm, so one patch; the third alone.
  BridgingDomainSpec d;
  d.region = RegionKind::around_axis;
  d.cx = 0.0;
  d.cy = 0.0;
  d.more_axes = {{0.030, 0.0}, {0.100, 0.0}};
  d.radius = 0.010;
  d.overlap_width = 0.002;
  const dem::Particles b =
      balls_at({{0.001, 0.0}, {0.029, 0.0}, {0.101, 0.0}, {0.016, 0.0}, {0.090, 0.0}});
  const ParticlePatches p = find_particle_patches(d, 0.007, b, 1);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.of_axis, (std::vector<std::uint32_t>{0, 0, 1}));
  EXPECT_EQ(p.of_ball, (std::vector<std::uint32_t>{0, 0, 1, 0, 1}));
  EXPECT_EQ(p.balls, (std::vector<std::size_t>{3, 2}));
  // A reach 2 mm shorter keeps all three apart.
  EXPECT_EQ(find_particle_patches(d, 0.005, b, 1).size(), 3u);
}

TEST(ParticlePatches, PatchZeroIsProcessZerosAndTheRestGoLargestFirstToTheLeastLoaded) {
  // Four discs far apart, with 1, 3, 2 and 1 balls.
  BridgingDomainSpec d;
  d.region = RegionKind::around_axis;
  d.more_axes = {{1.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}};
  d.radius = 0.01;
  d.overlap_width = 0.01;
  const dem::Particles b = balls_at(
      {{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.001}, {1.0, 0.002}, {2.0, 0.0}, {2.0, 0.001}, {3.0, 0.0}});
  const ParticlePatches p = find_particle_patches(d, 0.0, b, 2);
  ASSERT_EQ(p.balls, (std::vector<std::size_t>{1, 3, 2, 1}));
  // patch 0 -> 0 (1 ball); patch 1 (3) -> 1; patch 2 (2) -> 0 (1 < 3); patch 3 (1) -> 0 or 1,
  // both at 3: the lower rank.
  EXPECT_EQ(p.process, (std::vector<unsigned>{0, 1, 0, 0}));
  EXPECT_EQ(p.balls_on(0), 4u);
  EXPECT_EQ(p.balls_on(1), 3u);
  EXPECT_EQ(balls_of_process(p, 1), (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_THROW(find_particle_patches(d, 0.0, b, 0), std::invalid_argument);
  EXPECT_THROW(find_particle_patches(d, -1.0, b, 1), std::invalid_argument);
}

TEST(ParticlePatches, AProcessesPartOfAJointKeepsTheBondsBetweenItsBallsInOrder) {
  dem::LapJointGeometry g;
  const dem::LapJointLattice whole =
      dem::build_lap_joint_lattice(g, {dem::LatticeKind::paper, 2, 1.0, 5}, 1800.0);
  // Every third ball of the lower plate and every ball of the upper plate within 15 mm of the
  // bolt's axis.
  std::vector<std::uint32_t> kept;
  for (std::uint32_t q = 0; q < whole.particles.size(); ++q)
    if ((q < whole.n_lower && q % 3 == 0) ||
        (q >= whole.n_lower && std::abs(whole.particles.x0[3 * q] - whole.bolt_axis.x) < 0.015))
      kept.push_back(q);
  std::vector<std::size_t> kept_bonds;
  const dem::LapJointLattice part = dem::select_balls(whole, kept, &kept_bonds);
  ASSERT_EQ(part.particles.size(), kept.size());
  std::size_t lower = 0;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    lower += kept[k] < whole.n_lower;
    EXPECT_EQ(part.particles.x0[3 * k], whole.particles.x0[3 * kept[k]]);
    EXPECT_EQ(part.plate[k], whole.plate[kept[k]]);
  }
  EXPECT_EQ(part.n_lower, lower);
  // the bonds between two kept balls, each once, in order, with their balls renumbered
  std::vector<std::size_t> expected;
  const auto is_kept = [&](std::uint32_t q) {
    return std::binary_search(kept.begin(), kept.end(), q);
  };
  for (std::size_t b = 0; b < whole.bonds.size(); ++b)
    if (is_kept(whole.bonds.i[b]) && is_kept(whole.bonds.j[b]))
      expected.push_back(b);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(kept_bonds, expected);
  ASSERT_EQ(part.bonds.size(), expected.size());
  for (std::size_t b = 0; b < expected.size(); ++b) {
    EXPECT_EQ(kept[part.bonds.i[b]], whole.bonds.i[expected[b]]);
    EXPECT_EQ(kept[part.bonds.j[b]], whole.bonds.j[expected[b]]);
    EXPECT_EQ(part.bonds.type[b], whole.bonds.type[expected[b]]);
    EXPECT_EQ(part.bonds.length0[b], whole.bonds.length0[expected[b]]);
  }
  EXPECT_THROW(dem::select_balls(whole, {3, 2}), std::invalid_argument);
  EXPECT_THROW(dem::select_balls(whole, {static_cast<std::uint32_t>(whole.particles.size())}),
               std::invalid_argument);
}

TEST(ParticlePatches, APatchsBondsAloneTakeTheirOrderAmongAllThePatches) {
  // The joint's balls split in two by x (no bond across the cut kept in either part): the
  // simulation's order of each part's bonds is the whole's order restricted to them.
  dem::LapJointGeometry g;
  const dem::LapJointLattice whole =
      dem::build_lap_joint_lattice(g, {dem::LatticeKind::paper, 2, 1.0, 5}, 1800.0);
  const double cut = whole.bolt_axis.x;
  std::vector<std::uint32_t> left, right;
  for (std::uint32_t q = 0; q < whole.particles.size(); ++q)
    (whole.particles.x0[3 * q] < cut ? left : right).push_back(q);
  // the two parts, and the whole with the bonds across the cut dropped
  std::vector<std::size_t> left_bonds, right_bonds;
  const dem::LapJointLattice L = dem::select_balls(whole, left, &left_bonds);
  const dem::LapJointLattice R = dem::select_balls(whole, right, &right_bonds);
  std::vector<std::size_t> within(left_bonds);
  within.insert(within.end(), right_bonds.begin(), right_bonds.end());
  std::sort(within.begin(), within.end());
  dem::Bonds both = whole.bonds;
  both.reorder(within);
  const std::vector<std::size_t> order =
      dem::BondedParticleSimulation::bond_order(whole.particles.size(), both);
  for (const auto& [part, kept] : {std::pair{&L, &left_bonds}, std::pair{&R, &right_bonds}}) {
    // the whole's order of this part's bonds (as indices into `within`)
    std::vector<std::size_t> expected;
    for (const std::size_t k : order)
      if (std::binary_search(kept->begin(), kept->end(), within[k]))
        expected.push_back(within[k]);
    std::vector<std::size_t> alone;
    for (const std::size_t k :
         dem::BondedParticleSimulation::bond_order(part->particles.size(), part->bonds))
      alone.push_back((*kept)[k]);
    EXPECT_EQ(alone, expected);
  }
}
