#include "dem/lap_joint_lattice.h"

#include "common/errors.h"
#include "dem/bolt_assembly.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace fdem::dem {

double LapJointGeometry::end_distance() const {
  return 0.5 * (lap_length - (bolt_columns - 1.0) * pitch);
}

double LapJointGeometry::edge_distance() const {
  return 0.5 * (width - (bolt_rows - 1.0) * gauge);
}

std::vector<Vec3> bolt_axes(const LapJointGeometry& g) {
  std::ostringstream msg;
  const double D = g.hole_diameter;
  if (g.bolt_rows == 0 || g.bolt_columns == 0)
    msg << "{joint.bolt_rows} = " << g.bolt_rows << ", {joint.bolt_columns} = " << g.bolt_columns
        << ": a joint needs at least one bolt";
  else if (g.bolt_columns > 1 && !(g.pitch > D))
    msg << "{joint.pitch} = " << g.pitch << " m: the holes of neighbouring columns meet (the pitch "
        << "must exceed {joint.hole_diameter} = " << D << " m)";
  else if (g.bolt_rows > 1 && !(g.gauge > D))
    msg << "{joint.gauge} = " << g.gauge << " m: the holes of neighbouring rows meet (the gauge "
        << "must exceed {joint.hole_diameter} = " << D << " m)";
  else if (g.bolt_columns > 1 && g.washer_diameter > 0.0 && !(g.pitch > g.washer_diameter))
    msg << "{joint.pitch} = " << g.pitch << " m: neighbouring bolts' washers meet "
        << "({joint.washer_diameter} = " << g.washer_diameter << " m)";
  else if (g.bolt_rows > 1 && g.washer_diameter > 0.0 && !(g.gauge > g.washer_diameter))
    msg << "{joint.gauge} = " << g.gauge << " m: neighbouring bolts' washers meet "
        << "({joint.washer_diameter} = " << g.washer_diameter << " m)";
  else if (!(g.end_distance() > 0.5 * D))
    msg << "{joint.lap_length} = " << g.lap_length << " m with " << g.bolt_columns
        << " bolt columns at {joint.pitch} = " << g.pitch << " m: the end distance, "
        << g.end_distance() << " m, leaves the end holes outside the lap (it must exceed the "
        << "hole's radius, " << 0.5 * D << " m)";
  else if (!(g.edge_distance() > 0.5 * D))
    msg << "{joint.width} = " << g.width << " m with " << g.bolt_rows
        << " bolt rows at {joint.gauge} = " << g.gauge << " m: the edge distance, "
        << g.edge_distance() << " m, puts the outer holes across the plate's edge (it must "
        << "exceed the hole's radius, " << 0.5 * D << " m)";
  if (!msg.str().empty())
    throw InputError(msg.str());
  std::vector<Vec3> axes;
  const double cx = g.free_length + 0.5 * g.lap_length, cy = 0.5 * g.width;
  for (unsigned j = 0; j < g.bolt_rows; ++j)
    for (unsigned i = 0; i < g.bolt_columns; ++i)
      axes.push_back({cx + (i - 0.5 * (g.bolt_columns - 1.0)) * g.pitch,
                      cy + (j - 0.5 * (g.bolt_rows - 1.0)) * g.gauge, g.thickness});
  return axes;
}

LapJointLattice build_lap_joint_lattice(const LapJointGeometry& g,
                                        const LatticeSpec& spec,
                                        double density,
                                        const std::function<bool(double, double, double)>& keep) {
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
  const std::vector<Vec3> axes = bolt_axes(g);
  PlateGeometry lower{plate_length, g.width, g.thickness, g.hole_diameter, axes[0].x, axes[0].y};
  PlateGeometry upper{plate_length,    g.width,           g.thickness,
                      g.hole_diameter, axes[0].x - shift, axes[0].y};
  for (std::size_t k = 1; k < axes.size(); ++k) {
    lower.more_holes.push_back({axes[k].x, axes[k].y});
    upper.more_holes.push_back({axes[k].x - shift, axes[k].y});
  }
  using Keep = std::function<bool(double, double, double)>;
  const PlateLattice a = build_plate_lattice(lower, spec, density, keep);
  const PlateLattice b = build_plate_lattice(
      upper, spec, density,
      keep ? Keep([&](double x, double y, double z) { return keep(x + shift, y, z + g.thickness); })
           : Keep());

  LapJointLattice j;
  j.radius = a.radius;
  j.n_lower = a.particles.size();
  j.bolt_axis = {hole_x, 0.5 * g.width, g.thickness};
  j.bolt_axes = axes;
  j.upper_shift = shift;
  j.plate_length = plate_length;
  j.thickness = g.thickness;
  j.width = g.width;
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
                b.bonds.bond_class(k), b.bonds.is_interlaminar(k), b.bonds.length0[k]);
  return j;
}

