#include "coupling/handshake.h"

#include "common/errors.h"
#include "dem/bonded_particle_simulation.h"

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <algorithm>
#include <cmath>
#include <limits>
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
  // points come in lattice order, neighbours mostly in one cell); of the cells that hold a point
  // on a face, the first in the serial mesh's order (the same cell on any partition). Then the
  // shape functions cell by cell, all of a cell's points in one quadrature.
  const auto& tria = dh.get_triangulation();
  dealii::GridTools::Cache<3> cache(tria, mapping);
  std::map<std::pair<int, int>, std::vector<std::pair<std::size_t, Point<3>>>> by_cell;
  auto hint = tria.begin_active();
  for (std::size_t q = 0; q < points.size(); ++q) {
    unsigned best = std::numeric_limits<unsigned>::max();
    std::pair<dealii::Triangulation<3>::active_cell_iterator, Point<3>> chosen;
    try {
      const auto found = dealii::GridTools::find_active_cell_around_point(cache, points[q], hint);
      if (found.first != tria.end() && found.first.state() == dealii::IteratorState::valid)
        for (const auto& c : dealii::GridTools::find_all_active_cells_around_point(
                 mapping, tria, points[q], 1e-10, found)) {
          if (c.first->is_artificial())
            continue;
          const unsigned position = continuum.serial_cell(*c.first);
          if (position < best) {
            best = position;
            chosen = c;
          }
        }
    } catch (...) {
      best = std::numeric_limits<unsigned>::max();
    }
    if (best == std::numeric_limits<unsigned>::max()) {
      std::ostringstream msg;
      msg << "the point (" << points[q] << ") m lies outside the continuum's mesh"
          << (continuum.n_processes() > 1 ? " (outside this process's cells)" : "");
      throw InputError(msg.str());
    }
    hint = chosen.first;
    by_cell[{chosen.first->level(), chosen.first->index()}].emplace_back(
        q, dealii::GeometryInfo<3>::project_to_unit_cell(chosen.second));
  }
  const auto& part = *continuum.displacement().get_partitioner();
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
        const auto local = static_cast<int>(part.global_to_local(indices[i]));
        if (phi != 0.0)
          values.emplace_back(static_cast<int>(3 * q + c), local, phi);
        if (curl_rows) {
          // omega = 1/2 curl v: omega_x = (dvz/dy - dvy/dz) / 2, and cyclically.
          const dealii::Tensor<1, 3> g = fv.shape_grad(i, k);
          const unsigned c1 = (c + 1) % 3, c2 = (c + 2) % 3;
          // (curl v)_i = eps_ijk d_j v_k: component c of v enters omega_{c1} with +d/dx_{c2}
          // and omega_{c2} with -d/dx_{c1}
          curls.emplace_back(static_cast<int>(3 * q + c1), local, 0.5 * g[c2]);
          curls.emplace_back(static_cast<int>(3 * q + c2), local, -0.5 * g[c1]);
        }
      }
    }
  }
  const auto rows = static_cast<int>(3 * points.size());
  const auto cols = static_cast<int>(part.locally_owned_size() + part.n_ghost_indices());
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
    , rotations_(rotations)
    , communicator_(continuum.communicator())
    , n_processes_(continuum.n_processes()) {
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

  // The rows: translations, then (tied) rotations; a row keeps when one side has a free dof.
  // Their columns first the continuum's local indices.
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
  inv_mass_D_ = Eigen::Map<const Eigen::VectorXd>(inv_D.data(), rows);

  // N's columns: the continuum dofs the rows touch, in the serial mesh's dof order (so that A, S
  // and their factors are the same matrices on any partition).
  const auto& part = *continuum.displacement().get_partitioner();
  std::vector<std::pair<global_dof_index, int>> touched;
  {
    std::vector<bool> seen(static_cast<std::size_t>(N_all.cols()), false);
    for (const auto& t : kept)
      if (!seen[static_cast<std::size_t>(t.col())]) {
        seen[static_cast<std::size_t>(t.col())] = true;
        touched.emplace_back(continuum.serial_index(part.local_to_global(t.col())), t.col());
      }
  }
  std::sort(touched.begin(), touched.end());
  const auto m = static_cast<int>(touched.size());
  std::vector<int> canonical(static_cast<std::size_t>(N_all.cols()), -1);
  column_local_.resize(touched.size());
  for (int c = 0; c < m; ++c) {
    column_local_[static_cast<std::size_t>(c)] = static_cast<unsigned>(touched[c].second);
    canonical[static_cast<std::size_t>(touched[c].second)] = c;
  }
  for (auto& t : kept)
    t = Triplet(t.row(), canonical[static_cast<std::size_t>(t.col())], t.value());
  N_.resize(rows, m);
  N_.setFromTriplets(kept.begin(), kept.end());
  nonzero_local_.resize(static_cast<std::size_t>(N_.nonZeros()));
  for (Eigen::Index k = 0; k < N_.nonZeros(); ++k)
    nonzero_local_[static_cast<std::size_t>(k)] =
        static_cast<int>(column_local_[static_cast<std::size_t>(N_.innerIndexPtr()[k])]);

  // The columns' inverse masses: none where a boundary prescribes the dof (on whichever process
  // owns it: the mask's ghosts tell).
  const fem::DofVector& M = continuum.lumped_mass();
  increments_.reinit(M.get_partitioner());
  for (const auto i : continuum.prescribed_dofs())
    increments_[i] = 1.0;
  if (n_processes_ > 1)
    increments_.update_ghost_values();
  inv_mass_C_.resize(m);
  for (int c = 0; c < m; ++c) {
    const unsigned local = column_local_[static_cast<std::size_t>(c)];
    inv_mass_C_[c] = increments_.local_element(local) != 0.0 ? 0.0 : 1.0 / M.local_element(local);
  }
  // The owned dofs that the increments of any process reach.
  drop_ghosts(increments_);
  increments_ = 0.0;
  for (const unsigned local : column_local_)
    increments_.local_element(local) = 1.0;
  if (n_processes_ > 1)
    increments_.compress(dealii::VectorOperation::add);
  for (unsigned i = 0; i < part.locally_owned_size(); ++i)
    if (increments_.local_element(i) != 0.0)
      receivers_.push_back(i);
  increments_ = 0.0;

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

void Handshake::read_ghosts(const fem::DofVector& x) const {
  if (n_processes_ > 1)
    x.update_ghost_values();
}

void Handshake::drop_ghosts(const fem::DofVector& x) const {
  if (n_processes_ > 1)
    x.zero_out_ghost_values();
}

void Handshake::add_increments(fem::DofVector& x) const {
  if (n_processes_ > 1)
    increments_.compress(dealii::VectorOperation::add); // the ghosts' to their owners, zeroed
  double* to = x.begin();
  double* from = increments_.begin();
  for (const unsigned i : receivers_) {
    to[i] += from[i];
    from[i] = 0.0;
  }
}

void Handshake::correct(dem::Particles& p, fem::DofVector& vC) {
  if (kind_ == MultiplierKind::full) {
    correct_by_woodbury(p, vC);
    return;
  }
  const auto rows = static_cast<Eigen::Index>(row_particle_.size());
  const int* start = N_.outerIndexPtr();
  const double* val = N_.valuePtr();
  const int* local = nonzero_local_.data();
  read_ghosts(vC);
  const double* v = vC.begin();
  for (Eigen::Index r = 0; r < rows; ++r) {
    double Nv = 0.0;
    for (int k = start[r]; k < start[r + 1]; ++k)
      Nv += val[k] * v[local[k]];
    g_[r] = row_velocity(p, static_cast<std::size_t>(r)) - Nv;
  }
  drop_ghosts(vC);
  g_ = g_.cwiseQuotient(lumped_); // mu
  double* dv = increments_.begin();
  const int* col = N_.innerIndexPtr();
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double mu = g_[r];
    const std::uint8_t d = row_dof_[r];
    const std::uint32_t q = row_particle_[r];
    (d < 3 ? p.v[3 * q + d] : p.w[3 * q + d - 3]) -= inv_mass_D_[r] * mu;
    for (int k = start[r]; k < start[r + 1]; ++k)
      dv[local[k]] += inv_mass_C_[col[k]] * val[k] * mu;
  }
  add_increments(vC);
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
  const int* local = nonzero_local_.data();
  const double* val = N_.valuePtr();
  const int* compact = compact_column_.data(); // a prescribed dof's: the spare last entry of z
  const double* inv_mC = inv_mass_C_.data();
  const double* mD = mass_D_.data();
  double* z = z_.data();
  double* Nv = Nv_.data(); // N v_C per row, kept for pass 2
  double* t = g_.data();   // M_D (v_D - N v_C) per row
  z_.setZero();
  read_ghosts(vC);
  const double* v = vC.begin();
  for (std::size_t r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (int k = start[r]; k < start[r + 1]; ++k)
      sum += val[k] * v[local[k]];
    Nv[r] = sum;
    t[r] = mD[r] * (row_velocity(p, r) - sum);
    for (int k = start[r]; k < start[r + 1]; ++k)
      z[compact[k]] += val[k] * t[r];
  }
  drop_ghosts(vC);
  z[z_.size() - 1] = 0.0; // the spare entry (S's solve leaves it alone)
  woodbury_->solve(z_);
  double* dv = increments_.begin();
  for (std::size_t r = 0; r < rows; ++r) {
    double Nz = 0.0;
    for (int k = start[r]; k < start[r + 1]; ++k)
      Nz += val[k] * z[compact[k]];
    const double mu = t[r] - mD[r] * Nz;
    const std::uint8_t d = row_dof_[r];
    const std::uint32_t q = row_particle_[r];
    (d < 3 ? p.v[3 * q + d] : p.w[3 * q + d - 3]) = Nv[r] + Nz;
    for (int k = start[r]; k < start[r + 1]; ++k)
      dv[local[k]] += inv_mC[col[k]] * val[k] * mu;
  }
  add_increments(vC);
}

