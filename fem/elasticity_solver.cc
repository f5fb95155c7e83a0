#include "fem/elasticity_solver.h"

#include "fem/orthotropic_elasticity.h"

#include <Eigen/Eigenvalues>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria_base.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace fdem::fem {

using namespace dealii;

namespace {

// A vector-valued Function from a point -> Tensor<1,3> callable (zero if empty).
class TensorFunctionAdaptor : public Function<3> {
public:
  explicit TensorFunctionAdaptor(std::function<Tensor<1, 3>(const Point<3>&)> f)
      : Function<3>(3)
      , f_(std::move(f)) {}
  double value(const Point<3>& p, const unsigned component) const override {
    return f_ ? f_(p)[component] : 0.0;
  }
  void vector_value(const Point<3>& p, Vector<double>& values) const override {
    const Tensor<1, 3> t = f_ ? f_(p) : Tensor<1, 3>();
    for (unsigned d = 0; d < 3; ++d)
      values[d] = t[d];
  }

private:
  std::function<Tensor<1, 3>(const Point<3>&)> f_;
};

ComponentMask mask_of(const std::array<bool, 3>& c) {
  return ComponentMask(std::vector<bool>(c.begin(), c.end()));
}

// Stress (xx, yy, zz, yz, xz, xy) from the displacement gradient, for DataOut.
class StressPostprocessor : public DataPostprocessor<3> {
public:
  explicit StressPostprocessor(const ElasticitySolver& solver)
      : solver_(solver) {}
  void evaluate_vector_field(const DataPostprocessorInputs::Vector<3>& in,
                             std::vector<Vector<double>>& out) const override {
    for (unsigned q = 0; q < in.solution_gradients.size(); ++q) {
      Tensor<2, 3> grad;
      for (unsigned d = 0; d < 3; ++d)
        grad[d] = in.solution_gradients[q][d];
      const SymmetricTensor<2, 3> s =
          solver_.stiffness_at(in.evaluation_points[q]) * symmetrize(grad);
      out[q][0] = s[0][0];
      out[q][1] = s[1][1];
      out[q][2] = s[2][2];
      out[q][3] = s[1][2];
      out[q][4] = s[0][2];
      out[q][5] = s[0][1];
    }
  }
  std::vector<std::string> get_names() const override {
    return {"stress_xx_Pa", "stress_yy_Pa", "stress_zz_Pa",
            "stress_yz_Pa", "stress_xz_Pa", "stress_xy_Pa"};
  }
  UpdateFlags get_needed_update_flags() const override {
    return update_gradients | update_quadrature_points;
  }

private:
  const ElasticitySolver& solver_;
};

} // namespace

namespace {
// A mapping's support points on a cell (MappingQ keeps them to itself).
class SupportPointsOf : public MappingQ<3> {
public:
  using MappingQ<3>::MappingQ;
  std::vector<Point<3>> of(const Triangulation<3>::cell_iterator& cell) const {
    return compute_mapping_support_points(cell);
  }
};

// The element stiffness K_e = sum_q eps(phi_i) : alpha C : eps(phi_j) JxW, with the weight taken
// at every quadrature point.
void cell_stiffness(const FEValues<3>& fv,
                    const std::function<SymmetricTensor<4, 3>(const Point<3>&)>& C_at,
                    FullMatrix<double>& Ke) {
  const unsigned n = fv.dofs_per_cell;
  const FEValuesExtractors::Vector u(0);
  std::vector<SymmetricTensor<2, 3>> eps(n), C_eps(n);
  Ke = 0.0;
  for (unsigned q = 0; q < fv.n_quadrature_points; ++q) {
    const SymmetricTensor<4, 3> C = C_at(fv.quadrature_point(q));
    for (unsigned i = 0; i < n; ++i) {
      eps[i] = fv[u].symmetric_gradient(i, q);
      C_eps[i] = C * eps[i];
    }
    const double w = fv.JxW(q);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = i; j < n; ++j)
        Ke(i, j) += (eps[i] * C_eps[j]) * w;
  }
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < i; ++j)
      Ke(i, j) = Ke(j, i);
}
} // namespace

ElasticitySolver::ElasticitySolver(const Triangulation<3>& triangulation,
                                   const ElasticSolid& solid,
                                   const ElasticitySettings& settings,
                                   const Triangulation<3>* serial)
    : triangulation_(triangulation)
    , communicator_(triangulation.get_communicator())
    , n_processes_(Utilities::MPI::n_mpi_processes(communicator_))
    , rank_(Utilities::MPI::this_mpi_process(communicator_))
    , solid_(solid)
    , settings_(settings)
    , C_(elasticity_tensor(solid.stiffness))
    , fe_(FE_Q<3>(settings.degree), 3)
    , dof_handler_(triangulation) {
  if (settings.degree < 1 || settings.degree > 2)
    throw std::invalid_argument("ElasticitySolver: degree must be 1 or 2, got " +
                                std::to_string(settings.degree));
  if (!(solid.density > 0.0))
    throw std::invalid_argument("ElasticitySolver: density must be positive, got " +
                                std::to_string(solid.density));
  const bool distributed =
      dynamic_cast<const parallel::TriangulationBase<3>*>(&triangulation) != nullptr;
  if (distributed && serial == nullptr)
    throw std::invalid_argument("ElasticitySolver: a distributed mesh needs the serial mesh it "
                                "was made from (fem::distribute_mesh)");
  // Every cell evaluated on its own: with deal.II's thread limit at one, FEValues takes a cell
  // that is a translation of the one before it as the same and reuses its Jacobians, so that a
  // cell's K_e and M_e depend in their last bits on which cell came before, and so on the
  // partition. deal.II turns that off above one thread (a process-wide setting).
  if (MultithreadInfo::n_threads() < 2)
    MultithreadInfo::set_thread_limit(2);
  // The mapping's support points, once per cell: on a distributed mesh its serial twin's (a
  // transfinite interpolation refers to coarse cells a process may not hold).
  auto cache = std::make_unique<MappingQCache<3>>(settings.degree);
  if (distributed) {
    const SupportPointsOf points(settings.degree);
    cache->initialize(triangulation, [&](const Triangulation<3>::cell_iterator& cell) {
      return points.of(serial->create_cell_iterator(cell->id()));
    });
  } else
    cache->initialize(MappingQ<3>(settings.degree), triangulation);
  mapping_ = std::move(cache);
  setup_system(distributed ? serial : nullptr);
}

