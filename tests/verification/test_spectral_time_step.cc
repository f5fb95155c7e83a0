// The Lanczos stable step (dem/spectral_time_step.h): the mass-scaled stiffness against analytic
// two-body eigenvalues and against a dense eigensolver, the largest eigenvalue against the
// Gershgorin bound, and the step itself against the engine's own dynamics: just below it an
// assembly stays bounded, just above it the highest mode grows, undamped (2 / omega_max) and with
// PFC's local damping (2 / sqrt((1 + alpha) omega_max^2)), in a plate block and in a lap joint
// with its bolt and contacts.
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/lap_joint_model.h"
#include "dem/plate_lattice.h"
#include "dem/spectral_time_step.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace fdem;
using namespace fdem::dem;

namespace {

// Two balls at rest on the x axis, 2R apart.
Particles two_balls(double m1, double m2, double R) {
  Particles p;
  p.add(0.0, 0.0, 0.0, R, m1, 0.4 * m1 * R * R, 0);
  p.add(2.0 * R, 0.0, 0.0, R, m2, 0.4 * m2 * R * R, 0);
  return p;
}

Eigen::MatrixXd dense(const MassScaledStiffness& A) {
  const auto n = static_cast<Eigen::Index>(A.size());
  Eigen::MatrixXd D(n, n);
  std::vector<double> e(A.size(), 0.0), col;
  for (Eigen::Index c = 0; c < n; ++c) {
    e[static_cast<std::size_t>(c)] = 1.0;
    A.apply(e, col);
    e[static_cast<std::size_t>(c)] = 0.0;
    for (Eigen::Index r = 0; r < n; ++r)
      D(r, c) = col[static_cast<std::size_t>(r)];
  }
  return D;
}

BondStrengths unbreakable() {
  BondStrengths never;
  for (auto& s : never.by_class)
    s = {1e30, 1e30, 0.0};
  never.interlaminar = {1e30, 1e30, 0.0};
  return never;
}

struct Block {
  PlateLattice lattice;
  std::vector<BondType> types;
};

Block plate_block(double Lx, double Ly, unsigned layers) {
  const double R = 0.5e-3;
  LatticeSpec spec;
  spec.layers = layers;
  spec.laminae = 1;
  Block b{build_plate_lattice({Lx, Ly, 2.0 * R * layers, 0.0}, spec, 1800.0), {}};
  const auto k =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  b.types = make_bond_types(k, unbreakable());
  return b;
}

// Random velocities and spins, then `steps` steps at dt: true if the kinetic energy ever exceeds
// 10^3 times its start (or a value goes non-finite).
bool grows(BondedParticleSimulation& sim, std::size_t steps) {
  const double e0 = sim.kinetic_energy();
  try {
    for (std::size_t n = 0; n < steps; ++n) {
      sim.step();
      if (!(sim.kinetic_energy() < 1e3 * e0))
        return true;
    }
  } catch (const std::runtime_error&) {
    return true;
  }
  return false;
}

void randomise(Particles& p, double R) {
  std::mt19937 gen(11);
  std::normal_distribution<double> n01;
  for (std::size_t q = 0; q < p.size(); ++q)
    for (int d = 0; d < 3; ++d) {
      p.v[3 * q + d] = 1e-3 * n01(gen);
      p.w[3 * q + d] = 1e-3 / R * n01(gen);
    }
}

} // namespace

TEST(MassScaledStiffness, TwoBodiesGiveTheReducedMassEigenvalues) {
  // A normal spring kn and shear springs ks between a ball (m) and a rigid body (M) at their
  // centres: lambda = k (1/m + 1/M) for each direction; the rest are rigid motions (0).
  const double m = 2e-3, M = 0.5, R = 1e-3, kn = 3e6, ks = 1e6;
  Particles p;
  p.add(0.0, 0.0, 0.0, R, m, 0.4 * m * R * R, 0);
  MassScaledStiffness A(p);
  const auto body = A.add_rigid_body(M, 1e-6, 4e-6, {0.0, 0.0, 1.0});
  A.add_springs(0, body, {1.0, 0.0, 0.0}, {}, {}, kn, ks);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense(A)).eigenvalues();
  EXPECT_NEAR(ev[11], kn * (1.0 / m + 1.0 / M), 1e-9 * ev[11]);
  EXPECT_NEAR(ev[10], ks * (1.0 / m + 1.0 / M), 1e-9 * ev[11]);
  EXPECT_NEAR(ev[9], ks * (1.0 / m + 1.0 / M), 1e-9 * ev[11]);
  EXPECT_NEAR(ev[8], 0.0, 1e-9 * ev[11]);
  const EigenvalueEstimate e = largest_eigenvalue(A);
  EXPECT_NEAR(e.ritz, kn * (1.0 / m + 1.0 / M), 1e-9 * ev[11]);
  EXPECT_LT(e.residual, 1e-6 * e.ritz);
}

