#include "common/lanczos.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>

namespace fdem {

std::vector<double> lanczos_start_draws(std::size_t count) {
  std::vector<double> v(count);
  std::mt19937_64 gen(20261216);
  std::normal_distribution<double> n01;
  for (double& c : v)
    c = n01(gen);
  return v;
}

EigenvalueEstimate largest_eigenvalue(std::size_t n,
                                      const LinearOperator& A,
                                      unsigned max_iterations,
                                      double tolerance,
                                      const std::function<void(std::vector<double>&)>& project,
                                      const LanczosVectors& vectors) {
  EigenvalueEstimate e;
  const auto dot = [&](const std::vector<double>& x, const std::vector<double>& y) {
    if (vectors.dot)
      return vectors.dot(x, y);
    double s = 0.0;
    for (std::size_t q = 0; q < x.size(); ++q)
      s += x[q] * y[q];
    return s;
  };
  std::vector<double> ones(n, 1.0);
  const double n_all = vectors.dot ? vectors.dot(ones, ones) : static_cast<double>(n);
  if (n_all == 0.0)
    return e;
  std::vector<double> v(n), v_old(n, 0.0), w(n);
  if (vectors.start)
    vectors.start(v);
  else
    v = lanczos_start_draws(n);
  if (project)
    project(v);
  const double norm = dot(v, v);
  if (!(norm > 0.0))
    return e;
  for (double& c : v)
    c /= std::sqrt(norm);
  std::vector<double> alpha, beta;
  double beta_prev = 0.0;
  const unsigned max_it =
      std::max(1u, static_cast<unsigned>(std::min<double>(max_iterations, n_all)));
  for (unsigned it = 1; it <= max_it; ++it) {
    A(v, w);
    const double al = dot(w, v);
    for (std::size_t q = 0; q < n; ++q)
      w[q] -= al * v[q] + beta_prev * v_old[q];
    const double be = std::sqrt(dot(w, w));
    alpha.push_back(al);
    beta.push_back(be);
    const bool invariant = !(be > 1e-14 * std::abs(al)); // an exact invariant subspace
    if (it % 10 == 0 || it == max_it || invariant) {
      // Ritz values: the eigenvalues of the tridiagonal T = tridiag(beta, alpha, beta).
      const auto K = static_cast<Eigen::Index>(alpha.size());
      Eigen::VectorXd diag(K), sub(std::max<Eigen::Index>(K - 1, 0));
      for (Eigen::Index r = 0; r < K; ++r)
        diag[r] = alpha[static_cast<std::size_t>(r)];
      for (Eigen::Index r = 0; r + 1 < K; ++r)
        sub[r] = beta[static_cast<std::size_t>(r)];
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
      es.computeFromTridiagonal(diag, sub, Eigen::ComputeEigenvectors);
      e.ritz = es.eigenvalues()[K - 1];
      e.residual = invariant ? 0.0 : std::abs(be * es.eigenvectors()(K - 1, K - 1));
      e.iterations = it;
      if (invariant || e.residual <= tolerance * std::abs(e.ritz))
        break;
    }
    for (std::size_t q = 0; q < n; ++q) {
      v_old[q] = v[q];
      v[q] = w[q] / be;
    }
    beta_prev = be;
  }
  return e;
}

} // namespace fdem
