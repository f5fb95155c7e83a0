#pragma once

#include "dem/contact_kinematics.h"
#include "dem/linear_contact.h"
#include "dem/vec3.h"

#include <algorithm>

namespace fdem::dem {

/// The bolt's shank: a rigid cylinder of radius `radius` whose axis runs along the unit vector
/// `axis` (z at the start) through `centre` (its mid-point), between centre -+ half_length axis.
/// A rigid body: translation and rotation about its centre; the axis turns with it.
///
/// A ball meets the shank's side as it would meet a ball of the shank's radius sitting on the axis
/// next to it (at the ball's height): the normal runs radially, the overlap is R + radius - the
/// radial distance, and that virtual ball moves with the shank's rigid motion. The ball-ball
/// contact law (LinearContactModel) then applies unchanged, and the shank receives the opposite
/// force, with its moment about the shank's centre.
///
/// The washers under the head and the nut are two flat rings fixed to the shank, perpendicular to
/// its axis at its two ends (centre -+ half_length axis), from the shank's radius out to
/// `washer_radius`. A ball whose centre lies within a ring's radius meets the ring's face as it
/// would meet a ball standing behind the face: overlap R - d for a centre at distance d in front
/// of it, normal along the axis, the face moving with the shank. The rings only push (no
/// pre-stress: a plate that moves away from a washer leaves it).
struct RigidBolt {
  Vec3 centre;
  double radius = 0.0;
  double half_length = 0.0;
  Vec3 velocity;
  Vec3 angular_velocity;
  Vec3 axis{0.0, 0.0, 1.0};
  double washer_radius = 0.0; ///< 0: no washers

  /// Distance of x along the axis from the centre.
  double height_of(const Vec3& x) const { return (x - centre).dot(axis); }
  /// Distance of x from the axis.
  double radial_distance(const Vec3& x) const {
    const Vec3 d = x - centre;
    return (d - axis * d.dot(axis)).norm();
  }
  /// The point of the axis level with x (clamped to the shank's length).
  Vec3 axis_point_near(const Vec3& x) const {
    const double h = std::min(std::max(height_of(x), -half_length), half_length);
    return centre + axis * h;
  }
  /// Velocity of the rigid body's material point at p.
  Vec3 velocity_at(const Vec3& p) const { return velocity + angular_velocity.cross(p - centre); }

  /// The pair (ball i, the shank's virtual ball j) for the contact law.
  PairState pair_with(const Vec3& x, double R, const Vec3& v, const Vec3& w) const {
    const Vec3 p = axis_point_near(x);
    return {x, p, R, radius, v, velocity_at(p), w, angular_velocity};
  }

  /// The pair (ball i, the virtual ball behind washer `side`: +1 at centre + half_length axis,
  /// -1 at the other end). The virtual ball's radius is 10 R, so that its centre stays on the far
  /// side of the ball even for a ball pushed past the face; the overlap R - d does not depend on
  /// it.
  PairState
  pair_with_washer(int side, const Vec3& x, double R, const Vec3& v, const Vec3& w) const {
    const Vec3 s = axis * double(side);
    const double d = half_length - (x - centre).dot(s); // centre to face, >0 in front of it
    const Vec3 p = x + s * (d + 10.0 * R);
    return {x, p, R, 10.0 * R, v, velocity_at(p), w, angular_velocity};
  }
};

/// What one ball-shank (or ball-washer) contact does: to the ball, and to the bolt (force, and
/// moment about its centre).
struct BoltContactUpdate {
  ContactUpdate ball; ///< force_i, torque_i: on the ball
  Vec3 force_on_bolt;
  Vec3 torque_on_bolt;
};

inline BoltContactUpdate rigid_body_contact(const LinearContactModel& law,
                                            const RigidBolt& bolt,
                                            const PairState& pair,
                                            double dt,
                                            double kn,
                                            double ks,
                                            Vec3& fs) {
  BoltContactUpdate u;
  u.ball = law.update(pair, dt, kn, ks, fs);
  if (u.ball.touching) {
    u.force_on_bolt = -u.ball.force_i;
    u.torque_on_bolt = u.ball.torque_j + (pair.xj - bolt.centre).cross(u.force_on_bolt);
  }
  return u;
}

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
  return rigid_body_contact(law, bolt, bolt.pair_with(x, R, v, w), dt, kn, ks, fs);
}

/// Contact of a ball with washer `side` (+1 or -1); none for a ball outside the ring.
inline BoltContactUpdate washer_contact(const LinearContactModel& law,
                                        const RigidBolt& bolt,
                                        int side,
                                        const Vec3& x,
                                        double R,
                                        const Vec3& v,
                                        const Vec3& w,
                                        double dt,
                                        double kn,
                                        double ks,
                                        Vec3& fs) {
  if (bolt.radial_distance(x) > bolt.washer_radius) {
    fs = Vec3{};
    return {};
  }
  return rigid_body_contact(law, bolt, bolt.pair_with_washer(side, x, R, v, w), dt, kn, ks, fs);
}

} // namespace fdem::dem
