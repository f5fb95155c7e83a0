#include "dem/parallel_bond.h"

#include "common/errors.h"

#include <cmath>
#include <sstream>

namespace fdem::dem {

BondType BondType::make(double kn_per_area, double ks_per_area, double Rb, const BondStrength& s) {
  BondType t;
  t.bond_radius = Rb;
  t.area = M_PI * Rb * Rb;
  t.inertia = 0.25 * M_PI * Rb * Rb * Rb * Rb;
  t.polar = 2.0 * t.inertia;
  t.kn_area = kn_per_area * t.area;
  t.ks_area = ks_per_area * t.area;
  t.kn_inertia = kn_per_area * t.inertia;
  t.ks_polar = ks_per_area * t.polar;
  t.tensile_strength = s.tensile_strength;
  t.cohesion = s.cohesion;
  t.tan_friction = std::tan(s.friction_angle);
  t.inv_area = 1.0 / t.area;
  t.rb_over_inertia = Rb / t.inertia;
  t.rb_over_polar = Rb / t.polar;
  // Linear softening from the strength to zero, G = strength * final stretch / 2 per unit
  // section: the final stretch is (1 + s) times the stretch at the strength.
  const auto span = [](double G, double k, double strength, const char* what) {
    if (G == 0.0)
      return 0.0;
    const double brittle = strength * strength / (2.0 * k);
    if (!(G > 0.0) || !(strength > 0.0) || G < brittle) {
      std::ostringstream msg;
      msg << what << " = " << G << " J/m^2 is below the brittle bond's work to break, "
          << "strength^2 / (2 k) = " << brittle << " J/m^2 (strength " << strength << " Pa, k " << k
          << " Pa/m): a softening bond would have to snap back; use 0 for a brittle bond or at "
             "least that value";
      throw InputError(msg.str());
    }
    return G / brittle - 1.0;
  };
  t.softening_tension = span(s.fracture_energy, kn_per_area, s.tensile_strength, "fracture energy");
  t.softening_shear =
      span(s.shear_fracture_energy, ks_per_area, s.cohesion, "shear fracture energy");
  t.softens = t.softening_tension > 0.0 || t.softening_shear > 0.0;
  return t;
}

BondUpdate ParallelBondModel::soften(const BondType& t,
                                     const ContactKinematics& c,
                                     double fn,
                                     double shear_strength,
                                     Vec3 fs,
                                     double mt,
                                     Vec3 mb,
                                     double& damage) const {
  BondUpdate u;
  u.spring_normal_force = fn;
  u.normal_force = fn;
  u.shear_strength = shear_strength;
  // The stress ratios of the undamaged springs, each against its own law.
  const double sigma = fn * t.inv_area + beta_ * t.rb_over_inertia * std::sqrt(mb.norm2());
  const double r_t = t.tensile_strength > 0.0 ? sigma / t.tensile_strength
                     : sigma > 0.0            ? HUGE_VAL
                                              : 0.0;
  const double tau = std::sqrt(fs.norm2()) * t.inv_area + beta_ * std::abs(mt) * t.rb_over_polar;
  const double r_s = shear_strength > 0.0 ? tau / shear_strength : HUGE_VAL;
  const double d_t = damage_at(r_t, t.softening_tension);
  const double d_s = damage_at(r_s, t.softening_shear);
  damage = std::max(damage, std::max(d_t, d_s));
  if (damage >= 1.0) {
    damage = 1.0;
    u.state = d_t >= 1.0 ? BondState::broken_tension : BondState::broken_shear;
    return u; // no force from this update on
  }
  const double q = 1.0 - damage;
  u.normal_force = fn > 0.0 ? q * fn : fn; // compression passes a crack whole
  transmit(c, u.normal_force, fs * q, (c.n * mt + mb) * q, u);
  return u;
}

} // namespace fdem::dem
