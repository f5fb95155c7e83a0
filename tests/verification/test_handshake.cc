// The bridging-domain handshake against what it must do exactly:
//  - the interpolation rows reproduce a linear field at any point (FE_Q(1) and (2)), and the curl
//    rows give a rigid rotation's angular velocity;
//  - the full correction is the mass-orthogonal projection onto the constrained velocities: the
//    constraint holds to round-off after it, momentum is kept, kinetic energy can only fall, and
//    a second correction changes nothing; the lumped one never adds energy;
//  - the coupled bar conserves momentum with no load, and the undamped coupled leapfrog keeps its
//    invariant;
//  - the coupled pair's stable step (Lanczos on the projected operator) is sharp: stable at
//    0.97 of it, growing at 1.05.
#include "tests/coupling/hybrid_bar.h"

#include <Eigen/Dense>
#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

namespace {

using namespace fdem;
using namespace fdem::test_hybrid;
using coupling::MultiplierKind;
using coupling::OverlapRotations;

class LinearField : public dealii::Function<3> {
public:
  LinearField()
      : dealii::Function<3>(3) {}
  double value(const dealii::Point<3>& p, unsigned c) const override {
    // u = a + B x with B = S + W: a strain and a rotation about z of rate 2
    static const double a[3] = {1e-3, -2e-3, 0.5e-3};
    static const double B[3][3] = {
        {0.3, -2.0 + 0.1, 0.05}, {2.0 + 0.1, -0.2, 0.02}, {0.05, 0.02, 0.15}};
    return a[c] + B[c][0] * p[0] + B[c][1] * p[1] + B[c][2] * p[2];
  }
};

// The multipliers' solver splits A into its independent blocks and factorises each distinct one
// once: four blocks equal to P (three of them interleaved, row 3 i + b, as a ball's x, y, z rows
// are) and one Q solve as a dense LLT does, with two factors for the five blocks, on one thread
// and on two.
TEST(MultiplierSolver, SplitsIntoBlocksSharesEqualFactorsAndSolvesAsDenseLLT) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int m = 40; // rows per block
  // An SPD block: a random sparse pattern plus a dominant diagonal.
  const auto block = [&](unsigned seed) {
    std::mt19937 r(seed);
    std::uniform_real_distribution<double> v(-1.0, 1.0);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < i; ++j)
        if (std::abs(v(r)) < 0.15)
          B(i, j) = B(j, i) = v(r);
    for (int i = 0; i < m; ++i)
      B(i, i) = 4.0 + std::abs(v(r));
    return B;
  };
  const Eigen::MatrixXd P = block(1), Q = block(2);
  const int n = 5 * m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        A(3 * i + b, 3 * j + b) = P(i, j);
  A.block(3 * m, 3 * m, m, m) = Q;
  A.block(4 * m, 4 * m, m, m) = P;
  const Eigen::SparseMatrix<double> As = A.sparseView();
  for (int threads : {1, 2}) {
    coupling::MultiplierSolver solver(As);
    solver.set_threads(threads);
    EXPECT_EQ(solver.n_blocks(), 5u);
    EXPECT_EQ(solver.n_factors(), 2u);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i)
      b[i] = u(rng);
    const Eigen::VectorXd expected = A.llt().solve(b);
    Eigen::VectorXd x = b;
    solver.solve(x);
    EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm());
  }
}

TEST(Handshake, InterpolationReproducesLinearFieldsAndHalfTheCurl) {
  for (unsigned degree : {1u, 2u}) {
    BarSpec s;
    s.degree = degree;
    s.element = 2 * spacing;
    s.overlap = 2 * spacing;
    s.lattice_constants = false;
    Bar bar(s);
    fem::DofVector u(bar.continuum->n_dofs());
    dealii::VectorTools::interpolate(bar.continuum->mapping(), bar.continuum->dof_handler(),
                                     LinearField(), u);
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> along(0.0, s.length), across(0.0, s.width),
        through(0.0, s.layers * spacing);
    std::vector<dealii::Point<3>> points;
    for (int k = 0; k < 200; ++k) {
      dealii::Point<3> p(along(gen), across(gen), through(gen));
      if (bar.plate.domain.has_continuum(p[0], p[1]))
        points.push_back(p);
    }
    Eigen::SparseMatrix<double, Eigen::RowMajor> curl;
    const auto N = coupling::interpolation_rows(*bar.continuum, points, &curl);
    const Eigen::Map<const Eigen::VectorXd> U(u.begin(), static_cast<Eigen::Index>(u.size()));
    const Eigen::VectorXd Nu = N * U, Cu = curl * U;
    const LinearField f;
    double worst = 0.0, worst_curl = 0.0;
    for (std::size_t q = 0; q < points.size(); ++q) {
      for (unsigned c = 0; c < 3; ++c)
        worst = std::max(
            worst, std::abs(Nu[static_cast<Eigen::Index>(3 * q + c)] - f.value(points[q], c)));
      // omega = 1/2 curl u = (0.5 (0.02 - 0.02), 0.5 (0.05 - 0.05), 0.5 (2.1 + 1.9)) = (0, 0, 2)
      worst_curl = std::max({worst_curl, std::abs(Cu[static_cast<Eigen::Index>(3 * q)]),
                             std::abs(Cu[static_cast<Eigen::Index>(3 * q + 1)]),
                             std::abs(Cu[static_cast<Eigen::Index>(3 * q + 2)] - 2.0)});
    }
    EXPECT_LT(worst, 1e-14) << "FE_Q(" << degree << ")";
    EXPECT_LT(worst_curl, 1e-9) << "FE_Q(" << degree << ")";
    EXPECT_GT(points.size(), 100u);
  }
}

