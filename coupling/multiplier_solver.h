#pragma once

// The handshake's multiplier system A mu = g, A = N M_C^-1 N^T + M_D^-1, solved every step.
// A falls apart into independent blocks: a ball's x, y and z rows meet only the continuum's x, y
// and z dofs (with free rotations), and the two overlaps of a band share no element. The blocks
// of one overlap's three directions are the same matrix (the same balls, shape functions and
// masses), so one sparse Cholesky factor serves all three, its triangular solves running over the
// three right-hand sides at once: a third of the factor's memory traffic, and blocks that fit in
// a core's cache.

#include <Eigen/Sparse>

#include <cstddef>
#include <vector>

namespace fdem::coupling {

class MultiplierSolver {
public:
  /// Factorises A (symmetric positive definite; only its lower triangle is read). Throws
  /// std::runtime_error when a block is not positive definite.
  explicit MultiplierSolver(const Eigen::SparseMatrix<double>& A);

  /// rhs <- A^-1 rhs. The distinct factors are solved side by side on `threads` threads.
  void solve(Eigen::VectorXd& rhs) const;
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }

  /// Non-zeros of the factors (each distinct block's once).
  std::size_t factor_nonzeros() const;
  /// Independent blocks of A, and the distinct factors among them.
  std::size_t n_blocks() const { return n_blocks_; }
  std::size_t n_factors() const { return groups_.size(); }

private:
  /// Blocks with one matrix: their rows (block b's row i is rows[b][i]), and the factor L of
  /// P A_b P^T = L L^T in compressed columns.
  struct Group {
    std::vector<std::vector<int>> rows;
    std::vector<int> perm; ///< the factor's row i is the block's row perm[i]
    std::vector<int> col_start, row_index;
    std::vector<double> value; ///< per column, the diagonal first
  };
  std::vector<Group> groups_;
  std::size_t n_blocks_ = 0;
  int threads_ = 1;
  mutable std::vector<std::vector<double>> work_; ///< per group
};

} // namespace fdem::coupling
