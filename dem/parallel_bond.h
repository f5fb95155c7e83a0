#pragma once

#include "dem/bonds.h"
#include "dem/contact_kinematics.h"
#include "dem/vec3.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fdem::dem {

/// Strength of one bond class (PFC's pb_ten, pb_coh, pb_fa).
struct BondStrength {
  double tensile_strength = 0.0; ///< sigma_c, Pa
  double cohesion = 0.0;         ///< c, Pa
  double friction_angle = 0.0;   ///< phi, rad
  /// Work per unit of bond section to break the bond in tension, from unstressed to broken
  /// (J/m^2); 0: brittle, PFC's bond. Otherwise at least sigma_c^2 / (2 kn), the brittle
  /// bond's, and the bond softens linearly past its strength (see ParallelBondModel).
  double fracture_energy = 0.0;
  /// The same for the shear criterion (J/m^2, at least c^2 / (2 ks) unless 0).
  double shear_fracture_energy = 0.0;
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
  /// Linear softening: the bond breaks when its trial stress reaches (1 + s) times the strength,
  /// s = 2 G k / strength^2 - 1; 0 = brittle. One value for the tension criterion, one for shear.
  double softening_tension = 0.0;
  double softening_shear = 0.0;
  bool softens = false; ///< either of the two is non-zero
  // Derived once so that the bond loop multiplies instead of dividing.
  double inv_area = 0.0;        ///< 1 / A
  double rb_over_inertia = 0.0; ///< Rb / I
  double rb_over_polar = 0.0;   ///< Rb / J

  /// kn, ks per unit area (Pa/m), bond radius Rb (m), strength. Throws InputError when a fracture
  /// energy is below the brittle bond's work to break (the bond would have to snap back).
  static BondType make(double kn_per_area, double ks_per_area, double Rb, const BondStrength& s);
};

/// The outcome of one bond update.
struct BondUpdate {
  Vec3 force_i;                        ///< on particle i (j gets -force_i)
  Vec3 torque_i;                       ///< on particle i, about its centre
  Vec3 torque_j;                       ///< on particle j, about its centre
  double normal_force = 0.0;           ///< Fn transmitted, tension positive
  double spring_normal_force = 0.0;    ///< kn A (L - L0), the undamaged spring's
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
/// With a fracture energy G (BondStrength) the bond does not break at its strength but softens:
/// with r = sigma / sigma_c (or tau over the shear strength) computed from its undamaged springs,
/// its damage d = 1 - (1 + s - r) / (s r) for 1 < r < 1 + s grows with the largest r it has seen
/// (never heals), it transmits (1 - d) of its spring forces and moments (the normal force only in
/// tension: a cracked bond still bears in compression), and it breaks at r = 1 + s. The force
/// then falls linearly with the stretch from the strength to zero, and the work to break it is
/// G per unit section, s = 2 G k / strength^2 - 1. Unloading is secant.
/// Both criteria are tested in squared form (|Mb| >= r  <=>  r <= 0 or |Mb|^2 >= r^2), so that an
/// update takes one square root (the centre distance) in the common case.
class ParallelBondModel {
public:
  /// `beta`: moment-contribution factor in [0, 1].
  explicit ParallelBondModel(double beta)
      : beta_(beta) {}
  double beta() const { return beta_; }

  /// Updates one bond over the step dt. Positions are at the end of the step; velocities are
  /// those that moved the particles over it. `fs`, `mt`, `mb` (its undamaged springs) and
  /// `damage` are the bond's state, updated in place.
  BondUpdate update(const BondType& t,
                    double length0,
                    const PairState& pair,
                    double dt,
                    Vec3& fs,
                    double& mt,
                    Vec3& mb,
                    double& damage) const;

  /// Damage of a softening law with span s at the stress ratio r (0 up to r = 1; 1 from 1 + s on,
  /// and at once past r = 1 when s = 0).
  static double damage_at(double r, double s) {
    if (r <= 1.0)
      return 0.0;
    if (s <= 0.0 || r >= 1.0 + s)
      return 1.0;
    return 1.0 - (1.0 + s - r) / (s * r);
  }

private:
  /// The rest of update() for a softening bond past its strength or already damaged: the damage
  /// grows to the larger stress ratio's, and the bond transmits (1 - damage) of its springs `fs`,
  /// `mt`, `mb`, or breaks (the caller then clears them). Out of line: the sound bonds' path stays
  /// as short as the brittle model's.
  BondUpdate soften(const BondType& t,
                    const ContactKinematics& c,
                    double fn,
                    double shear_strength,
                    Vec3 fs,
                    double mt,
                    Vec3 mb,
                    double& damage) const;

  /// Fills in the forces and torques of a bond transmitting the normal force `fn` and the shear
  /// force `fs` along c.n and the moment `m`: ri x F and rj x (-F) with one cross product
  /// (ri = a n, rj = (a - L) n, and n x (n fn + fs) = n x fs).
  static FDEM_INLINE void
  transmit(const ContactKinematics& c, double fn, const Vec3& fs, const Vec3& m, BondUpdate& u) {
    u.force_i = c.n * fn + fs;
    const Vec3 n_cross_f = c.n.cross(fs);
    u.torque_i = n_cross_f * c.a + m;
    u.torque_j = n_cross_f * (c.L - c.a) - m;
  }

  double beta_;
};

FDEM_INLINE BondUpdate ParallelBondModel::update(const BondType& t,
                                                 double length0,
                                                 const PairState& pair,
                                                 double dt,
                                                 Vec3& fs,
                                                 double& mt,
                                                 Vec3& mb,
                                                 double& damage) const {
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
  const double sigma_n = fn * t.inv_area;
  const double shear_strength = t.cohesion - std::min(sigma_n, t.tensile_strength) * t.tan_friction;
  // Tension: beta |Mb| Rb / I >= sigma_c - Fn / A.
  const double tension_left = t.tensile_strength - sigma_n;
  const double bending_scale = beta_ * t.rb_over_inertia;
  // Shear: |Fs| / A >= shear strength - beta |Mt| Rb / J.
  const double shear_left = (shear_strength - beta_ * std::abs(mt) * t.rb_over_polar) * t.area;
  const bool past_tension = tension_left <= 0.0 || bending_scale * bending_scale * mb.norm2() >=
                                                       tension_left * tension_left;
  const bool past_shear =
      !past_tension && (shear_left <= 0.0 || fs.norm2() >= shear_left * shear_left);
  if (__builtin_expect(past_tension || past_shear || damage > 0.0, 0)) {
    BondUpdate b;
    if (t.softens) {
      // by value: the springs of the common path stay in registers
      b = soften(t, c, fn, shear_strength, fs, mt, mb, damage);
      if (b.state == BondState::intact)
        return b;
    } else {
      b.normal_force = b.spring_normal_force = fn;
      b.shear_strength = shear_strength;
      b.state = past_tension ? BondState::broken_tension : BondState::broken_shear;
      damage = 1.0;
    }
    fs = Vec3{};
    mt = 0.0;
    mb = Vec3{};
    return b; // no force from this update on
  }
  BondUpdate u;
  u.normal_force = u.spring_normal_force = fn;
  u.shear_strength = shear_strength;
  transmit(c, fn, fs, n * mt + mb, u);
  return u;
}

} // namespace fdem::dem
