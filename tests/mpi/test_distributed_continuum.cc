// The continuum on a mesh distributed over MPI processes (run under mpirun -np 2): the explicit
// path is the one-process solver's to the last bit, whatever the partition (each process sums its
// rows in the serial mesh's order), and the static solve agrees to the CG tolerance. Every process
// also builds the serial solver on the same mesh (MPI_COMM_SELF) as the reference.
#include "fem/distributed_mesh.h"
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "tests/test_materials.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

namespace {

using namespace dealii;
using namespace fdem;
using fem::BoundaryCondition;
using fem::ElasticitySettings;
using fem::ElasticitySolver;

const MPI_Comm world = MPI_COMM_WORLD;

// A 60 x 10 x 4 mm bar of 12 x 3 x 2 cells, slightly distorted (so that no two cells are alike),
// ends: boundary 0 at x = 0, 1 at x = L.
void make_bar(Triangulation<3>& tria, bool distorted = true) {
  GridGenerator::subdivided_hyper_rectangle(tria, {12, 3, 2}, Point<3>(0, 0, 0),
                                            Point<3>(60e-3, 10e-3, 4e-3), true);
  if (distorted)
    GridTools::distort_random(0.2, tria, true, 2024);
}

ElasticitySettings bar_settings(unsigned degree) {
  ElasticitySettings s;
  s.degree = degree;
  // a weight that varies along the bar, as the bridging domain's does
  s.weight = [](const Point<3>& p) { return 0.25 + 0.75 * std::min(1.0, p[0] / 30e-3); };
  s.static_tolerance = 1e-12;
  return s;
}

fem::ElasticSolid bar_solid() {
  return {test_materials::general_orthotropic().stiffness(), 1800.0};
}

// A smooth initial displacement, set at every owned dof's support point.
void set_initial_displacement(ElasticitySolver& s) {
  std::map<types::global_dof_index, Point<3>> support;
  DoFTools::map_dofs_to_support_points(s.mapping(), s.dof_handler(), support);
  std::vector<bool> m(3, false);
  std::map<types::global_dof_index, unsigned> component;
  for (unsigned d = 0; d < 3; ++d) {
    std::fill(m.begin(), m.end(), false);
    m[d] = true;
    for (const auto i : DoFTools::extract_dofs(s.dof_handler(), ComponentMask(m)))
      component[i] = d;
  }
  fem::DofVector& u = s.displacement();
  for (const auto& [dof, x] : support)
    if (s.locally_owned_dofs().is_element(dof))
      u[dof] = 1e-6 * std::sin(100.0 * x[0] + 3.0 * component[dof]) * (1.0 + 50.0 * x[1]);
}

// The run both solvers make: the x = 0 end held, the x = L end pulled at 0.5 m/s, local damping,
// `steps` steps at 0.9 of the rigorous bound.
void run_steps(ElasticitySolver& s, unsigned steps) {
  s.set_explicit_conditions({{0, {{true, true, true}}, {}, {}},
                             {1,
                              {{true, false, false}},
                              [](const Point<3>&) {
                                return Tensor<1, 3>({0.5, 0.0, 0.0});
                              },
                              {}}},
                            0.0);
  s.set_local_damping(0.7);
  const double dt = 0.9 * s.stable_time_step().rigorous;
  for (unsigned n = 0; n < steps; ++n)
    s.explicit_step(dt, std::min(1.0, (n + 1) / 20.0));
}

// Partitions of the bar's cells over the world's processes: slabs along x, and every cell to
// process (cell index mod N), a partition with interfaces everywhere.
std::vector<std::vector<unsigned>> partitions(const Triangulation<3>& tria) {
  const unsigned n = Utilities::MPI::n_mpi_processes(world);
  std::vector<unsigned> scattered(tria.n_active_cells());
  for (unsigned c = 0; c < scattered.size(); ++c)
    scattered[c] = c % n;
  return {fem::partition_along_x(tria, n), scattered};
}

class DistributedContinuum : public ::testing::TestWithParam<unsigned> {};

TEST_P(DistributedContinuum, ExplicitStepsAreTheOneProcessSolversToTheLastBit) {
  const unsigned degree = GetParam();
  // distorted (no two cells alike) and not (every cell a translation of the others, which
  // deal.II's FEValues may take as a cue to reuse the last cell's Jacobians)
  for (const bool distorted : {true, false}) {
    Triangulation<3> serial;
    make_bar(serial, distorted);
    ElasticitySolver reference(serial, bar_solid(), bar_settings(degree));
    set_initial_displacement(reference);
    run_steps(reference, 60);
    const auto reaction = reference.internal_force_on(0);

    for (const auto& owner : partitions(serial)) {
      const auto tria = fem::distribute_mesh(serial, owner, world);
      ElasticitySolver s(*tria, bar_solid(), bar_settings(degree), &serial);
      ASSERT_EQ(s.n_dofs(), reference.n_dofs());
      ASSERT_EQ(s.n_processes(), Utilities::MPI::n_mpi_processes(world));
      set_initial_displacement(s);
      run_steps(s, 60);
      EXPECT_EQ(s.stable_time_step().rigorous, reference.stable_time_step().rigorous);
      unsigned differ = 0, compared = 0;
      for (const auto g : s.locally_owned_dofs()) {
        const auto r = s.serial_index(g);
        ++compared;
        differ += s.displacement()[g] != reference.displacement()[r] ||
                  s.velocity()[g] != reference.velocity()[r] ||
                  s.internal_force()[g] != reference.internal_force()[r];
      }
      EXPECT_GT(compared, 0u);
      EXPECT_EQ(differ, 0u) << "of " << compared << " owned dofs, on process "
                            << Utilities::MPI::this_mpi_process(world);
      ASSERT_GT(reference.displacement().linfty_norm(), 0.0);
      // the boundary's reaction is summed in the serial order on every process: the same bits
      const auto r = s.internal_force_on(0);
      for (unsigned d = 0; d < 3; ++d)
        EXPECT_EQ(r[d], reaction[d]) << "component " << d;
      // energies are MPI sums: the same to round-off
      EXPECT_NEAR(s.kinetic_energy(), reference.kinetic_energy(),
                  1e-12 * reference.kinetic_energy());
      EXPECT_NEAR(s.energy_in({}), reference.energy_in({}), 1e-12 * reference.energy_in({}));
    }
  }
}

TEST_P(DistributedContinuum, StaticSolveAgreesWithTheOneProcessSolveToTheSolverTolerance) {
  const unsigned degree = GetParam();
  Triangulation<3> serial;
  make_bar(serial);
  const std::vector<BoundaryCondition> bcs{{0, {{true, true, true}}, {}, {}},
                                           {1,
                                            {{true, true, true}},
                                            [](const Point<3>&) {
                                              return Tensor<1, 3>({6e-5, 1e-5, 0.0});
                                            },
                                            {}}};
  ElasticitySolver reference(serial, bar_solid(), bar_settings(degree));
  reference.solve_static(bcs);
  const double F = reference.internal_force_on(1)[0];
  ASSERT_GT(F, 0.0);
  for (const auto& owner : partitions(serial)) {
    const auto tria = fem::distribute_mesh(serial, owner, world);
    ElasticitySolver s(*tria, bar_solid(), bar_settings(degree), &serial);
    s.solve_static(bcs);
    EXPECT_NEAR(s.internal_force_on(1)[0], F, 1e-8 * F);
    for (const double x : {5e-3, 21e-3, 44e-3, 59e-3}) {
      const Point<3> p(x, 3e-3, 2.5e-3);
      const auto u = s.displacement_at(p), ur = reference.displacement_at(p);
      for (unsigned d = 0; d < 3; ++d)
        EXPECT_NEAR(u[d], ur[d], 1e-8 * 6e-5) << "u_" << d << " at x = " << x;
      const auto sigma = s.stress_at(p), sr = reference.stress_at(p);
      EXPECT_NEAR(sigma[0][0], sr[0][0], 1e-7 * std::abs(sr[0][0])) << "at x = " << x;
    }
  }
}

TEST(DistributedContinuum, HoledPlateUnderAxialGripsAgreesWithTheOneProcessSolve) {
  // The fem scene's plate: the O-grid (without and with hanging nodes round the hole), a
  // cylinder on its wall, FE_Q(2), the ends pulled along x and held by two point supports.
  for (const unsigned refinements : {0u, 1u}) {
    Triangulation<3> serial;
    const fem::PlateMeshSpec spec{0.2, 0.025, 0.0064, 0.010, 0.002, refinements, 0.002};
    fem::make_plate_mesh(spec, serial);
    const auto bcs =
        fem::axial_plate_supports(serial, spec.width, spec.thickness, [](const Point<3>&) {
          return Tensor<1, 3>({2e-4, 0.0, 0.0});
        });
    ElasticitySettings settings;
    settings.degree = 2;
    settings.static_tolerance = 1e-13;
    ElasticitySolver reference(serial, bar_solid(), settings);
    reference.solve_static(bcs);
    const double F = reference.internal_force_on(fem::plate_loaded_end)[0];
    const auto tria = fem::distribute_mesh(
        serial, fem::partition_along_x(serial, Utilities::MPI::n_mpi_processes(world)), world);
    ElasticitySolver s(*tria, bar_solid(), settings, &serial);
    s.solve_static(bcs);
    EXPECT_NEAR(s.internal_force_on(fem::plate_loaded_end)[0], F, 1e-9 * F);
    const Point<3> edge(0.1, 0.5 * spec.width + 0.5 * spec.hole_diameter * (1.0 + 1e-6), 1e-3);
    EXPECT_NEAR(s.stress_at(edge)[0][0], reference.stress_at(edge)[0][0],
                1e-8 * std::abs(reference.stress_at(edge)[0][0]));
  }
}

INSTANTIATE_TEST_SUITE_P(Degrees, DistributedContinuum, ::testing::Values(1u, 2u));

TEST(DistributedMesh, SlabsAlongXHoldEqualSharesAndEveryProcessACell) {
  Triangulation<3> serial;
  make_bar(serial);
  for (const unsigned n : {1u, 2u, 5u, 72u}) {
    const auto owner = fem::partition_along_x(serial, n);
    std::vector<unsigned> count(n, 0);
    for (const auto p : owner)
      ++count.at(p);
    for (unsigned p = 0; p < n; ++p) {
      EXPECT_GE(count[p], 72u / n) << n << " parts, part " << p;
      EXPECT_LE(count[p], 72u / n + 1) << n << " parts, part " << p;
    }
    // slabs: a part's cells all lie left of the next part's
    double right_of_previous = -1.0;
    for (unsigned p = 0; p < n; ++p) {
      double lo = 1.0, hi = -1.0;
      for (const auto& cell : serial.active_cell_iterators())
        if (owner[cell->active_cell_index()] == p) {
          lo = std::min(lo, cell->center()[0]);
          hi = std::max(hi, cell->center()[0]);
        }
      EXPECT_GE(lo, right_of_previous) << n << " parts, part " << p;
      right_of_previous = hi;
    }
  }
  EXPECT_THROW(fem::partition_along_x(serial, 0), std::invalid_argument);
  EXPECT_THROW(fem::partition_along_x(serial, 73), std::invalid_argument);
  EXPECT_THROW(fem::distribute_mesh(serial, std::vector<unsigned>(5, 0), world),
               std::invalid_argument);
  EXPECT_THROW(fem::distribute_mesh(serial, std::vector<unsigned>(72, 7), world),
               std::invalid_argument);
}

TEST(DistributedMesh, PinnedCellsKeepTheirPartAndEachPartCarriesTheMeanOfCellsAndLoad) {
  // The cells left of the bar's first sixth pinned to part 2, a load of 30 cells on part 0: each
  // part's cells and load then come to the mean of the whole (cells + loads) / parts within a
  // cell, the pinned cells where they were put.
  Triangulation<3> serial;
  make_bar(serial);
  const unsigned n_cells = serial.n_active_cells(), n = 3;
  double x_min = 1.0, x_max = -1.0;
  for (const auto& cell : serial.active_cell_iterators()) {
    x_min = std::min(x_min, cell->center()[0]);
    x_max = std::max(x_max, cell->center()[0]);
  }
  std::vector<int> pinned(n_cells, -1);
  unsigned n_pinned = 0;
  for (const auto& cell : serial.active_cell_iterators())
    if (cell->center()[0] < x_min + (x_max - x_min) / 6.0) {
      pinned[cell->active_cell_index()] = 2;
      ++n_pinned;
    }
  ASSERT_GT(n_pinned, 0u);
  const std::vector<double> load = {30.0, 0.0, 0.0};
  const auto owner = fem::partition_along_x(serial, n, {}, pinned, load);
  std::vector<double> work(load);
  for (unsigned c = 0; c < n_cells; ++c) {
    work[owner[c]] += 1.0;
    if (pinned[c] >= 0) {
      EXPECT_EQ(owner[c], 2u) << "pinned cell " << c;
    }
  }
  const double mean = (n_cells + 30.0) / n;
  for (unsigned p = 0; p < n; ++p) {
    EXPECT_NEAR(work[p], mean, 1.0) << "part " << p;
    EXPECT_GT(work[p] - load[p], 0.0) << "part " << p << " has no cell";
  }
  EXPECT_THROW(fem::partition_along_x(serial, n, {}, std::vector<int>(n_cells, 3), {}),
               std::invalid_argument);
  EXPECT_THROW(fem::partition_along_x(serial, n, {}, {}, {1.0}), std::invalid_argument);
  // a load above the whole mesh leaves its part no cell
  EXPECT_THROW(fem::partition_along_x(serial, n, {}, {}, {1000.0, 0.0, 0.0}),
               std::invalid_argument);
}

TEST(DistributedMesh, EveryCellKeepsItsSerialGeometry) {
  // The holed plate's mesh: an O-grid refined under its transfinite interpolation (then, with a
  // local refinement round the hole, flattened but for the wall's cylinder). Each cell of the
  // distributed mesh has its serial twin's vertices and, under the solver's curved (degree 2)
  // mapping, its volume, to the bit. (deal.II's own MappingQ on the distributed mesh would not
  // give it: the transfinite interpolation refers to the coarse cells a process holds.)
  for (const unsigned refinements : {0u, 1u}) {
    Triangulation<3> serial;
    fem::make_plate_mesh({0.2, 0.025, 0.0064, 0.010, 0.002, refinements, 0.002}, serial);
    const auto tria = fem::distribute_mesh(
        serial, fem::partition_along_x(serial, Utilities::MPI::n_mpi_processes(world)), world);
    ElasticitySettings settings;
    settings.degree = 2;
    const ElasticitySolver reference(serial, bar_solid(), settings);
    const ElasticitySolver s(*tria, bar_solid(), settings, &serial);
    const FE_Nothing<3> nothing;
    const QGauss<3> q(3);
    FEValues<3> a(s.mapping(), nothing, q, update_JxW_values),
        b(reference.mapping(), nothing, q, update_JxW_values);
    unsigned compared = 0, moved = 0, other_volume = 0;
    for (const auto& cell : tria->active_cell_iterators()) {
      if (!cell->is_locally_owned())
        continue;
      const auto twin = serial.create_cell_iterator(cell->id());
      ++compared;
      for (const unsigned v : cell->vertex_indices())
        moved += cell->vertex(v) != twin->vertex(v);
      a.reinit(cell);
      b.reinit(twin);
      double va = 0.0, vb = 0.0;
      for (unsigned k = 0; k < q.size(); ++k) {
        va += a.JxW(k);
        vb += b.JxW(k);
      }
      other_volume += va != vb;
    }
    EXPECT_GT(compared, 0u);
    EXPECT_EQ(moved, 0u) << refinements << " refinements: vertices off their serial place, of "
                         << compared << " cells";
    EXPECT_EQ(other_volume, 0u) << refinements << " refinements: cells of another volume, of "
                                << compared;
  }
}

TEST(DistributedMesh, ADistributedMeshWithoutItsSerialOneIsRefused) {
  Triangulation<3> serial;
  make_bar(serial);
  const auto tria = fem::distribute_mesh(
      serial, fem::partition_along_x(serial, Utilities::MPI::n_mpi_processes(world)), world);
  EXPECT_THROW(ElasticitySolver(*tria, bar_solid(), bar_settings(1)), std::invalid_argument);
}

} // namespace
