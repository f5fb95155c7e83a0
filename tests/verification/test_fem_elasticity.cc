// The continuum model against analytic answers: the patch test (a linear field reproduced to
// round-off on a distorted mesh), a manufactured solution converging at the rates of FE_Q(p), and
// the explicit path's wave speed and energy conservation.
#include "fem/elasticity_solver.h"
#include "fem/orthotropic_elasticity.h"
#include "tests/test_materials.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace dealii;
using namespace fdem;
using fem::BoundaryCondition;
using fem::ElasticitySettings;
using fem::ElasticitySolver;
using fem::ElasticSolid;

ElasticSolid general_solid() {
  return {test_materials::general_orthotropic().stiffness(), 1800.0};
}

// All six faces of a colorized box.
std::vector<BoundaryCondition>
all_faces(const std::function<Tensor<1, 3>(const Point<3>&)>& value) {
  std::vector<BoundaryCondition> bcs;
  for (types::boundary_id b = 0; b < 6; ++b)
    bcs.push_back({b, {{true, true, true}}, value, {}});
  return bcs;
}

// ---------------------------------------------------------------------------------------------
// Patch test: u = A x + b on the boundary of a randomly distorted mesh, no body force. The exact
// solution lies in the finite element space, so the discrete one must be it, to round-off.
class PatchTest : public ::testing::TestWithParam<unsigned> {};

TEST_P(PatchTest, LinearFieldReproducedToRoundOffOnDistortedMesh) {
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle(tria, {4, 4, 4}, Point<3>(0, 0, 0),
                                            Point<3>(2e-2, 1e-2, 1e-2), true);
  GridTools::distort_random(0.25, tria, true, 12345);
  const Tensor<2, 3> A({{1e-3, 2e-4, -3e-4}, {-1e-4, 5e-4, 2e-4}, {3e-4, -2e-4, -4e-4}});
  const Tensor<1, 3> b({1e-5, -2e-5, 3e-5});
  const auto exact = [&](const Point<3>& p) { return Tensor<1, 3>(A * p + b); };

  ElasticitySettings settings;
  settings.degree = GetParam();
  settings.static_tolerance = 1e-13;
  ElasticitySolver solver(tria, general_solid(), settings);
  solver.solve_static(all_faces(exact));

  // Every nodal value against the field at the node.
  std::map<types::global_dof_index, Point<3>> support;
  DoFTools::map_dofs_to_support_points(solver.mapping(), solver.dof_handler(), support);
  std::vector<unsigned> component(solver.n_dofs());
  for (unsigned d = 0; d < 3; ++d) {
    std::vector<bool> m(3, false);
    m[d] = true;
    for (const auto i : DoFTools::extract_dofs(solver.dof_handler(), ComponentMask(m)))
      component[i] = d;
  }
  double worst = 0.0, scale = 0.0;
  for (const auto& [dof, x] : support) {
    scale = std::max(scale, exact(x).norm());
    worst = std::max(worst, std::abs(solver.displacement()[dof] - exact(x)[component[dof]]));
  }
  ASSERT_EQ(support.size(), solver.n_dofs());
  EXPECT_LT(worst, 1e-10 * scale) << "p = " << GetParam() << ": largest nodal error " << worst
                                  << " m against a field of size " << scale << " m";
}
INSTANTIATE_TEST_SUITE_P(Degrees, PatchTest, ::testing::Values(1u, 2u));