ElasticitySolver::~ElasticitySolver() = default;

double ElasticitySolver::weight_at(const Point<3>& p) const {
  if (!settings_.weight)
    return 1.0;
  const double a = settings_.weight(p);
  if (!(a > 0.0) || a > 1.0) {
    std::ostringstream msg;
    msg << "ElasticitySolver: the weight alpha must lie in (0, 1], got " << a << " at (" << p
        << ")";
    throw std::invalid_argument(msg.str());
  }
  return a;
}

SymmetricTensor<4, 3> ElasticitySolver::stiffness_at(const Point<3>& p) const {
  if (settings_.stiffness)
    return weight_at(p) * elasticity_tensor(settings_.stiffness(p));
  return weight_at(p) * C_;
}

void ElasticitySolver::element_stiffness(const DoFHandler<3>::active_cell_iterator& cell,
                                         FullMatrix<double>& Ke) const {
  std::array<unsigned, 3> n{{1, 1, 1}};
  if (settings_.subdivisions) {
    Point<3> lo = cell->vertex(0), hi = cell->vertex(0);
    for (const unsigned v : cell->vertex_indices())
      for (unsigned d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], cell->vertex(v)[d]);
        hi[d] = std::max(hi[d], cell->vertex(v)[d]);
      }
    n = settings_.subdivisions(lo, hi);
    for (auto& k : n)
      k = std::max(1u, k);
  }
  auto& fv = stiffness_values_[n];
  if (!fv) {
    const QGauss<1> gauss(settings_.degree + 1);
    const Quadrature<3> q =
        n == std::array<unsigned, 3>{{1, 1, 1}}
            ? Quadrature<3>(QGauss<3>(settings_.degree + 1))
            : Quadrature<3>(Quadrature<2>(QIterated<1>(gauss, n[0]), QIterated<1>(gauss, n[1])),
                            QIterated<1>(gauss, n[2]));
    fv = std::make_unique<FEValues<3>>(*mapping_, fe_, q,
                                       update_gradients | update_quadrature_points |
                                           update_JxW_values);
  }
  fv->reinit(cell);
  cell_stiffness(*fv, [this](const Point<3>& p) { return stiffness_at(p); }, Ke);
}

void ElasticitySolver::reinit_vector(DofVector& v) const {
  v.reinit(u_.get_partitioner());
}

void ElasticitySolver::setup_system(const Triangulation<3>* serial) {
  dof_handler_.distribute_dofs(fe_);
  has_hanging_nodes_ = dof_handler_.get_triangulation().has_hanging_nodes();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, relevant_dofs_);
  u_.reinit(dof_handler_.locally_owned_dofs(), relevant_dofs_, communicator_);
  reinit_vector(v_);
  const Utilities::MPI::Partitioner& part = *u_.get_partitioner();
  const std::size_t n_local = part.locally_owned_size() + part.n_ghost_indices();
  component_of_local_.assign(n_local, 0);
  // On several processes each dof's index in the serial mesh's numbering (the same FE on the
  // same cells), and the cells in the serial mesh's order: what the explicit path sums in.
  std::unique_ptr<DoFHandler<3>> serial_dofs;
  if (serial != nullptr) {
    serial_dofs = std::make_unique<DoFHandler<3>>(*serial);
    serial_dofs->distribute_dofs(fe_);
    serial_of_local_.assign(n_local, numbers::invalid_dof_index);
    serial_cell_of_active_.assign(triangulation_.n_active_cells(), 0);
  }
  const unsigned dpc = fe_.n_dofs_per_cell();
  std::vector<types::global_dof_index> indices(dpc), serial_indices(dpc);
  std::vector<std::pair<unsigned, DoFHandler<3>::active_cell_iterator>> order;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() && !cell->is_ghost())
      continue;
    cell->get_dof_indices(indices);
    for (unsigned i = 0; i < dpc; ++i)
      component_of_local_[part.global_to_local(indices[i])] =
          static_cast<unsigned char>(fe_.system_to_component_index(i).first);
    unsigned position = cell->active_cell_index();
    if (serial != nullptr) {
      const auto tc = serial->create_cell_iterator(cell->id());
      const DoFHandler<3>::active_cell_iterator sc(serial, tc->level(), tc->index(),
                                                   serial_dofs.get());
      sc->get_dof_indices(serial_indices);
      for (unsigned i = 0; i < dpc; ++i)
        serial_of_local_[part.global_to_local(indices[i])] = serial_indices[i];
      position = sc->active_cell_index();
    }
    order.emplace_back(position, cell);
    if (serial != nullptr)
      serial_cell_of_active_[cell->active_cell_index()] = position;
  }
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  cells_in_serial_order_.clear();
  for (const auto& [position, cell] : order)
    cells_in_serial_order_.push_back(cell);
}

types::global_dof_index ElasticitySolver::serial_index(types::global_dof_index dof) const {
  if (serial_of_local_.empty())
    return dof;
  return serial_of_local_[u_.get_partitioner()->global_to_local(dof)];
}

double ElasticitySolver::sum_in_serial_order(const std::vector<types::global_dof_index>& dofs,
                                             const DofVector& v) const {
  std::vector<std::pair<types::global_dof_index, double>> terms;
  terms.reserve(dofs.size());
  for (const auto g : dofs)
    terms.emplace_back(serial_index(g), v[g]);
  if (n_processes_ > 1) {
    const auto all = Utilities::MPI::all_gather(communicator_, terms);
    terms.clear();
    for (const auto& part : all)
      terms.insert(terms.end(), part.begin(), part.end());
  }
  std::sort(terms.begin(), terms.end());
  double sum = 0.0;
  for (const auto& t : terms)
    sum += t.second;
  return sum;
}

