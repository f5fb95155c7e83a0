// The bonds held at rest inside a clamped grip (SimulationSettings::skip_held_bonds): skipping them
// moves every ball exactly as updating them does, breaks the same bonds, and changes a grip's
// reaction by round-off only; a group that turns or leaves a dof free holds nothing.
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

using namespace fdem;
using namespace fdem::dem;

namespace {

constexpr double R = 0.64e-3, spacing = 2.0 * R;
constexpr double bar_length = 40 * spacing, grip_length = 6 * spacing;

struct Bar {
  PlateLattice lattice;
  std::vector<BondType> types;
  double time_step = 0.0;
};

// A paper-lattice bar of brittle bonds (as in test_bond_block.cc), 3 ball layers.
const Bar& bar() {
  static const Bar b = [] {
    Bar r;
    LatticeSpec spec;
    spec.kind = LatticeKind::paper;
    spec.layers = 3;
    spec.laminae = 1;
    r.lattice = build_plate_lattice({bar_length, 8 * spacing, 3 * spacing, 0.0}, spec, 1800.0);
    const ContactStiffness k =
        calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
    BondStrengths s;
    for (auto& c : s.by_class)
      c = {60e6, 80e6, 0.5};
    s.interlaminar = {60e6, 80e6, 0.5};
    r.types = make_bond_types(k, s);
    r.time_step =
        0.8 *
        compute_stable_time_step(r.lattice.particles, r.lattice.bonds, r.types, 0, 0).critical;
    return r;
  }();
  return b;
}

// The bar's grips: one end held, the other pulled along x, each a boundary group with `dofs` and
// `spin`.
BondedParticleSimulation
make_bar(bool skip_held, int threads, std::uint8_t dofs = prescribe_all, Vec3 spin = {}) {
  const Bar& b = bar();
  SimulationSettings settings;
  settings.time_step = b.time_step;
  settings.local_damping = 0.7;
  settings.threads = threads;
  settings.skip_held_bonds = skip_held;
  BondedParticleSimulation sim(b.lattice.particles, b.lattice.bonds, b.types, settings);
  BoundaryGroup held{{}, dofs, {}, spin};
  BoundaryGroup pulled{{}, dofs, {2.0, 0.0, 0.0}, spin};
  const auto& x = b.lattice.particles.x;
  for (std::size_t q = 0; q < b.lattice.particles.size(); ++q) {
    if (x[3 * q] < grip_length)
      held.particles.push_back(static_cast<std::uint32_t>(q));
    else if (x[3 * q] > bar_length - grip_length)
      pulled.particles.push_back(static_cast<std::uint32_t>(q));
  }
  sim.add_boundary_group(held);
  sim.add_boundary_group(pulled);
  return sim;
}

// Bonds with both balls in one grip.
std::size_t bonds_inside_grips(const BondedParticleSimulation& sim) {
  const auto& x = sim.particles().x0;
  const auto grip = [&](std::uint32_t q) {
    return x[3 * q] < grip_length ? 0 : (x[3 * q] > bar_length - grip_length ? 1 : -1);
  };
  std::size_t n = 0;
  const auto& bonds = sim.bonds();
  for (std::size_t k = 0; k < bonds.size(); ++k)
    n += grip(bonds.i[k]) >= 0 && grip(bonds.i[k]) == grip(bonds.j[k]);
  return n;
}

struct PulledRun {
  std::vector<double> x, v, w;
  std::vector<std::pair<std::size_t, std::uint64_t>> breaks;
  std::vector<Vec3> reactions; // the two grips' every 50 steps
  std::uint64_t bond_updates = 0;
  std::size_t held = 0;
};

PulledRun pull(bool skip_held, int threads, int steps) {
  BondedParticleSimulation sim = make_bar(skip_held, threads);
  PulledRun r;
  for (int n = 0; n < steps; ++n) {
    sim.step();
    for (const BondBreak& b : sim.new_breaks())
      r.breaks.emplace_back(b.bond, b.step);
    if (n % 50 == 0) {
      r.reactions.push_back(sim.internal_force_on(0));
      r.reactions.push_back(sim.internal_force_on(1));
    }
  }
  r.x = sim.particles().x;
  r.v = sim.particles().v;
  r.w = sim.particles().w;
  r.bond_updates = sim.bond_updates();
  r.held = sim.held_bond_count();
  return r;
}

std::size_t bits_differing(const std::vector<double>& a, const std::vector<double>& b) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    n += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return n;
}

} // namespace