// ---------------------------------------------------------------------------------------------
// Manufactured solution u_k = a_k sin(pi x) sin(pi y) sin(pi z) on the unit cube (zero on the
// boundary) with the body force f_i = -C_ijkl a_k d_j d_l g, g = sin sin sin.
class Manufactured : public Function<3> {
public:
  Manufactured()
      : Function<3>(3) {}
  static double g(const Point<3>& p) {
    return std::sin(M_PI * p[0]) * std::sin(M_PI * p[1]) * std::sin(M_PI * p[2]);
  }
  static Tensor<1, 3> grad_g(const Point<3>& p) {
    const double s[3] = {std::sin(M_PI * p[0]), std::sin(M_PI * p[1]), std::sin(M_PI * p[2])};
    const double c[3] = {std::cos(M_PI * p[0]), std::cos(M_PI * p[1]), std::cos(M_PI * p[2])};
    return Tensor<1, 3>(
        {M_PI * c[0] * s[1] * s[2], M_PI * s[0] * c[1] * s[2], M_PI * s[0] * s[1] * c[2]});
  }
  static Tensor<2, 3> hessian_g(const Point<3>& p) {
    const double s[3] = {std::sin(M_PI * p[0]), std::sin(M_PI * p[1]), std::sin(M_PI * p[2])};
    const double c[3] = {std::cos(M_PI * p[0]), std::cos(M_PI * p[1]), std::cos(M_PI * p[2])};
    Tensor<2, 3> H;
    for (unsigned j = 0; j < 3; ++j)
      for (unsigned l = 0; l < 3; ++l) {
        double v = M_PI * M_PI;
        for (unsigned d = 0; d < 3; ++d)
          v *= (d == j) != (d == l) ? c[d] : s[d];
        H[j][l] = j == l ? -v : v;
      }
    return H;
  }
  static constexpr double amplitude[3] = {1e-4, -2e-4, 1.5e-4};
  double value(const Point<3>& p, unsigned k) const override { return amplitude[k] * g(p); }
  Tensor<1, 3> gradient(const Point<3>& p, unsigned k) const override {
    return amplitude[k] * grad_g(p);
  }
};

struct Errors {
  double l2, h1;
};

Errors manufactured_errors(unsigned degree, unsigned cells_per_side) {
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_cube(tria, cells_per_side, 0.0, 1.0, true);
  const ElasticSolid solid = general_solid();
  const SymmetricTensor<4, 3> C = fem::elasticity_tensor(solid.stiffness);
  const auto force = [&](const Point<3>& p) {
    const Tensor<2, 3> H = Manufactured::hessian_g(p);
    Tensor<1, 3> f;
    for (unsigned i = 0; i < 3; ++i)
      for (unsigned j = 0; j < 3; ++j)
        for (unsigned k = 0; k < 3; ++k)
          for (unsigned l = 0; l < 3; ++l)
            f[i] -= C[i][j][k][l] * Manufactured::amplitude[k] * H[j][l];
    return f;
  };
  ElasticitySettings settings;
  settings.degree = degree;
  settings.static_tolerance = 1e-12;
  ElasticitySolver solver(tria, solid, settings);
  solver.solve_static(all_faces({}), force);
  const Manufactured exact;
  Vector<float> cellwise(tria.n_active_cells());
  const QGauss<3> q(degree + 2);
  VectorTools::integrate_difference(solver.mapping(), solver.dof_handler(), solver.displacement(),
                                    exact, cellwise, q, VectorTools::L2_norm);
  const double l2 = VectorTools::compute_global_error(tria, cellwise, VectorTools::L2_norm);
  VectorTools::integrate_difference(solver.mapping(), solver.dof_handler(), solver.displacement(),
                                    exact, cellwise, q, VectorTools::H1_seminorm);
  const double h1 = VectorTools::compute_global_error(tria, cellwise, VectorTools::H1_seminorm);
  return {l2, h1};
}

TEST(ManufacturedSolution, ConvergesAtRatePPlusOneInL2AndPInH1) {
  for (const unsigned p : {1u, 2u}) {
    const std::vector<unsigned> sides =
        p == 1 ? std::vector<unsigned>{4, 8, 16} : std::vector<unsigned>{2, 4, 8};
    std::vector<Errors> e;
    for (const unsigned n : sides)
      e.push_back(manufactured_errors(p, n));
    const double rate_l2 = std::log2(e[1].l2 / e[2].l2);
    const double rate_h1 = std::log2(e[1].h1 / e[2].h1);
    std::printf("[ measured ] p = %u: L2 rate %.3f, H1 rate %.3f (errors L2 %.3e %.3e %.3e)\n", p,
                rate_l2, rate_h1, e[0].l2, e[1].l2, e[2].l2);
    EXPECT_NEAR(rate_l2, p + 1.0, 0.2)
        << "p = " << p << ": L2 errors " << e[0].l2 << ", " << e[1].l2 << ", " << e[2].l2;
    EXPECT_NEAR(rate_h1, p, 0.2) << "p = " << p << ": H1 errors " << e[0].h1 << ", " << e[1].h1
                                 << ", " << e[2].h1;
    // The rates hold on the coarser pair too (asymptotic range reached).
    EXPECT_NEAR(std::log2(e[0].l2 / e[1].l2), p + 1.0, 0.35) << "p = " << p;
  }
}

