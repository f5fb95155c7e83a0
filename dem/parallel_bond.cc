#include "dem/parallel_bond.h"

#include <cmath>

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
  return t;
}

} // namespace fdem::dem