void Handshake::transmit(const dem::Particles& p, fem::DofVector& f) const {
  const int* start = N_.outerIndexPtr();
  const double* val = N_.valuePtr();
  const int* local = nonzero_local_.data();
  double* df = increments_.begin();
  for (Eigen::Index r = 0; r < N_.rows(); ++r) {
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    const double F = d < 3 ? p.f[3 * q + d] : p.t[3 * q + d - 3];
    for (int k = start[r]; k < start[r + 1]; ++k)
      df[local[k]] += val[k] * F;
  }
  add_increments(f);
}

std::vector<std::uint8_t> Handshake::constrained_masks(std::size_t n_particles) const {
  std::vector<std::uint8_t> m(n_particles, 0);
  for (std::size_t r = 0; r < row_particle_.size(); ++r)
    m.at(row_particle_[r]) |=
        row_dof_[r] < 3 ? std::uint8_t(1u << row_dof_[r]) : std::uint8_t(dem::prescribe_rotation);
  return m;
}

double Handshake::largest_row_misfit(const dem::Particles& p,
                                     const fem::DofVector& x,
                                     bool displacement) const {
  const int* start = N_.outerIndexPtr();
  const double* val = N_.valuePtr();
  const int* local = nonzero_local_.data();
  read_ghosts(x);
  const double* xc = x.begin();
  double worst = 0.0;
  for (Eigen::Index r = 0; r < N_.rows(); ++r) {
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    if (d >= 3)
      continue;
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    double Nx = 0.0;
    for (int k = start[r]; k < start[r + 1]; ++k)
      Nx += val[k] * xc[local[k]];
    const double xD = displacement ? p.x[3 * q + d] - p.x0[3 * q + d] : p.v[3 * q + d];
    worst = std::max(worst, std::abs(xD - Nx));
  }
  if (!displacement)
    drop_ghosts(x);
  return n_processes_ > 1 ? dealii::Utilities::MPI::max(worst, communicator_) : worst;
}