TEST(MassScaledStiffness, TwistAndBendingSeeTheBodysAxialAndTransverseInertia) {
  // Rotational springs only, between a ball (I) and a body with axial Ia (about z) and
  // transverse It: twist about z gives kt (1/I + 1/Ia), bending about x and y kb (1/I + 1/It).
  const double m = 2e-3, R = 1e-3, I = 0.4 * m * R * R, Ia = 1e-7, It = 5e-7;
  const double kt = 2.0, kb = 3.0;
  Particles p;
  p.add(0.0, 0.0, 0.0, R, m, I, 0);
  MassScaledStiffness A(p);
  const auto body = A.add_rigid_body(1.0, Ia, It, {0.0, 0.0, 1.0});
  A.add_springs(0, body, {0.0, 0.0, 1.0}, {}, {}, 0.0, 0.0, kt, kb);
  Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense(A)).eigenvalues();
  std::vector<double> expected = {kt * (1.0 / I + 1.0 / Ia), kb * (1.0 / I + 1.0 / It),
                                  kb * (1.0 / I + 1.0 / It)};
  std::sort(expected.begin(), expected.end());
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(ev[9 + c], expected[static_cast<std::size_t>(c)], 1e-9 * expected[2]);
}

TEST(MassScaledStiffness, ALeverArmCouplesTranslationAndRotation) {
  // Two equal balls with a shear spring ks at the contact point midway (ra = R x, rb = -R x):
  // the antisymmetric shear mode with rotation has the eigenvalue
  // ks (2/m + 2 R^2 / I) = ks (2 + 5) / m for a sphere (I = 0.4 m R^2).
  const double m = 1e-3, R = 1e-3, ks = 1e6;
  const Particles p = two_balls(m, m, R);
  MassScaledStiffness A(p);
  A.add_springs(0, 1, {1.0, 0.0, 0.0}, {R, 0.0, 0.0}, {-R, 0.0, 0.0}, 0.0, ks);
  const Eigen::MatrixXd D = dense(A);
  EXPECT_LT((D - D.transpose()).norm(), 1e-12 * D.norm());
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D).eigenvalues();
  EXPECT_NEAR(ev[11], ks * 7.0 / m, 1e-9 * ev[11]);
}

TEST(MassScaledStiffness, LanczosFindsTheDenseLargestEigenvalueOfAPlateBlock) {
  // A 6 x 4 x 2 block of the 19-ball lattice: symmetric, positive semi-definite, its largest
  // eigenvalue found by Lanczos to the tolerance, below the Gershgorin bound.
  const Block b = plate_block(6e-3, 4e-3, 2);
  const auto& p = b.lattice.particles;
  MassScaledStiffness A(p);
  A.add_bonds(p, b.lattice.bonds, b.types, 0.0, 0.0);
  EXPECT_EQ(A.n_spring_sets(), b.lattice.bonds.size());
  const Eigen::MatrixXd D = dense(A);
  EXPECT_LT((D - D.transpose()).norm(), 1e-12 * D.norm());
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D).eigenvalues();
  const double lambda = ev[ev.size() - 1];
  EXPECT_GT(ev[0], -1e-9 * lambda);
  const EigenvalueEstimate e = largest_eigenvalue(A, 400, 1e-8);
  EXPECT_LE(e.ritz, lambda * (1.0 + 1e-10));
  EXPECT_NEAR(e.ritz, lambda, 1e-6 * lambda);
  EXPECT_GE(e.upper(), lambda * (1.0 - 1e-10));
  const auto g = compute_stable_time_step(p, b.lattice.bonds, b.types, 0.0, 0.0);
  const double gershgorin = 4.0 / (g.critical * g.critical);
  EXPECT_GT(gershgorin, lambda);
  std::printf("6 x 4 x 2 block: lambda_max %.4e 1/s^2, Gershgorin %.4e (%.2f x), Lanczos %u "
              "iterations\n",
              lambda, gershgorin, gershgorin / lambda, e.iterations);
}

