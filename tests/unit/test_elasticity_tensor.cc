#include "fem/orthotropic_elasticity.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

// sigma = C : eps with the rank-4 tensor must equal the Voigt product with engineering strains.
TEST(ElasticityTensor, MatchesTheVoigtProduct) {
  const fdem::Voigt6 C = fdem::test_materials::general_orthotropic().stiffness();
  const auto T = fdem::fem::elasticity_tensor(C);
  dealii::SymmetricTensor<2, 3> eps;
  eps[0][0] = 1e-3;
  eps[1][1] = -2e-4;
  eps[2][2] = 3e-4;
  eps[1][2] = 5e-4;
  eps[0][2] = -7e-4;
  eps[0][1] = 1.1e-3;
  Eigen::Matrix<double, 6, 1> e;
  e << eps[0][0], eps[1][1], eps[2][2], 2 * eps[1][2], 2 * eps[0][2], 2 * eps[0][1];
  const Eigen::Matrix<double, 6, 1> s = C * e;
  const dealii::SymmetricTensor<2, 3> sigma = T * eps;
  const double tol = 1e-12 * C.norm() * 1e-3;
  EXPECT_NEAR(sigma[0][0], s(0), tol);
  EXPECT_NEAR(sigma[1][1], s(1), tol);
  EXPECT_NEAR(sigma[2][2], s(2), tol);
  EXPECT_NEAR(sigma[1][2], s(3), tol);
  EXPECT_NEAR(sigma[0][2], s(4), tol);
  EXPECT_NEAR(sigma[0][1], s(5), tol);
  // and the energy densities agree
  EXPECT_NEAR(0.5 * (eps * T * eps), 0.5 * e.dot(C * e), 1e-12 * e.dot(C * e));
}
