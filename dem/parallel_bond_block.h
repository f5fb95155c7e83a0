#pragma once

#include "dem/parallel_bond.h"
#include "dem/simd.h"

#include <cmath>
#include <cstdint>

namespace fdem::dem {

/// ParallelBondModel::update for a block of simd::lanes bonds at once, one per vector lane, for
/// every bond that does not break in this update: sound, or softening (past its strength or damaged
/// before, ParallelBondModel::soften). The arithmetic is the scalar update's, operation for
/// operation (contact_kinematics, rotate_into_plane, the criteria, soften, transmit), and the
/// scalar code's branches become lane selects, so each lane gives the scalar update's springs,
/// damage and forces to the last bit. A block in which a bond breaks is handed back (update()
/// returns false and changes nothing) and the caller updates its four bonds one by one with
/// ParallelBondModel::update, which breaks it.
class ParallelBondBlock {
public:
  using DoubleN = simd::DoubleN;
  using MaskN = simd::MaskN;
  using Vec3xN = simd::Vec3xN;

  /// What the update needs of the four bonds' types (BondType's fields, lane by lane).
  struct Types {
    DoubleN kn_area, ks_area, kn_inertia, ks_polar, area, inv_area, tensile_strength, cohesion,
        tan_friction, rb_over_inertia, rb_over_polar, softening_tension, softening_shear;
    MaskN softens; ///< all ones where the bond type softens

    /// Lane l from *t[l].
    static FDEM_INLINE Types gather(const BondType* const t[simd::lanes]) {
      return from(
          [t](double BondType::*f) {
            DoubleN v{};
            for (int l = 0; l < simd::lanes; ++l)
              v[l] = t[l]->*f;
            return v;
          },
          [t] {
            MaskN m{};
            for (int l = 0; l < simd::lanes; ++l)
              m[l] = t[l]->softens ? -1 : 0;
            return m;
          });
    }
    /// All lanes of one type: its fields broadcast.
    static FDEM_INLINE Types broadcast(const BondType& b) {
      return from([&b](double BondType::*f) { return simd::broadcast(b.*f); },
                  [&b] {
                    const MaskN none{};
                    return b.softens ? ~none : none;
                  });
    }
    /// The one list of the fields: each as `field` takes it from the types, the mask as
    /// `softens` does.
    template <class Field, class Softens>
    static FDEM_INLINE Types from(Field field, Softens softens) {
      Types g;
      g.kn_area = field(&BondType::kn_area);
      g.ks_area = field(&BondType::ks_area);
      g.kn_inertia = field(&BondType::kn_inertia);
      g.ks_polar = field(&BondType::ks_polar);
      g.area = field(&BondType::area);
      g.inv_area = field(&BondType::inv_area);
      g.tensile_strength = field(&BondType::tensile_strength);
      g.cohesion = field(&BondType::cohesion);
      g.tan_friction = field(&BondType::tan_friction);
      g.rb_over_inertia = field(&BondType::rb_over_inertia);
      g.rb_over_polar = field(&BondType::rb_over_polar);
      g.softening_tension = field(&BondType::softening_tension);
      g.softening_shear = field(&BondType::softening_shear);
      g.softens = softens();
      return g;
    }
  };

  /// The pairs (PairState lane by lane).
  struct Pairs {
    Vec3xN xi, xj, vi, vj, wi, wj;
    DoubleN Ri, Rj;
  };

  /// The bonds' force on i and torques on i and j (j's force is -force_i).
  struct Result {
    Vec3xN force_i, torque_i, torque_j;
  };

  explicit ParallelBondBlock(double beta)
      : beta_(beta) {}