TEST(LanczosStableStep, TheEngineIsStableJustBelowItAndUnstableJustAbove) {
  // The engine's own force law and integrator, a 16 x 6 x 3 block with random velocities:
  // undamped, 0.97 x 2 / omega_max runs 10^4 steps bounded and 1.03 x grows; with local damping
  // 0.7 the limit is 2 / sqrt(1.7 omega_max^2), 0.77 x the undamped one, and the same holds
  // around it (so the undamped limit would not be safe with damping).
  const double R = 0.5e-3;
  for (const double alpha : {0.0, 0.7}) {
    Block b = plate_block(16 * 2 * R, 6 * 2 * R, 3);
    auto& p = b.lattice.particles;
    StableTimeStep s = compute_stable_time_step(p, b.lattice.bonds, b.types, 0.0, 0.0);
    MassScaledStiffness A(p);
    A.add_bonds(p, b.lattice.bonds, b.types, 0.0, 0.0);
    refine_with_lanczos(s, A, alpha);
    EXPECT_TRUE(s.lanczos);
    if (alpha == 0.0) { // the Gershgorin bound overestimates lambda_max (1.4 x in this block)
      EXPECT_GT(s.critical, 1.1 * s.gershgorin_critical);
    }
    randomise(p, R);
    for (const double f : {0.97, 1.03}) {
      SimulationSettings ss;
      ss.time_step = f * s.critical;
      ss.local_damping = alpha;
      BondedParticleSimulation sim(p, b.lattice.bonds, b.types, ss);
      const bool unstable = grows(sim, 10000);
      EXPECT_EQ(unstable, f > 1.0) << "alpha " << alpha << ", " << f << " x the Lanczos step";
    }
  }
}

TEST(LanczosStableStep, AJointWithItsBoltAndContactsIsStableJustBelowIt) {
  // The lap joint (2 layers, 2 laminae) with the bolt, the washers and the plate-on-plate
  // contacts in the operator: its step is well above the Gershgorin one (which counts the bolt's
  // contacts conservatively), the engine with the bolt and contacts stays bounded at 0.97 x it
  // and the highest mode grows at 1.05 x, under PFC's local damping 0.7.
  const LapJointGeometry g{0.040, 0.0064, 0.010, 0.050, 0.086};
  LatticeSpec spec;
  spec.layers = 2;
  spec.laminae = 2;
  const double R = g.thickness / (2.0 * spec.layers);
  const auto k =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  const auto types = make_bond_types(k, unbreakable());
  const double kn_c = types[bond_type_index(BondClass::yy, false)].kn_area;
  const LinearContactCoefficients contact{kn_c, 0.5 * kn_c, 0.5};
  const double alpha = 0.7;
  for (const double f : {0.97, 1.05}) {
    LapJointModel m = build_lap_joint_model(g, spec, 1800.0, types, contact, {0.02, 0.03, 0.5},
                                            StableStepMethod::lanczos, alpha);
    EXPECT_TRUE(m.stable.lanczos);
    EXPECT_EQ(m.bolt_mass_scale, 1.0);
    EXPECT_GT(m.stable.critical, 1.1 * m.stable.gershgorin_critical);
    auto& p = m.lattice.particles;
    randomise(p, R);
    SimulationSettings ss;
    ss.time_step = f * m.stable.critical;
    ss.local_damping = alpha;
    ss.contact = contact;
    ss.verlet_skin = 0.2 * R;
    BondedParticleSimulation sim(p, m.lattice.bonds, types, ss);
    sim.add_body(m.bolts[0].get());
    EXPECT_EQ(grows(sim, 4000), f > 1.0) << f << " x the Lanczos step";
  }
}