// Pulled to failure under local damping (which turns any last-bit difference in a free ball's
// force into a different run), on 1 and 2 threads: the same motion to the last bit, the same
// breaks, the grips' reactions equal to round-off, and the held bonds' updates saved exactly.
TEST(HeldBonds, SkippingTheClampedGripsBondsMovesEveryBallTheSame) {
  constexpr int steps = 6000;
  for (int threads : {1, 2}) {
    const PulledRun skip = pull(true, threads, steps);
    const PulledRun all = pull(false, threads, steps);
    ASSERT_GT(all.breaks.size(), 20u) << "the bar must break for the test to cover breakage";
    const std::size_t inside = bonds_inside_grips(make_bar(true, threads));
    std::printf("%d thread(s): %zu of the %zu bonds inside the grips held, %zu bonds broken\n",
                threads, skip.held, inside, skip.breaks.size());
    EXPECT_EQ(all.held, 0u);
    EXPECT_GT(skip.held, inside / 2) << "the grips' bonds come in runs of the bond loop's unit";
    EXPECT_LE(skip.held, inside);
    // held from the first step on (the balls start at rest)
    EXPECT_EQ(all.bond_updates - skip.bond_updates, skip.held * steps);
    EXPECT_EQ(skip.breaks, all.breaks);
    EXPECT_EQ(bits_differing(skip.x, all.x), 0u);
    EXPECT_EQ(bits_differing(skip.v, all.v), 0u);
    EXPECT_EQ(bits_differing(skip.w, all.w), 0u);
    double largest = 0.0, off = 0.0;
    for (std::size_t k = 0; k < all.reactions.size(); ++k) {
      largest = std::max(largest, all.reactions[k].norm());
      off = std::max(off, (skip.reactions[k] - all.reactions[k]).norm());
    }
    ASSERT_GT(largest, 0.0);
    EXPECT_LE(off, 1e-11 * largest) << "the grips' reactions differ by more than round-off";
  }
}

// A grip that turns, or leaves a dof free, deforms its bonds: by definition it holds none.
TEST(HeldBonds, AGroupThatTurnsOrLeavesADofFreeHoldsNothing) {
  BondedParticleSimulation turning = make_bar(true, 1, prescribe_all, {0.3, 0.5, 1.0});
  BondedParticleSimulation sliding = make_bar(true, 1, prescribe_translation);
  for (int n = 0; n < 5; ++n) {
    turning.step();
    sliding.step();
  }
  EXPECT_EQ(turning.held_bond_count(), 0u);
  EXPECT_EQ(sliding.held_bond_count(), 0u);
  EXPECT_EQ(sliding.bond_updates(), 5 * static_cast<std::uint64_t>(sliding.bonds().size()));
}

// The grips changed between steps (one freed to turn, clamped again; the other set turning and
// stopped): with and without skipping, the same motion to the last bit. The held bonds follow:
// fewer while a grip is free or turns, none of those it deformed afterwards.
TEST(HeldBonds, GripsChangedBetweenStepsMoveTheBallsAsWithoutSkipping) {
  std::vector<double> x[2], v[2], w[2];
  std::vector<std::size_t> held;
  for (int skip = 0; skip < 2; ++skip) {
    BondedParticleSimulation sim = make_bar(skip == 1, 1);
    for (int n = 0; n < 500; ++n) {
      if (n == 100)
        sim.boundary_group(1).dofs = prescribe_translation;
      if (n == 200)
        sim.boundary_group(1).dofs = prescribe_all;
      if (n == 300)
        sim.boundary_group(0).angular_velocity = {0.3, 0.5, 1.0};
      if (n == 400)
        sim.boundary_group(0).angular_velocity = {};
      sim.step();
      if (skip == 1 && n % 100 == 99)
        held.push_back(sim.held_bond_count());
    }
    x[skip] = sim.particles().x;
    v[skip] = sim.particles().v;
    w[skip] = sim.particles().w;
  }
  EXPECT_EQ(bits_differing(x[0], x[1]), 0u);
  EXPECT_EQ(bits_differing(v[0], v[1]), 0u);
  EXPECT_EQ(bits_differing(w[0], w[1]), 0u);
  ASSERT_EQ(held.size(), 5u);
  std::printf("held bonds: clamped %zu, one grip free %zu, clamped again %zu, the other turning "
              "%zu, stopped %zu\n",
              held[0], held[1], held[2], held[3], held[4]);
  EXPECT_GT(held[0], 0u);
  EXPECT_LT(held[1], held[0]) << "a freed grip must give its bonds back";
  EXPECT_GT(held[1], 0u) << "the other grip stays clamped";
  EXPECT_LT(held[2], held[0]) << "the bonds the free grip turned are not at rest";
  EXPECT_LT(held[3], held[2]) << "a turning grip must give its bonds back";
  EXPECT_LE(held[4], held[3]) << "the bonds the turning grip deformed are not at rest";
}
