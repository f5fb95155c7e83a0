#include "coupling/handshake.h"

#include "common/errors.h"
#include "dem/bonded_particle_simulation.h"

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace fdem::coupling {

using dealii::Point;
using dealii::types::global_dof_index;

const char* name(MultiplierKind k) {
  return k == MultiplierKind::full ? "full" : "lumped";
}

const char* name(OverlapRotations r) {
  return r == OverlapRotations::free ? "free" : "tied";
}

Eigen::SparseMatrix<double, Eigen::RowMajor>
interpolation_rows(const fem::ElasticitySolver& continuum,
                   const std::vector<Point<3>>& points,
                   Eigen::SparseMatrix<double, Eigen::RowMajor>* curl_rows) {
  const auto& dh = continuum.dof_handler();
  const auto& fe = dh.get_fe();
  const auto& mapping = continuum.mapping();
  // Locate every point (the cache's search, with the previous point's cell as the hint: the
  // points come in lattice order, neighbours mostly in one cell), then evaluate the shape
  // functions cell by cell, all of a cell's points in one quadrature.
  dealii::GridTools::Cache<3> cache(dh.get_triangulation(), mapping);
  std::map<std::pair<int, int>, std::vector<std::pair<std::size_t, Point<3>>>> by_cell;
  auto hint = dh.get_triangulation().begin_active();
  for (std::size_t q = 0; q < points.size(); ++q) {
    std::pair<dealii::Triangulation<3>::active_cell_iterator, Point<3>> found;
    try {
      found = dealii::GridTools::find_active_cell_around_point(cache, points[q], hint);
    } catch (...) {
      found.first = dh.get_triangulation().end();
    }
    if (found.first == dh.get_triangulation().end() ||
        found.first.state() != dealii::IteratorState::valid) {
      std::ostringstream msg;
      msg << "the point (" << points[q] << ") m lies outside the continuum's mesh";
      throw InputError(msg.str());
    }
    hint = found.first;
    by_cell[{found.first->level(), found.first->index()}].emplace_back(
        q, dealii::GeometryInfo<3>::project_to_unit_cell(found.second));
  }
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> values, curls;
  const unsigned dpc = fe.n_dofs_per_cell();
  std::vector<global_dof_index> indices(dpc);
  for (const auto& [key, list] : by_cell) {
    std::vector<Point<3>> ref;
    for (const auto& [q, p] : list)
      ref.push_back(p);
    const dealii::Quadrature<3> quad(ref);
    dealii::FEValues<3> fv(mapping, fe, quad,
                           curl_rows ? dealii::update_values | dealii::update_gradients
                                     : dealii::update_values);
    const dealii::DoFHandler<3>::active_cell_iterator cell(&dh.get_triangulation(), key.first,
                                                           key.second, &dh);
    fv.reinit(cell);
    cell->get_dof_indices(indices);
    for (unsigned k = 0; k < list.size(); ++k) {
      const std::size_t q = list[k].first;
      for (unsigned i = 0; i < dpc; ++i) {
        const unsigned c = fe.system_to_component_index(i).first;
        const double phi = fv.shape_value(i, k);
        if (phi != 0.0)
          values.emplace_back(static_cast<int>(3 * q + c), static_cast<int>(indices[i]), phi);
        if (curl_rows) {
          // omega = 1/2 curl v: omega_x = (dvz/dy - dvy/dz) / 2, and cyclically.
          const dealii::Tensor<1, 3> g = fv.shape_grad(i, k);
          const unsigned c1 = (c + 1) % 3, c2 = (c + 2) % 3;
          // (curl v)_i = eps_ijk d_j v_k: component c of v enters omega_{c1} with +d/dx_{c2}
          // and omega_{c2} with -d/dx_{c1}
          curls.emplace_back(static_cast<int>(3 * q + c1), static_cast<int>(indices[i]),
                             0.5 * g[c2]);
          curls.emplace_back(static_cast<int>(3 * q + c2), static_cast<int>(indices[i]),
                             -0.5 * g[c1]);
        }
      }
    }
  }
  const auto rows = static_cast<int>(3 * points.size());
  const auto cols = static_cast<int>(dh.n_dofs());
  Eigen::SparseMatrix<double, Eigen::RowMajor> N(rows, cols);
  N.setFromTriplets(values.begin(), values.end());
  if (curl_rows) {
    curl_rows->resize(rows, cols);
    curl_rows->setFromTriplets(curls.begin(), curls.end());
  }
  return N;
}

Handshake::Handshake(fem::ElasticitySolver& continuum,
                     const dem::Particles& particles,
                     const std::vector<std::uint32_t>& constrained,
                     const std::vector<std::uint8_t>& particle_prescribed,
                     MultiplierKind kind,
                     OverlapRotations rotations)
    : constrained_(constrained)
    , kind_(kind)
    , rotations_(rotations) {
  const std::size_t n = constrained.size();
  std::vector<Point<3>> points(n);
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t q = constrained[c];
    points[c] = Point<3>(particles.x0[3 * q], particles.x0[3 * q + 1], particles.x0[3 * q + 2]);
  }
  const bool tied = rotations == OverlapRotations::tied;
  Eigen::SparseMatrix<double, Eigen::RowMajor> curl;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> N_all =
      interpolation_rows(continuum, points, tied ? &curl : nullptr);

  const fem::DofVector& M = continuum.lumped_mass();
  inv_mass_C_.resize(static_cast<Eigen::Index>(M.size()));
  for (global_dof_index i = 0; i < M.size(); ++i)
    inv_mass_C_[static_cast<Eigen::Index>(i)] = 1.0 / M[i];
  for (const auto i : continuum.prescribed_dofs())
    inv_mass_C_[static_cast<Eigen::Index>(i)] = 0.0;

  // The rows: translations, then (tied) rotations; a row keeps when one side has a free dof.
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> kept;
  std::vector<double> inv_D;
  const auto add_row = [&](const Eigen::SparseMatrix<double, Eigen::RowMajor>& src, int r,
                           std::uint32_t q, std::uint8_t dof, double inv_m) {
    const int row = static_cast<int>(row_particle_.size());
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(src, r); it; ++it)
      kept.emplace_back(row, static_cast<int>(it.col()), it.value());
    row_particle_.push_back(q);
    row_dof_.push_back(dof);
    inv_D.push_back(inv_m);
  };
  // A dof a boundary prescribes is not constrained: the boundary sets it.
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t q = constrained[c];
    const std::uint8_t mask = particle_prescribed.empty() ? 0 : particle_prescribed[q];
    for (std::uint8_t d = 0; d < 3; ++d)
      if (!(mask & (1u << d)))
        add_row(N_all, static_cast<int>(3 * c + d), q, d, 1.0 / particles.mass[q]);
  }
  if (tied)
    for (std::size_t c = 0; c < n; ++c) {
      const std::uint32_t q = constrained[c];
      const std::uint8_t mask = particle_prescribed.empty() ? 0 : particle_prescribed[q];
      if (!(mask & dem::prescribe_rotation))
        for (std::uint8_t d = 0; d < 3; ++d)
          add_row(curl, static_cast<int>(3 * c + d), q, static_cast<std::uint8_t>(3 + d),
                  1.0 / particles.inertia[q]);
    }
  const auto rows = static_cast<int>(row_particle_.size());
  N_.resize(rows, N_all.cols());
  N_.setFromTriplets(kept.begin(), kept.end());
  inv_mass_D_ = Eigen::Map<const Eigen::VectorXd>(inv_D.data(), rows);

  // A = N M_C^-1 N^T + M_D^-1.
  Eigen::SparseMatrix<double> A = N_ * inv_mass_C_.asDiagonal() * N_.transpose();
  for (int r = 0; r < rows; ++r)
    A.coeffRef(r, r) += inv_mass_D_[r];
  A.makeCompressed();
  // Always factorised: the coupled pair's stable step projects exactly whatever the kind.
  cholesky_ = std::make_unique<MultiplierSolver>(A);
  if (kind == MultiplierKind::full) {
    // The step's solve through the Woodbury identity on the continuum's side,
    //   A^-1 = M_D - M_D N' S^-1 N'^T M_D,  S = M_C' + N'^T M_D N',
    // N' the columns of N whose dof has a mass (a prescribed dof's inverse mass is 0: it adds
    // nothing to A). S has a row per continuum dof the overlap touches, several balls per node:
    // its factor is a fraction of A's, and the rest is two products with N.
    mass_D_ = inv_mass_D_.cwiseInverse();
    std::vector<int> compact(static_cast<std::size_t>(N_.cols()), -1);
    std::vector<double> touched_mass;
    std::vector<Triplet> kept_w;
    compact_column_.assign(static_cast<std::size_t>(N_.nonZeros()), -1);
    for (int r = 0; r < rows; ++r)
      for (int k = N_.outerIndexPtr()[r]; k < N_.outerIndexPtr()[r + 1]; ++k) {
        const int c = N_.innerIndexPtr()[k];
        if (inv_mass_C_[c] == 0.0)
          continue;
        if (compact[static_cast<std::size_t>(c)] < 0) {
          compact[static_cast<std::size_t>(c)] = static_cast<int>(touched_mass.size());
          touched_mass.push_back(1.0 / inv_mass_C_[c]);
        }
        compact_column_[static_cast<std::size_t>(k)] = compact[static_cast<std::size_t>(c)];
        kept_w.emplace_back(r, compact[static_cast<std::size_t>(c)], N_.valuePtr()[k]);
      }
    const auto n_touched = static_cast<int>(touched_mass.size());
    Eigen::SparseMatrix<double> Nw(rows, n_touched);
    Nw.setFromTriplets(kept_w.begin(), kept_w.end());
    Eigen::SparseMatrix<double> S = Nw.transpose() * mass_D_.asDiagonal() * Nw;
    for (int c = 0; c < n_touched; ++c)
      S.coeffRef(c, c) += touched_mass[static_cast<std::size_t>(c)];
    S.makeCompressed();
    woodbury_ = std::make_unique<MultiplierSolver>(S);
    for (int& c : compact_column_)
      if (c < 0)
        c = n_touched; // the spare entry: keeps the passes free of branches
    z_.resize(n_touched + 1);
    Nv_.resize(rows);
  } else {
    lumped_ = Eigen::VectorXd::Zero(rows);
    for (int k = 0; k < A.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
        lumped_[it.row()] += std::abs(it.value());
  }
  g_.resize(rows);
}