// Random velocities on both sides; the correction's properties.
struct Corrected {
  double residual_before = 0.0, residual_after = 0.0, residual_again = 0.0;
  double kinetic_before = 0.0, kinetic_after = 0.0;
  dem::Vec3 momentum_before, momentum_after;
  double momentum_scale = 0.0;
};

Corrected correct_random_velocities(MultiplierKind kind, OverlapRotations rotations) {
  BarSpec s;
  s.kind = kind;
  s.rotations = rotations;
  s.lattice_constants = false;
  Bar bar(s);
  bar.couple();
  bar.stable_step();
  bar.assemble(1e-8);
  auto& p = bar.particles->particles();
  auto& vC = bar.continuum->velocity();
  const auto& M = bar.continuum->lumped_mass();
  std::mt19937 gen(11);
  std::normal_distribution<double> n01;
  for (double& v : p.v)
    v = n01(gen);
  for (double& w : p.w)
    w = 100.0 * n01(gen);
  for (auto& v : vC)
    v = n01(gen);
  const auto kinetic = [&] {
    double e = 0.0;
    for (std::size_t q = 0; q < p.size(); ++q)
      for (int d = 0; d < 3; ++d)
        e += 0.5 * (p.mass[q] * p.v[3 * q + d] * p.v[3 * q + d] +
                    p.inertia[q] * p.w[3 * q + d] * p.w[3 * q + d]);
    for (unsigned i = 0; i < vC.size(); ++i)
      e += 0.5 * M[i] * vC[i] * vC[i];
    return e;
  };
  Corrected r;
  for (std::size_t q = 0; q < p.size(); ++q)
    r.momentum_scale += p.mass[q] * dem::Vec3::load(&p.v[3 * q]).norm();
  for (unsigned i = 0; i < vC.size(); ++i)
    r.momentum_scale += M[i] * std::abs(vC[i]);
  r.residual_before = bar.handshake->velocity_residual(p, vC);
  r.kinetic_before = kinetic();
  r.momentum_before = bar.model->momentum();
  bar.handshake->correct(p, vC);
  r.residual_after = bar.handshake->velocity_residual(p, vC);
  r.kinetic_after = kinetic();
  r.momentum_after = bar.model->momentum();
  bar.handshake->correct(p, vC);
  r.residual_again = bar.handshake->velocity_residual(p, vC);
  return r;
}

TEST(Handshake, FullCorrectionIsTheMassOrthogonalProjection) {
  for (auto rot : {OverlapRotations::free, OverlapRotations::tied}) {
    const Corrected r = correct_random_velocities(MultiplierKind::full, rot);
    std::printf(
        "[ measured ] full (%s rotations): residual %.2e -> %.2e m/s, kinetic energy x %.4f\n",
        coupling::name(rot), r.residual_before, r.residual_after,
        r.kinetic_after / r.kinetic_before);
    EXPECT_GT(r.residual_before, 0.5);
    EXPECT_LT(r.residual_after, 1e-12 * r.residual_before);
    EXPECT_LT(r.residual_again, 1e-12 * r.residual_before);
    EXPECT_LE(r.kinetic_after, r.kinetic_before);
    EXPECT_LT((r.momentum_after - r.momentum_before).norm(), 1e-13 * r.momentum_scale);
  }
}

TEST(Handshake, LumpedCorrectionNeverAddsEnergyAndKeepsMomentum) {
  const Corrected r = correct_random_velocities(MultiplierKind::lumped, OverlapRotations::free);
  std::printf("[ measured ] lumped: residual %.2e -> %.2e -> %.2e m/s, kinetic energy x %.4f\n",
              r.residual_before, r.residual_after, r.residual_again,
              r.kinetic_after / r.kinetic_before);
  EXPECT_LT(r.residual_after, r.residual_before);
  EXPECT_LT(r.residual_again, r.residual_after);
  EXPECT_LE(r.kinetic_after, r.kinetic_before);
  EXPECT_LT((r.momentum_after - r.momentum_before).norm(), 1e-13 * r.momentum_scale);
}

