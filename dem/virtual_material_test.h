#pragma once

#include "dem/contact_stiffness.h"

#include <array>

namespace fdem::dem {

/// The elastic constants a lattice really delivers, measured the way a laboratory would: a cube of
/// n x n x n balls, bonded with the calibrated springs (and free to rotate), loaded
/// quasi-statically by its boundary balls and relaxed with local damping.
///  - Uniaxial test along axis a: the end layers normal to a are moved along a only (free to slide
///    and rotate); E_a = stress / strain from the end reaction, nu_ab = -eps_b / eps_a from the
///    mean displacement of the two free faces normal to b. A free face of the simple cubic lattice
///    carries no surface relaxation under uniaxial stress, so the test is exact for the lattice.
///  - Shear test in plane ab: every boundary ball follows the affine simple-shear displacement
///    (translation prescribed, rotation free); the shear stress is the Love-Weber average of the
///    bond forces over the balls at least two layers from the boundary, and the shear strain the
///    least-squares displacement gradient of the same balls. Rotations are what makes G13, G23
///    differ from the rotation-free energy match of Eq. 6: under out-of-plane shear the lattice's
///    balls rotate, relaxing the stiff zz shear springs.
struct MeasuredElasticConstants {
  double E1 = 0, E2 = 0, E3 = 0;
  double nu12 = 0, nu13 = 0, nu23 = 0; ///< nu_ij = -eps_j / eps_i under load along i
  double nu21 = 0, nu31 = 0, nu32 = 0;
  double G12 = 0, G13 = 0, G23 = 0;

  /// The nine constants of an orthotropic solid that behaves as the lattice does (E, G and the
  /// major ratios nu12, nu13, nu23 as measured; the minor ones follow from symmetry).
  OrthotropicElasticConstants as_orthotropic() const {
    OrthotropicElasticConstants m;
    m.E1 = E1;
    m.E2 = E2;
    m.E3 = E3;
    m.G12 = G12;
    m.G13 = G13;
    m.G23 = G23;
    m.nu12 = nu12;
    m.nu13 = nu13;
    m.nu23 = nu23;
    return m;
  }
};

struct VirtualTestSettings {
  int balls_per_side = 10;
  double density = 1800.0;
  double strain = 1e-4;
  double beta = 1.0;
  int threads = 1; ///< the engine's (the result does not depend on it)
};

MeasuredElasticConstants measure_elastic_constants(const ContactStiffness& stiffness,
                                                   const VirtualTestSettings& settings);

} // namespace fdem::dem