double Handshake::velocity_residual(const dem::Particles& p, const fem::DofVector& vC) const {
  return largest_row_misfit(p, vC, false);
}

double Handshake::displacement_residual(const dem::Particles& p, const fem::DofVector& uC) const {
  return largest_row_misfit(p, uC, true);
}

void Handshake::project_mass_scaled(std::vector<double>& yD, fem::DofVector& yC) const {
  const auto rows = static_cast<Eigen::Index>(row_particle_.size());
  const int* start = N_.outerIndexPtr();
  const int* col = N_.innerIndexPtr();
  const double* val = N_.valuePtr();
  const int* local = nonzero_local_.data();
  Eigen::VectorXd g(rows);
  read_ghosts(yC);
  const double* y = yC.begin();
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    double s = std::sqrt(inv_mass_D_[r]) * yD[6 * q + d];
    for (int k = start[r]; k < start[r + 1]; ++k)
      s -= val[k] * std::sqrt(inv_mass_C_[col[k]]) * y[local[k]];
    g[r] = s;
  }
  drop_ghosts(yC);
  cholesky_->solve(g);
  double* dy = increments_.begin();
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::uint32_t q = row_particle_[static_cast<std::size_t>(r)];
    const std::uint8_t d = row_dof_[static_cast<std::size_t>(r)];
    yD[6 * q + d] -= std::sqrt(inv_mass_D_[r]) * g[r];
    for (int k = start[r]; k < start[r + 1]; ++k)
      dy[local[k]] += val[k] * std::sqrt(inv_mass_C_[col[k]]) * g[r];
  }
  add_increments(yC);
}

} // namespace fdem::coupling
