// The hybrid lap joint's geometry: its balls are the pure particle joint's within the band, each
// overlap lies in one plate (so each constrained ball has its own plate's elements), the two
// far-field pieces cover exactly the lattice's cells outside the band, and a band that misses the
// lap, cuts a washer or reaches a grip is refused naming the entry.
#include "common/errors.h"
#include "coupling/hybrid_lap_joint.h"

#include <deal.II/grid/grid_tools.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <tuple>

using namespace fdem;
using namespace fdem::coupling;

namespace {

// The paper's 25 mm joint at 3 layers (R = 1.0667 mm), a band 27 mm either side of the bolt.
HybridLapJointSpec joint_e25() {
  HybridLapJointSpec s;
  s.geometry = dem::LapJointGeometry{};
  s.lattice = {dem::LatticeKind::paper, 3, 1.0, 5};
  s.density = 1800.0;
  s.domain.region = RegionKind::band;
  const double bolt_x = s.geometry.free_length + 0.5 * s.geometry.lap_length;
  s.domain.x0 = bolt_x - 0.027;
  s.domain.x1 = bolt_x + 0.027;
  const double h = s.geometry.thickness / 3.0;
  s.domain.overlap_width = 4 * h;
  s.element_size = 2 * h;
  s.far_element_size = 0.008;
  s.grip_length = 0.05;
  s.washer_diameter = 0.02;
  return s;
}

std::string refusal(const HybridLapJointSpec& s) {
  try {
    build_hybrid_lap_joint(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(HybridLapJoint, KeepsThePureJointsBallsInTheBandAndEachOverlapInOnePlate) {
  const HybridLapJointSpec s = joint_e25();
  const HybridLapJoint j = build_hybrid_lap_joint(s);
  const dem::LapJointLattice whole = dem::build_lap_joint_lattice(s.geometry, s.lattice, s.density);
  const BridgingDomain& d = j.domain;
  // Every ball of the whole joint that lies in the band (with its overlaps) is a ball of the
  // hybrid's, at the same place, of the same plate; there are no others.
  const auto key = [](double x, double y, double z) {
    return std::make_tuple(std::lround(x * 1e7), std::lround(y * 1e7), std::lround(z * 1e7));
  };
  std::map<std::tuple<long, long, long>, int> hybrid;
  const auto& p = j.lattice.particles;
  for (std::size_t q = 0; q < p.size(); ++q)
    hybrid[key(p.x0[3 * q], p.x0[3 * q + 1], p.x0[3 * q + 2])] = j.lattice.plate[q];
  std::size_t in_band = 0;
  const auto& w = whole.particles;
  for (std::size_t q = 0; q < w.size(); ++q) {
    if (!d.has_particles(w.x0[3 * q], w.x0[3 * q + 1]))
      continue;
    ++in_band;
    const auto it = hybrid.find(key(w.x0[3 * q], w.x0[3 * q + 1], w.x0[3 * q + 2]));
    ASSERT_NE(it, hybrid.end()) << "ball " << q;
    EXPECT_EQ(it->second, whole.plate[q]);
  }
  EXPECT_EQ(in_band, p.size());
  // The left overlap holds lower-plate balls only, the right one upper-plate balls only, and the
  // band every plate-on-plate pair of the lap.
  ASSERT_FALSE(j.constrained.empty());
  for (const auto q : j.constrained) {
    const bool left = p.x0[3 * q] < 0.5 * (d.spec().x0 + d.spec().x1);
    EXPECT_EQ(j.lattice.plate[q], left ? 0 : 1) << "ball " << q << " at x = " << p.x0[3 * q];
  }
  EXPECT_EQ(dem::interface_contact_pairs(j.lattice).size(),
            dem::interface_contact_pairs(whole).size());
  // Balls in the particle-only band keep their whole mass.
  for (std::size_t q = 0; q < p.size(); ++q)
    if (d.alpha(p.x0[3 * q], p.x0[3 * q + 1]) == 0.0) {
      EXPECT_DOUBLE_EQ(p.mass[q], w.mass[0]);
    }
}

TEST(HybridLapJoint, TheFarFieldCoversTheLatticesCellsOutsideTheBandInEachPlate) {
  const HybridLapJointSpec s = joint_e25();
  const HybridLapJoint j = build_hybrid_lap_joint(s);
  const auto& g = s.geometry;
  const double h = g.thickness / 3.0;
  const double lattice_width = std::lround(g.width / h) * h;
  const double x0 = j.domain.spec().x0, x1 = j.domain.spec().x1;
  EXPECT_NEAR(dealii::GridTools::volume(*j.mesh),
              lattice_width * g.thickness * (x0 + j.joint_length - x1),
              1e-9 * lattice_width * g.thickness * j.joint_length);
  // The lower plate's piece below z = T left of the band, the upper one's above it on the right.
  for (const auto& cell : j.mesh->active_cell_iterators()) {
    const auto c = cell->center();
    if (c[0] < x0)
      EXPECT_LT(c[2], g.thickness);
    else
      EXPECT_GT(c[2], g.thickness);
  }
  EXPECT_NEAR(j.joint_length, std::round(g.free_length / h) * h + g.free_length + g.lap_length,
              1e-12);
}

TEST(HybridLapJoint, RefusesABandThatMissesTheLapCutsAWasherOrReachesAGrip) {
  HybridLapJointSpec s = joint_e25();
  const double bolt_x = s.geometry.free_length + 0.5 * s.geometry.lap_length;
  s.domain.x0 = bolt_x - 0.02;
  s.domain.x1 = bolt_x + 0.02;
  EXPECT_NE(refusal(s).find("must hold the lap"), std::string::npos) << refusal(s);
  s = joint_e25();
  s.washer_diameter = 0.06;
  EXPECT_NE(refusal(s).find("cuts a washer"), std::string::npos) << refusal(s);
  s = joint_e25();
  s.grip_length = 0.083;
  EXPECT_NE(refusal(s).find("reaches a grip"), std::string::npos) << refusal(s);
  s = joint_e25();
  s.domain.region = RegionKind::around_axis;
  s.domain.radius = 0.02;
  EXPECT_NE(refusal(s).find("region = around axis"), std::string::npos) << refusal(s);
}