std::vector<std::pair<types::global_dof_index, double>>
ElasticitySolver::prescribed_values(const std::vector<BoundaryCondition>& conditions) const {
  // The values at the dofs of this process's cells; a condition that finds no node on any
  // process is an error on all of them.
  const auto none_anywhere = [this](std::size_t n) {
    return Utilities::MPI::sum(n, communicator_) == 0;
  };
  std::map<types::global_dof_index, double> values;
  std::map<types::global_dof_index, Point<3>> support;
  for (const auto& bc : conditions) {
    const TensorFunctionAdaptor f(bc.value);
    std::map<types::global_dof_index, double> these;
    if (bc.boundary == every_node) {
      // Every node where `where` holds: the value at its support point, per component.
      if (support.empty())
        DoFTools::map_dofs_to_support_points(*mapping_, dof_handler_, support);
      const Utilities::MPI::Partitioner& part = *u_.get_partitioner();
      for (const auto& [dof, p] : support) {
        const unsigned c = component_of_local_[part.global_to_local(dof)];
        if (bc.components[c] && (!bc.where || bc.where(p)))
          these[dof] = bc.value ? bc.value(p)[c] : 0.0;
      }
      if (none_anywhere(these.size()))
        throw std::invalid_argument("no node of the mesh lies where a condition on every node "
                                    "asks");
      values.insert(these.begin(), these.end());
      continue;
    }
    VectorTools::interpolate_boundary_values(*mapping_, dof_handler_, bc.boundary, f, these,
                                             mask_of(bc.components));
    const bool on_boundary = !none_anywhere(these.size());
    if (bc.where && on_boundary) {
      if (support.empty())
        DoFTools::map_dofs_to_support_points(*mapping_, dof_handler_, support);
      for (auto it = these.begin(); it != these.end();)
        it = bc.where(support.at(it->first)) ? std::next(it) : these.erase(it);
      if (none_anywhere(these.size())) {
        std::ostringstream msg;
        msg << "no node of boundary " << static_cast<unsigned>(bc.boundary)
            << " lies where a support condition asks";
        throw std::invalid_argument(msg.str());
      }
    }
    if (!on_boundary) {
      std::ostringstream msg;
      msg << "the mesh has no boundary with id " << static_cast<unsigned>(bc.boundary)
          << " (a boundary condition names it)";
      throw std::invalid_argument(msg.str());
    }
    values.insert(these.begin(), these.end());
  }
  return {values.begin(), values.end()};
}

StaticSolveReport
ElasticitySolver::solve_static(const std::vector<BoundaryCondition>& displacements,
                               const std::function<Tensor<1, 3>(const Point<3>&)>& body_force) {
  const auto t0 = std::chrono::steady_clock::now();
  const IndexSet& owned = dof_handler_.locally_owned_dofs();
  // Hanging nodes (a locally refined mesh) follow their parents' face; a prescribed value on a
  // hanging node is implied by its parents' (which are on the same boundary).
  AffineConstraints<double> constraints(relevant_dofs_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints);
  for (const auto& [dof, value] : prescribed_values(displacements)) {
    if (constraints.is_constrained(dof))
      continue;
    constraints.add_line(dof);
    constraints.set_inhomogeneity(dof, value);
  }
  constraints.close();

  DynamicSparsityPattern dsp(relevant_dofs_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned, communicator_, relevant_dofs_);
  TrilinosWrappers::SparseMatrix K;
  K.reinit(owned, owned, dsp, communicator_);
  TrilinosWrappers::MPI::Vector rhs(owned, communicator_);

  const QGauss<3> quadrature(settings_.degree + 1);
  // The body force's load vector (element_stiffness has its own quadrature).
  FEValues<3> fv(*mapping_, fe_, quadrature,
                 update_values | update_quadrature_points | update_JxW_values);
  const unsigned dpc = fe_.n_dofs_per_cell();
  FullMatrix<double> Ke(dpc, dpc);
  Vector<double> fe_rhs(dpc);
  std::vector<types::global_dof_index> indices(dpc);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    element_stiffness(cell, Ke);
    fe_rhs = 0.0;
    if (body_force) {
      fv.reinit(cell);
      for (unsigned q = 0; q < fv.n_quadrature_points; ++q) {
        const Tensor<1, 3> b = body_force(fv.quadrature_point(q));
        for (unsigned i = 0; i < dpc; ++i) {
          const unsigned c = fe_.system_to_component_index(i).first;
          fe_rhs(i) += fv.shape_value(i, q) * b[c] * fv.JxW(q);
        }
      }
    }
    cell->get_dof_indices(indices);
    constraints.distribute_local_to_global(Ke, fe_rhs, indices, K, rhs);
  }
  K.compress(VectorOperation::add);
  rhs.compress(VectorOperation::add);

  // ML's near null space: the six rigid-body modes (three translations, three rotations e_k x x),
  // which deal.II 9.4's AdditionalData cannot pass (it takes 0/1 modes only).
  TrilinosWrappers::PreconditionAMG amg;
  TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
  amg_data.elliptic = true;
  amg_data.higher_order_elements = settings_.degree > 1;
  amg_data.smoother_sweeps = 2;
  amg_data.aggregation_threshold = 1e-4;
  // deal.II's own set-up with its constant modes, overwritten below by the six rigid modes.
  std::vector<std::vector<bool>> constant_modes;
  DoFTools::extract_constant_modes(dof_handler_, ComponentMask(3, true), constant_modes);
  amg_data.constant_modes = constant_modes;
  Teuchos::ParameterList ml;
  std::unique_ptr<Epetra_MultiVector> deal_modes;
  amg_data.set_parameters(ml, deal_modes, K);
  // Rows of the owned dofs, in the order of the owned index set (the matrix's domain map).
  Epetra_MultiVector rigid(K.trilinos_matrix().DomainMap(), 6);
  {
    std::map<types::global_dof_index, Point<3>> x;
    DoFTools::map_dofs_to_support_points(*mapping_, dof_handler_, x);
    const Utilities::MPI::Partitioner& part = *u_.get_partitioner();
    for (const auto& [i, p] : x) {
      if (!owned.is_element(i))
        continue;
      const auto row = static_cast<int>(owned.index_within_set(i));
      const unsigned c = component_of_local_[part.global_to_local(i)];
      rigid[c][row] = 1.0;
      // rotation about axis k: (e_k x p)_c
      for (unsigned k = 0; k < 3; ++k) {
        Tensor<1, 3> e;
        e[k] = 1.0;
        rigid[3 + k][row] = cross_product_3d(e, Tensor<1, 3>(p))[c];
      }
    }
  }
  ml.set("null space: type", "pre-computed");
  ml.set("null space: dimension", rigid.NumVectors());
  ml.set("null space: vectors", rigid.Values());
  amg.initialize(K, ml);

  TrilinosWrappers::MPI::Vector x(owned, communicator_);
  for (const auto i : owned)
    x[i] = constraints.is_constrained(i) ? constraints.get_inhomogeneity(i) : 0.0;
  x.compress(VectorOperation::insert);
  const double b_norm = rhs.l2_norm();
  SolverControl control(settings_.max_iterations,
                        std::max(settings_.static_tolerance * b_norm, 1e-300));
  SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
  try {
    cg.solve(K, x, rhs, amg);
  } catch (const SolverControl::NoConvergence& e) {
    std::ostringstream msg;
    msg << "static solve: CG did not converge in " << e.last_step << " iterations (residual "
        << e.last_residual << ", target " << control.tolerance() << ")";
    throw std::runtime_error(msg.str());
  }
  constraints.distribute(x);
  for (const auto i : owned)
    u_[i] = x[i];
  u_.update_ghost_values();
  u_ghosts_current_ = true;

  StaticSolveReport report;
  report.iterations = control.last_step();
  report.residual = control.last_value();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

