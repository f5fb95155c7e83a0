#pragma once

#include "dem/parallel_bond.h"
#include "dem/simd.h"

#include <cmath>
#include <cstdint>

namespace fdem::dem {

/// ParallelBondModel::update for four bonds at once, one per vector lane, for every bond that
/// does not break in this update: sound, or softening (past its strength or damaged before,
/// ParallelBondModel::soften). The arithmetic is the scalar update's, operation for operation
/// (contact_kinematics, rotate_into_plane, the criteria, soften, transmit), and the scalar
/// code's branches become lane selects, so each lane gives the scalar update's springs, damage
/// and forces to the last bit. A block in which a bond breaks is handed back (update() returns
/// false and changes nothing) and the caller updates its four bonds one by one with
/// ParallelBondModel::update, which breaks it.
class ParallelBondBlock {
public:
  using Double4 = simd::Double4;
  using Mask4 = simd::Mask4;
  using Vec3x4 = simd::Vec3x4;

  /// What the update needs of the four bonds' types (BondType's fields, lane by lane).
  struct Types {
    Double4 kn_area, ks_area, kn_inertia, ks_polar, area, inv_area, tensile_strength, cohesion,
        tan_friction, rb_over_inertia, rb_over_polar, softening_tension, softening_shear;
    Mask4 softens; ///< all ones where the bond type softens

    static FDEM_INLINE Types gather(const BondType* const t[simd::lanes]) {
      Types g;
#define FDEM_GATHER_FIELD(f) g.f = Double4{t[0]->f, t[1]->f, t[2]->f, t[3]->f}
      FDEM_GATHER_FIELD(kn_area);
      FDEM_GATHER_FIELD(ks_area);
      FDEM_GATHER_FIELD(kn_inertia);
      FDEM_GATHER_FIELD(ks_polar);
      FDEM_GATHER_FIELD(area);
      FDEM_GATHER_FIELD(inv_area);
      FDEM_GATHER_FIELD(tensile_strength);
      FDEM_GATHER_FIELD(cohesion);
      FDEM_GATHER_FIELD(tan_friction);
      FDEM_GATHER_FIELD(rb_over_inertia);
      FDEM_GATHER_FIELD(rb_over_polar);
      FDEM_GATHER_FIELD(softening_tension);
      FDEM_GATHER_FIELD(softening_shear);
#undef FDEM_GATHER_FIELD
      g.softens = Mask4{-std::int64_t(t[0]->softens), -std::int64_t(t[1]->softens),
                        -std::int64_t(t[2]->softens), -std::int64_t(t[3]->softens)};
      return g;
    }
  };

  /// The four pairs (PairState lane by lane).
  struct Pairs {
    Vec3x4 xi, xj, vi, vj, wi, wj;
    Double4 Ri, Rj;
  };

  /// The four bonds' force on i and torques on i and j (j's force is -force_i).
  struct Result {
    Vec3x4 force_i, torque_i, torque_j;
  };

  explicit ParallelBondBlock(double beta)
      : beta_(beta) {}

