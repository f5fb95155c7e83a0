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
  double a = 0; ///< distance from x_i to x_c: ri = a n, rj = (a - L) n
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

FDEM_INLINE ContactKinematics contact_kinematics(const PairState& s, double dt) {
  const Vec3 &xi = s.xi, &xj = s.xj, &vi = s.vi, &vj = s.vj, &wi = s.wi, &wj = s.wj;
  const double Ri = s.Ri, Rj = s.Rj;
  ContactKinematics k;
  const Vec3 d = xj - xi;
  k.L = d.norm();
  k.n = d * (1.0 / k.L);
  const double a = 0.5 * (k.L + Ri - Rj);
  k.a = a;
  k.ri = k.n * a;
  k.rj = k.n * (a - k.L);
  // (vj + wj x rj) - (vi + wi x ri) with one cross product: ri, rj are both along n.
  const Vec3 vc = (vj - vi) + (wj * (a - k.L) - wi * a).cross(k.n);
  k.dus = (vc - k.n * vc.dot(k.n)) * dt;
  return k;
}

/// Removes from `f` its component along the unit vector n and rescales it to its old length: the
/// rotation of a shear force (or bending moment) into the new contact plane. The scale is
/// 1 / sqrt(1 - x) with x = (f.n)^2 / |f|^2; over one step the normal turns little, x < 1e-4, and
/// the series 1 + x/2 + 3x^2/8 + 5x^3/16 + 35x^4/128 is exact to rounding (the next term is below
/// 3e-21), so the square root is taken only for larger turns.
FDEM_INLINE void rotate_into_plane(Vec3& f, const Vec3& n) {
  const double f2 = f.norm2();
  const double fn = f.dot(n);
  const double fn2 = fn * fn;
  // The branch compares without the division, so it does not wait for it.
  if (fn2 < 1e-4 * f2) {
    const double x = fn2 / f2;
    f = (f - n * fn) * (1.0 + x * (0.5 + x * (0.375 + x * (0.3125 + x * 0.2734375))));
  } else if (fn2 < f2) {
    f = (f - n * fn) * (1.0 / std::sqrt(1.0 - fn2 / f2));
  } else if (f2 > 0.0) {
    f -= n * fn; // along n: nothing is left in the plane
  }
}

} // namespace fdem::dem
