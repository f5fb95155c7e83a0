#pragma once

#include "dem/contact_kinematics.h"
#include "dem/linear_contact.h"
#include "dem/vec3.h"

#include <algorithm>

namespace fdem::dem {

/// The bolt's shank: a rigid cylinder of radius `radius` whose axis runs along z through `centre`
/// (its mid-point), between centre.z -+ half_length. A rigid body: translation and rotation about
/// its centre.
///
/// A ball meets the shank's side as it would meet a ball of the shank's radius sitting on the axis
/// next to it (at the ball's height): the normal runs radially, the overlap is R + radius - the
/// radial distance, and that virtual ball moves with the shank's rigid motion. The ball-ball
/// contact law (LinearContactModel) then applies unchanged, and the shank receives the opposite
/// force, with its moment about the shank's centre.
struct RigidBolt {
  Vec3 centre;
  double radius = 0.0;
  double half_length = 0.0;
  Vec3 velocity;
  Vec3 angular_velocity;

  /// The point of the axis level with x (clamped to the shank's length).
  Vec3 axis_point_near(const Vec3& x) const {
    const double z = std::min(std::max(x.z, centre.z - half_length), centre.z + half_length);
    return {centre.x, centre.y, z};
  }

  /// The pair (ball i, the shank's virtual ball j) for the contact law.
  PairState pair_with(const Vec3& x, double R, const Vec3& v, const Vec3& w) const {
    const Vec3 p = axis_point_near(x);
    return {x, p, R, radius, v, velocity + angular_velocity.cross(p - centre), w, angular_velocity};
  }
};

/// What one ball-shank contact does: to the ball, and to the shank (force, and moment about its
/// centre).
struct BoltContactUpdate {
  ContactUpdate ball; ///< force_i, torque_i: on the ball
  Vec3 force_on_bolt;
  Vec3 torque_on_bolt;
};

inline BoltContactUpdate bolt_contact(const LinearContactModel& law,
                                      const RigidBolt& bolt,
                                      const Vec3& x,
                                      double R,
                                      const Vec3& v,
                                      const Vec3& w,
                                      double dt,
                                      double kn,
                                      double ks,
                                      Vec3& fs) {
  const PairState pair = bolt.pair_with(x, R, v, w);
  BoltContactUpdate u;
  u.ball = law.update(pair, dt, kn, ks, fs);
  if (u.ball.touching) {
    u.force_on_bolt = -u.ball.force_i;
    u.torque_on_bolt = u.ball.torque_j + (pair.xj - bolt.centre).cross(u.force_on_bolt);
  }
  return u;
}

} // namespace fdem::dem
