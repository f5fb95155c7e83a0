// The bridging-domain partition: alpha ramps from 0 to 1 across the overlap, the two weights
// partition unity inside it (away from their floors), the floors keep both positive, and bad
// specifications are refused naming the entry.
#include "common/errors.h"
#include "coupling/bridging_domain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

using namespace fdem::coupling;

TEST(BridgingDomain, BandRampsLinearlyOnBothSidesAndPartitionsUnity) {
  BridgingDomainSpec s;
  s.region = RegionKind::band;
  s.x0 = 0.09;
  s.x1 = 0.11;
  s.overlap_width = 0.004;
  const BridgingDomain d(s);
  EXPECT_DOUBLE_EQ(d.alpha(0.10, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(d.alpha(0.09, 0.0), 0.0);
  EXPECT_NEAR(d.alpha(0.088, 0.0), 0.5, 1e-12);
  EXPECT_NEAR(d.alpha(0.113, 0.01), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(d.alpha(0.086, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(d.alpha(0.0, 0.0), 1.0);
  for (double x = 0.0861; x < 0.0899; x += 0.0002) {
    if (d.alpha(x, 0.0) > 1e-3 && d.alpha(x, 0.0) < 1.0 - 1e-3) {
      EXPECT_NEAR(d.continuum_weight(x, 0.0) + d.particle_weight(x, 0.0), 1.0, 1e-12) << x;
    }
  }
  EXPECT_TRUE(d.in_overlap(0.088, 0.0));
  EXPECT_FALSE(d.in_overlap(0.10, 0.0));
  EXPECT_TRUE(d.has_particles(0.088, 0.0));
  EXPECT_FALSE(d.has_particles(0.08, 0.0));
  EXPECT_TRUE(d.has_continuum(0.088, 0.0));
  EXPECT_FALSE(d.has_continuum(0.10, 0.0));
  // The overlap is closed: both models at both of its edges.
  for (double edge : {0.086, 0.09, 0.11, 0.114}) {
    EXPECT_TRUE(d.in_overlap(edge, 0.0)) << edge;
    EXPECT_TRUE(d.has_particles(edge, 0.0)) << edge;
    EXPECT_TRUE(d.has_continuum(edge, 0.0)) << edge;
  }
  EXPECT_FALSE(d.has_particles(0.0859, 0.0));
  EXPECT_FALSE(d.has_continuum(0.0901, 0.0));
  EXPECT_NEAR(d.signed_distance(0.1, 0.0), -0.01, 1e-15);
  EXPECT_NEAR(d.signed_distance(0.115, 0.0), 0.005, 1e-15);
}

TEST(BridgingDomain, AroundAnAxisRampsWithTheDistanceInPlan) {
  BridgingDomainSpec s;
  s.region = RegionKind::around_axis;
  s.cx = 0.1;
  s.cy = 0.02;
  s.radius = 0.01;
  s.overlap_width = 0.004;
  const BridgingDomain d(s);
  EXPECT_DOUBLE_EQ(d.alpha(0.1, 0.02), 0.0);
  EXPECT_NEAR(d.alpha(0.1 + 0.012 / std::sqrt(2.0), 0.02 + 0.012 / std::sqrt(2.0)), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(d.alpha(0.1, 0.035), 1.0);
  EXPECT_NEAR(d.distance_from_particle_region(0.1, 0.033), 0.003, 1e-12);
}

TEST(BridgingDomain, AroundSeveralAxesTheNearestDiscSetsTheWeight) {
  BridgingDomainSpec s;
  s.region = RegionKind::around_axis;
  s.cx = 0.1;
  s.cy = 0.02;
  s.more_axes = {{0.14, 0.02}, {0.1, 0.06}};
  s.radius = 0.01;
  s.overlap_width = 0.004;
  const BridgingDomain d(s);
  for (const auto& [x, y] :
       std::vector<std::pair<double, double>>{{0.1, 0.02}, {0.14, 0.02}, {0.1, 0.06}})
    EXPECT_DOUBLE_EQ(d.alpha(x, y), 0.0) << x << ", " << y;
  // Between the first two discs, 20 mm from each: elements only; 12 mm from the second: ramp.
  EXPECT_DOUBLE_EQ(d.alpha(0.12, 0.02), 1.0);
  EXPECT_NEAR(d.alpha(0.128, 0.02), 0.5, 1e-12);
  EXPECT_NEAR(d.signed_distance(0.1, 0.047), 0.003, 1e-12);
  EXPECT_TRUE(d.in_overlap(0.1, 0.072));
  EXPECT_FALSE(d.has_particles(0.14, 0.06)); // 20 mm from the nearest axes
}

TEST(BridgingDomain, SmoothRampIsC1AtBothEdges) {
  BridgingDomainSpec s;
  s.x0 = 0.0;
  s.x1 = 0.0;
  s.overlap_width = 1.0;
  s.shape = WeightShape::smooth;
  const BridgingDomain d(s);
  const double h = 1e-6;
  EXPECT_NEAR(d.alpha(0.5, 0.0), 0.5, 1e-12);
  EXPECT_NEAR((d.alpha(h, 0.0) - d.alpha(0.0, 0.0)) / h, 0.0, 1e-5);       // slope 0 at t = 0
  EXPECT_NEAR((d.alpha(1.0, 0.0) - d.alpha(1.0 - h, 0.0)) / h, 0.0, 1e-5); // and at t = 1
  EXPECT_NEAR((d.alpha(0.5 + h, 0.0) - d.alpha(0.5 - h, 0.0)) / (2 * h), 1.5, 1e-6);
}

TEST(BridgingDomain, FloorKeepsBothWeightsPositive) {
  BridgingDomainSpec s;
  s.x0 = 0.05;
  s.x1 = 0.06;
  s.overlap_width = 0.01;
  s.floor = 1e-2;
  const BridgingDomain d(s);
  EXPECT_DOUBLE_EQ(d.continuum_weight(0.055, 0.0), 1e-2);
  EXPECT_DOUBLE_EQ(d.particle_weight(0.055, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(d.particle_weight(0.0, 0.0), 1e-2);
  EXPECT_DOUBLE_EQ(d.continuum_weight(0.0, 0.0), 1.0);
}

TEST(BridgingDomain, RefusesZeroWidthBadFloorAndBackwardBand) {
  BridgingDomainSpec s;
  s.x0 = 0.05;
  s.x1 = 0.06;
  s.overlap_width = 0.0;
  EXPECT_THROW(BridgingDomain{s}, fdem::InputError);
  s.overlap_width = 0.01;
  for (double f : {0.0, -1e-3, 0.51}) {
    s.floor = f;
    EXPECT_THROW(BridgingDomain{s}, fdem::InputError) << f;
  }
  s.floor = 0.5;
  EXPECT_NO_THROW(BridgingDomain{s});
  s.x1 = 0.04;
  try {
    BridgingDomain{s};
    FAIL() << "a backward band was accepted";
  } catch (const fdem::InputError& e) {
    EXPECT_NE(e.raw().find("{domain.band}"), std::string::npos) << e.raw();
    EXPECT_EQ(std::string(e.what()).find('{'), std::string::npos) << e.what();
  }
}