  /// The update of ParallelBondModel::update for the four lanes; `fs`, `mt`, `mb` (the bonds'
  /// undamaged springs) and `damage` are updated in place only when it returns true (no lane
  /// breaks).
  FDEM_INLINE bool update(const Types& t,
                          Double4 length0,
                          const Pairs& s,
                          double dt,
                          Vec3x4& fs,
                          Double4& mt,
                          Vec3x4& mb,
                          Double4& damage,
                          Result& out) const {
    // contact_kinematics
    const Vec3x4 d = s.xj - s.xi;
    const Double4 L = simd::sqrt(d.norm2());
    const Vec3x4 n = d * (1.0 / L);
    const Double4 a = 0.5 * (L + s.Ri - s.Rj);
    const Vec3x4 vc = (s.vj - s.vi) + (s.wj * (a - L) - s.wi * a).cross(n);
    const Vec3x4 dus = (vc - n * vc.dot(n)) * simd::broadcast(dt);

    Vec3x4 fs_new = rotate_into_plane(fs, n) + dus * t.ks_area;
    const Vec3x4 dtheta = (s.wj - s.wi) * simd::broadcast(dt);
    const Double4 dtheta_t = dtheta.dot(n);
    const Double4 mt_new = mt + t.ks_polar * dtheta_t;
    const Vec3x4 mb_new = rotate_into_plane(mb, n) + (dtheta - n * dtheta_t) * t.kn_inertia;

    const Double4 fn = t.kn_area * (L - length0);
    const Double4 sigma_n = fn * t.inv_area;
    const Double4 shear_strength =
        t.cohesion - simd::min(sigma_n, t.tensile_strength) * t.tan_friction;
    const Double4 tension_left = t.tensile_strength - sigma_n;
    const Double4 bending_scale = beta_ * t.rb_over_inertia;
    const Double4 shear_left =
        (shear_strength - beta_ * simd::abs(mt_new) * t.rb_over_polar) * t.area;
    const Mask4 past_tension =
        (tension_left <= 0.0) |
        (bending_scale * bending_scale * mb_new.norm2() >= tension_left * tension_left);
    const Mask4 past_shear = (shear_left <= 0.0) | (fs_new.norm2() >= shear_left * shear_left);
    // The lanes ParallelBondModel::update hands to soften(): past a criterion, or damaged.
    const Mask4 softening = past_tension | past_shear | (damage > 0.0);
    Double4 normal_force = fn, q = simd::broadcast(1.0), damage_new = damage;
    if (__builtin_expect(simd::any(softening), 0)) {
      if (simd::any(softening & ~t.softens))
        return false; // a brittle bond breaks
      // soften(): the stress ratios of the undamaged springs, each against its own law
      const Double4 sigma =
          fn * t.inv_area + beta_ * t.rb_over_inertia * simd::sqrt(mb_new.norm2());
      const Double4 r_t = t.tensile_strength > 0.0
                              ? sigma / t.tensile_strength
                              : (sigma > 0.0 ? simd::broadcast(HUGE_VAL) : simd::broadcast(0.0));
      const Double4 tau =
          simd::sqrt(fs_new.norm2()) * t.inv_area + beta_ * simd::abs(mt_new) * t.rb_over_polar;
      const Double4 r_s = shear_strength > 0.0 ? tau / shear_strength : simd::broadcast(HUGE_VAL);
      const Double4 d_t = damage_at(r_t, t.softening_tension);
      const Double4 d_s = damage_at(r_s, t.softening_shear);
      const Double4 grown = simd::max(damage, simd::max(d_t, d_s));
      if (simd::any(softening & (grown >= 1.0)))
        return false; // a softening bond breaks
      damage_new = softening ? grown : damage;
      q = softening ? 1.0 - grown : q;
      // compression passes a crack whole
      normal_force = softening & (fn > 0.0) ? q * fn : fn;
    }

    fs = fs_new;
    mt = mt_new;
    mb = mb_new;
    damage = damage_new;
    // transmit, with (1 - damage) of the springs on the softening lanes (exactly the sound
    // springs on the others: their q is 1)
    const Vec3x4 m = n * mt_new + mb_new;
    const Vec3x4 fs_q = simd::select(softening, fs_new * q, fs_new);
    const Vec3x4 m_q = simd::select(softening, m * q, m);
    out.force_i = n * normal_force + fs_q;
    const Vec3x4 n_cross_f = n.cross(fs_q);
    out.torque_i = n_cross_f * a + m_q;
    out.torque_j = n_cross_f * (L - a) - m_q;
    return true;
  }

  /// ParallelBondModel::damage_at lane by lane.
  static FDEM_INLINE Double4 damage_at(Double4 r, Double4 s) {
    const Double4 between = 1.0 - (1.0 + s - r) / (s * r);
    const Double4 d = (s <= 0.0) | (r >= 1.0 + s) ? simd::broadcast(1.0) : between;
    return r <= 1.0 ? simd::broadcast(0.0) : d;
  }

  /// rotate_into_plane (dem/contact_kinematics.h) lane by lane: its three branches as selects,
  /// the square root taken only when a lane needs it.
  static FDEM_INLINE Vec3x4 rotate_into_plane(const Vec3x4& f, const Vec3x4& n) {
    const Double4 f2 = f.norm2();
    const Double4 fn = f.dot(n);
    const Double4 fn2 = fn * fn;
    const Mask4 series = fn2 < 1e-4 * f2;
    const Double4 x = fn2 / f2;
    Double4 scale = series ? 1.0 + x * (0.5 + x * (0.375 + x * (0.3125 + x * 0.2734375)))
                           : simd::broadcast(1.0);
    const Mask4 turned = ~series & (fn2 < f2);
    if (__builtin_expect(simd::any(turned), 0))
      scale = turned ? 1.0 / simd::sqrt(1.0 - fn2 / f2) : scale;
    return simd::select(f2 > 0.0, (f - n * fn) * scale, f);
  }

private:
  double beta_;
};

} // namespace fdem::dem
