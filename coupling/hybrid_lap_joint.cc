#include "coupling/hybrid_lap_joint.h"

#include "common/errors.h"
#include "coupling/hybrid_plate.h"
#include "fem/plate_mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fdem::coupling {

namespace {

// The band: on the lattice's planes, holding the lap, both plates' ends in it and the washers;
// its overlaps, each in one plate, out of the grips.
void check_band(
    HybridLapJointSpec& s, double o, double h, long n_x, double shift, double joint_length) {
  BridgingDomainSpec& d = s.domain;
  const dem::LapJointGeometry& g = s.geometry;
  put_band_on_lattice_planes(o, h, s.element_size, d);
  const double w = d.overlap_width;
  // A ball on the particle-only band's edge is in the overlap: the last plane of each plate's
  // end in the lap must lie strictly inside, a plane away.
  const double first_upper = shift + o, last_lower = o + static_cast<double>(n_x - 1) * h;
  const double bolt_x = g.free_length + 0.5 * g.lap_length;
  // The pattern's extent along x, washers included (dem::bolt_axes checks the pattern itself).
  const double washer_r = 0.5 * s.washer_diameter + 0.5 * (g.bolt_columns - 1.0) * g.pitch;
  std::ostringstream msg;
  if (d.x0 > first_upper - h + 1e-9 * h || d.x1 < last_lower + h - 1e-9 * h)
    msg << "{coupling.size}: the particle-only band [" << d.x0 << ", " << d.x1 << "] m (on the "
        << "lattice's planes) must hold the lap and both plates' ends in it, from x <= "
        << first_upper - h << " to x >= " << last_lower + h << " m (a half length of at least "
        << std::max(bolt_x - (first_upper - h), last_lower + h - bolt_x)
        << " m about the bolt's axis)";
  else if (washer_r > 0.0 && (bolt_x - washer_r < d.x0 || bolt_x + washer_r > d.x1))
    msg << "{coupling.size}: the particle-only band [" << d.x0 << ", " << d.x1 << "] m cuts a "
        << "washer (the bolts' washers reach x = " << bolt_x - washer_r << " to "
        << bolt_x + washer_r << " m)";
  else if (d.x0 - w < s.grip_length - 1e-12 || d.x1 + w > joint_length - s.grip_length + 1e-12)
    msg << "{coupling.region}: the particle band [" << d.x0 << ", " << d.x1
        << "] m with its overlap of " << w
        << " m on each side reaches a grip ({test.grip_length} = " << s.grip_length
        << " m at each end of the joint, x in [0, " << joint_length << "] m)";
  if (!msg.str().empty())
    throw InputError(msg.str());
}

// The pattern's patches: one disc per bolt, centred on its axis, holding its washer and a ball
// spacing beyond; with their overlaps out of the grips.
void place_patches(HybridLapJointSpec& s, double h, double joint_length) {
  BridgingDomainSpec& d = s.domain;
  const std::vector<dem::Vec3> axes = dem::bolt_axes(s.geometry); // checks the pattern
  d.cx = axes.front().x;
  d.cy = axes.front().y;
  d.more_axes.clear();
  for (std::size_t k = 1; k < axes.size(); ++k)
    d.more_axes.push_back({axes[k].x, axes[k].y});
  const double w = d.overlap_width, washer_r = 0.5 * s.washer_diameter;
  double first = axes.front().x, last = first;
  for (const auto& a : axes) {
    first = std::min(first, a.x);
    last = std::max(last, a.x);
  }
  std::ostringstream msg;
  if (d.radius < 0.5 * s.geometry.hole_diameter + h)
    msg << "{coupling.size} = " << d.radius << " m: each bolt's particle patch (the particle-only "
        << "disc round its axis) must hold its hole and a ball spacing beyond it, radius >= "
        << 0.5 * s.geometry.hole_diameter + h << " m";
  else if (washer_r > 0.0 && d.radius < washer_r + h)
    msg << "{coupling.size} = " << d.radius << " m cuts a washer: each bolt's particle patch must "
        << "hold its washer (radius " << washer_r
        << " m) and a ball spacing beyond it, radius >= " << washer_r + h << " m";
  else if (first - d.radius - w < s.grip_length - 1e-12 ||
           last + d.radius + w > joint_length - s.grip_length + 1e-12)
    msg << "{coupling.region}: the bolts' particle patches (radius " << d.radius
        << " m round the axes at x = " << first << " to " << last << " m) with their overlap of "
        << w << " m reach a grip "
        << "({test.grip_length} = " << s.grip_length << " m at each end of the joint, x in [0, "
        << joint_length << "] m)";
  // The elements between patches and beside a plate's edge: a ligament thinner than an element,
  // or a disc that grazes an edge, leaves slivers of cells whose stable step is a fraction of the
  // lattice's. A disc is either an element clear of an edge or crosses it by an element.
  const double e = s.element_size;
  const dem::LapJointGeometry& g = s.geometry;
  const double lap_begin = g.free_length, lap_end = g.free_length + g.lap_length;
  for (std::size_t a = 0; a < axes.size() && msg.str().empty(); ++a) {
    for (std::size_t b = a + 1; b < axes.size() && msg.str().empty(); ++b) {
      const double gap = std::hypot(axes[a].x - axes[b].x, axes[a].y - axes[b].y) - 2.0 * d.radius;
      if (std::abs(gap) < e)
        msg << "{coupling.size} = " << d.radius << " m: the patches of bolts " << a << " and " << b
            << " leave a ligament of " << gap << " m between them, within an element "
            << "({coupling.element_size} = " << e
            << " m) of touching; the elements there would be slivers. "
            << "Use a smaller size (at least " << 0.5 * g.hole_diameter + h << " m) or region = "
            << "band";
    }
    for (const double edge :
         {axes[a].y, g.width - axes[a].y, axes[a].x - lap_begin, lap_end - axes[a].x})
      if (msg.str().empty() && std::abs(edge - d.radius) < e)
        msg << "{coupling.size} = " << d.radius << " m: the patch of bolt " << a << " grazes a "
            << "plate's edge (" << edge << " m from its axis, within an element, "
            << "{coupling.element_size} = " << e
            << " m, of its radius); the elements there would be slivers. Keep "
            << "each patch an element clear of the edges or across them";
  }
  if (!msg.str().empty())
    throw InputError(msg.str());
}

} // namespace

