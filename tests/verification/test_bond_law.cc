// A bond law plugged into the engine (SimulationSettings::bond_law, dem/bond_law.h): a law of
// its own is obeyed (a normal spring that snaps at a set stretch breaks there), and the parallel
// bond plugged in through the interface moves a block as the inlined one does.
#include "dem/bond_law.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace fdem;
using namespace fdem::dem;

namespace {

/// A normal spring kn A (L - L0) that breaks once its stretch reaches `critical`: no shear, no
/// moments.
class SnappingSpring : public BondLaw {
public:
  explicit SnappingSpring(double critical)
      : critical_(critical) {}
  BondUpdate update(const BondType& t,
                    double length0,
                    const PairState& pair,
                    double /*dt*/,
                    Vec3& /*fs*/,
                    double& /*mt*/,
                    Vec3& /*mb*/,
                    double& damage) const override {
    const Vec3 d = pair.xj - pair.xi;
    const double L = d.norm();
    BondUpdate u;
    if (L - length0 >= critical_) {
      damage = 1.0;
      u.state = BondState::broken_tension;
      return u;
    }
    u.normal_force = u.spring_normal_force = t.kn_area * (L - length0);
    u.force_i = d * (u.normal_force / L);
    return u;
  }

private:
  double critical_;
};

} // namespace

TEST(BondLaw, APluggedInLawIsObeyed_ASnappingSpringBreaksAtItsStretch) {
  constexpr double R = 0.5e-3, kn = 1.5e13, ks = 1.0e12, v = 0.1, critical = 2e-6;
  Particles p;
  const double m = 1800.0 * 8 * R * R * R;
  p.add(0.0, 0.0, 0.0, R, m, 0.4 * m * R * R, 0);
  p.add(2 * R, 0.0, 0.0, R, m, 0.4 * m * R * R, 0);
  Bonds b;
  b.add(0, 1, 0, BondClass::xx, false, 2 * R);
  const BondType t = BondType::make(kn, ks, R, {1e15, 1e15, 0.0});
  SimulationSettings s;
  s.time_step = 0.5 * compute_stable_time_step(p, b, {t}, 0.0, 0.0).critical;
  s.local_damping = 0.0;
  s.bond_law = std::make_shared<SnappingSpring>(critical);
  BondedParticleSimulation sim(p, b, {t}, s);
  sim.add_boundary_group({{0}, prescribe_all, {}, {}});
  sim.add_boundary_group({{1}, prescribe_all, {v, 0.0, 0.0}, {}});
  double last_force = 0.0;
  while (sim.broken_bond_count() == 0 && sim.steps_done() < 100000) {
    sim.step();
    if (sim.broken_bond_count() == 0)
      last_force = sim.bond_force_on_i(0).x;
  }
  ASSERT_EQ(sim.broken_bond_count(), 1u);
  // The stretch at the break: the first step's end position past `critical`, within one step's
  // motion; the force before it is the spring's at that stretch.
  const double stretch = sim.particles().x[3] - 2 * R - v * s.time_step; // at the breaking update
  EXPECT_GE(stretch, critical * (1 - 1e-9));
  EXPECT_LT(stretch, critical + v * s.time_step);
  EXPECT_NEAR(last_force, t.kn_area * critical, t.kn_area * v * s.time_step * 1.0001);
  EXPECT_EQ(sim.bonds().fs[0], 0.0); // the law kept no shear
}

TEST(BondLaw, TheParallelBondPluggedInMovesABlockAsTheInlinedOne) {
  const PlateGeometry g{0.010, 0.004, 0.002, 0.0};
  LatticeSpec spec;
  spec.layers = 3;
  const PlateLattice lattice = build_plate_lattice(g, spec, 1800.0);
  const auto k = calibrate_contact_stiffness(test_materials::extren500(),
                                             {LatticeKind::paper, lattice.radius, 1.0});
  BondStrengths strengths; // unbreakable: the elastic motion is compared
  for (auto& c : strengths.by_class)
    c = {1e15, 1e15, 0.0};
  strengths.interlaminar = {1e15, 1e15, 0.0};
  const auto types = make_bond_types(k, strengths);
  SimulationSettings s;
  s.time_step =
      0.8 * compute_stable_time_step(lattice.particles, lattice.bonds, types, 0.0, 0.0).critical;
  s.local_damping = 0.0;
  const auto pulled = [&](bool plugged) {
    SimulationSettings sp = s;
    if (plugged)
      sp.bond_law = std::make_shared<PluggedParallelBond>(s.beta);
    BondedParticleSimulation sim(lattice.particles, lattice.bonds, types, sp);
    BoundaryGroup held{{}, prescribe_all, {}, {}};
    BoundaryGroup pull{{}, prescribe_all, {0.5, 0.1, 0.0}, {0.0, 0.0, 3.0}}; // pull and twist
    for (std::size_t q = 0; q < lattice.particles.size(); ++q) {
      const double x = lattice.particles.x[3 * q];
      if (x < 0.001)
        held.particles.push_back(static_cast<std::uint32_t>(q));
      else if (x > 0.009)
        pull.particles.push_back(static_cast<std::uint32_t>(q));
    }
    sim.add_boundary_group(held);
    sim.add_boundary_group(pull);
    for (int step = 0; step < 300; ++step)
      sim.step();
    return sim.particles().x;
  };
  const std::vector<double> inlined = pulled(false), plugged = pulled(true);
  ASSERT_EQ(inlined.size(), plugged.size());
  double largest_move = 0.0, largest_difference = 0.0;
  for (std::size_t c = 0; c < inlined.size(); ++c) {
    largest_move = std::max(largest_move, std::abs(inlined[c] - lattice.particles.x[c]));
    largest_difference = std::max(largest_difference, std::abs(inlined[c] - plugged[c]));
  }
  ASSERT_GT(largest_move, 0.0);
  // The same arithmetic; the inlined loop may be compiled with fused multiply-adds, the plugged
  // law without: round-off only.
  EXPECT_LE(largest_difference, 1e-9 * largest_move);
}