LapJointLattice select_balls(const LapJointLattice& whole,
                             const std::vector<std::uint32_t>& kept,
                             std::vector<std::size_t>* kept_bonds) {
  constexpr std::uint32_t dropped = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> new_index(whole.particles.size(), dropped);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    if (kept[k] >= new_index.size() || (k > 0 && kept[k] <= kept[k - 1]))
      throw std::invalid_argument("select_balls: the kept balls must be increasing indices below " +
                                  std::to_string(new_index.size()) + " (entry " +
                                  std::to_string(k) + " is " + std::to_string(kept[k]) + ")");
    new_index[kept[k]] = static_cast<std::uint32_t>(k);
  }
  LapJointLattice part = whole;
  part.particles = whole.particles.select(kept);
  part.plate.resize(kept.size());
  part.n_lower = 0;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    part.plate[k] = whole.plate[kept[k]];
    part.n_lower += kept[k] < whole.n_lower;
  }
  std::vector<std::size_t> bonds;
  for (std::size_t b = 0; b < whole.bonds.size(); ++b)
    if (new_index[whole.bonds.i[b]] != dropped && new_index[whole.bonds.j[b]] != dropped)
      bonds.push_back(b);
  part.bonds.reorder(bonds);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    part.bonds.i[b] = new_index[part.bonds.i[b]];
    part.bonds.j[b] = new_index[part.bonds.j[b]];
  }
  if (kept_bonds)
    *kept_bonds = std::move(bonds);
  return part;
}

std::vector<double> hole_wall_reach(const LapJointLattice& j, double hole_diameter) {
  const auto& p = j.particles;
  const double r_hole = 0.5 * hole_diameter, h = 2.0 * j.radius;
  const std::vector<Vec3> one = {j.bolt_axis};
  const std::vector<Vec3>& axes = j.bolt_axes.empty() ? one : j.bolt_axes;
  std::vector<double> reach(p.radius);
  for (const Vec3& a : axes) {
    const auto inside = [&](double x, double y) { return std::hypot(x - a.x, y - a.y) < r_hole; };
    for (std::size_t q = 0; q < p.size(); ++q) {
      const double x = p.x0[3 * q], y = p.x0[3 * q + 1];
      if (inside(x + h, y) || inside(x - h, y) || inside(x, y + h) || inside(x, y - h))
        reach[q] = std::hypot(x - a.x, y - a.y) - r_hole;
    }
  }
  return reach;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>>
interface_contact_pairs(const LapJointLattice& j) {
  // The two plates' balls stand in columns across the lap: the lower plate's top-layer ball at
  // (x, y) faces the upper plate's bottom-layer ball at the same (x, y).
  const auto& p = j.particles;
  const double h = 2.0 * j.radius;
  const auto key = [&](std::size_t q) {
    const auto ix = static_cast<std::int64_t>(std::llround(p.x0[3 * q] / h * 2.0));
    const auto iy = static_cast<std::int64_t>(std::llround(p.x0[3 * q + 1] / h * 2.0));
    return (ix << 32) ^ iy;
  };
  const double top = j.thickness - j.radius, bottom = j.thickness + j.radius;
  std::unordered_map<std::int64_t, std::uint32_t> lower_top;
  for (std::size_t q = 0; q < j.n_lower; ++q)
    if (std::abs(p.x0[3 * q + 2] - top) < 0.5 * j.radius)
      lower_top.emplace(key(q), static_cast<std::uint32_t>(q));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t q = j.n_lower; q < p.size(); ++q) {
    if (std::abs(p.x0[3 * q + 2] - bottom) > 0.5 * j.radius)
      continue;
    const auto it = lower_top.find(key(q));
    if (it != lower_top.end())
      pairs.emplace_back(it->second, static_cast<std::uint32_t>(q));
  }
  return pairs;
}

void add_interface_gershgorin_rows(const LapJointLattice& j,
                                   double kn,
                                   double ks,
                                   std::vector<double>& rows) {
  const auto& p = j.particles;
  for (const auto& [o, q] : interface_contact_pairs(j)) {
    rows[q] += contact_gershgorin_row(kn, ks, p.mass[q], p.inertia[q], p.radius[q], p.mass[o],
                                      p.inertia[o], p.radius[o]);
    rows[o] += contact_gershgorin_row(kn, ks, p.mass[o], p.inertia[o], p.radius[o], p.mass[q],
                                      p.inertia[q], p.radius[q]);
  }
}

