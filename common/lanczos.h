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
/// On several processes each holds its part of the vectors (n entries here): `dot` then gives the
/// whole vectors' dot product (the same on every process) and `start` fills this process's part
/// of the start vector (its entries of the one-process run's, for the same iteration to the last
/// bit); empty, the local dot product in index order and the fixed pseudo-random start.
struct LanczosVectors {
  std::function<double(const std::vector<double>&, const std::vector<double>&)> dot;
  std::function<void(std::vector<double>&)> start;
};
EigenvalueEstimate largest_eigenvalue(std::size_t n,
                                      const LinearOperator& A,
                                      unsigned max_iterations = 150,
                                      double tolerance = 1e-3,
                                      const std::function<void(std::vector<double>&)>& project = {},
                                      const LanczosVectors& vectors = {});

/// The start vector's entries of the one-process run (a fixed seed): `count` standard normal
/// draws in order.
std::vector<double> lanczos_start_draws(std::size_t count);

} // namespace fdem
