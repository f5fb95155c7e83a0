#pragma once

// The continuum that stands for a plate of the lattice in the hybrid model: the lattice's bulk
// constants, less what its surface balls lack. A ball on a lateral face of the plate has no
// neighbours beyond it, so the bonds that would cross the face are missing from its cell's energy;
// the plate's outer rows are softer than its inside (a structural effect of a few per cent on a
// plate five balls thick). A continuum with the bulk constants everywhere is stiffer there than
// the particles it meets in the overlap, and the difference shows as ghost forces on the overlap's
// surface balls.

#include "common/elastic_constants.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"

#include <deal.II/base/point.h>

#include <array>
#include <functional>

namespace fdem::coupling {

struct LatticeContinuum {
  /// C(p): `bulk` less, in the cell of a surface ball (a ball spacing deep from the face, the
  /// ball's own y-z extent), the normal block (c11 .. c33) of the rotation-free affine stiffness
  /// of the bonds that ball lacks (dem::affine_stiffness_of over its missing neighbours); the
  /// shear moduli stay the bulk's. Inside the plate: `bulk`.
  std::function<Voigt6(const dealii::Point<3>&)> stiffness;
  /// For an element with corners lo, hi: the number of Gauss sub-intervals along x, y, z that
  /// puts the cells' edges on sub-interval edges wherever an element holds a surface row (one
  /// per ball spacing along y or z there, one elsewhere).
  std::function<std::array<unsigned, 3>(const dealii::Point<3>&, const dealii::Point<3>&)>
      subdivisions;
};

/// The lattice's grid (origin, cells, radius, the whole plate's rows along y and z) gives the
/// surface rows; the plate's lateral faces lie half a spacing beyond the outer ball centres.
/// Throws std::invalid_argument when the corrected stiffness is not positive definite somewhere
/// (the bulk constants softer than the bonds the surface lacks).
LatticeContinuum lattice_continuum(const Voigt6& bulk,
                                   dem::LatticeKind kind,
                                   const dem::SpringConstants& springs,
                                   const dem::PlateLattice& lattice);

} // namespace fdem::coupling
