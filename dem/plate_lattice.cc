#include "dem/plate_lattice.h"

#include "common/errors.h"

#include <array>
#include <cmath>
#include <sstream>
#include <string>

namespace fdem::dem {

std::vector<BondType> make_bond_types(const ContactStiffness& k, const BondStrengths& s) {
  std::vector<BondType> types(2 * n_bond_classes);
  const double Rb = k.input.radius_multiplier * k.input.radius;
  for (BondClass c : all_bond_classes) {
    const int i = static_cast<int>(c);
    for (bool inter : {false, true}) {
      try {
        types[bond_type_index(c, inter)] = BondType::make(
            k.normal_per_area[i], k.shear_per_area[i], Rb, inter ? s.interlaminar : s.by_class[i]);
      } catch (const InputError& e) {
        throw InputError(std::string("Bond strength/") + (inter ? "interlaminar" : name(c)) + "/" +
                         e.what() + (inter ? std::string(" (") + name(c) + " bonds)" : ""));
      }
    }
  }
  return types;
}

PlateLattice plate_lattice_grid(const PlateGeometry& g, const LatticeSpec& spec) {
  if (spec.layers == 0 || spec.laminae == 0)
    throw InputError("a plate lattice needs at least one layer and one lamina");
  PlateLattice L;
  const double R = g.thickness / (2.0 * spec.layers);
  const double h = 2.0 * R;
  L.radius = R;
  L.cells = {static_cast<int>(std::lround(g.length / h)),
             static_cast<int>(std::lround(g.width / h)), static_cast<int>(spec.layers)};
  if (L.cells[0] < 2 || L.cells[1] < 1) {
    std::ostringstream msg;
    msg << "plate " << g.length << " x " << g.width << " m is too small for balls of radius " << R
        << " m";
    throw InputError(msg.str());
  }
  // Centre the lattice in the plate box.
  L.origin = {0.5 * (g.length - (L.cells[0] - 1) * h), 0.5 * (g.width - (L.cells[1] - 1) * h), R};
  return L;
}

PlateLattice build_plate_lattice(const PlateGeometry& g,
                                 const LatticeSpec& spec,
                                 double density,
                                 const std::function<bool(double, double, double)>& keep) {
  PlateLattice L = plate_lattice_grid(g, spec);
  const double R = L.radius, h = 2.0 * R;
  std::vector<std::array<double, 2>> holes = {
      {g.hole_x >= 0.0 ? g.hole_x : 0.5 * g.length, g.hole_y >= 0.0 ? g.hole_y : 0.5 * g.width}};
  holes.insert(holes.end(), g.more_holes.begin(), g.more_holes.end());
  const double hole_r2 = 0.25 * g.hole_diameter * g.hole_diameter;
  const auto in_a_hole = [&](double x, double y) {
    for (const auto& [hx, hy] : holes)
      if ((x - hx) * (x - hx) + (y - hy) * (y - hy) < hole_r2)
        return true;
    return false;
  };

  const double mass = density * h * h * h;
  const double inertia = 0.4 * mass * R * R;
  std::vector<std::int64_t> id(static_cast<std::size_t>(L.cells[0]) * L.cells[1] * L.cells[2], -1);
  const auto flat = [&](int ix, int iy, int iz) {
    return (static_cast<std::size_t>(iz) * L.cells[1] + iy) * L.cells[0] + ix;
  };
  // x fastest: the balls in memory order, each ball's bonds listed with it (the simulation then
  // groups them by colour).
  for (int iz = 0; iz < L.cells[2]; ++iz)
    for (int iy = 0; iy < L.cells[1]; ++iy)
      for (int ix = 0; ix < L.cells[0]; ++ix) {
        const double x = L.origin[0] + ix * h, y = L.origin[1] + iy * h, z = L.origin[2] + iz * h;
        if (hole_r2 > 0.0 && in_a_hole(x, y))
          continue;
        if (keep && !keep(x, y, z))
          continue;
        // The lamina is the one the ball's centre lies in (laminae of equal thickness); with
        // fewer layers than laminae some laminae hold no ball and every zz bond is interlaminar.
        const auto lamina = static_cast<std::uint8_t>(std::min<unsigned>(
            spec.laminae - 1,
            static_cast<unsigned>((2 * iz + 1) * spec.laminae / (2 * spec.layers))));
        id[flat(ix, iy, iz)] = static_cast<std::int64_t>(L.particles.size());
        L.particles.add(x, y, z, R, mass, inertia, lamina);
        L.grid_index.push_back({ix, iy, iz});
      }
  const auto offsets = forward_neighbour_offsets(spec.kind);
  for (std::size_t q = 0; q < L.particles.size(); ++q) {
    const auto [ix, iy, iz] = L.grid_index[q];
    for (const auto& o : offsets) {
      const int jx = ix + o.offset[0], jy = iy + o.offset[1], jz = iz + o.offset[2];
      if (jx < 0 || jy < 0 || jz < 0 || jx >= L.cells[0] || jy >= L.cells[1] || jz >= L.cells[2])
        continue;
      const std::int64_t r = id[flat(jx, jy, jz)];
      if (r < 0)
        continue;
      const bool inter = L.particles.lamina[q] != L.particles.lamina[r];
      const double length0 =
          h * std::sqrt(double(o.offset[0] * o.offset[0] + o.offset[1] * o.offset[1] +
                               o.offset[2] * o.offset[2]));
      L.bonds.add(static_cast<std::uint32_t>(q), static_cast<std::uint32_t>(r),
                  bond_type_index(o.bond_class, inter), o.bond_class, inter, length0);
    }
  }
  return L;
}

} // namespace fdem::dem