void ElasticitySolver::assemble_explicit_operators() {
  if (explicit_ready_)
    return;
  const Utilities::MPI::Partitioner& part = *u_.get_partitioner();
  const unsigned n_owned = part.locally_owned_size();
  const unsigned n_local = n_owned + part.n_ghost_indices();
  const auto serial_key = [&](unsigned l) {
    return serial_of_local_.empty() ? part.local_to_global(l) : serial_of_local_[l];
  };
  const unsigned dpc = fe_.n_dofs_per_cell();
  std::vector<types::global_dof_index> indices(dpc);
  std::vector<unsigned> local(dpc);
  const auto local_indices = [&](const DoFHandler<3>::active_cell_iterator& cell) {
    cell->get_dof_indices(indices);
    for (unsigned i = 0; i < dpc; ++i)
      local[i] = part.global_to_local(indices[i]);
  };

  // The owned rows' columns (local indices) from every cell that touches them, each row in the
  // serial dof order.
  {
    DynamicSparsityPattern pattern(n_owned, n_local);
    std::vector<types::global_dof_index> columns(dpc);
    for (const auto& cell : cells_in_serial_order_) {
      local_indices(cell);
      for (unsigned j = 0; j < dpc; ++j)
        columns[j] = local[j];
      std::sort(columns.begin(), columns.end());
      for (unsigned i = 0; i < dpc; ++i)
        if (local[i] < n_owned)
          pattern.add_entries(local[i], columns.begin(), columns.end(), true);
    }
    K_start_.assign(n_owned + 1, 0);
    K_column_.clear();
    std::vector<unsigned> row;
    for (unsigned r = 0; r < n_owned; ++r) {
      row.clear();
      for (auto e = pattern.begin(r); e != pattern.end(r); ++e)
        row.push_back(static_cast<unsigned>(e->column()));
      std::sort(row.begin(), row.end(),
                [&](unsigned a, unsigned b) { return serial_key(a) < serial_key(b); });
      K_column_.insert(K_column_.end(), row.begin(), row.end());
      K_start_[r + 1] = K_column_.size();
    }
    K_value_.assign(K_column_.size(), 0.0);
  }
  reinit_vector(lumped_mass_);

  // Gauss-Lobatto points are FE_Q's nodes: the mass at this rule is diagonal, with positive
  // entries for p = 1 and 2 (no row-sum needed).
  const QGaussLobatto<3> nodal(settings_.degree + 1);
  FEValues<3> fm(*mapping_, fe_, nodal,
                 update_values | update_quadrature_points | update_JxW_values);
  FullMatrix<double> Ke(dpc, dpc);
  std::vector<double> Me(dpc);
  double lambda_bound = 0.0;
  Eigen::MatrixXd A(dpc, dpc);
  for (const auto& cell : cells_in_serial_order_) {
    fm.reinit(cell);
    element_stiffness(cell, Ke);
    for (unsigned i = 0; i < dpc; ++i) {
      double m = 0.0;
      for (unsigned q = 0; q < fm.n_quadrature_points; ++q) {
        const double phi = fm.shape_value(i, q);
        m += phi * phi * solid_.density * weight_at(fm.quadrature_point(q)) * fm.JxW(q);
      }
      Me[i] = m;
    }
    local_indices(cell);
    // Each cell's share added to the owned rows in the serial mesh's cell order.
    for (unsigned i = 0; i < dpc; ++i) {
      const unsigned r = local[i];
      if (r >= n_owned)
        continue;
      const unsigned* first = K_column_.data() + K_start_[r];
      const unsigned* last = K_column_.data() + K_start_[r + 1];
      for (unsigned j = 0; j < dpc; ++j) {
        const unsigned* at = std::lower_bound(first, last, local[j], [&](unsigned a, unsigned b) {
          return serial_key(a) < serial_key(b);
        });
        K_value_[static_cast<std::size_t>(at - K_column_.data())] += Ke(i, j);
      }
      lumped_mass_.local_element(r) += Me[i];
    }
    if (!cell->is_locally_owned())
      continue;
    // lambda_max(K_e, M_e) of the scaled matrix M^-1/2 K M^-1/2; its Gershgorin bound first, and
    // the eigenvalue only where that bound could raise the maximum.
    double gershgorin = 0.0;
    for (unsigned i = 0; i < dpc; ++i) {
      double row = 0.0;
      for (unsigned j = 0; j < dpc; ++j) {
        A(i, j) = Ke(i, j) / std::sqrt(Me[i] * Me[j]);
        row += std::abs(A(i, j));
      }
      gershgorin = std::max(gershgorin, row);
    }
    if (gershgorin > lambda_bound) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A, Eigen::EigenvaluesOnly);
      lambda_bound = std::max(lambda_bound, eig.eigenvalues().maxCoeff());
    }
  }
  lambda_bound = Utilities::MPI::max(lambda_bound, communicator_);
  std::size_t bad = numbers::invalid_dof_index;
  for (unsigned r = 0; r < n_owned; ++r)
    if (!(lumped_mass_.local_element(r) > 0.0)) {
      bad = part.local_to_global(r);
      break;
    }
  bad = Utilities::MPI::min(bad, communicator_);
  if (bad != numbers::invalid_dof_index)
    throw std::logic_error("lumped mass not positive at dof " + std::to_string(bad));
  lumped_mass_.update_ghost_values();

  step_bound_.rigorous = 2.0 / std::sqrt(lambda_bound);
  explicit_ready_ = true;
}

