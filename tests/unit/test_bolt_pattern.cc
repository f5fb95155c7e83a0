// A joint's bolt pattern: the axes centred in the lap and across the width, the holes cut in both
// plates, a pattern whose holes meet or leave the plate refused naming the entry; and the spring
// estimate of the bolts' shares against its closed forms (one column carries all, two identical
// columns halve it, rigid bolts load only the end columns, flexible ones share evenly).
#include "common/errors.h"
#include "dem/lap_joint_lattice.h"
#include "dem/spring_bolt_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace fdem;
using namespace fdem::dem;

namespace {

LapJointGeometry three_in_a_row() {
  LapJointGeometry g;
  g.bolt_columns = 3;
  g.pitch = 0.03;
  g.lap_length = 0.11; // end distance 25 mm, as the paper's 25 mm joint
  g.washer_diameter = 0.02;
  return g;
}

std::string refusal(const LapJointGeometry& g) {
  try {
    bolt_axes(g);
  } catch (const InputError& e) {
    return e.raw();
  }
  return "";
}

} // namespace

TEST(BoltPattern, AxesAreCentredInTheLapAndEveryHoleIsCutInBothPlates) {
  const LapJointGeometry g = three_in_a_row();
  EXPECT_NEAR(g.end_distance(), 0.025, 1e-12);
  const auto axes = bolt_axes(g);
  ASSERT_EQ(axes.size(), 3u);
  const double centre = g.free_length + 0.5 * g.lap_length;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(axes[i].x, centre + (i - 1) * g.pitch, 1e-12);
    EXPECT_NEAR(axes[i].y, 0.5 * g.width, 1e-12);
    EXPECT_NEAR(axes[i].z, g.thickness, 1e-12);
  }
  const LapJointLattice j = build_lap_joint_lattice(g, {LatticeKind::paper, 3, 1.0, 5}, 1800.0);
  ASSERT_EQ(j.bolt_axes.size(), 3u);
  // No ball centre inside any hole, in either plate; each hole's wall has balls in both.
  const auto& p = j.particles;
  for (const auto& a : axes) {
    std::size_t wall[2] = {0, 0};
    for (std::size_t q = 0; q < p.size(); ++q) {
      const double r = std::hypot(p.x0[3 * q] - a.x, p.x0[3 * q + 1] - a.y);
      EXPECT_GE(r, 0.5 * g.hole_diameter) << "ball " << q;
      wall[j.plate[q]] += r < 0.5 * g.hole_diameter + 2.0 * j.radius;
    }
    EXPECT_GT(wall[0], 0u);
    EXPECT_GT(wall[1], 0u);
  }
}

TEST(BoltPattern, RefusesHolesThatMeetOrLeaveThePlate) {
  LapJointGeometry g = three_in_a_row();
  g.pitch = 0.009;
  EXPECT_NE(refusal(g).find("{joint.pitch} = 0.009 m: the holes of neighbouring columns meet"),
            std::string::npos)
      << refusal(g);
  g = three_in_a_row();
  g.pitch = 0.015;
  EXPECT_NE(refusal(g).find("washers meet"), std::string::npos) << refusal(g);
  g = three_in_a_row();
  g.lap_length = 0.065; // end distance 2.5 mm
  EXPECT_NE(refusal(g).find("leaves the end holes outside the lap"), std::string::npos)
      << refusal(g);
  g = LapJointGeometry{};
  g.bolt_rows = 2;
  g.gauge = 0.036;
  g.washer_diameter = 0.0;
  EXPECT_NE(refusal(g).find("across the plate's edge"), std::string::npos) << refusal(g);
}

TEST(SpringBoltEstimate, MatchesItsClosedForms) {
  SpringBoltJoint j;
  j.pitch = 0.03;
  j.EA_upper = j.EA_lower = 17.46e9 * 0.04 * 0.0064;
  j.bolt_flexibility = 1e-8;
  j.columns = 1;
  EXPECT_DOUBLE_EQ(spring_bolt_shares(j)[0], 1.0);
  j.columns = 2;
  auto s = spring_bolt_shares(j);
  EXPECT_NEAR(s[0], 0.5, 1e-12);
  EXPECT_NEAR(s[1], 0.5, 1e-12);
  // Rigid bolts: the middle column carries nothing, the ends half each.
  j.columns = 3;
  j.bolt_flexibility = 0.0;
  s = spring_bolt_shares(j);
  EXPECT_NEAR(s[0], 0.5, 1e-12);
  EXPECT_NEAR(s[1], 0.0, 1e-12);
  EXPECT_NEAR(s[2], 0.5, 1e-12);
  // Very flexible bolts: even shares.
  j.bolt_flexibility = 1e3 * j.pitch / j.EA_upper;
  s = spring_bolt_shares(j);
  for (double x : s)
    EXPECT_NEAR(x, 1.0 / 3.0, 1e-3);
  // In between, the end columns carry more than the middle one, symmetrically, summing to 1.
  HuthFlexibility h{0.0064, 0.0064, 0.010, 17.46e9, 17.46e9};
  j.bolt_flexibility = h.flexibility();
  s = spring_bolt_shares(j);
  EXPECT_NEAR(s[0], s[2], 1e-12);
  EXPECT_GT(s[0], s[1]);
  EXPECT_NEAR(s[0] + s[1] + s[2], 1.0, 1e-12);
  // Huth's flexibility for these plates: ((t1 + t2) / 2d)^(2/3) 4.2 (2 / (t E) + 1 / (t Eb)).
  const double t = 0.0064, E = 17.46e9, Eb = 210e9;
  EXPECT_NEAR(h.flexibility(),
              std::pow(2 * t / (2 * 0.010), 2.0 / 3.0) * 4.2 * (2.0 / (t * E) + 1.0 / (t * Eb)),
              1e-20);
}
