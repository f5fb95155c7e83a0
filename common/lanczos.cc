#include "common/lanczos.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>

namespace fdem {

EigenvalueEstimate largest_eigenvalue(std::size_t n,
                                      const LinearOperator& A,
                                      unsigned max_iterations,
                                      double tolerance,
                                      const std::function<void(std::vector<double>&)>& project,
                                      const std::function<double(double)>& global_sum,
                                      unsigned long long seed) {
  EigenvalueEstimate e;
  const auto sum = [&](double x) { return global_sum ? global_sum(x) : x; };
  const double n_all = sum(static_cast<double>(n));
  if (n_all == 0.0)
    return e;
  std::vector<double> v(n), v_old(n, 0.0), w(n);
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> n01;
  for (double& c : v)
    c = n01(gen);
  if (project)
    project(v);
  double norm = 0.0;
  for (double c : v)
    norm += c * c;
  norm = sum(norm);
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
    double al = 0.0;
    for (std::size_t q = 0; q < n; ++q)
      al += w[q] * v[q];
    al = sum(al);
    double be = 0.0;
    for (std::size_t q = 0; q < n; ++q) {
      w[q] -= al * v[q] + beta_prev * v_old[q];
      be += w[q] * w[q];
    }
    be = std::sqrt(sum(be));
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