void ElasticitySolver::apply_rows(const DofVector& u, DofVector& f) const {
  const auto n = static_cast<std::ptrdiff_t>(K_start_.size() - 1);
  const std::size_t* start = K_start_.data();
  const unsigned* column = K_column_.data();
  const double* value = K_value_.data();
  const double* x = u.begin(); // owned entries, then the ghosts
  double* y = f.begin();
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t k = start[i]; k < start[i + 1]; ++k)
      sum += value[k] * x[column[k]];
    y[i] = sum;
  }
}

void ElasticitySolver::update_displacement_ghosts() {
  if (!u_ghosts_current_) {
    u_.update_ghost_values();
    u_ghosts_current_ = true;
  }
}

DofVector ElasticitySolver::stiffness_times_displacement() {
  assemble_explicit_operators();
  update_displacement_ghosts();
  DofVector f;
  reinit_vector(f);
  apply_rows(u_, f);
  return f;
}

ExplicitStepBound ElasticitySolver::stable_time_step() {
  assemble_explicit_operators();
  if (step_bound_.power_iterations > 0)
    return step_bound_;
  // Power iteration on M^-1 K: the Rayleigh quotient approaches lambda_max from below.
  DofVector x, y;
  reinit_vector(x);
  reinit_vector(y);
  const unsigned n_owned = u_.get_partitioner()->locally_owned_size();
  for (unsigned l = 0; l < n_owned; ++l) // not orthogonal to the top mode
    x.local_element(l) = 1.0 + 0.5 * std::sin(1.0 + 7.3 * static_cast<double>(serial_index(
                                                           u_.get_partitioner()->local_to_global(l))));
  double lambda = 0.0;
  unsigned it = 0;
  for (; it < 200; ++it) {
    x.update_ghost_values();
    apply_rows(x, y);
    double xKx = 0.0, xMx = 0.0;
    for (unsigned l = 0; l < n_owned; ++l) {
      xKx += x.local_element(l) * y.local_element(l);
      xMx += x.local_element(l) * lumped_mass_.local_element(l) * x.local_element(l);
    }
    xKx = Utilities::MPI::sum(xKx, communicator_);
    xMx = Utilities::MPI::sum(xMx, communicator_);
    const double next = xKx / xMx;
    for (unsigned l = 0; l < n_owned; ++l)
      y.local_element(l) /= lumped_mass_.local_element(l);
    x.zero_out_ghost_values();
    x.equ(1.0 / y.linfty_norm(), y);
    const bool converged = std::abs(next - lambda) <= 1e-4 * next;
    lambda = next;
    if (converged)
      break;
  }
  step_bound_.estimate = 2.0 / std::sqrt(lambda);
  step_bound_.power_iterations = it + 1;
  return step_bound_;
}

void ElasticitySolver::require_conforming_mesh(const char* what) const {
  if (has_hanging_nodes_)
    throw std::invalid_argument(std::string(what) +
                                ": the mesh is locally refined (hanging nodes), which the lumped-"
                                "mass explicit path does not constrain; use a conforming mesh");
}

void ElasticitySolver::set_explicit_conditions(const std::vector<BoundaryCondition>& velocities,
                                               double damping,
                                               const std::array<bool, 3>& held) {
  require_conforming_mesh("explicit step");
  if (!(damping >= 0.0))
    throw std::invalid_argument("mass-proportional damping must be >= 0, got " +
                                std::to_string(damping));
  assemble_explicit_operators();
  const Utilities::MPI::Partitioner& part = *u_.get_partitioner();
  std::map<unsigned, double> all;
  for (const auto& [dof, value] : prescribed_values(velocities))
    if (part.in_local_range(dof))
      all[part.global_to_local(dof)] = value;
  for (unsigned l = 0; l < part.locally_owned_size(); ++l)
    if (held[component_of_local_[l]])
      all[l] = 0.0;
  prescribed_velocity_.assign(all.begin(), all.end());
  damping_ = damping;
}

void ElasticitySolver::set_local_damping(double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    throw std::invalid_argument("local damping must lie in [0, 1), got " + std::to_string(alpha));
  local_damping_ = alpha;
}

void ElasticitySolver::explicit_step(double dt, double velocity_scale) {
  compute_internal_forces();
  update_velocities(dt, velocity_scale);
  update_positions(dt);
}

void ElasticitySolver::compute_internal_forces() {
  assemble_explicit_operators();
  update_displacement_ghosts();
  if (f_.get_partitioner() != u_.get_partitioner())
    reinit_vector(f_);
  apply_rows(u_, f_);
  strain_energy_at_step_ = 0.5 * (u_ * f_); // at the level the centred kinetic energy refers to
}

void ElasticitySolver::set_step_limit(double dt_max) {
  if (!(dt_max > 0.0))
    throw std::invalid_argument("ElasticitySolver::set_step_limit: the limit must be positive");
  step_limit_ = dt_max;
}

