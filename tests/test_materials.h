#pragma once

#include "common/elastic_constants.h"

namespace fdem::test_materials {

/// The paper's EXTREN 500 lamina (Table 1 test values, E3 = E2, G13 = G23 = G12 = 2.93 GPa,
/// out-of-plane Poisson ratios ignored), as in apps/scenes/materials/extren500.prm.
inline OrthotropicElasticConstants extren500() {
  OrthotropicElasticConstants m;
  m.E1 = 17.46e9;
  m.E2 = m.E3 = 5.52e9;
  m.G12 = m.G13 = m.G23 = 2.93e9;
  m.nu12 = 0.303;
  m.nu13 = m.nu23 = 0.0;
  return m;
}

/// T300/5208 unidirectional carbon/epoxy (Tsai and Hahn), a strongly orthotropic lamina (E1/E2 =
/// 17.6), as in apps/scenes/materials/t300_5208.prm.
inline OrthotropicElasticConstants t300_5208() {
  OrthotropicElasticConstants m;
  m.E1 = 181e9;
  m.E2 = m.E3 = 10.3e9;
  m.G12 = m.G13 = 7.17e9;
  m.G23 = 3.68e9;
  m.nu12 = m.nu13 = 0.28;
  m.nu23 = 0.4;
  return m;
}

/// An isotropic solid with Young's modulus E and Poisson ratio nu.
inline OrthotropicElasticConstants isotropic(double E, double nu) {
  OrthotropicElasticConstants m;
  m.E1 = m.E2 = m.E3 = E;
  m.G12 = m.G13 = m.G23 = E / (2.0 * (1.0 + nu));
  m.nu12 = m.nu13 = m.nu23 = nu;
  return m;
}

/// A general orthotropic material with every constant distinct and non-zero out-of-plane Poisson
/// ratios (a glass-fabric-like laminate), representable by the full lattice.
inline OrthotropicElasticConstants general_orthotropic() {
  OrthotropicElasticConstants m;
  m.E1 = 25e9;
  m.E2 = 18e9;
  m.E3 = 9e9;
  m.G12 = 4.5e9;
  m.G13 = 4.5e9;
  m.G23 = 4.0e9;
  m.nu12 = 0.12;
  m.nu13 = 0.10;
  m.nu23 = 0.08;
  return m;
}

} // namespace fdem::test_materials