// ---------------------------------------------------------------------------------------------
// Explicit path: a bar along x, fixed at x = 0, free at x = L, its sides on rollers (uniaxial
// strain), released from the first mode's shape u_x = U sin(pi x / 2L). It vibrates at
// omega = (pi / 2L) c with c = sqrt(C11 / rho): the period gives the longitudinal wave speed.
struct Bar {
  Triangulation<3> tria;
  std::unique_ptr<ElasticitySolver> solver;
  double L = 0.2;
};

class FirstMode : public Function<3> {
public:
  explicit FirstMode(double L)
      : Function<3>(3)
      , L_(L) {}
  double value(const Point<3>& p, unsigned c) const override {
    return c == 0 ? 1e-5 * std::sin(M_PI * p[0] / (2.0 * L_)) : 0.0;
  }

private:
  double L_;
};

std::unique_ptr<Bar> make_bar(unsigned degree, unsigned cells_along) {
  auto bar = std::make_unique<Bar>();
  GridGenerator::subdivided_hyper_rectangle(bar->tria, {cells_along, 1, 1}, Point<3>(0, 0, 0),
                                            Point<3>(bar->L, 0.01, 0.01), true);
  ElasticitySettings settings;
  settings.degree = degree;
  bar->solver = std::make_unique<ElasticitySolver>(bar->tria, general_solid(), settings);
  const double L = bar->L;
  VectorTools::interpolate(bar->solver->mapping(), bar->solver->dof_handler(), FirstMode(L),
                           bar->solver->displacement());
  std::vector<BoundaryCondition> rollers{{0, {{true, false, false}}, {}, {}},
                                         {2, {{false, true, false}}, {}, {}},
                                         {3, {{false, true, false}}, {}, {}},
                                         {4, {{false, false, true}}, {}, {}},
                                         {5, {{false, false, true}}, {}, {}}};
  bar->solver->set_explicit_conditions(rollers, 0.0);
  return bar;
}

TEST(ExplicitElasticity, FirstModeGivesTheLongitudinalWaveSpeedWithinOnePercent) {
  const ElasticSolid solid = general_solid();
  const double c_exact = std::sqrt(solid.stiffness(0, 0) / solid.density);
  for (const unsigned p : {1u, 2u}) {
    auto bar = make_bar(p, p == 1 ? 40 : 20);
    ElasticitySolver& s = *bar->solver;
    const fem::ExplicitStepBound bound = s.stable_time_step();
    EXPECT_GE(bound.estimate, bound.rigorous) << "the rigorous step must not exceed the estimate";
    const double dt = 0.9 * bound.rigorous;
    // The end displacement: the mean of the dofs on x = L, component x.
    std::vector<bool> m{true, false, false};
    const IndexSet end = DoFTools::extract_boundary_dofs(s.dof_handler(), ComponentMask(m), {1});
    const auto end_ux = [&] {
      double sum = 0.0;
      for (const auto i : end)
        sum += s.displacement()[i];
      return sum / end.n_elements();
    };
    const double T_exact = 4.0 * bar->L / c_exact;
    std::vector<double> crossings;
    double previous = end_ux();
    for (unsigned n = 1; n * dt < 3.2 * T_exact; ++n) {
      s.explicit_step(dt);
      const double now = end_ux();
      if ((previous > 0.0) != (now > 0.0))
        crossings.push_back((n - 1 + previous / (previous - now)) * dt);
      previous = now;
    }
    ASSERT_GE(crossings.size(), 5u);
    const double period = (crossings[4] - crossings[0]) / 2.0;
    const double c = 4.0 * bar->L / period;
    std::printf("[ measured ] p = %u: c = %.2f m/s, sqrt(C11/rho) = %.2f m/s (%+.4f %%)\n", p, c,
                c_exact, 100.0 * (c / c_exact - 1.0));
    EXPECT_NEAR(c / c_exact, 1.0, 0.01)
        << "p = " << p << ": c = " << c << " m/s, sqrt(C11/rho) = " << c_exact << " m/s";
  }
}

