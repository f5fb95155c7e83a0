#include "common/errors.h"
#include "coupling/bridging_weight.h"

#include <gtest/gtest.h>

using fdem::coupling::BridgingWeight;

TEST(BridgingWeight, RampsLinearlyAcrossTheOverlapAndPartitionsUnity) {
  const BridgingWeight w(0.05, 0.07, 1e-3);
  EXPECT_DOUBLE_EQ(w.alpha(0.0), 1.0);
  EXPECT_DOUBLE_EQ(w.alpha(0.05), 1.0);
  EXPECT_NEAR(w.alpha(0.06), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(w.alpha(0.07), 0.0);
  EXPECT_DOUBLE_EQ(w.alpha(0.2), 0.0);
  for (double x = 0.051; x < 0.069; x += 0.001)
    EXPECT_NEAR(w.continuum_weight(x) + w.particle_weight(x), 1.0, 1e-12) << x;
  EXPECT_TRUE(w.in_overlap(0.06));
  EXPECT_FALSE(w.in_overlap(0.08));
}

TEST(BridgingWeight, FloorKeepsBothWeightsPositive) {
  const BridgingWeight w(0.07, 0.05, 1e-2); // ramp in the other direction
  EXPECT_DOUBLE_EQ(w.continuum_weight(0.0), 1e-2);
  EXPECT_DOUBLE_EQ(w.particle_weight(0.0), 1.0);
  EXPECT_DOUBLE_EQ(w.particle_weight(0.1), 1e-2);
}

TEST(BridgingWeight, RefusesZeroWidthAndBadFloor) {
  EXPECT_THROW(BridgingWeight(0.05, 0.05, 1e-3), fdem::InputError);
  EXPECT_THROW(BridgingWeight(0.05, 0.06, 0.5), fdem::InputError);
}
