// Timings of the continuum model on the paper's plain plate (200 x 40 x 6.4 mm, EXTREN 500,
// FE_Q(1), pulled axially), meshed finer and finer:
//
//   static_solve/H      mesh, assembly, ML setup and CG solve of the static problem with element
//                       size H micrometres (H = 550: about 10^6 unknowns); counters: unknowns,
//                       cg_iterations, peak_rss_MiB (the process's high-water mark so far)
//   explicit_step/H/T   one central-difference step (K u, lumped-mass update) on that mesh on T
//                       threads; counter unknown_steps_per_second = unknowns x steps per second
//   allreduce           one MPI_Allreduce of a double (sum) over the processes: the latency of
//                       the global reductions a distributed hybrid step makes (the scaling model,
//                       apps/scripts/scaling_model.py, takes it per reduction)
//
// Under mpirun -np N each benchmark runs on the mesh distributed over the N processes in slabs
// along x (fem::distribute_mesh; the explicit step a fixed number of times, the same on every
// process, which exchange ghosts each step); process 0 reports. So the two cores of this machine
// compare as 1 process x 2 threads against 2 processes x 1 thread:
//   build/apps/bench/fem_bench --benchmark_filter=explicit_step/1000/2
//   mpirun -np 2 build/apps/bench/fem_bench --benchmark_filter=explicit_step/1000/1
//
// Run: build/apps/bench/fem_bench --benchmark_filter=static_solve/550 (about a minute).
#include "fem/distributed_mesh.h"
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "tests/test_materials.h"

#include <benchmark/benchmark.h>
#include <deal.II/base/mpi.h>

#include <chrono>
#include <fstream>
#include <memory>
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

const MPI_Comm world = MPI_COMM_WORLD;

/// The plate's mesh, and its distribution over the world's processes when there are several.
struct BenchMesh {
  dealii::Triangulation<3> serial;
  std::unique_ptr<dealii::Triangulation<3>> distributed;

  explicit BenchMesh(double h) {
    make_plate_mesh(plate(h), serial);
    const unsigned n = dealii::Utilities::MPI::n_mpi_processes(world);
    if (n > 1)
      distributed = distribute_mesh(serial, partition_along_x(serial, n), world);
  }
  std::unique_ptr<ElasticitySolver> solver() const {
    return std::make_unique<ElasticitySolver>(distributed ? *distributed : serial, solid,
                                              ElasticitySettings{},
                                              distributed ? &serial : nullptr);
  }
};

void static_solve(benchmark::State& state) {
  const double h = state.range(0) * 1e-6;
  StaticSolveReport report;
  unsigned n = 0;
  for (auto _ : state) {
    const BenchMesh mesh(h);
    const auto solver = mesh.solver();
    report = solver->solve_static(
        axial_plate_supports(mesh.serial, 0.040, 0.0064, [](const dealii::Point<3>&) {
          return dealii::Tensor<1, 3>({2e-4, 0.0, 0.0});
        }));
    n = solver->n_dofs();
  }
  state.counters["unknowns"] = n;
  state.counters["cg_iterations"] = report.iterations;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(static_solve)->Arg(2000)->Arg(1000)->Arg(550)->Iterations(1)->Unit(benchmark::kSecond);

void explicit_step(benchmark::State& state) {
  const double h = state.range(0) * 1e-6;
  const BenchMesh mesh(h);
  const auto solver = mesh.solver();
  solver->set_threads(static_cast<int>(state.range(1)));
  solver->set_explicit_conditions(
      axial_plate_supports(mesh.serial, 0.040, 0.0064,
                           [](const dealii::Point<3>&) {
                             return dealii::Tensor<1, 3>({0.5, 0.0, 0.0});
                           }),
      0.0);
  const double dt = 0.9 * solver->stable_time_step().rigorous;
  for (auto _ : state)
    solver->explicit_step(dt);
  state.counters["unknowns"] = solver->n_dofs();
  state.counters["processes"] = solver->n_processes();
  state.counters["unknown_steps_per_second"] = benchmark::Counter(
      static_cast<double>(solver->n_dofs()) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
// A fixed count: every process must step as often as the others (they exchange each step).
BENCHMARK(explicit_step)
    ->ArgsProduct({{2000, 1000}, {1, 2}})
    ->Iterations(400)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void allreduce(benchmark::State& state) {
  double x = 1.0, sum = 0.0;
  for (auto _ : state) {
    MPI_Allreduce(&x, &sum, 1, MPI_DOUBLE, MPI_SUM, world);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["processes"] = dealii::Utilities::MPI::n_mpi_processes(world);
}
BENCHMARK(allreduce)->Iterations(20000)->UseRealTime()->Unit(benchmark::kMicrosecond);

} // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  benchmark::Initialize(&argc, argv);
  if (dealii::Utilities::MPI::this_mpi_process(world) == 0) {
    benchmark::RunSpecifiedBenchmarks();
  } else {
    // the same work, unreported
    class Silent : public benchmark::BenchmarkReporter {
    public:
      bool ReportContext(const Context&) override { return true; }
      void ReportRuns(const std::vector<Run>&) override {}
    } silent;
    benchmark::RunSpecifiedBenchmarks(&silent);
  }
  benchmark::Shutdown();
  return 0;
}
