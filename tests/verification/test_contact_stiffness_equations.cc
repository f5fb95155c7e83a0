// The contact-stiffness calibration against the energy it is derived from.
//
// Eq. 6 and Eq. 8 are the paper's algebra; affine_lattice_stiffness() computes the lattice's
// macroscopic stiffness independently, straight from the strain energy of its springs (Eq. 1-3).
// These tests check (i) that Eq. 6 as coded is that energy match, (ii) that the springs each
// lattice gets satisfy all nine equations, (iii) that the 2D reduction is Eq. 7, and (iv) that
// materials a lattice cannot represent are refused.
#include "common/errors.h"
#include "dem/contact_stiffness.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <random>

using namespace fdem;
using namespace fdem::dem;

namespace {
constexpr double R = 0.64e-3;

double max_relative_difference(const Voigt6& A, const Voigt6& B) {
  return (A - B).cwiseAbs().maxCoeff() / B.cwiseAbs().maxCoeff();
}

SpringConstants random_springs(LatticeKind kind, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(1e6, 1e7);
  SpringConstants k;
  for (auto c : all_bond_classes)
    if (lattice_has_class(kind, c)) {
      k.kn[static_cast<int>(c)] = u(gen);
      k.ks[static_cast<int>(c)] = u(gen);
    }
  return k;
}
} // namespace

TEST(ContactStiffnessEquations, Eq6IsTheAffineEnergyMatchOfThe19BallUnit) {
  // For arbitrary springs, the nine Eq. 6 left-hand sides are delta times the affine stiffness.
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto k = random_springs(LatticeKind::full, seed);
    const Voigt6 C = affine_lattice_stiffness(LatticeKind::full, k, R);
    const auto b = eq6_balance(k, C, 2 * R);
    EXPECT_LT(b.relative_residual(), 1e-13) << "seed " << seed;
    // the lattice is orthotropic in its axes: no normal-shear or shear-shear coupling
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        if ((i < 3) != (j < 3) || (i >= 3 && j >= 3 && i != j)) {
          EXPECT_NEAR(C(i, j), 0.0, 1e-12 * C.norm());
        }
  }
}

TEST(ContactStiffnessEquations, PaperLatticeSatisfiesAllNineEquationsForThePapersMaterial) {
  const auto k =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  const auto& b = k.balance_against_material;
  std::cout << "paper lattice, EXTREN 500: Eq. 6 relative residual " << b.relative_residual()
            << "\n";
  EXPECT_LT(b.relative_residual(), 1e-14);
  EXPECT_TRUE(k.notes.empty());
  // and the affine stiffness of the lattice is the material's Voigt stiffness, entry by entry
  const Voigt6 C_lattice = affine_lattice_stiffness(LatticeKind::paper, k.springs, R);
  EXPECT_LT(max_relative_difference(C_lattice, test_materials::extren500().stiffness()), 1e-14);
  // Eq. 8's shear assumption
  EXPECT_DOUBLE_EQ(k.springs.shear(BondClass::xx), k.springs.shear(BondClass::xy));
  EXPECT_DOUBLE_EQ(k.springs.shear(BondClass::yy), k.springs.shear(BondClass::xy));
}

TEST(ContactStiffnessEquations, FullLatticeSatisfiesAllNineEquations) {
  for (const auto& m : {test_materials::extren500(), test_materials::general_orthotropic()}) {
    const auto k = calibrate_contact_stiffness(m, {LatticeKind::full, R, 1.0});
    const auto& b = k.balance_against_material;
    std::cout << "full lattice, " << m.describe() << ": Eq. 6 relative residual "
              << b.relative_residual() << "\n";
    EXPECT_LT(b.relative_residual(), 1e-14);
    for (int row = 0; row < 9; ++row)
      EXPECT_NEAR(b.lhs[row], b.rhs[row], 1e-13 * 2 * R * m.stiffness().maxCoeff()) << row;
    const Voigt6 C_lattice = affine_lattice_stiffness(LatticeKind::full, k.springs, R);
    EXPECT_LT(max_relative_difference(C_lattice, m.stiffness()), 1e-14);
    for (auto c : all_bond_classes) {
      EXPECT_GT(k.springs.normal(c), 0.0) << name(c);
      EXPECT_GT(k.springs.shear(c), 0.0) << name(c);
    }
    // the stated assumptions (A1) and (A2)
    EXPECT_DOUBLE_EQ(k.springs.shear(BondClass::xx), k.springs.shear(BondClass::xy));
    EXPECT_DOUBLE_EQ(k.springs.shear(BondClass::yy), k.springs.shear(BondClass::xy));
    EXPECT_NEAR(0.5 * (k.springs.shear(BondClass::xz) + k.springs.shear(BondClass::yz)),
                k.springs.shear(BondClass::xy), 1e-9 * k.springs.shear(BondClass::xy));
  }
}