double Handshake::row_velocity(const dem::Particles& p, std::size_t r) const {
  const std::uint8_t d = row_dof_[r];
  const std::uint32_t q = row_particle_[r];
  return d < 3 ? p.v[3 * q + d] : p.w[3 * q + d - 3];
}

void Handshake::correct(dem::Particles& p, fem::DofVector& vC) {
  if (kind_ == MultiplierKind::full) {
    correct_by_woodbury(p, vC);
    return;
  }
  const auto rows = static_cast<Eigen::Index>(row_particle_.size());
  for (Eigen::Index r = 0; r < rows; ++r) {
    double Nv = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N_, r); it; ++it)
      Nv += it.value() * vC[static_cast<global_dof_index>(it.col())];
    g_[r] = row_velocity(p, static_cast<std::size_t>(r)) - Nv;
  }
  g_ = g_.cwiseQuotient(lumped_); // mu
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double mu = g_[r];
    const std::uint8_t d = row_dof_[r];
    const std::uint32_t q = row_particle_[r];
    (d < 3 ? p.v[3 * q + d] : p.w[3 * q + d - 3]) -= inv_mass_D_[r] * mu;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N_, r); it; ++it)
      vC[static_cast<global_dof_index>(it.col())] += inv_mass_C_[it.col()] * it.value() * mu;
  }
}

