// The bolt shank's contact with a ball against the contact law in closed form: a ball pressed
// radially against the shank gets kn times the overlap along the radius; slid along the shank it
// gets at most mu times that; the shank gets the opposite force, and the moments balance.
#include "dem/rigid_bolt.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace fdem::dem;

namespace {

constexpr double R = 0.64e-3, kn = 2e7, ks = 1e7, mu = 0.5, dt = 1e-7;

RigidBolt bolt_at_origin() {
  return {{0.0, 0.0, 3.2e-3}, 5e-3, 3.2e-3, {}, {}};
}

TEST(BoltContact, BallPressedRadiallyGetsKnTimesOverlap) {
  const LinearContactModel law({kn, ks, mu});
  const RigidBolt bolt = bolt_at_origin();
  // A ball at 30 degrees round the shank, mid-height, overlapping it by 10 micrometres.
  const double overlap = 10e-6, angle = M_PI / 6.0;
  const double r = bolt.radius + R - overlap;
  const Vec3 x{r * std::cos(angle), r * std::sin(angle), 2.0e-3};
  Vec3 fs;
  const BoltContactUpdate u = bolt_contact(law, bolt, x, R, {}, {}, dt, kn, ks, fs);
  ASSERT_TRUE(u.ball.touching);
  const Vec3 radial{std::cos(angle), std::sin(angle), 0.0};
  EXPECT_NEAR(u.ball.force_i.dot(radial), kn * overlap, 1e-9 * kn * overlap); // pushes outward
  EXPECT_NEAR((u.ball.force_i - radial * u.ball.force_i.dot(radial)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((u.force_on_bolt + u.ball.force_i).norm(), 0.0, 1e-15);
  // A radial force has no moment about the shank's axis, nor about the ball's centre.
  EXPECT_NEAR(u.ball.torque_i.norm(), 0.0, 1e-15);
  EXPECT_NEAR(u.torque_on_bolt.z, 0.0, 1e-15);
  // Below mid-height the push tilts the shank: moment (x_c - centre) x F about its centre.
  const Vec3 lever = Vec3{0.0, 0.0, x.z} - bolt.centre;
  const Vec3 expected = lever.cross(u.force_on_bolt);
  EXPECT_NEAR((u.torque_on_bolt - expected).norm(), 0.0, 1e-12 * expected.norm());
}

TEST(BoltContact, BallClearOfTheShankFeelsNothing) {
  const LinearContactModel law({kn, ks, mu});
  const RigidBolt bolt = bolt_at_origin();
  Vec3 fs{1.0, 0.0, 0.0};
  const BoltContactUpdate u =
      bolt_contact(law, bolt, {bolt.radius + R + 1e-6, 0.0, 1e-3}, R, {}, {}, dt, kn, ks, fs);
  EXPECT_FALSE(u.ball.touching);
  EXPECT_EQ(fs.norm(), 0.0); // the contact's shear memory is reset on separation
}

TEST(BoltContact, BallSlidingAlongTheShankIsCappedAtMuTimesTheNormalForce) {
  const LinearContactModel law({kn, ks, mu});
  const RigidBolt bolt = bolt_at_origin();
  const double overlap = 5e-6;
  const Vec3 x{bolt.radius + R - overlap, 0.0, 3.2e-3};
  const Vec3 v{0.0, 0.0, 0.1}; // along the axis, 0.1 m/s
  Vec3 fs;
  double stick = 0.0;
  for (int n = 1; n <= 1000; ++n) { // ks v dt = 0.1 N per step: the cap (50 N) at step 500
    const BoltContactUpdate u = bolt_contact(law, bolt, x, R, v, {}, dt, kn, ks, fs);
    const double tangential = std::abs(u.ball.force_i.z);
    if (n == 1)
      stick = tangential; // first increment: ks times the slip, below the cap
    EXPECT_LE(tangential, mu * kn * overlap * (1.0 + 1e-12));
    if (n == 1000) {
      EXPECT_TRUE(u.ball.sliding);
      EXPECT_NEAR(tangential, mu * kn * overlap, 1e-9 * kn * overlap);
      EXPECT_LT(u.ball.force_i.z, 0.0); // friction opposes the ball's motion
    }
  }
  EXPECT_NEAR(stick, ks * 0.1 * dt, 1e-9 * ks * 0.1 * dt);
}

TEST(BoltContact, MovingShankDrivesTheBallLikeABallWould) {
  // The shank moving at V towards a touching ball: the ball at rest sees the same relative motion
  // as a ball moving at -V against a shank at rest, so the shear increments agree.
  const LinearContactModel law({kn, ks, mu});
  RigidBolt moving = bolt_at_origin();
  moving.velocity = {0.0, 0.2, 0.0}; // tangential to a ball on the +x side
  const RigidBolt still = bolt_at_origin();
  const Vec3 x{moving.radius + R - 4e-6, 0.0, 3.0e-3};
  Vec3 fs_a, fs_b;
  const BoltContactUpdate a = bolt_contact(law, moving, x, R, {}, {}, dt, kn, ks, fs_a);
  const BoltContactUpdate b =
      bolt_contact(law, still, x, R, {0.0, -0.2, 0.0}, {}, dt, kn, ks, fs_b);
  EXPECT_NEAR((a.ball.force_i - b.ball.force_i).norm(), 0.0, 1e-12 * a.ball.force_i.norm());
}

} // namespace

// --- the washers: flat rings at the shank's ends, pushing only ----------------------------------

namespace {

TEST(WasherContact, BallPressedIntoTheTopWasherGetsKnTimesOverlapAlongTheAxis) {
  const LinearContactModel law({kn, ks, mu});
  RigidBolt bolt = bolt_at_origin();
  bolt.washer_radius = 10e-3;
  // The top face lies at centre.z + half_length = 6.4 mm; a ball 7 mm off the axis whose centre
  // stands R - 3 micrometres below it.
  const double overlap = 3e-6;
  const Vec3 x{7e-3, 0.0, 6.4e-3 - R + overlap};
  Vec3 fs;
  const BoltContactUpdate u = washer_contact(law, bolt, +1, x, R, {}, {}, dt, kn, ks, fs);
  ASSERT_TRUE(u.ball.touching);
  EXPECT_NEAR(u.ball.force_i.z, -kn * overlap, 1e-9 * kn * overlap); // pushed back into the plate
  EXPECT_NEAR(std::hypot(u.ball.force_i.x, u.ball.force_i.y), 0.0, 1e-12);
  EXPECT_NEAR((u.force_on_bolt + u.ball.force_i).norm(), 0.0, 1e-15);
  // The push at 7 mm off the axis turns the bolt about y: moment (x_c - centre) x F.
  const Vec3 xc{x.x, 0.0, 6.4e-3 - 0.5 * overlap};
  const Vec3 expected = (xc - bolt.centre).cross(u.force_on_bolt);
  EXPECT_NEAR((u.torque_on_bolt - expected).norm(), 0.0, 1e-9 * expected.norm());
  // The bottom washer does not reach it.
  Vec3 fs_bottom;
  EXPECT_FALSE(washer_contact(law, bolt, -1, x, R, {}, {}, dt, kn, ks, fs_bottom).ball.touching);
}

TEST(WasherContact, PullsNothingAndHoldsNothingBeyondItsRim) {
  const LinearContactModel law({kn, ks, mu});
  RigidBolt bolt = bolt_at_origin();
  bolt.washer_radius = 10e-3;
  Vec3 fs;
  // Clear of the face by 1 micrometre: no force (no pre-stress, no adhesion).
  EXPECT_FALSE(
      washer_contact(law, bolt, +1, {7e-3, 0.0, 6.4e-3 - R - 1e-6}, R, {}, {}, dt, kn, ks, fs)
          .ball.touching);
  // Outside the ring, even when pushed past the face.
  EXPECT_FALSE(washer_contact(law, bolt, +1, {10.5e-3, 0.0, 6.4e-3}, R, {}, {}, dt, kn, ks, fs)
                   .ball.touching);
  // The bottom washer holds from below.
  const BoltContactUpdate b =
      washer_contact(law, bolt, -1, {0.0, 8e-3, R - 2e-6}, R, {}, {}, dt, kn, ks, fs);
  ASSERT_TRUE(b.ball.touching);
  EXPECT_NEAR(b.ball.force_i.z, kn * 2e-6, 1e-9 * kn * 2e-6);
}

TEST(WasherContact, TiltedBoltTiltsItsFaces) {
  // The bolt turned by 5 degrees about y: the top face's normal is the axis, and a ball standing
  // on the tilted face (distance R - overlap along the axis) gets kn overlap along -axis.
  const LinearContactModel law({kn, ks, mu});
  RigidBolt bolt = bolt_at_origin();
  bolt.washer_radius = 10e-3;
  const double a = 5.0 * M_PI / 180.0;
  bolt.axis = {std::sin(a), 0.0, std::cos(a)};
  const Vec3 radial{std::cos(a), 0.0, -std::sin(a)}; // in the face, perpendicular to the axis
  const double overlap = 4e-6;
  const Vec3 x = bolt.centre + bolt.axis * (bolt.half_length - R + overlap) + radial * 6e-3;
  Vec3 fs;
  const BoltContactUpdate u = washer_contact(law, bolt, +1, x, R, {}, {}, dt, kn, ks, fs);
  ASSERT_TRUE(u.ball.touching);
  EXPECT_NEAR((u.ball.force_i + bolt.axis * (kn * overlap)).norm(), 0.0, 1e-9 * kn * overlap);
}

} // namespace
