// The bonds' reference lengths kept per bond type where a regular lattice gives each type one
// length (BondedParticleSimulation::bond_length0): every bond's length is its own to the last bit,
// and a lattice whose bonds of one type differ keeps them bond by bond.
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

using namespace fdem;
using namespace fdem::dem;

namespace {

constexpr double R = 0.64e-3, spacing = 2.0 * R;

PlateLattice plate_with_hole() {
  LatticeSpec spec;
  spec.kind = LatticeKind::paper;
  spec.layers = 3;
  spec.laminae = 1;
  return build_plate_lattice({30 * spacing, 12 * spacing, 3 * spacing, 4 * spacing}, spec, 1800.0);
}

std::vector<BondType> types() {
  const ContactStiffness k =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  return make_bond_types(k, BondStrengths{});
}

// Each bond's reference length in the simulation (by its balls) against the lattice's, bit for
// bit; returns how many differ.
std::size_t lengths_differing(const BondedParticleSimulation& sim, const Bonds& lattice) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> by_pair;
  for (std::size_t k = 0; k < lattice.size(); ++k)
    by_pair[{lattice.i[k], lattice.j[k]}] = lattice.length0[k];
  std::size_t n = 0;
  const Bonds& b = sim.bonds();
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double L0 = sim.bond_length0(k), expected = by_pair.at({b.i[k], b.j[k]});
    n += std::memcmp(&L0, &expected, sizeof L0) != 0;
  }
  return n;
}

} // namespace

TEST(BondLengths, ARegularLatticeKeepsOneLengthPerType) {
  const PlateLattice lat = plate_with_hole();
  SimulationSettings settings;
  settings.time_step = 1e-8;
  const BondedParticleSimulation sim(lat.particles, lat.bonds, types(), settings);
  ASSERT_EQ(sim.bonds().size(), lat.bonds.size());
  EXPECT_TRUE(sim.bonds().length0.empty()) << "the paper lattice's bond lengths are per type";
  EXPECT_EQ(lengths_differing(sim, lat.bonds), 0u);
  // and each is its balls' distance at rest, to round-off
  const auto& x = sim.particles().x0;
  const Bonds& b = sim.bonds();
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double d = std::sqrt(std::pow(x[3 * b.j[k]] - x[3 * b.i[k]], 2) +
                               std::pow(x[3 * b.j[k] + 1] - x[3 * b.i[k] + 1], 2) +
                               std::pow(x[3 * b.j[k] + 2] - x[3 * b.i[k] + 2], 2));
    ASSERT_NEAR(sim.bond_length0(k), d, 1e-12 * d) << "bond " << k;
  }
}

TEST(BondLengths, ABondOfAnotherLengthKeepsThemBondByBond) {
  PlateLattice lat = plate_with_hole();
  const std::size_t odd = lat.bonds.size() / 3;
  lat.bonds.length0[odd] = std::nextafter(lat.bonds.length0[odd], 1.0); // one bit longer
  SimulationSettings settings;
  settings.time_step = 1e-8;
  const BondedParticleSimulation sim(lat.particles, lat.bonds, types(), settings);
  EXPECT_EQ(sim.bonds().length0.size(), lat.bonds.size());
  EXPECT_EQ(lengths_differing(sim, lat.bonds), 0u);
}
