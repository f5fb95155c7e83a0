#include "dem/plate_tension_test.h"

#include "common/errors.h"

#include <sstream>

namespace fdem::dem {

TensionSpecimen plate_specimen(const PlateLattice& lattice,
                               const PlateGeometry& geometry,
                               const TensionTestSettings& settings) {
  const auto& p = lattice.particles;
  const auto& grid = lattice.grid_index;
  TensionSpecimen s;
  if (settings.grip_length > 0.0) {
    auto g = end_grips(p, 0.0, geometry.length, settings.grip_length);
    s.fixed_grip = std::move(g[0]);
    s.moving_grip = std::move(g[1]);
  } else { // the end layers of balls
    const int nx = lattice.cells[0];
    for (std::size_t q = 0; q < p.size(); ++q) {
      if (grid[q][0] == 0)
        s.fixed_grip.push_back(static_cast<std::uint32_t>(q));
      else if (grid[q][0] == nx - 1)
        s.moving_grip.push_back(static_cast<std::uint32_t>(q));
    }
  }
  s.grip_dofs = grip_dofs(settings.grip_mode);
  s.length = geometry.length;
  s.free_length = geometry.length - 2.0 * settings.grip_length;
  s.spacing = 2.0 * lattice.radius;
  if (settings.gauge_length >= s.free_length) {
    std::ostringstream msg;
    msg << "{test.gauge_length} = " << settings.gauge_length
        << " m does not fit between the grips (free length " << s.free_length << " m)";
    throw InputError(msg.str());
  }
  // Gauge target points: top-surface balls nearest to (L/2 -+ g/2, W/2).
  const int top = lattice.cells[2] - 1;
  for (int side = 0; side < 2; ++side)
    s.gauge[side] = nearest_ball_in_plan(
        p, 0.5 * geometry.length + (side == 0 ? -0.5 : 0.5) * settings.gauge_length,
        0.5 * geometry.width, [&](std::size_t q) { return grid[q][2] == top; });
  return s;
}

} // namespace fdem::dem
