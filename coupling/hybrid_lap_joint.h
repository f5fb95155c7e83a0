#pragma once

// A lap joint in the hybrid model: the lattice over the lap and a band around it, or a patch round
// each bolt (the bolts, their washers, the plate-on-plate contact and the interlaminar bonds there
// stay in it), each plate's far field and grip in elements, one mesh per plate in one
// triangulation.

#include "coupling/bridging_domain.h"
#include "dem/lap_joint_lattice.h"

#include <deal.II/grid/tria.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace fdem::coupling {

/// The particle region is either
/// - a band across both plates, x0 <= x <= x1 (domain.region = band), put on the lattice's planes
///   as for a plate (put_band_on_lattice_planes). It must hold the lap (both plates' ends there,
///   so every upper-plate ball is in the particle-only band on the left and every lower-plate ball
///   on the right) and the washers; the overlaps, each then in one plate, stay out of the grips;
///   each plate's far field is a graded box (fem::make_graded_plate_pieces);
/// - or one patch per bolt (domain.region = around_axis): a particle-only disc of domain.radius
///   round each bolt's axis (the centres are the pattern's, dem::bolt_axes; domain's own are
///   ignored) through both plates, holding its washer, with its overlap out of the grips. Each
///   plate's continuum is the whole plate less the discs (fem::make_lap_joint_plates_mesh, gmsh);
///   where the plates lap outside the patches their elements do not interact (no contact, no tie:
///   they pass through each other; the particles carry all that passes between the plates).
struct HybridLapJointSpec {
  dem::LapJointGeometry geometry;
  dem::LatticeSpec lattice;
  double density = 0.0;
  BridgingDomainSpec domain;     ///< as asked for; HybridLapJoint::domain holds it as built
  double element_size = 0.0;     ///< m, of the cells in the overlap
  double far_element_size = 0.0; ///< m, of the far field's (0: element_size everywhere)
  double growth = 1.3;           ///< of the cell lengths from the overlap outward
  double grip_length = 0.0;      ///< m, of each plate's grip (Loading/grip length)
  double washer_diameter = 0.0;  ///< m (0: no washers)
  /// false: the joint without its balls (the mesh, the domain and the checks only), for a
  /// process that holds no particle.
  bool particles = true;
};

struct HybridLapJoint {
  /// The balls of the particle region and the overlaps, weighted (apply_bridging_weights); their
  /// positions are those of the pure particle model's joint (build_lap_joint_lattice).
  dem::LapJointLattice lattice;
  std::vector<std::uint32_t> constrained; ///< the balls with alpha > 0
  double ball_mass = 0.0;                 ///< unweighted, rho (2R)^3
  /// The lower plate's far field (z in [0, T]; beside a band x in [0, x0]) and the upper one's
  /// (z in [T, 2T]; x in [x1, end]): boundary ids plate_fixed_end at x = 0, plate_loaded_end at
  /// the joint's end, plate_interface at the particle-only region's edges, plate_surface
  /// elsewhere.
  std::unique_ptr<dealii::Triangulation<3>> mesh;
  BridgingDomain domain;
  double element_size = 0.0; ///< of the overlap's cells as built, m
  double joint_length = 0.0; ///< m, from the lower plate's end to the upper one's
};

/// Throws InputError naming the Coupling entry and the value when the band does not hold the lap or
/// a washer, a patch does not hold its hole or washer, an overlap reaches a grip, or the elements
/// are longer than the overlap is wide.
HybridLapJoint build_hybrid_lap_joint(const HybridLapJointSpec& spec);

} // namespace fdem::coupling
