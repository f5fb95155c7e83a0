#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace fdem {

/// The largest eigenvalue of a symmetric operator by Lanczos iteration.
struct EigenvalueEstimate {
  double ritz = 0.0;     ///< largest Ritz value theta (never above lambda_max)
  double residual = 0.0; ///< |A y - theta y| of its Ritz vector: an eigenvalue lies within it
  unsigned iterations = 0;
  /// theta + residual: lambda_max itself once theta has found the largest eigenvalue, which a
  /// random start vector makes all but certain.
  double upper() const { return ritz + residual; }
};

/// y = A x for vectors of the operator's size; y is resized by the callee if needed.
using LinearOperator = std::function<void(const std::vector<double>& x, std::vector<double>& y)>;

/// Lanczos iteration on the symmetric operator A of size n from a fixed pseudo-random start (no
/// re-orthogonalisation: lost orthogonality only repeats converged Ritz values), until the
/// residual falls below `tolerance` times theta, or `max_iterations`. `project`, if given, is
/// applied to the start vector: the iteration then stays in the operator's range when A itself
/// projects (a constrained system whose A = P B P).
/// On several processes each holds its part of the vectors (n entries here) and `global_sum`
/// adds a number over the processes (the dot products' partial sums, the sizes); `seed` then
/// differs per process, so that the start vector is random over the whole.
EigenvalueEstimate largest_eigenvalue(std::size_t n,
                                      const LinearOperator& A,
                                      unsigned max_iterations = 150,
                                      double tolerance = 1e-3,
                                      const std::function<void(std::vector<double>&)>& project = {},
                                      const std::function<double(double)>& global_sum = {},
                                      unsigned long long seed = 20261216);

} // namespace fdem
