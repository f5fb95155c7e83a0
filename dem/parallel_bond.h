#pragma once

#include "dem/bonds.h"
#include "dem/contact_kinematics.h"
#include "dem/vec3.h"

#include <cmath>
#include <vector>

namespace fdem::dem {

/// Strength of one bond class (PFC's pb_ten, pb_coh, pb_fa).
struct BondStrength {
  double tensile_strength = 0.0; ///< sigma_c, Pa
  double cohesion = 0.0;         ///< c, Pa
  double friction_angle = 0.0;   ///< phi, rad
};

/// Everything a bond of one type needs, derived once: stiffness (per-area kn, ks times the
/// section), section properties and strength.
struct BondType {
  double kn_area = 0.0;     ///< kn A, N/m
  double ks_area = 0.0;     ///< ks A, N/m
  double kn_inertia = 0.0;  ///< kn I, N m / rad (bending)
  double ks_polar = 0.0;    ///< ks J, N m / rad (twist)
  double area = 0.0;        ///< A = pi Rb^2
  double inertia = 0.0;     ///< I = pi Rb^4 / 4
  double polar = 0.0;       ///< J = 2 I
  double bond_radius = 0.0; ///< Rb
  double tensile_strength = 0.0;
  double cohesion = 0.0;
  double tan_friction = 0.0;
  // Derived once so that the bond loop multiplies instead of dividing.
  double inv_area = 0.0;        ///< 1 / A
  double rb_over_inertia = 0.0; ///< Rb / I
  double rb_over_polar = 0.0;   ///< Rb / J

  /// kn, ks per unit area (Pa/m), bond radius Rb (m), strength.
  static BondType make(double kn_per_area, double ks_per_area, double Rb, const BondStrength& s);
};

/// The outcome of one bond update.
struct BondUpdate {
  Vec3 force_i;                        ///< on particle i (j gets -force_i)
  Vec3 torque_i;                       ///< on particle i, about its centre
  Vec3 torque_j;                       ///< on particle j, about its centre
  double normal_force = 0.0;           ///< Fn, tension positive
  double shear_strength = 0.0;         ///< c - min(Fn/A, sigma_c) tan(phi)
  BondState state = BondState::intact; ///< broken_* if it broke in this update
};

/// PFC 5's linear parallel bond (Potyondy and Cundall 2004; PFC 5 manual, "Linear Parallel Bond
/// Model"), one model for all bonds:
///  - normal force from the change of centre distance, Fn = kn A (L - L0), tension positive (the
///    total form of PFC's increment dFn = kn A d(delta_n): identical for a linear law, without
///    drift);
///  - shear force, twisting and bending moments incremental, from the relative motion at the
///    contact point; the old shear force and bending moment are first rotated into the new
///    contact plane (projected, magnitude kept);
///  - edge stresses sigma = Fn/A + beta |Mb| Rb / I, tau = |Fs|/A + beta |Mt| Rb / J;
///  - breaks in tension when sigma >= sigma_c, else in shear when tau >= c - sigma_n tan(phi) with
///    sigma_n = Fn/A capped at sigma_c (so the Mohr-Coulomb line is cut off where tension failure
///    takes over, as PFC does); a broken bond carries nothing from that update on.
/// Both criteria are tested in squared form (|Mb| >= r  <=>  r <= 0 or |Mb|^2 >= r^2), so that an
/// update takes one square root (the centre distance) in the common case.
class ParallelBondModel {
public:
  /// `beta`: moment-contribution factor in [0, 1].
  explicit ParallelBondModel(double beta)
      : beta_(beta) {}
  double beta() const { return beta_; }

  /// Updates one bond over the step dt. Positions are at the end of the step; velocities are
  /// those that moved the particles over it. `fs`, `mt`, `mb` are the bond's state, updated in
  /// place.
  BondUpdate update(const BondType& t,
                    double length0,
                    const PairState& pair,
                    double dt,
                    Vec3& fs,
                    double& mt,
                    Vec3& mb) const;

private:
  double beta_;
};

FDEM_INLINE BondUpdate ParallelBondModel::update(const BondType& t,
                                                 double length0,
                                                 const PairState& pair,
                                                 double dt,
                                                 Vec3& fs,
                                                 double& mt,
                                                 Vec3& mb) const {
  const ContactKinematics c = contact_kinematics(pair, dt);
  const Vec3& n = c.n;

  // Rotate the shear force into the new contact plane, keeping its magnitude.
  rotate_into_plane(fs, n);
  fs += c.dus * t.ks_area;

  const Vec3 dtheta = (pair.wj - pair.wi) * dt;
  const double dtheta_t = dtheta.dot(n);
  mt += t.ks_polar * dtheta_t;
  rotate_into_plane(mb, n);
  mb += (dtheta - n * dtheta_t) * t.kn_inertia;

  const double fn = t.kn_area * (c.L - length0);
  BondUpdate u;
  u.normal_force = fn;
  const double sigma_n = fn * t.inv_area;
  u.shear_strength = t.cohesion - std::min(sigma_n, t.tensile_strength) * t.tan_friction;
  // Tension: beta |Mb| Rb / I >= sigma_c - Fn / A.
  const double tension_left = t.tensile_strength - sigma_n;
  const double bending_scale = beta_ * t.rb_over_inertia;
  // Shear: |Fs| / A >= shear strength - beta |Mt| Rb / J.
  const double shear_left = (u.shear_strength - beta_ * std::abs(mt) * t.rb_over_polar) * t.area;
  if (tension_left <= 0.0 ||
      bending_scale * bending_scale * mb.norm2() >= tension_left * tension_left) {
    u.state = BondState::broken_tension;
  } else if (shear_left <= 0.0 || fs.norm2() >= shear_left * shear_left) {
    u.state = BondState::broken_shear;
  }
  if (u.state != BondState::intact) {
    fs = Vec3{};
    mt = 0.0;
    mb = Vec3{};
    return u; // no force from this update on
  }
  const Vec3 m = n * mt + mb;
  u.force_i = n * fn + fs;
  // ri x F and rj x (-F) with one cross product: ri = a n, rj = (a - L) n.
  const Vec3 n_cross_f = n.cross(fs); // n x (n fn + fs) = n x fs
  u.torque_i = n_cross_f * c.a + m;
  u.torque_j = n_cross_f * (c.L - c.a) - m;
  return u;
}

} // namespace fdem::dem