  /// The update of ParallelBondModel::update for every lane; `fs`, `mt`, `mb` (the bonds'
  /// undamaged springs) and `damage` are updated in place only when it returns true (no lane
  /// breaks).
  FDEM_INLINE bool update(const Types& t,
                          DoubleN length0,
                          const Pairs& s,
                          double dt,
                          Vec3xN& fs,
                          DoubleN& mt,
                          Vec3xN& mb,
                          DoubleN& damage,
                          Result& out) const {
    // contact_kinematics
    const Vec3xN d = s.xj - s.xi;
    const DoubleN L = simd::sqrt(d.norm2());
    const Vec3xN n = d * (1.0 / L);
    const DoubleN a = 0.5 * (L + s.Ri - s.Rj);
    const Vec3xN vc = (s.vj - s.vi) + (s.wj * (a - L) - s.wi * a).cross(n);
    const Vec3xN dus = (vc - n * vc.dot(n)) * simd::broadcast(dt);

    Vec3xN fs_new = rotate_into_plane(fs, n) + dus * t.ks_area;
    const Vec3xN dtheta = (s.wj - s.wi) * simd::broadcast(dt);
    const DoubleN dtheta_t = dtheta.dot(n);
    const DoubleN mt_new = mt + t.ks_polar * dtheta_t;
    const Vec3xN mb_new = rotate_into_plane(mb, n) + (dtheta - n * dtheta_t) * t.kn_inertia;

    const DoubleN fn = t.kn_area * (L - length0);
    const DoubleN sigma_n = fn * t.inv_area;
    const DoubleN shear_strength =
        t.cohesion - simd::min(sigma_n, t.tensile_strength) * t.tan_friction;
    const DoubleN tension_left = t.tensile_strength - sigma_n;
    const DoubleN bending_scale = beta_ * t.rb_over_inertia;
    const DoubleN shear_left =
        (shear_strength - beta_ * simd::abs(mt_new) * t.rb_over_polar) * t.area;
    const MaskN past_tension =
        (tension_left <= 0.0) |
        (bending_scale * bending_scale * mb_new.norm2() >= tension_left * tension_left);
    const MaskN past_shear = (shear_left <= 0.0) | (fs_new.norm2() >= shear_left * shear_left);
    // The lanes ParallelBondModel::update hands to soften(): past a criterion, or damaged.
    const MaskN softening = past_tension | past_shear | (damage > 0.0);
    DoubleN normal_force = fn, q = simd::broadcast(1.0), damage_new = damage;
    if (__builtin_expect(simd::any(softening), 0)) {
      if (simd::any(softening & ~t.softens))
        return false; // a brittle bond breaks
      // soften(): the stress ratios of the undamaged springs, each against its own law
      const DoubleN sigma =
          fn * t.inv_area + beta_ * t.rb_over_inertia * simd::sqrt(mb_new.norm2());
      const DoubleN r_t = t.tensile_strength > 0.0
                              ? sigma / t.tensile_strength
                              : (sigma > 0.0 ? simd::broadcast(HUGE_VAL) : simd::broadcast(0.0));
      const DoubleN tau =
          simd::sqrt(fs_new.norm2()) * t.inv_area + beta_ * simd::abs(mt_new) * t.rb_over_polar;
      const DoubleN r_s = shear_strength > 0.0 ? tau / shear_strength : simd::broadcast(HUGE_VAL);
      const DoubleN d_t = damage_at(r_t, t.softening_tension);
      const DoubleN d_s = damage_at(r_s, t.softening_shear);
      const DoubleN grown = simd::max(damage, simd::max(d_t, d_s));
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
    const Vec3xN m = n * mt_new + mb_new;
    const Vec3xN fs_q = simd::select(softening, fs_new * q, fs_new);
    const Vec3xN m_q = simd::select(softening, m * q, m);
    out.force_i = n * normal_force + fs_q;
    const Vec3xN n_cross_f = n.cross(fs_q);
    out.torque_i = n_cross_f * a + m_q;
    out.torque_j = n_cross_f * (L - a) - m_q;
    return true;
  }

  /// ParallelBondModel::damage_at lane by lane.
  static FDEM_INLINE DoubleN damage_at(DoubleN r, DoubleN s) {
    const DoubleN between = 1.0 - (1.0 + s - r) / (s * r);
    const DoubleN d = (s <= 0.0) | (r >= 1.0 + s) ? simd::broadcast(1.0) : between;
    return r <= 1.0 ? simd::broadcast(0.0) : d;
  }

  /// rotate_into_plane (dem/contact_kinematics.h) lane by lane: its three branches as selects,
  /// the square root taken only when a lane needs it.
  static FDEM_INLINE Vec3xN rotate_into_plane(const Vec3xN& f, const Vec3xN& n) {
    const DoubleN f2 = f.norm2();
    const DoubleN fn = f.dot(n);
    const DoubleN fn2 = fn * fn;
    const MaskN series = fn2 < 1e-4 * f2;
    const DoubleN x = fn2 / f2;
    DoubleN scale = series ? 1.0 + x * (0.5 + x * (0.375 + x * (0.3125 + x * 0.2734375)))
                           : simd::broadcast(1.0);
    const MaskN turned = ~series & (fn2 < f2);
    if (__builtin_expect(simd::any(turned), 0))
      scale = turned ? 1.0 / simd::sqrt(1.0 - fn2 / f2) : scale;
    return simd::select(f2 > 0.0, (f - n * fn) * scale, f);
  }

private:
  double beta_;
};

} // namespace fdem::dem