TEST(ContactStiffnessEquations, FullLatticeKeepsCubicSymmetryForAnIsotropicSolid) {
  const double E = 10e9, nu = 0.15; // a lattice with shear springs needs nu < 1/4
  const auto k =
      calibrate_contact_stiffness(test_materials::isotropic(E, nu), {LatticeKind::full, R, 1.0});
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  for (auto c : all_bond_classes)
    EXPECT_NEAR(k.springs.shear(c), 0.4 * 2 * R * (mu - lambda), 1e-9 * E * R) << name(c);
  EXPECT_NEAR(k.springs.normal(BondClass::xx), k.springs.normal(BondClass::zz), 1e-9 * E * R);
  EXPECT_NEAR(k.springs.normal(BondClass::xy), k.springs.normal(BondClass::yz), 1e-9 * E * R);
}

TEST(ContactStiffnessEquations, ReductionTo2DIsEq7) {
  // Rows 1, 2, 4 and 9 of Eq. 6 with every z-related spring zero are Eq. 7.
  auto k = random_springs(LatticeKind::full, 42);
  for (auto c : {BondClass::zz, BondClass::xz, BondClass::yz})
    k.kn[static_cast<int>(c)] = k.ks[static_cast<int>(c)] = 0.0;
  const Voigt6 C = test_materials::general_orthotropic().stiffness();
  const auto e6 = eq6_balance(k, C, 2 * R);
  const auto e7 = eq7_balance(k, C, 2 * R);
  const int rows[4] = {0, 1, 3, 8};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(e6.lhs[rows[i]], e7.lhs[i]);
    EXPECT_DOUBLE_EQ(e6.rhs[rows[i]], e7.rhs[i]);
  }
  // The planar 9-disc lattice obeys Eq. 7 in its own right (energy, not algebra) ...
  const Voigt6 C_planar = affine_planar_lattice_stiffness(k, R);
  const auto e7_planar = eq7_balance(k, C_planar, 2 * R);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(e7_planar.lhs[i], e7_planar.rhs[i], 1e-12 * e7_planar.rhs[i]) << i;
  // ... and the paper's Eq. 8 springs solve Eq. 7 for the paper's in-plane constants.
  const auto paper =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  const auto e7_paper = eq7_balance(paper.springs, paper.target_stiffness, 2 * R);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(e7_paper.lhs[i], e7_paper.rhs[i], 1e-12 * e7_paper.rhs[0]) << i;
}

TEST(ContactStiffnessEquations, StiffnessScalesWithRadius) {
  // Springs grow with R (k = delta * c), per-area stiffness falls as 1/R.
  const auto a =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  const auto b =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, 2 * R, 1.0});
  for (auto c : {BondClass::xx, BondClass::zz, BondClass::xy}) {
    EXPECT_NEAR(b.springs.normal(c), 2 * a.springs.normal(c), 1e-9 * a.springs.normal(c));
    const int i = static_cast<int>(c);
    EXPECT_NEAR(b.normal_per_area[i], 0.5 * a.normal_per_area[i], 1e-9 * a.normal_per_area[i]);
  }
}

TEST(ContactStiffnessEquations, PaperLatticeSaysWhatItIgnores) {
  const auto k = calibrate_contact_stiffness(test_materials::general_orthotropic(),
                                             {LatticeKind::paper, R, 1.0});
  ASSERT_EQ(k.notes.size(), 2u);
  EXPECT_NE(k.notes[0].find("out-of-plane Poisson"), std::string::npos);
  EXPECT_NE(k.notes[1].find("G13"), std::string::npos);
  EXPECT_GT(k.balance_against_material.relative_residual(), 1e-3); // and the residual shows it
}

TEST(ContactStiffnessEquations, RefusesAMaterialTheLatticeCannotRepresent) {
  auto m = test_materials::extren500();
  m.G12 = 1.5e9; // c66 = 1.5 GPa < c12 = 1.72 GPa: the shear springs would be negative
  for (auto kind : {LatticeKind::paper, LatticeKind::full}) {
    try {
      calibrate_contact_stiffness(m, {kind, R, 1.0});
      ADD_FAILURE() << "no refusal for " << name(kind);
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("cannot represent"), std::string::npos) << msg;
      EXPECT_NE(msg.find("(c66 - c12)"), std::string::npos) << msg;
      EXPECT_NE(msg.find("c66 = 1.5"), std::string::npos) << msg;
      EXPECT_NE(msg.find("c12 = 1.72"), std::string::npos) << msg;
    }
  }
  // Isotropic with nu > 1/4 has mu < lambda: no positive shear spring exists in either lattice.
  EXPECT_THROW(
      calibrate_contact_stiffness(test_materials::isotropic(1e9, 0.3), {LatticeKind::full, R, 1.0}),
      InputError);
  // Never clamped: an exactly zero spring is refused too (c66 = c12).
  m = test_materials::extren500();
  m.G12 = test_materials::extren500().stiffness()(0, 1);
  EXPECT_THROW(calibrate_contact_stiffness(m, {LatticeKind::paper, R, 1.0}), InputError);
}

TEST(ContactStiffnessEquations, RefusesNonPositiveRadius) {
  EXPECT_THROW(
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, 0.0, 1.0}),
      InputError);
  EXPECT_THROW(
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, -1.0}),
      InputError);
}