void ElasticitySolver::update_velocities(double dt,
                                         double velocity_scale,
                                         const DofVector* damped_by) {
  require_conforming_mesh("explicit step");
  const double limit = step_limit_ > 0.0 ? step_limit_ : step_bound_.rigorous;
  if (!(dt > 0.0) || dt > limit) {
    std::ostringstream msg;
    msg << "explicit time step " << dt << " s is not in (0, " << limit << "] s, "
        << (step_limit_ > 0.0 ? "the stable step of the coupled system"
                              : "the stable step 2/omega_max of this mesh");
    throw std::invalid_argument(msg.str());
  }
  if (f_.size() != v_.size())
    throw std::logic_error("ElasticitySolver::update_velocities before compute_internal_forces");
  const unsigned n_owned = u_.get_partitioner()->locally_owned_size();
  v_prev_ = v_;
  const double c = damping_ * dt / 2.0;
  const double alpha = local_damping_;
  for (unsigned i = 0; i < n_owned; ++i) {
    // PFC's local damping on this dof's unbalanced force (as dem/local_damping.h)
    const double F = -f_.local_element(i);
    const double v = v_.local_element(i);
    const double U = damped_by ? damped_by->local_element(i) : F;
    const double damped = alpha > 0.0 ? F - alpha * std::abs(U) * ((v > 0.0) - (v < 0.0)) : F;
    v_.local_element(i) = ((1.0 - c) * v + dt * damped / lumped_mass_.local_element(i)) / (1.0 + c);
  }
  for (const auto& [local, value] : prescribed_velocity_)
    v_.local_element(local) = velocity_scale * value;
}

void ElasticitySolver::update_positions(double dt) {
  u_.zero_out_ghost_values(); // the sum below, then one exchange
  u_.add(dt, v_);
  last_dt_ = dt;
  const Utilities::MPI::Partitioner& part = *u_.get_partitioner();
  std::size_t bad = numbers::invalid_dof_index;
  for (unsigned i = 0; i < part.locally_owned_size(); ++i)
    if (!std::isfinite(u_.local_element(i))) {
      bad = part.local_to_global(i);
      break;
    }
  if (n_processes_ > 1)
    bad = Utilities::MPI::min(bad, communicator_);
  if (bad != numbers::invalid_dof_index) {
    std::ostringstream msg;
    msg << "explicit step: non-finite displacement at dof " << bad << " (time step " << dt
        << " s)";
    throw std::runtime_error(msg.str());
  }
  u_.update_ghost_values();
  u_ghosts_current_ = true;
}

void ElasticitySolver::apply_stiffness(const DofVector& u, DofVector& f) {
  assemble_explicit_operators();
  DofVector x;
  reinit_vector(x);
  x.copy_locally_owned_data_from(u);
  x.update_ghost_values();
  if (f.get_partitioner() != u_.get_partitioner())
    reinit_vector(f);
  apply_rows(x, f);
}

const DofVector& ElasticitySolver::lumped_mass() {
  assemble_explicit_operators();
  return lumped_mass_;
}

std::vector<types::global_dof_index> ElasticitySolver::prescribed_dofs() const {
  std::vector<types::global_dof_index> d;
  for (const auto& [local, value] : prescribed_velocity_)
    d.push_back(u_.get_partitioner()->local_to_global(local));
  std::sort(d.begin(), d.end());
  return d;
}

std::vector<types::global_dof_index> ElasticitySolver::boundary_dofs(types::boundary_id boundary,
                                                                     unsigned component) const {
  std::vector<bool> m(3, false);
  m.at(component) = true;
  const IndexSet& owned = dof_handler_.locally_owned_dofs();
  std::vector<types::global_dof_index> d;
  for (const auto i : DoFTools::extract_boundary_dofs(dof_handler_, ComponentMask(m), {boundary}))
    if (owned.is_element(i))
      d.push_back(i);
  return d;
}

double ElasticitySolver::energy_in(const std::function<bool(const Point<3>&)>& where) const {
  if (!explicit_ready_)
    throw std::logic_error("ElasticitySolver::energy_in before the explicit operators exist");
  const unsigned dpc = fe_.n_dofs_per_cell();
  FullMatrix<double> Ke(dpc, dpc);
  std::vector<types::global_dof_index> indices(dpc);
  Vector<double> ue(dpc), Ku(dpc);
  const Utilities::MPI::Partitioner& part = *u_.get_partitioner();
  std::vector<bool> counted(part.locally_owned_size(), false);
  const bool centred = v_prev_.size() == v_.size();
  // v at the cells' dofs, ghosts too: on one process v_ itself (it has none)
  DofVector ghosted;
  if (n_processes_ > 1) {
    ghosted = v_;
    ghosted.update_ghost_values();
  }
  const DofVector& v = n_processes_ > 1 ? ghosted : v_;
  double e = 0.0;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || (where && !where(cell->center())))
      continue;
    element_stiffness(cell, Ke);
    cell->get_dof_indices(indices);
    // u_n = u_{n+1} - dt v_{n+1/2}: the level the centred velocity refers to
    for (unsigned i = 0; i < dpc; ++i)
      ue[i] = u_[indices[i]] - (centred ? last_dt_ * v[indices[i]] : 0.0);
    Ke.vmult(Ku, ue);
    e += 0.5 * (ue * Ku);
    for (unsigned i = 0; i < dpc; ++i) {
      const auto g = indices[i];
      if (!part.in_local_range(g))
        continue; // its owner counts it
      const unsigned l = part.global_to_local(g);
      if (counted[l])
        continue;
      counted[l] = true;
      const double vg = centred ? 0.5 * (v[g] + v_prev_[g]) : v[g];
      e += 0.5 * lumped_mass_[g] * vg * vg;
    }
  }
  return n_processes_ > 1 ? Utilities::MPI::sum(e, communicator_) : e;
}

double ElasticitySolver::kinetic_energy() const {
  // v at the integer step: the mean of the half-step velocities on either side of it.
  double e = 0.0;
  const bool centred = v_prev_.size() == v_.size();
  const unsigned n_owned = u_.get_partitioner()->locally_owned_size();
  for (unsigned i = 0; i < n_owned; ++i) {
    const double v = centred ? 0.5 * (v_.local_element(i) + v_prev_.local_element(i))
                             : v_.local_element(i);
    e += 0.5 * lumped_mass_.local_element(i) * v * v;
  }
  return n_processes_ > 1 ? Utilities::MPI::sum(e, communicator_) : e;
}

