#include "dem/bolt_failure.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace fdem::dem {

const char* name(BoltFailureMode m) {
  switch (m) {
  case BoltFailureMode::intact:
    return "intact";
  case BoltFailureMode::bearing:
    return "bearing";
  case BoltFailureMode::net_tension:
    return "net tension";
  case BoltFailureMode::shear_out:
    return "shear-out";
  case BoltFailureMode::cleavage:
    return "cleavage";
  }
  return "?";
}

namespace {

// The part of a strip's ball positions (along x: its columns, or along y: its rows) beside which a
// broken bond of `counts` lies, each bond marking the positions within R of its midpoint (its
// balls' own: one where it runs across the strip, two where it runs along it).
double strip_fraction(const LapJointLattice& j,
                      int plate,
                      bool along_x,
                      const std::function<bool(double, double)>& in_strip,
                      const Bonds& bonds,
                      const std::vector<BrokenBondRecord>& broken,
                      const std::function<bool(std::size_t)>& counts) {
  const double R = j.radius;
  std::vector<double> at;
  const auto& x0 = j.particles.x0;
  for (std::size_t q = 0; q < j.particles.size(); ++q)
    if (j.plate[q] == plate && in_strip(x0[3 * q], x0[3 * q + 1]))
      at.push_back(x0[3 * q + (along_x ? 0 : 1)]);
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end(),
                       [&](double u, double v) { return std::abs(u - v) < 0.5 * R; }),
           at.end());
  if (at.empty())
    return 0.0;
  std::vector<char> hit(at.size(), 0);
  for (const auto& r : broken) {
    if (j.plate[bonds.i[r.bond]] != plate || !counts(r.bond) || !in_strip(r.x, r.y))
      continue;
    const double u = along_x ? r.x : r.y;
    // the positions its balls stand at: its midpoint's, or the two either side of it
    for (auto it = std::lower_bound(at.begin(), at.end(), u - R * (1.0 + 1e-9));
         it != at.end() && *it <= u + R * (1.0 + 1e-9); ++it)
      hit[std::size_t(it - at.begin())] = 1;
  }
  return double(std::count(hit.begin(), hit.end(), 1)) / double(at.size());
}

} // namespace

std::size_t nearest_bolt(const LapJointLattice& j, double x, double y) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < j.bolt_axes.size(); ++k)
    if (std::hypot(j.bolt_axes[k].x - x, j.bolt_axes[k].y - y) <
        std::hypot(j.bolt_axes[best].x - x, j.bolt_axes[best].y - y))
      best = k;
  return best;
}

BoltFailure bolt_failure(const LapJointLattice& j,
                         double D,
                         int plate,
                         std::size_t bolt,
                         const Bonds& bonds,
                         const std::vector<BrokenBondRecord>& broken,
                         double through) {
  const Vec3 c = j.bolt_axes.at(bolt);
  const double a = 0.5 * D, h = 2.0 * j.radius, s = plate == 0 ? 1.0 : -1.0;
  // Where the paths end: along the load, the plate's end in the lap or the next hole's edge in
  // this row; across it, the plate's edges or the next row's hole.
  const double plate_end = plate == 0 ? j.plate_length : j.upper_shift;
  double ahead = s * (plate_end - c.x);
  double left = c.y - a, right = j.width - c.y - a; // from the hole's edge
  for (const auto& o : j.bolt_axes) {
    const double dx = s * (o.x - c.x), dy = o.y - c.y;
    if (std::abs(dy) < 1e-9 * D && dx > 1e-9 * D)
      ahead = std::min(ahead, dx - a);
    if (std::abs(o.x - c.x) < 1e-9 * D && dy > 1e-9 * D)
      right = std::min(right, dy - 2.0 * a);
    if (std::abs(o.x - c.x) < 1e-9 * D && dy < -1e-9 * D)
      left = std::min(left, -dy - 2.0 * a);
  }
  const auto forward = [&](double x) { return s * (x - c.x); };
  const auto in_plane = [&](std::size_t b) {
    const auto k = bonds.bond_class(b);
    return !bonds.is_interlaminar(b) &&
           (k == BondClass::xx || k == BondClass::yy || k == BondClass::xy);
  };
  const auto yy = [&](std::size_t b) { return bonds.bond_class(b) == BondClass::yy; };

  BoltFailure f;
  f.cleavage = strip_fraction(
      j, plate, true,
      [&](double x, double y) {
        return std::abs(y - c.y) < a && forward(x) > a && forward(x) < ahead;
      },
      bonds, broken, yy);
  double shear = 1.0;
  for (const double side : {-1.0, 1.0})
    shear = std::min(shear, strip_fraction(
                                j, plate, true,
                                [&](double x, double y) {
                                  return std::abs(y - (c.y + side * a)) < h && forward(x) > 0.0 &&
                                         forward(x) < ahead;
                                },
                                bonds, broken, in_plane));
  f.shear_out = shear;
  double net = 1.0;
  for (const double side : {-1.0, 1.0})
    net = std::min(net, strip_fraction(
                            j, plate, false,
                            [&](double x, double y) {
                              const double out = side * (y - c.y) - a; // beyond the hole's edge
                              return std::abs(x - c.x) < a && out > 0.0 &&
                                     out < (side > 0.0 ? right : left);
                            },
                            bonds, broken, in_plane));
  f.net_tension = net;
  for (const auto& r : broken)
    if (j.plate[bonds.i[r.bond]] == plate && in_plane(r.bond) && std::abs(r.y - c.y) < a &&
        forward(r.x) >= 0.0 && forward(r.x) <= 3.0 * a)
      ++f.bearing_broken;

  const double top = std::max({f.cleavage, f.shear_out, f.net_tension});
  if (top >= through)
    f.mode = f.cleavage == top    ? BoltFailureMode::cleavage
             : f.shear_out == top ? BoltFailureMode::shear_out
                                  : BoltFailureMode::net_tension;
  else if (f.bearing_broken > 0)
    f.mode = BoltFailureMode::bearing;
  return f;
}

} // namespace fdem::dem
