#include "coupling/multiplier_solver.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fdem::coupling {

namespace {

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// The block's entries in A's column order, in the block's own indices.
struct BlockMatrix {
  std::vector<Eigen::Triplet<double>> entries;
  double scale = 0.0;
};

BlockMatrix block_matrix(const Eigen::SparseMatrix<double>& A,
                         const std::vector<int>& rows,
                         const std::vector<int>& local) {
  BlockMatrix b;
  for (const int j : rows)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      b.entries.emplace_back(local[static_cast<std::size_t>(it.row())],
                             local[static_cast<std::size_t>(j)], it.value());
      b.scale = std::max(b.scale, std::abs(it.value()));
    }
  return b;
}

bool same_matrix(const BlockMatrix& a, const BlockMatrix& b) {
  if (a.entries.size() != b.entries.size())
    return false;
  const double tol = 1e-13 * std::max(a.scale, b.scale);
  for (std::size_t e = 0; e < a.entries.size(); ++e)
    if (a.entries[e].row() != b.entries[e].row() || a.entries[e].col() != b.entries[e].col() ||
        std::abs(a.entries[e].value() - b.entries[e].value()) > tol)
      return false;
  return true;
}

// L y = b, then L^T x = y, for K right-hand sides interleaved in y (y[i K + c]); the factor's
// columns hold the inverse diagonal first.
template <int K>
void triangular_solves(const std::vector<int>& start,
                       const std::vector<int>& index,
                       const std::vector<double>& value,
                       double* y,
                       int k_runtime) {
  const int k = K > 0 ? K : k_runtime;
  const int n = static_cast<int>(start.size()) - 1;
  for (int j = 0; j < n; ++j) {
    double* yj = y + static_cast<std::ptrdiff_t>(j) * k;
    const double inv = value[static_cast<std::size_t>(start[j])];
    for (int c = 0; c < k; ++c)
      yj[c] *= inv;
    for (int p = start[j] + 1; p < start[j + 1]; ++p) {
      double* yi = y + static_cast<std::ptrdiff_t>(index[static_cast<std::size_t>(p)]) * k;
      const double v = value[static_cast<std::size_t>(p)];
      for (int c = 0; c < k; ++c)
        yi[c] -= v * yj[c];
    }
  }
  for (int j = n - 1; j >= 0; --j) {
    double* yj = y + static_cast<std::ptrdiff_t>(j) * k;
    for (int p = start[j] + 1; p < start[j + 1]; ++p) {
      const double* yi = y + static_cast<std::ptrdiff_t>(index[static_cast<std::size_t>(p)]) * k;
      const double v = value[static_cast<std::size_t>(p)];
      for (int c = 0; c < k; ++c)
        yj[c] -= v * yi[c];
    }
    const double inv = value[static_cast<std::size_t>(start[j])];
    for (int c = 0; c < k; ++c)
      yj[c] *= inv;
  }
}

} // namespace

MultiplierSolver::MultiplierSolver(const Eigen::SparseMatrix<double>& A) {
  const int n = static_cast<int>(A.rows());
  // The blocks: connected components of A's graph.
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (int j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      const int a = find(parent, static_cast<int>(it.row())), b = find(parent, j);
      if (a != b)
        parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<std::vector<int>> blocks;
  std::vector<int> block_of_root(static_cast<std::size_t>(n), -1),
      local(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    const int root = find(parent, r);
    int& b = block_of_root[static_cast<std::size_t>(root)];
    if (b < 0) {
      b = static_cast<int>(blocks.size());
      blocks.emplace_back();
    }
    local[static_cast<std::size_t>(r)] =
        static_cast<int>(blocks[static_cast<std::size_t>(b)].size());
    blocks[static_cast<std::size_t>(b)].push_back(r);
  }
  n_blocks_ = blocks.size();

  // Blocks with the same matrix share a factor.
  std::vector<BlockMatrix> representative;
  for (const auto& rows : blocks) {
    BlockMatrix m = block_matrix(A, rows, local);
    std::size_t g = 0;
    while (g < groups_.size() &&
           !(groups_[g].rows.front().size() == rows.size() && same_matrix(representative[g], m)))
      ++g;
    if (g < groups_.size()) {
      groups_[g].rows.push_back(rows);
      continue;
    }
    const auto size = static_cast<int>(rows.size());
    Eigen::SparseMatrix<double> Ab(size, size);
    Ab.setFromTriplets(m.entries.begin(), m.entries.end());
    const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(Ab);
    if (llt.info() != Eigen::Success)
      throw std::runtime_error("the bridging-domain multiplier matrix A = N M_C^-1 N^T + M_D^-1 (a "
                               "block of " +
                               std::to_string(size) +
                               " rows) is not positive definite: two constraint rows have no "
                               "free dof between them");
    Group group;
    group.rows.push_back(rows);
    group.perm.resize(static_cast<std::size_t>(size));
    const auto& P = llt.permutationP().indices();
    for (int i = 0; i < size; ++i)
      group.perm[static_cast<std::size_t>(i)] = P[i];
    const Eigen::SparseMatrix<double> L = llt.matrixL();
    group.col_start.push_back(0);
    for (int j = 0; j < size; ++j) {
      double diagonal = 0.0;
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        if (it.row() == j)
          diagonal = it.value();
      group.row_index.push_back(j);
      group.value.push_back(1.0 / diagonal);
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        if (it.row() > j) {
          group.row_index.push_back(static_cast<int>(it.row()));
          group.value.push_back(it.value());
        }
      group.col_start.push_back(static_cast<int>(group.row_index.size()));
    }
    groups_.push_back(std::move(group));
    representative.push_back(std::move(m));
  }
}

void MultiplierSolver::solve(Eigen::VectorXd& rhs) const {
  const auto n_groups = static_cast<int>(groups_.size());
  work_.resize(groups_.size());
  // Each group writes only its own rows of rhs.
#pragma omp parallel for schedule(dynamic) num_threads(threads_) if (threads_ > 1 && n_groups > 1)
  for (int gi = 0; gi < n_groups; ++gi) {
    const Group& g = groups_[static_cast<std::size_t>(gi)];
    std::vector<double>& work = work_[static_cast<std::size_t>(gi)];
    const int k = static_cast<int>(g.rows.size());
    const std::size_t n = g.perm.size();
    work.resize(n * static_cast<std::size_t>(k));
    for (int c = 0; c < k; ++c) {
      const auto& rows = g.rows[static_cast<std::size_t>(c)];
      for (std::size_t i = 0; i < n; ++i)
        work[static_cast<std::size_t>(g.perm[i]) * static_cast<std::size_t>(k) +
             static_cast<std::size_t>(c)] = rhs[rows[i]];
    }
    if (k == 3)
      triangular_solves<3>(g.col_start, g.row_index, g.value, work.data(), 3);
    else if (k == 1)
      triangular_solves<1>(g.col_start, g.row_index, g.value, work.data(), 1);
    else
      triangular_solves<0>(g.col_start, g.row_index, g.value, work.data(), k);
    for (int c = 0; c < k; ++c) {
      const auto& rows = g.rows[static_cast<std::size_t>(c)];
      for (std::size_t i = 0; i < n; ++i)
        rhs[rows[i]] = work[static_cast<std::size_t>(g.perm[i]) * static_cast<std::size_t>(k) +
                            static_cast<std::size_t>(c)];
    }
  }
}

std::size_t MultiplierSolver::factor_nonzeros() const {
  std::size_t nz = 0;
  for (const Group& g : groups_)
    nz += g.value.size();
  return nz;
}

} // namespace fdem::coupling
