#pragma once

#include "dem/plate_lattice.h"
#include "dem/vec3.h"

#include <cstdint>
#include <vector>

namespace fdem::dem {

/// A single-bolt lap joint: two plates of the same width and thickness overlapping over the lap
/// length E, one bolt hole through both at the middle of the lap. The lower plate spans x in
/// [0, F + E], z in [0, T]; the upper one x in [F, 2F + E], z in [T, 2T]; the hole's axis is at
/// x = F + E/2, y = W/2. F is each plate's length beyond the lap (grip included).
///
/// The defaults: the paper's section cuts of its 40 mm joint lie at y = 10, 20 and 30 mm and run
/// through the bolt at 20 mm, so its plates are taken 40 mm wide (not the 25 mm coupon), 6.4 mm
/// thick, with the 10 mm hole; F = 87.5 mm puts the bolt of the 25 mm joint at x = 100 mm, where
/// the paper's transverse cuts of the 40 mm joint lie (x = 100-112 mm).
struct LapJointGeometry {
  double width = 0.040;
  double thickness = 0.0064;
  double hole_diameter = 0.010;
  double lap_length = 0.025;   ///< E
  double free_length = 0.0875; ///< F
};

struct LapJointLattice {
  Particles particles;             ///< the lower plate's balls, then the upper plate's
  Bonds bonds;                     ///< within each plate only: the plates meet through contact
  std::vector<std::uint8_t> plate; ///< per ball: 0 lower, 1 upper
  std::size_t n_lower = 0;         ///< balls of the lower plate (indices [0, n_lower))
  double radius = 0.0;
  Vec3 bolt_axis; ///< the hole's axis at the plates' interface (z = T)
};

/// Both plates' lattices (build_plate_lattice each, the same radius and lattice kind), the upper
/// one shifted into place by F rounded to whole ball spacings (at most R off), so the balls of the
/// two plates stand in columns across the lap. Throws InputError naming the entry for an impossible
/// joint.
LapJointLattice
build_lap_joint_lattice(const LapJointGeometry& g, const LatticeSpec& spec, double density);

} // namespace fdem::dem