// A smooth start: every ball and node moving with v(x) = V (sin(pi x / L), 0.3 cos(pi x / L),
// 0.1), projected onto the constraint by the first step.
void start_smoothly(Bar& bar) {
  const double L = bar.spec.length;
  const auto field = [L](double x, int c) {
    return c == 0 ? std::sin(M_PI * x / L) : (c == 1 ? 0.3 * std::cos(M_PI * x / L) : 0.1);
  };
  auto& p = bar.particles->particles();
  for (std::size_t q = 0; q < p.size(); ++q)
    for (int c = 0; c < 3; ++c)
      p.v[3 * q + c] = 0.01 * field(p.x0[3 * q], c);
  std::map<dealii::types::global_dof_index, dealii::Point<3>> support;
  dealii::DoFTools::map_dofs_to_support_points(bar.continuum->mapping(),
                                               bar.continuum->dof_handler(), support);
  const auto& fe = bar.continuum->dof_handler().get_fe();
  std::vector<dealii::types::global_dof_index> idx(fe.n_dofs_per_cell());
  for (const auto& cell : bar.continuum->dof_handler().active_cell_iterators()) {
    cell->get_dof_indices(idx);
    for (unsigned i = 0; i < idx.size(); ++i)
      bar.continuum->velocity()[idx[i]] =
          0.01 *
          field(support.at(idx[i])[0], static_cast<int>(fe.system_to_component_index(i).first));
  }
}

TEST(HybridBar, ConservesMomentumWithNoLoad) {
  BarSpec s;
  s.lattice_constants = false;
  Bar bar(s);
  bar.couple();
  const double dt = 0.9 * bar.stable_step().undamped;
  bar.assemble(dt);
  start_smoothly(bar);
  bar.model->step();
  const dem::Vec3 p0 = bar.model->momentum();
  for (int n = 0; n < 2000; ++n)
    bar.model->step();
  const dem::Vec3 p1 = bar.model->momentum();
  std::printf("[ measured ] momentum (%.6e, %.6e, %.6e) -> (%.6e, %.6e, %.6e) kg m/s\n", p0.x, p0.y,
              p0.z, p1.x, p1.y, p1.z);
  EXPECT_LT((p1 - p0).norm(), 1e-10 * p0.norm());
}

struct EnergyRun {
  double drift = 0.0;    ///< (E_end - E_0) / E_0
  double max_dev = 0.0;  ///< max |E - E0| / E0
  double residual = 0.0; ///< constraint's displacement residual at the end, m
};

EnergyRun run_undamped(MultiplierKind kind, OverlapRotations rot, unsigned steps) {
  BarSpec s;
  s.kind = kind;
  s.rotations = rot;
  Bar bar(s);
  bar.couple();
  const double dt = 0.9 * bar.stable_step().undamped;
  bar.assemble(dt);
  start_smoothly(bar);
  bar.model->step();
  const double E0 = bar.model->leapfrog_energy();
  EnergyRun r;
  double E = E0;
  for (unsigned n = 0; n < steps; ++n) {
    bar.model->step();
    E = bar.model->leapfrog_energy();
    r.max_dev = std::max(r.max_dev, std::abs(E - E0) / E0);
  }
  r.drift = (E - E0) / E0;
  r.residual = bar.handshake->displacement_residual(bar.particles->particles(),
                                                    bar.continuum->displacement());
  return r;
}

TEST(HybridBar, FullMultipliersConserveTheLeapfrogInvariant) {
  for (auto rot : {OverlapRotations::free, OverlapRotations::tied}) {
    const EnergyRun full = run_undamped(MultiplierKind::full, rot, 10000);
    std::printf("[ measured ] full, %s rotations, 10^4 undamped steps: energy drift %.2e, max "
                "deviation %.2e, displacement residual %.2e m\n",
                coupling::name(rot), full.drift, full.max_dev, full.residual);
    EXPECT_LT(full.max_dev, 1e-3);
    EXPECT_LT(full.residual, 1e-15);
  }
  const EnergyRun lumped = run_undamped(MultiplierKind::lumped, OverlapRotations::free, 10000);
  std::printf("[ measured ] lumped, 10^4 undamped steps: energy drift %.2e, displacement "
              "residual %.2e m\n",
              lumped.drift, lumped.residual);
  EXPECT_LT(lumped.drift, 0.0) << "the lumped correction can only take energy out";
}

