#include "dem/lap_joint_lattice.h"

#include "common/errors.h"

#include <cmath>
#include <sstream>

namespace fdem::dem {

LapJointLattice
build_lap_joint_lattice(const LapJointGeometry& g, const LatticeSpec& spec, double density) {
  const auto positive = [](const char* entry, double v) {
    if (!(v > 0.0)) {
      std::ostringstream msg;
      msg << "joint " << entry << " = " << v << " m must be positive";
      throw InputError(msg.str());
    }
  };
  positive("width", g.width);
  positive("thickness", g.thickness);
  positive("lap length", g.lap_length);
  positive("free length", g.free_length);
  if (g.hole_diameter < 0.0 || g.hole_diameter >= g.width || g.hole_diameter >= g.lap_length) {
    std::ostringstream msg;
    msg << "joint hole diameter = " << g.hole_diameter
        << " m must be >= 0 and smaller than the width (" << g.width << " m) and the lap length ("
        << g.lap_length << " m)";
    throw InputError(msg.str());
  }
  const double plate_length = g.free_length + g.lap_length;
  const double hole_x = g.free_length + 0.5 * g.lap_length;
  // The upper plate's lattice is the lower one's moved by a whole number of ball spacings (the
  // nearest to F), so that across the lap the balls stand in columns, the upper plate's bottom
  // layer on the lower plate's top layer; the hole stays where it is in both.
  const double h = g.thickness / spec.layers;
  const double shift = std::round(g.free_length / h) * h;
  const PlateGeometry lower{plate_length,    g.width, g.thickness,
                            g.hole_diameter, hole_x,  0.5 * g.width};
  const PlateGeometry upper{plate_length,    g.width,        g.thickness,
                            g.hole_diameter, hole_x - shift, 0.5 * g.width};
  const PlateLattice a = build_plate_lattice(lower, spec, density);
  const PlateLattice b = build_plate_lattice(upper, spec, density);

  LapJointLattice j;
  j.radius = a.radius;
  j.n_lower = a.particles.size();
  j.bolt_axis = {hole_x, 0.5 * g.width, g.thickness};
  j.particles = a.particles;
  j.bonds = a.bonds;
  j.plate.assign(a.particles.size(), 0);
  const auto& p = b.particles;
  for (std::size_t q = 0; q < p.size(); ++q) {
    j.particles.add(p.x[3 * q] + shift, p.x[3 * q + 1], p.x[3 * q + 2] + g.thickness, p.radius[q],
                    p.mass[q], p.inertia[q], p.lamina[q]);
    j.plate.push_back(1);
  }
  const auto offset = static_cast<std::uint32_t>(j.n_lower);
  for (std::size_t k = 0; k < b.bonds.size(); ++k)
    j.bonds.add(b.bonds.i[k] + offset, b.bonds.j[k] + offset, b.bonds.type[k],
                static_cast<BondClass>(b.bonds.cls[k]), b.bonds.interlaminar[k] != 0,
                b.bonds.length0[k]);
  return j;
}

} // namespace fdem::dem
