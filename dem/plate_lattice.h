#pragma once

#include "dem/bonds.h"
#include "dem/contact_stiffness.h"
#include "dem/parallel_bond.h"
#include "dem/particles.h"

#include <array>
#include <functional>
#include <vector>

namespace fdem::dem {

/// A rectangular plate, x along the length, y across, z through the thickness, with its corner at
/// the origin and an optional circular through-hole.
struct PlateGeometry {
  double length = 0.0;
  double width = 0.0;
  double thickness = 0.0;
  double hole_diameter = 0.0; ///< 0: no hole
  double hole_x = -1.0;       ///< hole centre; negative: the plate's centre
  double hole_y = -1.0;
  /// More holes of the same diameter, centres (x, y) in m (a bolt pattern's; the first hole is
  /// still (hole_x, hole_y)).
  std::vector<std::array<double, 2>> more_holes{};
};

struct LatticeSpec {
  LatticeKind kind = LatticeKind::paper;
  unsigned layers = 5;            ///< balls through the thickness: R = thickness / (2 layers)
  double radius_multiplier = 1.0; ///< lambda: Rb = lambda R
  unsigned laminae = 5;           ///< laminae through the thickness (interlaminar bonds cross them)
};

/// Strength of every bond class, the interlaminar bonds (those joining balls of two laminae)
/// separately.
struct BondStrengths {
  std::array<BondStrength, n_bond_classes> by_class{};
  BondStrength interlaminar{};
};

/// Bond-type index of a bond: its class, and whether it is interlaminar.
inline std::uint8_t bond_type_index(BondClass c, bool interlaminar) {
  return static_cast<std::uint8_t>(2 * static_cast<int>(c) + (interlaminar ? 1 : 0));
}

/// The 12 bond types (6 classes x intra/interlaminar): stiffness from the calibration (per-area
/// kn, ks of the class), strength from `strengths`.
std::vector<BondType> make_bond_types(const ContactStiffness& stiffness,
                                      const BondStrengths& strengths);

/// The lattice of a plate: balls of radius R on a simple cubic grid of spacing 2R, centred in the
/// plate box, a ball kept when its centre lies in the solid (outside the hole); every pair of
/// lattice neighbours (the `kind`'s bond set) bonded, with its class and whether it crosses a
/// lamina interface. Each ball carries the mass of its cube, rho (2R)^3, and a sphere's moment of
/// inertia 2/5 m R^2.
struct PlateLattice {
  Particles particles;
  Bonds bonds;
  double radius = 0.0;
  std::array<int, 3> cells{};                 ///< balls along x, y, z before the hole is cut
  std::array<double, 3> origin{};             ///< centre of ball (0, 0, 0)
  std::vector<std::array<int, 3>> grid_index; ///< per particle
};

/// The plate's grid alone (radius, cells, origin; no balls): what build_plate_lattice puts its
/// balls on. Throws InputError for no layer or lamina, or a plate too small for the balls.
PlateLattice plate_lattice_grid(const PlateGeometry& g, const LatticeSpec& spec);

/// `keep`, if given, keeps only the balls whose centre (x, y, z) it accepts (a particle region:
/// the bridging domain's), before the bonds are made.
PlateLattice build_plate_lattice(const PlateGeometry& g,
                                 const LatticeSpec& spec,
                                 double density,
                                 const std::function<bool(double, double, double)>& keep = {});

} // namespace fdem::dem
