#include "common/elastic_constants.h"
#include "common/errors.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

using namespace fdem;

TEST(ElasticConstants, IsotropicStiffnessHasLameForm) {
  const double E = 70e9, nu = 0.3;
  const Voigt6 C = test_materials::isotropic(E, nu).stiffness();
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double mu = E / (2 * (1 + nu));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(C(i, i), lambda + 2 * mu, 1e-9 * E);
    EXPECT_NEAR(C(i + 3, i + 3), mu, 1e-9 * E);
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_NEAR(C(i, j), lambda, 1e-9 * E);
      }
    }
  }
}

TEST(ElasticConstants, StiffnessInvertsCompliance) {
  const auto m = test_materials::general_orthotropic();
  const Voigt6 product = m.stiffness() * m.compliance();
  EXPECT_LT((product - Voigt6::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ElasticConstants, PaperMaterialGivesThePapersCij) {
  // targets.md: c11 = E1/(1-m), c22 = E2/(1-m), c12 = 0.303 E2/(1-m), c33 = E3, c44 = G23,
  // c66 = G12 with m = 0.303^2 E2/E1: the nu13 = nu23 = 0 stiffness.
  const auto m = test_materials::extren500();
  const Voigt6 C = m.stiffness();
  const double d = 1.0 - 0.303 * 0.303 * m.E2 / m.E1;
  const double tol = 1e-13 * m.E1; // round-off of the 6x6 inversion
  EXPECT_NEAR(C(0, 0), m.E1 / d, tol);
  EXPECT_NEAR(C(1, 1), m.E2 / d, tol);
  EXPECT_NEAR(C(0, 1), 0.303 * m.E2 / d, tol);
  EXPECT_NEAR(C(2, 2), m.E3, tol);
  EXPECT_NEAR(C(0, 2), 0.0, tol);
  EXPECT_NEAR(C(3, 3), m.G23, tol);
  EXPECT_NEAR(C(5, 5), m.G12, tol);
  EXPECT_NEAR(m.nu21(), 0.303 * 5.52 / 17.46, 1e-15);
}

TEST(ElasticConstants, TransverselyIsotropicShorthandIsSymmetricInTheTransversePlane) {
  TransverselyIsotropicConstants t{140e9, 10e9, 5e9, 0.3, 0.45};
  const auto m = t.to_orthotropic();
  EXPECT_DOUBLE_EQ(m.G23, 10e9 / (2 * 1.45));
  const Voigt6 C = m.stiffness();
  EXPECT_NEAR(C(1, 1), C(2, 2), 1e-6 * C(1, 1));
  EXPECT_NEAR(C(0, 1), C(0, 2), 1e-6 * C(1, 1));
  EXPECT_NEAR(C(4, 4), C(5, 5), 1e-6 * C(1, 1));
  // isotropy in the y-z plane: c44 = (c22 - c23) / 2
  EXPECT_NEAR(C(3, 3), 0.5 * (C(1, 1) - C(1, 2)), 1e-6 * C(1, 1));
}

namespace {
std::string refusal(const OrthotropicElasticConstants& m) {
  try {
    m.check_admissible();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST(ElasticConstants, RefusesNonPositiveModulusByName) {
  auto m = test_materials::extren500();
  m.G13 = -1e9;
  const auto msg = refusal(m);
  EXPECT_NE(msg.find("G13 = -1e+09"), std::string::npos) << msg;
  m = test_materials::extren500();
  m.E2 = 0.0;
  EXPECT_NE(refusal(m).find("E2 = 0"), std::string::npos);
}

TEST(ElasticConstants, RefusesPoissonRatioBeyondSqrtOfModulusRatio) {
  auto m = test_materials::extren500();
  m.nu12 = 1.9; // sqrt(E1/E2) = 1.778
  const auto msg = refusal(m);
  EXPECT_NE(msg.find("nu12 = 1.9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sqrt(Ei/Ej) = 1.778"), std::string::npos) << msg;
}

TEST(ElasticConstants, RefusesIndefiniteCompliance) {
  // nu = 0.5 is the incompressible limit: det = 1 - 3 nu^2 - 2 nu^3 = 0, not positive.
  const auto msg = refusal(test_materials::isotropic(1e9, 0.5));
  EXPECT_NE(msg.find("must be positive for a positive definite compliance"), std::string::npos)
      << msg;
  EXPECT_TRUE(refusal(test_materials::isotropic(1e9, 0.49)).empty());
  EXPECT_THROW(test_materials::isotropic(1e9, 0.5).stiffness(), InputError);
}