// mu = A^-1 g through A^-1 = M_D - M_D N' S^-1 N'^T M_D, in two passes over N's rows:
//  1. g = v_D - N v_C, t = M_D g, z = N'^T t;   then z <- S^-1 z;
//  2. mu = t - M_D N' z, so v_D - M_D^-1 mu = N v_C + N' z, and v_C += M_C^-1 N^T mu.
// Where a heavy ball meets light, floor-weighted nodes, t and M_D N' z nearly cancel: the
// constraint then holds to round-off times the weights' ratio (1e3 at a floor of 1e-3).
void Handshake::correct_by_woodbury(dem::Particles& p, fem::DofVector& vC) {
  const auto rows = static_cast<std::size_t>(N_.rows());
  const int* start = N_.outerIndexPtr();
  const int* col = N_.innerIndexPtr();
  const double* val = N_.valuePtr();
  const int* compact = compact_column_.data(); // a prescribed dof's: the spare last entry of z
  const double* inv_mC = inv_mass_C_.data();
  const double* mD = mass_D_.data();
  double* v = vC.begin();
  double* z = z_.data();
  double* Nv = Nv_.data(); // N v_C per row, kept for pass 2
  double* t = g_.data();   // M_D (v_D - N v_C) per row
  z_.setZero();
  for (std::size_t r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (int k = start[r]; k < start[r + 1]; ++k)
      sum += val[k] * v[col[k]];
    Nv[r] = sum;
    t[r] = mD[r] * (row_velocity(p, r) - sum);
    for (int k = start[r]; k < start[r + 1]; ++k)
      z[compact[k]] += val[k] * t[r];
  }
  z[z_.size() - 1] = 0.0; // the spare entry (S's solve leaves it alone)
  woodbury_->solve(z_);
  for (std::size_t r = 0; r < rows; ++r) {
    double Nz = 0.0;
    for (int k = start[r]; k < start[r + 1]; ++k)
      Nz += val[k] * z[compact[k]];
    const double mu = t[r] - mD[r] * Nz;
    const std::uint8_t d = row_dof_[r];
    const std::uint32_t q = row_particle_[r];
    (d < 3 ? p.v[3 * q + d] : p.w[3 * q + d - 3]) = Nv[r] + Nz;
    for (int k = start[r]; k < start[r + 1]; ++k)
      v[col[k]] += inv_mC[col[k]] * val[k] * mu;
  }
}