// Grows or not: the largest speed of any dof over 3000 steps against that of the small random
// start (stable: of order one; unstable: without bound, until the state overflows or, past the
// unbreakable bonds' 1e30 Pa, the lattice flies apart at a constant speed).
double growth(const BarSpec& s, double factor) {
  Bar bar(s);
  bar.couple();
  const auto b = bar.stable_step();
  bar.assemble(factor * b.undamped, true);
  std::mt19937 gen(3);
  std::normal_distribution<double> n01;
  auto& p = bar.particles->particles();
  for (double& v : p.v)
    v = 1e-3 * n01(gen);
  for (double& w : p.w) // the balls' spins too: twisting modes meet no translation
    w = 1e-3 / radius * n01(gen);
  for (auto& v : bar.continuum->velocity())
    v = 1e-3 * n01(gen);
  // The fastest dof of either model (a NaN counts as unbounded).
  const auto speed = [&] {
    double a = 0.0;
    for (double v : p.v)
      a = std::isfinite(v) ? std::max(a, std::abs(v)) : std::numeric_limits<double>::infinity();
    for (double w : p.w)
      a = std::isfinite(w) ? std::max(a, radius * std::abs(w))
                           : std::numeric_limits<double>::infinity();
    for (const double v : bar.continuum->velocity())
      a = std::isfinite(v) ? std::max(a, std::abs(v)) : std::numeric_limits<double>::infinity();
    return a;
  };
  const double start = speed();
  double peak = 0.0;
  try {
    for (int n = 0; n < 3000; ++n) {
      bar.model->step();
      peak = std::max(peak, speed());
    }
  } catch (const std::runtime_error&) { // the state overflowed: it grew without bound
    return std::numeric_limits<double>::infinity();
  }
  return peak / start;
}

double growth(MultiplierKind kind, double factor) {
  BarSpec s;
  s.kind = kind;
  return growth(s, factor);
}

TEST(HybridBar, CoupledStepBoundIsSharp) {
  const double below = growth(MultiplierKind::full, 0.97),
               above = growth(MultiplierKind::full, 1.05);
  std::printf("[ measured ] full: amplitude x %.3g at 0.97 of the coupled bound, x %.3g at 1.05\n",
              below, above);
  EXPECT_LT(below, 10.0);
  EXPECT_GT(above, 1e6);
}

// The coupled system's stability matrix: E1/E2 = 50, elements of 1 to 8 ball spacings, overlaps
// from one element to 8 spacings. Full multipliers, weight floors 1e-3 and 0.5: at the automatic
// step (Solver/safety factor 0.8 of the coupled bound) every case stays bounded over 3000
// undamped steps from random velocities and spins, and at 1.1 x the bound every case grows
// (with elements of one spacing the floor-weighted nodes set the bound, from 2 spacings on the
// lattice's own modes).
// Lumped multipliers are not the projection the bound is found for: with floors of 1e-3 and 1e-2
// they grow even at 0.3 x the bound, so the hybrid model takes them only with a floor of 0.25 or
// more (Coupling/weight floor), where every case is bounded at the automatic step.
TEST(HybridBar, StabilityMatrixStiffAnisotropy) {
  OrthotropicElasticConstants m;
  m.E1 = 50e9;
  m.E2 = m.E3 = 1e9;
  m.G12 = m.G13 = m.G23 = 0.5e9;
  m.nu12 = 0.3;
  int cases = 0;
  for (int e : {1, 2, 4, 8})
    for (int w : e == 8 ? std::vector<int>{8} : std::vector<int>{e, 8}) {
      for (auto [kind, floor] :
           std::vector<std::pair<MultiplierKind, double>>{{MultiplierKind::full, 1e-3},
                                                          {MultiplierKind::full, 0.5},
                                                          {MultiplierKind::lumped, 0.25},
                                                          {MultiplierKind::lumped, 0.5}}) {
        BarSpec s;
        s.material = m;
        s.length = 60e-3;
        s.band = 12e-3;
        s.element = e * spacing;
        s.overlap = w * spacing;
        s.floor = floor;
        s.kind = kind;
        const double at_auto = growth(s, 0.8);
        const bool binds = kind == MultiplierKind::full;
        const double above = binds ? growth(s, 1.1) : 0.0;
        char at_above[48] = "";
        if (binds)
          std::snprintf(at_above, sizeof at_above, ", x %.3g at 1.1", above);
        std::printf("[ measured ] elements %d, overlap %d, floor %g, %s: amplitude x %.3g at 0.8 "
                    "of the bound%s\n",
                    e, w, floor, coupling::name(kind), at_auto, at_above);
        // Bounded: the conserved energy caps a ball's speed; it gathers in the floor-weighted balls
        // at most by the root of their mass ratio to the rest (30 at a floor of 1e-3). Unstable
        // growth is exponential (1e33 and more here).
        EXPECT_LT(at_auto, 30.0);
        if (binds) {
          EXPECT_GT(above, 1e3);
        }
        ++cases;
      }
    }
  EXPECT_GE(cases, 28);
}

} // namespace
