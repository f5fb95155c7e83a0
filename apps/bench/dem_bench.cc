// Timings of the particle engine on the full-resolution plate_longitudinal lattice: a 200 x 40 x
// 6.4 mm EXTREN 500 plate, 5 ball layers (R = 0.64 mm), the paper lattice, gripped over 50 mm at
// each end (one grip held, the other pulled at 0.5 m/s), local damping 0.7, 0.8 x the critical
// step.
//
//   plate_step/T        one BondedParticleSimulation::step() per iteration on T threads;
//                       counters: bond_updates_per_second, particles, bonds, bytes_per_particle
//   stable_time_step    one compute_stable_time_step() per iteration (the Gershgorin bound)
//   lanczos_time_step   one Lanczos estimate of lambda_max per iteration (the operator built
//                       once); counter: iterations
//
// On a shared machine run it as
//   dem_bench --benchmark_filter=plate_step --benchmark_repetitions=5
//             --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// and read the "max" rows (the least disturbed run of each thread count).
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"
#include "dem/spectral_time_step.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h" // EXTREN 500, as in apps/scenes/materials/extren500.prm

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace {

using namespace fdem;
using namespace fdem::dem;

constexpr double density = 1800.0; // kg/m^3

struct Plate {
  PlateLattice lattice;
  std::vector<BondType> types;
};

Plate make_plate() {
  Plate plate;
  const PlateGeometry geometry{0.200, 0.040, 0.0064, 0.0};
  LatticeSpec spec;
  spec.kind = LatticeKind::paper;
  spec.layers = 5;
  plate.lattice = build_plate_lattice(geometry, spec, density);
  const auto stiffness = calibrate_contact_stiffness(
      test_materials::extren500(), {LatticeKind::paper, plate.lattice.radius, 1.0});
  // Tensile strength by class; cohesion 1e10 Pa (shear never governs) except between laminae.
  BondStrengths s;
  const auto set = [&](BondClass c, double tensile) {
    s.by_class[static_cast<int>(c)] = {tensile, 1e10, 0.0};
  };
  set(BondClass::xx, 330e6);
  set(BondClass::yy, 55e6);
  set(BondClass::zz, 60e6);
  set(BondClass::xy, 50e6);
  set(BondClass::xz, 55e6); // absent from the paper lattice
  set(BondClass::yz, 55e6); // absent from the paper lattice
  s.interlaminar = {60e6, 100e6, 0.0};
  plate.types = make_bond_types(stiffness, s);
  return plate;
}

const Plate& plate() {
  static const Plate p = make_plate();
  return p;
}

// Memory per particle from the engine's arrays: every vector of Particles and Bonds (the bond
// arrays spread over the particles), the engine's bond CSR (2 entries per bond plus N + 1
// offsets) and its per-particle boundary arrays.
double bytes_per_particle(const BondedParticleSimulation& sim) {
  const Particles& p = sim.particles();
  const Bonds& b = sim.bonds();
  const auto bytes = [](const auto& v) {
    return static_cast<double>(v.size() * sizeof(typename std::decay_t<decltype(v)>::value_type));
  };
  const double particles = bytes(p.x) + bytes(p.x0) + bytes(p.v) + bytes(p.w) + bytes(p.f) +
                           bytes(p.t) + bytes(p.radius) + bytes(p.mass) + bytes(p.inertia) +
                           bytes(p.lamina);
  const double bonds = bytes(b.i) + bytes(b.j) + bytes(b.type) + bytes(b.cls) +
                       bytes(b.interlaminar) + bytes(b.state) + bytes(b.length0) + bytes(b.fs) +
                       bytes(b.mt) + bytes(b.mb) + bytes(b.break_step);
  const double N = static_cast<double>(p.size()), M = static_cast<double>(b.size());
  const double csr = 2.0 * sizeof(std::uint32_t) * M + sizeof(std::uint32_t) * (N + 1.0);
  const double boundary = (sizeof(std::uint8_t) + sizeof(std::int32_t)) * N; // mask, group
  const double energy = sim.settings().track_energy ? bytes(p.v) + bytes(p.w) : 0.0;
  return (particles + bonds + csr + boundary + energy) / N;
}

void plate_step(benchmark::State& state) {
  const Plate& pl = plate();
  SimulationSettings settings;
  settings.time_step =
      0.8 *
      compute_stable_time_step(pl.lattice.particles, pl.lattice.bonds, pl.types, 0, 0).critical;
  settings.local_damping = 0.7;
  settings.threads = static_cast<int>(state.range(0));
  BondedParticleSimulation sim(pl.lattice.particles, pl.lattice.bonds, pl.types, settings);
  BoundaryGroup held{{}, prescribe_all, {}, {}};
  BoundaryGroup pulled{{}, prescribe_all, {0.5, 0.0, 0.0}, {}};
  const auto& x = pl.lattice.particles.x;
  for (std::size_t q = 0; q < pl.lattice.particles.size(); ++q) {
    if (x[3 * q] < 0.050)
      held.particles.push_back(static_cast<std::uint32_t>(q));
    else if (x[3 * q] > 0.150)
      pulled.particles.push_back(static_cast<std::uint32_t>(q));
  }
  sim.add_boundary_group(held);
  sim.add_boundary_group(pulled);

  for (auto _ : state)
    sim.step();

  const double M = static_cast<double>(sim.bonds().size());
  state.counters["bond_updates_per_second"] =
      benchmark::Counter(M * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["particles"] = static_cast<double>(sim.particles().size());
  state.counters["bonds"] = M;
  state.counters["bytes_per_particle"] = bytes_per_particle(sim);
  state.counters["broken_bonds"] = static_cast<double>(sim.broken_bond_count());
  state.counters["bond_colours"] = static_cast<double>(sim.bond_colour_count());
}
// With --benchmark_repetitions=N the runs also report "min" and "max" over the repetitions: on a
// shared machine the best run (min time, max bond_updates_per_second) is the one least disturbed.
double min_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}
double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}
BENCHMARK(plate_step)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", min_of)
    ->ComputeStatistics("max", max_of);

void stable_time_step(benchmark::State& state) {
  const Plate& pl = plate();
  for (auto _ : state) {
    const StableTimeStep s =
        compute_stable_time_step(pl.lattice.particles, pl.lattice.bonds, pl.types, 0, 0);
    benchmark::DoNotOptimize(s.critical);
  }
  state.counters["bonds_per_second"] =
      benchmark::Counter(static_cast<double>(pl.lattice.bonds.size() * state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["bonds"] = static_cast<double>(pl.lattice.bonds.size());
}
BENCHMARK(stable_time_step)->UseRealTime()->Unit(benchmark::kMillisecond);

void lanczos_time_step(benchmark::State& state) {
  const Plate& pl = plate();
  MassScaledStiffness A(pl.lattice.particles);
  A.add_bonds(pl.lattice.particles, pl.lattice.bonds, pl.types, 0, 0);
  EigenvalueEstimate e;
  for (auto _ : state) {
    e = largest_eigenvalue(A);
    benchmark::DoNotOptimize(e.ritz);
  }
  state.counters["iterations"] = e.iterations;
  state.counters["bonds"] = static_cast<double>(pl.lattice.bonds.size());
}
BENCHMARK(lanczos_time_step)->UseRealTime()->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
