// Timings of the continuum model on the paper's plain plate (200 x 40 x 6.4 mm, EXTREN 500,
// FE_Q(1), pulled axially), meshed finer and finer:
//
//   static_solve/H      mesh, assembly, ML setup and CG solve of the static problem with element
//                       size H micrometres (H = 550: about 10^6 unknowns); counters: unknowns,
//                       cg_iterations, peak_rss_MiB (the process's high-water mark so far)
//   explicit_step/H     one central-difference step (K u, lumped-mass update) on that mesh;
//                       counter unknown_steps_per_second = unknowns x steps per second
//
// Run: build/apps/bench/fem_bench --benchmark_filter=static_solve/550 (about a minute).
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "tests/test_materials.h"

#include <benchmark/benchmark.h>
#include <deal.II/base/mpi.h>

#include <chrono>
#include <fstream>
#include <string>

namespace {

using namespace fdem;
using namespace fdem::fem;

double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key)
    if (key == "VmHWM:") {
      double kb = 0.0;
      status >> kb;
      return kb / 1024.0;
    }
  return 0.0;
}

const ElasticSolid solid{test_materials::extren500().stiffness(), 1800.0};
const PlateMeshSpec plate(double h) {
  return {0.200, 0.040, 0.0064, 0.0, h};
}

void static_solve(benchmark::State& state) {
  const double h = state.range(0) * 1e-6;
  StaticSolveReport report;
  unsigned n = 0;
  for (auto _ : state) {
    dealii::Triangulation<3> tria;
    make_plate_mesh(plate(h), tria);
    ElasticitySolver solver(tria, solid, {});
    report =
        solver.solve_static(axial_plate_supports(tria, 0.040, 0.0064, [](const dealii::Point<3>&) {
          return dealii::Tensor<1, 3>({2e-4, 0.0, 0.0});
        }));
    n = solver.n_dofs();
  }
  state.counters["unknowns"] = n;
  state.counters["cg_iterations"] = report.iterations;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(static_solve)->Arg(2000)->Arg(1000)->Arg(550)->Iterations(1)->Unit(benchmark::kSecond);

void explicit_step(benchmark::State& state) {
  const double h = state.range(0) * 1e-6;
  dealii::Triangulation<3> tria;
  make_plate_mesh(plate(h), tria);
  ElasticitySolver solver(tria, solid, {});
  solver.set_explicit_conditions(
      axial_plate_supports(tria, 0.040, 0.0064,
                           [](const dealii::Point<3>&) {
                             return dealii::Tensor<1, 3>({0.5, 0.0, 0.0});
                           }),
      0.0);
  const double dt = 0.9 * solver.stable_time_step().rigorous;
  for (auto _ : state)
    solver.explicit_step(dt);
  state.counters["unknowns"] = solver.n_dofs();
  state.counters["unknown_steps_per_second"] = benchmark::Counter(
      static_cast<double>(solver.n_dofs()) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(explicit_step)->Arg(2000)->Arg(1000)->UseRealTime()->Unit(benchmark::kMillisecond);

} // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