double ElasticitySolver::leapfrog_energy() {
  if (v_prev_.size() != v_.size())
    return kinetic_energy() + strain_energy();
  double e = 0.0;
  const unsigned n_owned = u_.get_partitioner()->locally_owned_size();
  for (unsigned i = 0; i < n_owned; ++i)
    e += 0.5 * lumped_mass_.local_element(i) * v_prev_.local_element(i) * v_.local_element(i);
  if (n_processes_ > 1)
    e = Utilities::MPI::sum(e, communicator_);
  return e + strain_energy_at_step_;
}

double ElasticitySolver::strain_energy() {
  if (v_prev_.size() == u_.size())
    return strain_energy_at_step_;
  return 0.5 * (u_ * stiffness_times_displacement());
}

Tensor<1, 3> ElasticitySolver::internal_force_on(types::boundary_id boundary) {
  const DofVector f = stiffness_times_displacement();
  Tensor<1, 3> sum;
  for (unsigned d = 0; d < 3; ++d)
    sum[d] = sum_in_serial_order(boundary_dofs(boundary, d), f);
  return sum;
}

unsigned ElasticitySolver::first_owned_cell_holding(const Point<3>& p,
                                                    DoFHandler<3>::active_cell_iterator& cell,
                                                    Point<3>& reference) const {
  // Of the cells that hold p (several where it lies on a face, where the stress jumps), the one
  // first in the serial mesh's order: the same cell on any partition.
  unsigned best = std::numeric_limits<unsigned>::max();
  try {
    for (const auto& [c, x] :
         GridTools::find_all_active_cells_around_point(*mapping_, dof_handler_, p, 1e-10)) {
      if (!c->is_locally_owned())
        continue;
      const unsigned position = serial_cell(*c);
      if (position < best) {
        best = position;
        cell = c;
        reference = x;
      }
    }
  } catch (const std::exception&) {
    // not in a cell of this process
  }
  return best;
}

unsigned ElasticitySolver::owner_of_first(unsigned mine) const {
  constexpr unsigned none = std::numeric_limits<unsigned>::max();
  const unsigned first = n_processes_ > 1 ? Utilities::MPI::min(mine, communicator_) : mine;
  const unsigned candidate = first != none && mine == first ? rank_ : n_processes_;
  return n_processes_ > 1 ? Utilities::MPI::min(candidate, communicator_) : candidate;
}

unsigned ElasticitySolver::owner_of_point(const Point<3>& p) const {
  DoFHandler<3>::active_cell_iterator cell;
  Point<3> reference;
  return owner_of_first(first_owned_cell_holding(p, cell, reference));
}

std::vector<double> ElasticitySolver::evaluate_at(
    const Point<3>& p,
    const char* what,
    const std::function<std::vector<double>(const FEValues<3>&)>& evaluate,
    UpdateFlags flags) const {
  DoFHandler<3>::active_cell_iterator cell;
  Point<3> reference;
  const unsigned owner = owner_of_first(first_owned_cell_holding(p, cell, reference));
  if (owner == n_processes_) {
    std::ostringstream msg;
    msg << what << ": the point (" << p << ") lies outside the mesh";
    throw std::invalid_argument(msg.str());
  }
  std::vector<double> values;
  if (owner == rank_) {
    const Quadrature<3> q(GeometryInfo<3>::project_to_unit_cell(reference));
    FEValues<3> fv(*mapping_, fe_, q, flags);
    fv.reinit(cell);
    values = evaluate(fv);
  }
  if (n_processes_ == 1)
    return values;
  return Utilities::MPI::broadcast(communicator_, values, owner);
}

SymmetricTensor<2, 3> ElasticitySolver::stress_at(const Point<3>& p) const {
  const std::vector<double> s = evaluate_at(
      p, "stress_at",
      [this](const FEValues<3>& fv) {
        std::vector<Tensor<2, 3>> grad(1);
        fv[FEValuesExtractors::Vector(0)].get_function_gradients(u_, grad);
        const SymmetricTensor<2, 3> sigma =
            stiffness_at(fv.quadrature_point(0)) * symmetrize(grad[0]);
        return std::vector<double>{sigma[0][0], sigma[1][1], sigma[2][2],
                                   sigma[1][2], sigma[0][2], sigma[0][1]};
      },
      update_gradients | update_quadrature_points);
  SymmetricTensor<2, 3> sigma;
  sigma[0][0] = s[0];
  sigma[1][1] = s[1];
  sigma[2][2] = s[2];
  sigma[1][2] = s[3];
  sigma[0][2] = s[4];
  sigma[0][1] = s[5];
  return sigma;
}

Tensor<1, 3> ElasticitySolver::displacement_at(const Point<3>& p) const {
  const std::vector<double> d = evaluate_at(
      p, "displacement_at",
      [this](const FEValues<3>& fv) {
        std::vector<Tensor<1, 3>> u(1);
        fv[FEValuesExtractors::Vector(0)].get_function_values(u_, u);
        return std::vector<double>{u[0][0], u[0][1], u[0][2]};
      },
      update_values);
  return Tensor<1, 3>({d[0], d[1], d[2]});
}

namespace {
// deal.II numbers a hexahedron's vertices lexicographically; XDMF (as VTK) goes round the bottom
// face, then the top.
constexpr unsigned xdmf_order[8] = {0, 1, 3, 2, 4, 5, 7, 6};
} // namespace