HybridLapJoint build_hybrid_lap_joint(const HybridLapJointSpec& asked) {
  BridgingDomain{asked.domain}; // its own checks first: width, floor, order
  HybridLapJointSpec s = asked;
  BridgingDomainSpec& d = s.domain;
  const dem::LapJointGeometry& g = s.geometry;
  check_element_size(s.element_size, d);
  // The joint's balls along x (build_lap_joint_lattice): the lower plate's at o + i h, the upper
  // plate's moved by a whole number of spacings, so on the same planes.
  const double plate_length = g.free_length + g.lap_length;
  const dem::PlateLattice grid =
      dem::plate_lattice_grid({plate_length, g.width, g.thickness, 0.0}, s.lattice);
  const double h = 2.0 * grid.radius;
  const long n_x = grid.cells[0];
  const double o = grid.origin[0];
  const double shift = std::round(g.free_length / h) * h;
  const double joint_length = shift + plate_length;
  if (d.region == RegionKind::around_axis)
    place_patches(s, h, joint_length);
  else
    check_band(s, o, h, n_x, shift, joint_length);
  const double w = d.overlap_width;
  const BridgingDomain domain(d);
  HybridLapJoint j{dem::build_lap_joint_lattice(g, s.lattice, s.density,
                                                [&](double x, double y, double) {
                                                  return s.particles && domain.has_particles(x, y);
                                                }),
                   {},
                   0.0,
                   std::make_unique<dealii::Triangulation<3>>(),
                   domain,
                   s.element_size,
                   joint_length};
  dem::LapJointLattice& L = j.lattice;
  const double spacing = 2.0 * L.radius;
  j.ball_mass = s.density * spacing * spacing * spacing;
  j.constrained = apply_bridging_weights(domain, L.particles, L.bonds);

  // Across, each plate's elements cover the lattice's cells (n_y of 2R centred on the plate).
  const double y_begin = grid.origin[1] - 0.5 * h,
               y_end = grid.origin[1] + (grid.cells[1] - 0.5) * h;
  if (d.region == RegionKind::around_axis) {
    // Each plate whole but for the patches' particle-only discs (gmsh, meshes/), across the
    // lattice's cells as the band's pieces.
    fem::LapJointPlatesMeshSpec m;
    // The plates' ends in the lap are their lattices' (half a spacing beyond the last balls),
    // their ends in the grips the joint's.
    m.x_begin = {0.0, shift + o - 0.5 * h};
    m.x_end = {o + (static_cast<double>(n_x) - 0.5) * h, joint_length};
    m.z_begin = {0.0, g.thickness};
    m.z_end = {g.thickness, 2.0 * g.thickness};
    m.y_begin = y_begin;
    m.y_end = y_end;
    m.holes = d.axes();
    m.hole_radius = d.radius;
    m.fine_size = s.element_size;
    m.fine_band = w;
    m.coarse_size = s.far_element_size;
    m.growth = s.growth;
    fem::make_lap_joint_plates_mesh(m, *j.mesh);
    return j;
  }
  // One graded piece per plate, across the lattice's cells (n_y of 2R centred on the plate, the
  // plate's thickness), as beside a plate's band.
  fem::GradedPieceSpec piece;
  piece.y_begin = y_begin;
  piece.y_end = y_end;
  piece.plate_length = joint_length;
  piece.fine_length = w;
  piece.fine_size = s.element_size;
  piece.coarse_size = s.far_element_size;
  piece.growth = s.growth;
  std::vector<fem::GradedPieceSpec> pieces;
  piece.x_begin = 0.0;
  piece.x_end = d.x0;
  piece.z_begin = 0.0;
  piece.z_end = g.thickness;
  piece.fine_at_end = true;
  pieces.push_back(piece);
  piece.x_begin = d.x1;
  piece.x_end = joint_length;
  piece.z_begin = g.thickness;
  piece.z_end = 2.0 * g.thickness;
  piece.fine_at_end = false;
  pieces.push_back(piece);
  fem::make_graded_plate_pieces(pieces, *j.mesh);
  return j;
}

} // namespace fdem::coupling
