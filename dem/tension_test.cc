#include "dem/tension_test.h"

#include "common/errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace fdem::dem {

const char* name(GripMode m) {
  return m == GripMode::clamped ? "clamped" : "axial";
}

std::uint8_t grip_dofs(GripMode mode) {
  return mode == GripMode::clamped ? std::uint8_t(prescribe_all) : std::uint8_t(prescribe_vx);
}

std::size_t nearest_ball_in_plan(const Particles& p,
                                 double x,
                                 double y,
                                 const std::function<bool(std::size_t)>& accept) {
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::max();
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (!accept(q))
      continue;
    const double d2 = std::pow(p.x0[3 * q] - x, 2) + std::pow(p.x0[3 * q + 1] - y, 2);
    if (d2 < best) {
      best = d2;
      nearest = q;
    }
  }
  return nearest;
}

std::array<std::vector<std::uint32_t>, 2>
end_grips(const Particles& p, double lo, double hi, double grip_length) {
  std::array<std::vector<std::uint32_t>, 2> g;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double x = p.x0[3 * q];
    if (x < lo + grip_length)
      g[0].push_back(static_cast<std::uint32_t>(q));
    else if (x > hi - grip_length)
      g[1].push_back(static_cast<std::uint32_t>(q));
  }
  if (g[0].empty() || g[1].empty()) {
    std::ostringstream msg;
    msg << "{test.grip_length} = " << grip_length << " m leaves a grip without balls";
    throw InputError(msg.str());
  }
  return g;
}

ParticleGrippedSpecimen::ParticleGrippedSpecimen(BondedParticleSimulation& sim,
                                                 const TensionSpecimen& specimen,
                                                 double ball_mass)
    : sim_(sim)
    , specimen_(specimen) {
  fixed_group_ = sim_.add_boundary_group({specimen_.fixed_grip, specimen_.grip_dofs, {}, {}});
  moving_group_ = sim_.add_boundary_group({specimen_.moving_grip, specimen_.grip_dofs, {}, {}});
  // Wave transit along the specimen with the stiffest bond (an upper bound on the wave speed).
  double cmax = 0.0;
  for (const auto& t : sim_.bond_types())
    cmax = std::max(cmax, t.kn_area);
  const auto& p = sim_.particles();
  const double m = ball_mass > 0.0 ? ball_mass : (p.mass.empty() ? 1.0 : p.mass[0]);
  transit_ = specimen_.length / (specimen_.spacing * std::sqrt(cmax / m));
}

void ParticleGrippedSpecimen::step(double v) {
  sim_.boundary_group(moving_group_).velocity = {v, 0.0, 0.0};
  sim_.step();
  damage_.clear();
  const auto& p = sim_.particles();
  for (const auto& br : sim_.new_breaks()) {
    const auto i = sim_.bonds().i[br.bond], j = sim_.bonds().j[br.bond];
    damage_.push_back({br.bond, br.step, static_cast<std::uint8_t>(br.mode),
                       0.5 * (p.x0[3 * i] + p.x0[3 * j]), 0.5 * (p.x0[3 * i + 1] + p.x0[3 * j + 1]),
                       0.5 * (p.x0[3 * i + 2] + p.x0[3 * j + 2])});
  }
}

double ParticleGrippedSpecimen::gauge_displacement() const {
  const auto& p = sim_.particles();
  const auto a = specimen_.gauge[0], b = specimen_.gauge[1];
  return (p.x[3 * b] - p.x0[3 * b]) - (p.x[3 * a] - p.x0[3 * a]);
}

TensionTest::TensionTest(BondedParticleSimulation& sim,
                         const TensionSpecimen& specimen,
                         const TensionTestSettings& settings)
    : sim_(sim)
    , model_(sim, specimen)
    , loading_(model_, settings) {}

TensionTestResult TensionTest::run() {
  return loading().run();
}

TensionLoading& TensionTest::loading() {
  loading_.on_progress = on_progress;
  loading_.progress_every = progress_every;
  loading_.snapshot_count = snapshot_count;
  if (on_snapshot)
    loading_.on_snapshot = [this] { on_snapshot(sim_); };
  loading_.on_new_peak = on_new_peak;
  loading_.on_record = on_record;
  return loading_;
}

} // namespace fdem::dem
