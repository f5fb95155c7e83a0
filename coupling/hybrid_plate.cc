#include "coupling/hybrid_plate.h"

#include "common/errors.h"
#include "fem/plate_mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fdem::coupling {

void check_element_size(double element_size, const BridgingDomainSpec& d) {
  if (!(element_size > 0.0)) {
    std::ostringstream msg;
    msg << "{coupling.element_size} = " << element_size << " m must be positive";
    throw InputError(msg.str());
  }
  if (element_size > d.overlap_width * (1.0 + 1e-9)) {
    std::ostringstream msg;
    msg << "{coupling.element_size} = " << element_size << " m is larger than the overlap is "
        << "wide ({domain.overlap_width} = " << d.overlap_width << " m): the overlap needs at "
        << "least one element across";
    throw InputError(msg.str());
  }
}

void put_band_on_lattice_planes(double o, double h, double& element_size, BridgingDomainSpec& d) {
  const double m = std::max(1.0, std::round(element_size / h));
  element_size = m * h;
  d.overlap_width = std::max(1.0, std::round(d.overlap_width / element_size)) * element_size;
  d.x0 = o + std::round((d.x0 - o) / h) * h;
  d.x1 = o + std::round((d.x1 - o) / h) * h;
}

std::vector<std::uint32_t>
apply_bridging_weights(const BridgingDomain& domain, dem::Particles& p, dem::Bonds& b) {
  b.weight.resize(b.size());
  // The largest weight among each ball's bonds: its rotation's (below).
  std::vector<double> heaviest_bond(p.size(), 0.0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    const auto i = b.i[k], j = b.j[k];
    b.weight[k] = domain.particle_weight(0.5 * (p.x0[3 * i] + p.x0[3 * j]),
                                         0.5 * (p.x0[3 * i + 1] + p.x0[3 * j + 1]));
    heaviest_bond[i] = std::max(heaviest_bond[i], b.weight[k]);
    heaviest_bond[j] = std::max(heaviest_bond[j], b.weight[k]);
  }
  std::vector<std::uint32_t> constrained;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double x = p.x0[3 * q], y = p.x0[3 * q + 1];
    const double wp = domain.particle_weight(x, y);
    p.mass[q] *= wp;
    // A ball's rotation has no partner in the continuum, and no ball may turn faster than in the
    // whole lattice: its moment of inertia keeps the largest of its own weight and its bonds'.
    // (At the continuum's edge a ball keeps the floor while its bonds, half a spacing in, keep
    // half a spacing of the ramp: with the floor alone it would turn sqrt(that / floor) times
    // faster than the bulk, and no constraint holds a free rotation.)
    p.inertia[q] *= std::max(wp, heaviest_bond[q]);
    if (domain.in_overlap(x, y))
      constrained.push_back(static_cast<std::uint32_t>(q));
  }
  return constrained;
}

