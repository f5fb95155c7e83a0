#pragma once

#include "dem/vec3.h"

#include <cmath>

namespace fdem::dem {

/// Geometry and relative motion of two balls at their contact point, shared by the parallel bond
/// and the contact law. The contact point lies in the middle of the gap (or of the overlap):
/// x_c = x_i + a n with a = (L + R_i - R_j) / 2.
struct ContactKinematics {
  Vec3 n;       ///< unit normal from i to j
  double L = 0; ///< centre distance
  Vec3 ri, rj;  ///< x_c - x_i, x_c - x_j
  Vec3 dus;     ///< shear displacement increment of j relative to i at x_c over dt
};

/// Where two balls are and how they move: the input of every pair interaction.
struct PairState {
  Vec3 xi, xj; ///< centres
  double Ri = 0.0, Rj = 0.0;
  Vec3 vi, vj; ///< translational velocities
  Vec3 wi, wj; ///< angular velocities
};

inline ContactKinematics contact_kinematics(const PairState& s, double dt) {
  const Vec3 &xi = s.xi, &xj = s.xj, &vi = s.vi, &vj = s.vj, &wi = s.wi, &wj = s.wj;
  const double Ri = s.Ri, Rj = s.Rj;
  ContactKinematics k;
  const Vec3 d = xj - xi;
  k.L = d.norm();
  k.n = d * (1.0 / k.L);
  const double a = 0.5 * (k.L + Ri - Rj);
  k.ri = k.n * a;
  k.rj = k.n * (a - k.L);
  const Vec3 vc = (vj + wj.cross(k.rj)) - (vi + wi.cross(k.ri));
  k.dus = (vc - k.n * vc.dot(k.n)) * dt;
  return k;
}

/// Removes from `f` its component along the unit vector n and rescales it to its old length: the
/// rotation of a shear force (or bending moment) into the new contact plane. One square root.
inline void rotate_into_plane(Vec3& f, const Vec3& n) {
  const double f2 = f.norm2();
  const double fn = f.dot(n);
  const double p2 = f2 - fn * fn;
  f -= n * fn;
  if (p2 > 0.0)
    f = f * std::sqrt(f2 / p2);
}

} // namespace fdem::dem
