// Timings of the particle engine on the full-resolution plate_longitudinal lattice: a 200 x 40 x
// 6.4 mm EXTREN 500 plate, 5 ball layers (R = 0.64 mm), the paper lattice, gripped over 50 mm at
// each end (one grip held, the other pulled at 0.5 m/s), local damping 0.7, 0.8 x the critical
// step.
//
//   plate_step/T        one BondedParticleSimulation::step() per iteration on T threads;
//                       counters: bond_updates_per_second, particles, bonds, bytes_per_particle
//   plate_step_scalar/T the same bond by bond (SimulationSettings::vector_bonds = false: the
//                       scalar parallel bond, the reference of the vector path), the vector
//                       path's gain
//   plate_step_plugged_law/T   the same with the parallel bond plugged in as a BondLaw
//                       (SimulationSettings::bond_law: a virtual call per bond update), the cost
//                       of a research bond law against the inlined one
//   plate_step_held/T   the engine as the scenes run it: the grips' bonds held at rest
//                       (SimulationSettings::skip_held_bonds, off in the rows above so that they
//                       time every bond as the reference kernel does); counters as plate_step's,
//                       bond_updates_per_second counting the bonds visited, and held_bonds
//   reference_bond_kernel   the same step written the plain way
//   (apps/bench/reference_bond_kernel.h:
//                       an array of bond structs in the lattice's order, one serial loop, the
//                       textbook square roots), the baseline of plate_step/1; before timing it
//                       checks that it moves the balls as the engine does
//   stable_time_step    one compute_stable_time_step() per iteration (the Gershgorin bound)
//   lanczos_time_step   one Lanczos estimate of lambda_max per iteration (the operator built
//                       once); counter: iterations
//
// On a shared machine run it as
//   dem_bench --benchmark_filter=plate_step --benchmark_repetitions=5
//             --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// and read the "max" rows (the least disturbed run of each thread count).
#include "apps/bench/reference_bond_kernel.h"
#include "dem/bond_law.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"
#include "dem/spectral_time_step.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h" // EXTREN 500, as in apps/scenes/materials/extren500.prm

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace {

using namespace fdem;
using namespace fdem::dem;
using fdem::bench::ReferenceBondKernel;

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

// Memory per particle: every array the engine holds (BondedParticleSimulation::memory_bytes(),
// allocated), the bonds' spread over the balls.
double bytes_per_particle(const BondedParticleSimulation& sim) {
  return static_cast<double>(sim.memory_bytes()) / static_cast<double>(sim.particles().size());
}

double plate_time_step(const Plate& pl) {
  return 0.8 *
         compute_stable_time_step(pl.lattice.particles, pl.lattice.bonds, pl.types, 0, 0).critical;
}

// The grips: balls within 50 mm of an end, one end held, the other pulled at 0.5 m/s along x.
constexpr double grip_length = 0.050, pulled_from = 0.150, pull_speed = 0.5;

constexpr double local_damping = 0.7;

BondedParticleSimulation make_plate_simulation(const Plate& pl,
                                               int threads,
                                               bool plugged,
                                               double damping = local_damping,
                                               bool vector_bonds = true,
                                               bool skip_held = false) {
  SimulationSettings settings;
  if (plugged)
    settings.bond_law = std::make_shared<PluggedParallelBond>(settings.beta);
  settings.vector_bonds = vector_bonds;
  settings.skip_held_bonds = skip_held;
  settings.time_step = plate_time_step(pl);
  settings.local_damping = damping;
  settings.threads = threads;
  BondedParticleSimulation sim(pl.lattice.particles, pl.lattice.bonds, pl.types, settings);
  BoundaryGroup held{{}, prescribe_all, {}, {}};
  BoundaryGroup pulled{{}, prescribe_all, {pull_speed, 0.0, 0.0}, {}};
  const auto& x = pl.lattice.particles.x;
  for (std::size_t q = 0; q < pl.lattice.particles.size(); ++q) {
    if (x[3 * q] < grip_length)
      held.particles.push_back(static_cast<std::uint32_t>(q));
    else if (x[3 * q] > pulled_from)
      pulled.particles.push_back(static_cast<std::uint32_t>(q));
  }
  sim.add_boundary_group(held);
  sim.add_boundary_group(pulled);
  return sim;
}

void run_plate_steps(benchmark::State& state,
                     bool plugged,
                     bool vector_bonds = true,
                     bool skip_held = false) {
  const Plate& pl = plate();
  BondedParticleSimulation sim = make_plate_simulation(
      pl, static_cast<int>(state.range(0)), plugged, local_damping, vector_bonds, skip_held);

  sim.step(); // the held bonds found (SimulationSettings::skip_held_bonds)
  const std::uint64_t updates0 = sim.bond_updates();
  for (auto _ : state)
    sim.step();

  const double M = static_cast<double>(sim.bonds().size());
  // the bonds visited (intact and not held), as the reference kernel visits every bond
  state.counters["bond_updates_per_second"] = benchmark::Counter(
      static_cast<double>(sim.bond_updates() - updates0), benchmark::Counter::kIsRate);
  if (skip_held)
    state.counters["held_bonds"] = static_cast<double>(sim.held_bond_count());
  state.counters["particles"] = static_cast<double>(sim.particles().size());
  state.counters["bonds"] = M;
  state.counters["bytes_per_particle"] = bytes_per_particle(sim);
  state.counters["broken_bonds"] = static_cast<double>(sim.broken_bond_count());
  state.counters["bond_colours"] = static_cast<double>(sim.bond_colour_count());
}

void plate_step(benchmark::State& state) {
  run_plate_steps(state, false);
}
void plate_step_scalar(benchmark::State& state) {
  run_plate_steps(state, false, false);
}
void plate_step_plugged_law(benchmark::State& state) {
  run_plate_steps(state, true);
}
void plate_step_held(benchmark::State& state) {
  run_plate_steps(state, false, true, true);
}
// With --benchmark_repetitions=N the runs also report "min" and "max" over the repetitions: on a
// shared machine the best run (min time, max bond_updates_per_second) is the one least disturbed.
double min_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}
double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}
// Every plate_step variant: 1 and 2 threads, wall time, the min and max over repetitions.
void plate_step_runs(benchmark::internal::Benchmark* b) {
  b->Arg(1)
      ->Arg(2)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond)
      ->ComputeStatistics("min", min_of)
      ->ComputeStatistics("max", max_of);
}
BENCHMARK(plate_step)->Apply(plate_step_runs);
BENCHMARK(plate_step_scalar)->Apply(plate_step_runs);
BENCHMARK(plate_step_plugged_law)->Apply(plate_step_runs);
BENCHMARK(plate_step_held)->Apply(plate_step_runs);