HybridPlate build_hybrid_plate(const HybridPlateSpec& asked) {
  BridgingDomain{asked.domain}; // its own checks first: width, floor, order
  HybridPlateSpec s = asked;
  BridgingDomainSpec& d = s.domain;
  const dem::PlateGeometry& g = s.geometry;
  check_element_size(s.element_size, d);
  if (d.region == RegionKind::band) {
    // On the lattice's planes: the balls along x are at o + i h (build_plate_lattice).
    const dem::PlateLattice grid = dem::plate_lattice_grid(g, s.lattice);
    put_band_on_lattice_planes(grid.origin[0], 2.0 * grid.radius, s.element_size, d);
  }
  const double w = d.overlap_width;
  std::ostringstream msg;
  const double hole_x = g.hole_x >= 0.0 ? g.hole_x : 0.5 * g.length;
  const double hole_y = g.hole_y >= 0.0 ? g.hole_y : 0.5 * g.width;
  const double hole_r = 0.5 * g.hole_diameter;
  if (d.region == RegionKind::band) {
    if (d.x0 - w < -1e-12 || d.x1 + w > g.length + 1e-12)
      msg << "{domain.band}: the particle band [" << d.x0 << ", " << d.x1 << "] m with its "
          << "overlap of " << w << " m on each side leaves the plate [0, " << g.length << "] m";
    else if (hole_r > 0.0 && (hole_x - hole_r < d.x0 || hole_x + hole_r > d.x1))
      msg << "{domain.band}: the hole (x = " << hole_x - hole_r << " to " << hole_x + hole_r
          << " m) must lie inside the particle-only band [" << d.x0 << ", " << d.x1 << "] m";
  } else {
    const double reach = d.radius + w;
    if (d.cx - reach < 0.0 || d.cx + reach > g.length || d.cy - reach < 0.0 ||
        d.cy + reach > g.width)
      msg << "{domain.radius} = " << d.radius << " m with the overlap of " << w
          << " m reaches past the plate's edge (the region's centre is (" << d.cx << ", " << d.cy
          << ") m in a plate " << g.length << " x " << g.width << " m)";
    else if (hole_r > 0.0 && std::hypot(hole_x - d.cx, hole_y - d.cy) + hole_r > d.radius)
      msg << "{domain.radius} = " << d.radius << " m: the hole must lie inside the "
          << "particle-only disc";
    else if (std::abs(d.cx - 0.5 * g.length) > 1e-9 || std::abs(d.cy - 0.5 * g.width) > 1e-9)
      msg << "{domain.region} = around axis: the far-field mesh is generated for a region "
          << "centred on the plate only (got (" << d.cx << ", " << d.cy << ") m)";
  }
  if (!msg.str().empty())
    throw InputError(msg.str());

  const BridgingDomain domain(d);
  HybridPlate h{dem::build_plate_lattice(
                    g, s.lattice, s.density,
                    [&](double x, double y, double) { return domain.has_particles(x, y); }),
                {},
                0.0,
                std::make_unique<dealii::Triangulation<3>>(),
                domain,
                s.element_size};
  dem::PlateLattice& L = h.lattice;
  if (L.particles.size() == 0)
    throw InputError("Coupling: the particle region holds no ball of the lattice (radius " +
                     std::to_string(L.radius) + " m)");
  const double spacing = 2.0 * L.radius;
  h.ball_mass = s.density * spacing * spacing * spacing;
  h.constrained = apply_bridging_weights(domain, L.particles, L.bonds);

  // The far field: two graded pieces beside a band, or the plate round a centred disc.
  if (d.region == RegionKind::band) {
    std::vector<fem::GradedPieceSpec> pieces;
    // Across, the far field covers the lattice's cells (the body the particle model is: n_y
    // cells of 2R, centred on the plate), its elements' sides on the cells' faces, so that each
    // ball's cell lies in one element: there a column of balls samples the elements' shape
    // functions exactly, as the balance of the two models' weighted forces needs.
    fem::GradedPieceSpec piece;
    piece.y_begin = L.origin[1] - 0.5 * spacing;
    piece.y_end = L.origin[1] + (L.cells[1] - 0.5) * spacing;
    piece.z_begin = L.origin[2] - 0.5 * spacing;
    piece.z_end = L.origin[2] + (L.cells[2] - 0.5) * spacing;
    piece.plate_length = g.length;
    piece.fine_length = w;
    piece.fine_size = s.element_size;
    piece.coarse_size = s.far_element_size;
    piece.growth = s.growth;
    piece.x_begin = 0.0;
    piece.x_end = d.x0;
    piece.fine_at_end = true;
    pieces.push_back(piece);
    piece.x_begin = d.x1;
    piece.x_end = g.length;
    piece.fine_at_end = false;
    pieces.push_back(piece);
    fem::make_graded_plate_pieces(pieces, *h.mesh);
  } else {
    fem::make_plate_mesh({g.length, g.width, g.thickness, 2.0 * d.radius, s.element_size}, *h.mesh);
  }
  return h;
}

} // namespace fdem::coupling