TEST(ExplicitElasticity, UndampedEnergyDriftsLessThanOneTenthPercentOver10000Steps) {
  for (const unsigned p : {1u, 2u}) {
    auto bar = make_bar(p, p == 1 ? 40 : 20);
    ElasticitySolver& s = *bar->solver;
    const double dt = 0.9 * s.stable_time_step().rigorous;
    s.explicit_step(dt);
    const double e0 = s.kinetic_energy() + s.strain_energy();
    double worst = 0.0;
    for (unsigned n = 0; n < 10000; ++n) {
      s.explicit_step(dt);
      worst = std::max(worst, std::abs(s.kinetic_energy() + s.strain_energy() - e0));
    }
    std::printf("[ measured ] p = %u: largest energy change over 10^4 steps %.3e\n", p, worst / e0);
    EXPECT_LT(worst / e0, 1e-3) << "p = " << p << ": largest energy change " << worst / e0;
  }
}

TEST(ExplicitElasticity, InternalForceIsTheStiffnessTimesDisplacementOnOneOrTwoThreads) {
  // The explicit step's f = K u runs over the solver's own rows of K on its threads: against the
  // element-by-element product sum_e K_e u_e (K_e by Gauss quadrature of eps : C : eps with the
  // solver's stiffness), to round-off, and the same to the last bit on one and two threads.
  for (const unsigned p : {1u, 2u}) {
    auto bar = make_bar(p, 12);
    ElasticitySolver& s = *bar->solver;
    const double dt = 0.9 * s.stable_time_step().rigorous;
    for (unsigned n = 0; n < 50; ++n)
      s.explicit_step(dt);
    const auto& dh = s.dof_handler();
    const auto& fe = dh.get_fe();
    FEValues<3> fv(s.mapping(), fe, QGauss<3>(p + 1),
                   update_gradients | update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector disp(0);
    std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
    std::vector<double> reference(s.n_dofs(), 0.0);
    for (const auto& cell : dh.active_cell_iterators()) {
      fv.reinit(cell);
      cell->get_dof_indices(idx);
      for (unsigned q = 0; q < fv.n_quadrature_points; ++q) {
        SymmetricTensor<2, 3> eps;
        for (unsigned j = 0; j < idx.size(); ++j)
          eps += fv[disp].symmetric_gradient(j, q) * s.displacement()[idx[j]];
        const SymmetricTensor<2, 3> sigma = s.stiffness_at(fv.quadrature_point(q)) * eps;
        for (unsigned i = 0; i < idx.size(); ++i)
          reference[idx[i]] += (fv[disp].symmetric_gradient(i, q) * sigma) * fv.JxW(q);
      }
    }
    double scale = 0.0;
    for (const double r : reference)
      scale = std::max(scale, std::abs(r));
    ASSERT_GT(scale, 0.0);
    std::vector<double> one_thread;
    for (const int threads : {1, 2}) {
      s.set_threads(threads);
      s.compute_internal_forces();
      const fem::DofVector& f = s.internal_force();
      ASSERT_EQ(f.size(), reference.size());
      for (unsigned i = 0; i < f.size(); ++i) {
        ASSERT_NEAR(f[i], reference[i], 1e-12 * scale) << "p = " << p << ", dof " << i;
        if (threads == 1)
          one_thread.push_back(f[i]);
        else
          ASSERT_EQ(f[i], one_thread[i]) << "p = " << p << ", dof " << i << " on 2 threads";
      }
    }
  }
}

TEST(ExplicitElasticity, StepAboveTheStableOneIsRefusedWithBothNumbers) {
  auto bar = make_bar(1, 10);
  const double dt = bar->solver->stable_time_step().rigorous;
  try {
    bar->solver->explicit_step(1.01 * dt);
    FAIL() << "an unstable step was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stable step"), std::string::npos) << e.what();
  }
}

TEST(StaticElasticity, UnknownBoundaryIsNamed) {
  Triangulation<3> tria;
  GridGenerator::hyper_cube(tria, 0.0, 1.0, true);
  ElasticitySolver solver(tria, general_solid(), {});
  try {
    solver.solve_static({{42, {{true, true, true}}, {}, {}}});
    FAIL() << "a boundary the mesh lacks was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("42"), std::string::npos) << e.what();
  }
}

} // namespace