void Handshake::transmit(const dem::Particles& p, fem::DofVector& f) const {
  for (Eigen::Index r = 0; r < N_.rows(); ++r) {
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    const double F = d < 3 ? p.f[3 * q + d] : p.t[3 * q + d - 3];
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N_, r); it; ++it)
      f[static_cast<global_dof_index>(it.col())] += it.value() * F;
  }
}

std::vector<std::uint8_t> Handshake::constrained_masks(std::size_t n_particles) const {
  std::vector<std::uint8_t> m(n_particles, 0);
  for (std::size_t r = 0; r < row_particle_.size(); ++r)
    m.at(row_particle_[r]) |=
        row_dof_[r] < 3 ? std::uint8_t(1u << row_dof_[r]) : std::uint8_t(dem::prescribe_rotation);
  return m;
}

double Handshake::velocity_residual(const dem::Particles& p,
                                    const fem::DofVector& vC) const {
  double worst = 0.0;
  for (Eigen::Index r = 0; r < N_.rows(); ++r) {
    if (row_dof_[static_cast<std::size_t>(r)] >= 3)
      continue;
    double Nv = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N_, r); it; ++it)
      Nv += it.value() * vC[static_cast<global_dof_index>(it.col())];
    worst = std::max(worst, std::abs(row_velocity(p, static_cast<std::size_t>(r)) - Nv));
  }
  return worst;
}

double Handshake::displacement_residual(const dem::Particles& p,
                                        const fem::DofVector& uC) const {
  double worst = 0.0;
  for (Eigen::Index r = 0; r < N_.rows(); ++r) {
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    if (d >= 3)
      continue;
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    double Nu = 0.0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N_, r); it; ++it)
      Nu += it.value() * uC[static_cast<global_dof_index>(it.col())];
    worst = std::max(worst, std::abs(p.x[3 * q + d] - p.x0[3 * q + d] - Nu));
  }
  return worst;
}

void Handshake::project_mass_scaled(std::vector<double>& yD, std::vector<double>& yC) const {
  const auto rows = static_cast<Eigen::Index>(row_particle_.size());
  Eigen::VectorXd g(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    double s = std::sqrt(inv_mass_D_[r]) * yD[6 * q + d];
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N_, r); it; ++it)
      s -= it.value() * std::sqrt(inv_mass_C_[it.col()]) * yC[static_cast<std::size_t>(it.col())];
    g[r] = s;
  }
  cholesky_->solve(g);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    yD[6 * q + d] -= std::sqrt(inv_mass_D_[r]) * g[r];
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N_, r); it; ++it)
      yC[static_cast<std::size_t>(it.col())] +=
          it.value() * std::sqrt(inv_mass_C_[it.col()]) * g[r];
  }
}

} // namespace fdem::coupling
