#include "coupling/hybrid_lap_joint.h"

#include "common/errors.h"
#include "coupling/hybrid_plate.h"
#include "fem/plate_mesh.h"

#include <cmath>
#include <sstream>

namespace fdem::coupling {

HybridLapJoint build_hybrid_lap_joint(const HybridLapJointSpec& asked) {
  if (asked.domain.region != RegionKind::band)
    throw InputError("Coupling/region = " + std::string(name(asked.domain.region)) +
                     ": a lap joint's particle region is a band across both plates (the lap and "
                     "beyond); use region = band");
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
    msg << "Coupling/size: the particle-only band [" << d.x0 << ", " << d.x1 << "] m (on the "
        << "lattice's planes) must hold the lap and both plates' ends in it, from x <= "
        << first_upper - h << " to x >= " << last_lower + h << " m (a half length of at least "
        << std::max(bolt_x - (first_upper - h), last_lower + h - bolt_x)
        << " m about the bolt's axis)";
  else if (washer_r > 0.0 && (bolt_x - washer_r < d.x0 || bolt_x + washer_r > d.x1))
    msg << "Coupling/size: the particle-only band [" << d.x0 << ", " << d.x1 << "] m cuts a "
        << "washer (the bolts' washers reach x = " << bolt_x - washer_r << " to "
        << bolt_x + washer_r << " m)";
  else if (d.x0 - w < s.grip_length - 1e-12 || d.x1 + w > joint_length - s.grip_length + 1e-12)
    msg << "Coupling: the particle band [" << d.x0 << ", " << d.x1 << "] m with its overlap of "
        << w << " m on each side reaches a grip (Loading/grip length = " << s.grip_length
        << " m at each end of the joint, x in [0, " << joint_length << "] m)";
  if (!msg.str().empty())
    throw InputError(msg.str());

  const BridgingDomain domain(d);
  HybridLapJoint j{dem::build_lap_joint_lattice(
                       g, s.lattice, s.density,
                       [&](double x, double y, double) { return domain.has_particles(x, y); }),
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

  // One graded piece per plate, across the lattice's cells (n_y of 2R centred on the plate, the
  // plate's thickness), as beside a plate's band.
  fem::GradedPieceSpec piece;
  piece.y_begin = grid.origin[1] - 0.5 * h;
  piece.y_end = grid.origin[1] + (grid.cells[1] - 0.5) * h;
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