ReferenceBondKernel make_reference_kernel(const Plate& pl, double damping = local_damping) {
  const auto& x = pl.lattice.particles.x;
  const std::size_t N = pl.lattice.particles.size();
  std::vector<bool> prescribed(N, false);
  std::vector<double> velocity(3 * N, 0.0);
  for (std::size_t q = 0; q < N; ++q) {
    prescribed[q] = x[3 * q] < grip_length || x[3 * q] > pulled_from;
    if (x[3 * q] > pulled_from)
      velocity[3 * q] = pull_speed;
  }
  return ReferenceBondKernel(pl.lattice.particles, pl.lattice.bonds, pl.types, plate_time_step(pl),
                             damping, 1.0, std::move(prescribed), std::move(velocity));
}

// The largest difference between the engine's and the reference kernel's ball positions after
// `steps` steps, over the largest displacement: round-off (the engine has FMA and a series for
// the rotation into the contact plane), so a kernel that computed another law would show.
// Undamped: local damping switches with the sign of a velocity, and a velocity that is zero in
// one kernel and 1e-24 in the other (the sums' round-off) is then damped by 1 -/+ alpha.
double reference_mismatch(const Plate& pl, int steps) {
  BondedParticleSimulation sim = make_plate_simulation(pl, 1, false, 0.0);
  ReferenceBondKernel ref = make_reference_kernel(pl, 0.0);
  for (int s = 0; s < steps; ++s) {
    sim.step();
    ref.step();
  }
  const auto& a = sim.particles().x;
  const auto& b = ref.particles().x;
  const auto& x0 = pl.lattice.particles.x;
  double diff = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff = std::max(diff, std::abs(a[k] - b[k]));
    moved = std::max(moved, std::abs(a[k] - x0[k]));
  }
  return diff / moved;
}

void reference_bond_kernel(benchmark::State& state) {
  const Plate& pl = plate();
  const double mismatch = reference_mismatch(pl, 400);
  if (!(mismatch < 1e-6)) {
    state.SkipWithError("the reference kernel does not move the balls as the engine does");
    return;
  }
  ReferenceBondKernel ref = make_reference_kernel(pl);
  for (auto _ : state)
    ref.step();
  const double M = static_cast<double>(ref.bond_count());
  state.counters["bond_updates_per_second"] =
      benchmark::Counter(M * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bonds"] = M;
  state.counters["mismatch_against_engine"] = mismatch;
}
BENCHMARK(reference_bond_kernel)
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
