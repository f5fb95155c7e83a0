#pragma once

// How a lap joint's plate fails at a bolt, read from the bonds a test broke: the four classical
// modes of a bolted joint in a composite plate, each measured as the part of its crack path that
// broken bonds cross.

#include "common/tension_loading.h"
#include "dem/bonds.h"
#include "dem/lap_joint_lattice.h"

#include <cstddef>
#include <vector>

namespace fdem::dem {

enum class BoltFailureMode { intact, bearing, net_tension, shear_out, cleavage };
const char* name(BoltFailureMode m);

/// One plate at one bolt of radius a = D/2 at (cx, cy), the bolt bearing on the plate towards
/// s = +1 (the lower plate, towards its end in the lap) or -1 (the upper plate). The paths end at
/// the plate's end in the lap or at the next hole's edge in the bolt's row (shear-out, cleavage)
/// and at the plate's edge or the next row's hole (net tension). Each fraction is the part of its
/// path's ball columns (or rows) beside which an in-plane bond (xx, yy or xy, not interlaminar)
/// broke (in the hybrid model, of the path's balls the particle region holds):
/// - cleavage: the strip |y - cy| < a ahead of the hole (s (x - cx) > a), yy bonds only;
/// - shear_out: the lesser of the two strips within a ball spacing of the hole's tangent lines
///   y = cy -+ a, from the bolt's axis ahead;
/// - net_tension: the lesser of the two ligaments across the load, |x - cx| < a, from the hole's
///   edge out to the plate's edge (or the next row's hole) on each side;
/// - bearing_broken: broken in-plane bonds in front of the hole, |y - cy| < a and s (x - cx) from
///   0 to a + D (the crushed zone).
/// mode: the largest of the three fractions when it reaches `through` (cleavage before shear-out
/// before net tension on a tie), else bearing when a bond broke in front of the hole, else intact.
struct BoltFailure {
  BoltFailureMode mode = BoltFailureMode::intact;
  double cleavage = 0.0, shear_out = 0.0, net_tension = 0.0;
  std::size_t bearing_broken = 0;
};

/// `through`: the part of a path a crack must cross to count as the failure (0.8: a split the
/// lattice leaves two columns short of the end still counts).
BoltFailure bolt_failure(const LapJointLattice& lattice,
                         double hole_diameter,
                         int plate,
                         std::size_t bolt,
                         const Bonds& bonds,
                         const std::vector<BrokenBondRecord>& broken,
                         double through = 0.8);

/// The bolt nearest (in plan) to a point: where a break happened.
std::size_t nearest_bolt(const LapJointLattice& lattice, double x, double y);

} // namespace fdem::dem