MeshSnapshot ElasticitySolver::mesh_snapshot() const {
  MeshSnapshot m;
  std::vector<std::int64_t> index(triangulation_.n_vertices(), -1);
  const QMidpoint<3> centre;
  FEValues<3> fv(*mapping_, fe_, centre, update_gradients | update_quadrature_points);
  std::vector<Tensor<2, 3>> grad(1);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    for (unsigned k = 0; k < 8; ++k) {
      const unsigned v = xdmf_order[k];
      const unsigned vi = cell->vertex_index(v);
      if (index[vi] < 0) {
        index[vi] = static_cast<std::int64_t>(m.weight.size());
        const Point<3>& x = cell->vertex(v);
        for (unsigned c = 0; c < 3; ++c) {
          const double u = u_[cell->vertex_dof_index(v, c)];
          m.positions.push_back(x[c] + u);
          m.displacements.push_back(u);
        }
        m.weight.push_back(weight_at(x));
      }
      m.hexahedra.push_back(static_cast<std::uint32_t>(index[vi]));
    }
    fv.reinit(cell);
    fv[FEValuesExtractors::Vector(0)].get_function_gradients(u_, grad);
    const SymmetricTensor<2, 3> sigma = stiffness_at(fv.quadrature_point(0)) * symmetrize(grad[0]);
    for (const double c :
         {sigma[0][0], sigma[1][1], sigma[2][2], sigma[1][2], sigma[0][2], sigma[0][1]})
      m.stress.push_back(c);
  }
  return m;
}

MeshSnapshot ElasticitySolver::gathered_mesh_snapshot() {
  update_displacement_ghosts();
  MeshSnapshot mine = mesh_snapshot();
  if (n_processes_ == 1)
    return mine;
  const auto positions = Utilities::MPI::gather(communicator_, mine.positions);
  const auto displacements = Utilities::MPI::gather(communicator_, mine.displacements);
  const auto weight = Utilities::MPI::gather(communicator_, mine.weight);
  const auto hexahedra = Utilities::MPI::gather(communicator_, mine.hexahedra);
  const auto stress = Utilities::MPI::gather(communicator_, mine.stress);
  // Each point's node, by its x dof in the serial order (in mesh_snapshot()'s order of points): a
  // vertex two processes share is kept once, from the first process that has it; two nodes at
  // one place (the plates of a joint, which pass through each other) stay two.
  std::vector<types::global_dof_index> node;
  {
    std::vector<bool> seen_here(triangulation_.n_vertices(), false);
    for (const auto& cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned v : xdmf_order)
          if (!seen_here[cell->vertex_index(v)]) {
            seen_here[cell->vertex_index(v)] = true;
            node.push_back(serial_index(cell->vertex_dof_index(v, 0)));
          }
  }
  const auto nodes = Utilities::MPI::gather(communicator_, node);
  MeshSnapshot all;
  std::map<types::global_dof_index, std::uint32_t> seen;
  for (std::size_t r = 0; r < positions.size(); ++r) { // process 0 only: the others get none
    std::vector<std::uint32_t> index(positions[r].size() / 3);
    for (std::size_t v = 0; v < index.size(); ++v) {
      const auto [it, added] =
          seen.emplace(nodes[r][v], static_cast<std::uint32_t>(all.n_points()));
      index[v] = it->second;
      if (!added)
        continue;
      all.positions.insert(all.positions.end(), &positions[r][3 * v], &positions[r][3 * v] + 3);
      all.displacements.insert(all.displacements.end(), &displacements[r][3 * v],
                               &displacements[r][3 * v] + 3);
      if (!weight[r].empty())
        all.weight.push_back(weight[r][v]);
    }
    for (const std::uint32_t v : hexahedra[r])
      all.hexahedra.push_back(index[v]);
    all.stress.insert(all.stress.end(), stress[r].begin(), stress[r].end());
  }
  return all;
}

void ElasticitySolver::write_output(const std::string& directory, const std::string& name) const {
  DofVector u(u_);
  u.update_ghost_values();
  DataOut<3> out;
  out.attach_dof_handler(dof_handler_);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      3, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(u, std::vector<std::string>(3, "displacement_m"), DataOut<3>::type_dof_data,
                      vec);
  const StressPostprocessor stress(*this);
  out.add_data_vector(u, stress);
  out.build_patches(*mapping_, settings_.degree);
  DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(true, true));
  out.write_filtered_data(filter);
  const std::string h5 = name + ".h5";
  const std::filesystem::path dir(directory);
  out.write_hdf5_parallel(filter, (dir / h5).string(), communicator_);
  std::vector<XDMFEntry> entries{out.create_xdmf_entry(filter, h5, 0.0, communicator_)};
  out.write_xdmf_file(entries, (dir / (name + ".xdmf")).string(), communicator_);
}

void ElasticitySolver::save_state(StateArchive& a, const std::string& prefix) const {
  if (n_processes_ > 1)
    throw std::logic_error("checkpoints of a continuum on several processes are not written yet");
  const auto put = [&](const char* name, const DofVector& v) {
    a.put(prefix + "." + name, std::vector<double>(v.begin(), v.end()));
  };
  put("u", u_);
  put("v", v_);
  put("v_prev", v_prev_);
  put("f", f_);
  a.put(prefix + ".scalars", std::vector<double>{last_dt_, strain_energy_at_step_});
}

void ElasticitySolver::restore_state(const StateArchive& a, const std::string& prefix) {
  if (n_processes_ > 1)
    throw std::logic_error("checkpoints of a continuum on several processes are not read yet");
  const std::size_t n = dof_handler_.n_dofs();
  // u and v have this mesh's size; the last step's vectors that too, or none before a step.
  const auto get = [&](const char* name, DofVector& v, bool may_be_empty) {
    const std::string key = prefix + "." + name;
    const std::vector<double>& s = a.get<double>(key);
    if (s.size() != n && !(may_be_empty && s.empty()))
      throw StateMismatch("checkpoint: array '" + key + "' has " + std::to_string(s.size()) +
                          " entries, this run's continuum has " + std::to_string(n) + " dofs");
    if (s.empty()) {
      v.reinit(0);
      return;
    }
    reinit_vector(v);
    std::copy(s.begin(), s.end(), v.begin());
  };
  get("u", u_, false);
  get("v", v_, false);
  get("v_prev", v_prev_, true);
  get("f", f_, true);
  u_.update_ghost_values();
  u_ghosts_current_ = true;
  std::vector<double> scalars;
  a.get(prefix + ".scalars", scalars, 2);
  last_dt_ = scalars[0];
  strain_energy_at_step_ = scalars[1];
}

} // namespace fdem::fem
