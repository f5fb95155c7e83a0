#include "dem/spring_bolt_estimate.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace fdem::dem {

double HuthFlexibility::flexibility() const {
  const double n = 1.0; // single shear
  return std::pow((t1 + t2) / (2.0 * d), a) * (b / n) *
         (1.0 / (t1 * E1) + 1.0 / (n * t2 * E2) + 1.0 / (2.0 * t1 * Eb) +
          1.0 / (2.0 * n * t2 * Eb));
}

std::vector<double> spring_bolt_shares(const SpringBoltJoint& j) {
  const unsigned n = j.columns;
  if (n == 0)
    throw std::invalid_argument("spring_bolt_shares: no bolt column");
  if (n == 1)
    return {1.0};
  if (!(j.pitch > 0.0) || !(j.EA_upper > 0.0) || !(j.EA_lower > 0.0) ||
      !(j.bolt_flexibility >= 0.0) || j.rows == 0)
    throw std::invalid_argument("spring_bolt_shares: the pitch, the plates' stiffness and the "
                                "rows must be positive, the flexibility not negative");
  const double c = j.bolt_flexibility / j.rows; // a column's
  // Rows 0 .. n-2: compatibility between columns i and i+1; row n-1: equilibrium.
  std::vector<std::vector<double>> A(n, std::vector<double>(n + 1, 0.0));
  for (unsigned i = 0; i + 1 < n; ++i) {
    A[i][i + 1] += c;
    A[i][i] -= c;
    for (unsigned k = 0; k < n; ++k)
      A[i][k] -= k <= i ? j.pitch / j.EA_upper : -j.pitch / j.EA_lower;
  }
  for (unsigned k = 0; k < n; ++k)
    A[n - 1][k] = 1.0;
  A[n - 1][n] = 1.0;
  // Gaussian elimination with partial pivoting.
  for (unsigned col = 0; col < n; ++col) {
    unsigned pivot = col;
    for (unsigned r = col + 1; r < n; ++r)
      if (std::abs(A[r][col]) > std::abs(A[pivot][col]))
        pivot = r;
    std::swap(A[col], A[pivot]);
    for (unsigned r = 0; r < n; ++r) {
      if (r == col)
        continue;
      const double f = A[r][col] / A[col][col];
      for (unsigned k = col; k <= n; ++k)
        A[r][k] -= f * A[col][k];
    }
  }
  std::vector<double> shares(n);
  for (unsigned i = 0; i < n; ++i)
    shares[i] = A[i][n] / A[i][i];
  return shares;
}

} // namespace fdem::dem
