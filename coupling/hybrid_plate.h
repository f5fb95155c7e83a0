#pragma once

// A plate in the hybrid model: the lattice where alpha < 1 (the particle region and the overlap),
// the far-field mesh where alpha > 0, the weights on both, and the particles the handshake
// constrains.

#include "coupling/bridging_domain.h"
#include "dem/plate_lattice.h"

#include <deal.II/grid/tria.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace fdem::coupling {

/// A band's edges, its overlap and the overlap's cells are put on the lattice's planes (ball
/// centres along x): the element size to the nearest whole number of ball spacings, the overlap
/// width to the nearest whole number of elements, the particle band's ends to the nearest plane.
/// There the two models' weighted forces balance under a uniform strain (BridgingDomain).
struct HybridPlateSpec {
  dem::PlateGeometry geometry;
  dem::LatticeSpec lattice;
  double density = 0.0;
  BridgingDomainSpec domain;     ///< as asked for; HybridPlate::domain holds it as built
  double element_size = 0.0;     ///< m, of the cells in the overlap
  double far_element_size = 0.0; ///< m, of the far field's (0: element_size everywhere)
  double growth = 1.3;           ///< of the cell lengths from the overlap outward
};

struct HybridPlate {
  /// The balls of the particle region and the overlap, with their weighted masses and moments of
  /// inertia and their bonds' weights (Bonds::weight); the positions are those of the pure
  /// particle model's lattice of the same plate.
  dem::PlateLattice lattice;
  /// The balls with alpha > 0, which move with the continuum.
  std::vector<std::uint32_t> constrained;
  /// The unweighted mass of one ball, rho (2R)^3 (the loading's wave transit uses it).
  double ball_mass = 0.0;
  std::unique_ptr<dealii::Triangulation<3>> mesh;
  BridgingDomain domain;     ///< as built (a band's edges and width on the lattice's planes)
  double element_size = 0.0; ///< of the overlap's cells as built, m
};

/// Throws InputError naming Coupling/element size when it is not positive or exceeds the
/// overlap's width.
void check_element_size(double element_size, const BridgingDomainSpec& domain);

/// A band on the lattice's planes, whose balls along x stand at o + i h: the element size to the
/// nearest whole number of spacings h (at least one), the overlap width to the nearest whole number
/// of elements (at least one), the band's edges x0, x1 to the nearest plane.
void put_band_on_lattice_planes(double o, double h, double& element_size, BridgingDomainSpec& d);

/// The weights of the bridging domain on a particle model cut to its region: each ball's mass
/// times its particle weight, its moment of inertia times the largest of that and its bonds'
/// weights (no ball turns faster than in the whole lattice), each bond's weight (Bonds::weight) at
/// its midpoint. Returns the balls in the closed overlap, which the handshake constrains.
std::vector<std::uint32_t>
apply_bridging_weights(const BridgingDomain& domain, dem::Particles& p, dem::Bonds& b);

/// Builds the hybrid plate. Throws InputError naming the Coupling entry and the value when the
/// particle region or its overlap leaves the plate, a band leaves the hole outside its
/// particle-only part, the region holds no particle, or the elements are longer than the
/// overlap is wide.
HybridPlate build_hybrid_plate(const HybridPlateSpec& spec);

} // namespace fdem::coupling