TensionSpecimen lap_joint_specimen(const LapJointLattice& j,
                                   const LapJointGeometry& g,
                                   const TensionTestSettings& settings) {
  const Particles& p = j.particles;
  const double x_end = j.upper_shift + j.plate_length;
  TensionSpecimen s;
  auto grips = end_grips(p, 0.0, x_end, settings.grip_length);
  // Each grip holds its own plate only (a grip never reaches the lap).
  for (auto q : grips[0])
    if (j.plate[q] == 0)
      s.fixed_grip.push_back(q);
  for (auto q : grips[1])
    if (j.plate[q] == 1)
      s.moving_grip.push_back(q);
  s.grip_dofs = grip_dofs(settings.grip_mode);
  s.length = x_end;
  s.free_length = x_end - 2.0 * settings.grip_length;
  s.spacing = 2.0 * j.radius;
  const double gauge = settings.gauge_length;
  const double lo = j.bolt_axis.x - 0.5 * gauge, hi = j.bolt_axis.x + 0.5 * gauge;
  if (!(gauge > g.lap_length) || lo < settings.grip_length || hi > x_end - settings.grip_length) {
    std::ostringstream msg;
    msg << "{test.gauge_length} = " << gauge << " m: the joint's gauge spans the lap ("
        << g.lap_length << " m) and ends on both plates outside the grips, so it must lie in ("
        << g.lap_length << ", "
        << 2.0 * std::min(j.bolt_axis.x - settings.grip_length,
                          x_end - settings.grip_length - j.bolt_axis.x)
        << "] m";
    throw InputError(msg.str());
  }
  // Target points: the top-surface ball of each plate nearest to its target.
  for (int side = 0; side < 2; ++side) {
    const double top = (side + 1) * j.thickness - j.radius; // centre height of the top layer
    s.gauge[side] = nearest_ball_in_plan(p, side == 0 ? lo : hi, 0.5 * j.width, [&](std::size_t q) {
      return j.plate[q] == side && std::abs(p.x0[3 * q + 2] - top) <= 0.5 * j.radius;
    });
  }
  return s;
}

CleavageSplit cleavage_split(const LapJointLattice& j,
                             double hole_diameter,
                             int plate,
                             const Bonds& bonds,
                             const std::vector<BrokenBondRecord>& broken) {
  return cleavage_split(j, hole_diameter, plate, bonds, broken, j.bolt_axis);
}

CleavageSplit cleavage_split(const LapJointLattice& j,
                             double hole_diameter,
                             int plate,
                             const Bonds& bonds,
                             const std::vector<BrokenBondRecord>& broken,
                             const Vec3& c) {
  const double a = 0.5 * hole_diameter, R = j.radius;
  // The bearing side's strip: x beyond the hole's edge towards the plate's free end.
  const bool towards_plus = plate == 0;
  const auto in_strip = [&](double x, double y) {
    return std::abs(y - c.y) < a && (towards_plus ? x > c.x + a : x < c.x - a);
  };
  std::vector<double> columns;
  const auto& x0 = j.particles.x0;
  for (std::size_t q = 0; q < j.particles.size(); ++q)
    if (j.plate[q] == plate && in_strip(x0[3 * q], x0[3 * q + 1]))
      columns.push_back(x0[3 * q]);
  std::sort(columns.begin(), columns.end());
  columns.erase(std::unique(columns.begin(), columns.end(),
                            [&](double u, double v) { return std::abs(u - v) < 0.5 * R; }),
                columns.end());
  CleavageSplit s;
  s.columns = columns.size();
  std::vector<char> split(columns.size(), 0);
  for (const auto& r : broken) {
    if (bonds.bond_class(r.bond) != BondClass::yy || j.plate[bonds.i[r.bond]] != plate ||
        !in_strip(r.x, r.y))
      continue;
    ++s.yy_broken;
    // a yy bond's midpoint lies on its balls' column
    const auto it = std::lower_bound(columns.begin(), columns.end(), r.x - 0.5 * R);
    if (it != columns.end() && std::abs(*it - r.x) < 0.5 * R)
      split[std::size_t(it - columns.begin())] = 1;
  }
  s.split = std::size_t(std::count(split.begin(), split.end(), 1));
  return s;
}

} // namespace fdem::dem
