#include "fem/elasticity_solver.h"

#include "fem/orthotropic_elasticity.h"

#include <Eigen/Eigenvalues>
#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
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
                                   const ElasticitySettings& settings)
    : triangulation_(triangulation)
    , solid_(solid)
    , settings_(settings)
    , C_(elasticity_tensor(solid.stiffness))
    , fe_(FE_Q<3>(settings.degree), 3)
    , mapping_(std::make_unique<MappingQ<3>>(settings.degree))
    , dof_handler_(triangulation) {
  if (settings.degree < 1 || settings.degree > 2)
    throw std::invalid_argument("ElasticitySolver: degree must be 1 or 2, got " +
                                std::to_string(settings.degree));
  if (!(solid.density > 0.0))
    throw std::invalid_argument("ElasticitySolver: density must be positive, got " +
                                std::to_string(solid.density));
  setup_system();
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

void ElasticitySolver::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  has_hanging_nodes_ = dof_handler_.get_triangulation().has_hanging_nodes();
  component_of_dof_.assign(dof_handler_.n_dofs(), 0);
  for (unsigned d = 0; d < 3; ++d) {
    std::vector<bool> m(3, false);
    m[d] = true;
    for (const auto i : DoFTools::extract_dofs(dof_handler_, ComponentMask(m)))
      component_of_dof_[i] = d;
  }
  u_.reinit(dof_handler_.n_dofs());
  v_.reinit(dof_handler_.n_dofs());
}


std::vector<std::pair<types::global_dof_index, double>>
ElasticitySolver::prescribed_values(const std::vector<BoundaryCondition>& conditions) const {
  std::map<types::global_dof_index, double> values;
  std::map<types::global_dof_index, Point<3>> support;
  for (const auto& bc : conditions) {
    const TensorFunctionAdaptor f(bc.value);
    std::map<types::global_dof_index, double> these;
    if (bc.boundary == every_node) {
      // Every node where `where` holds: the value at its support point, per component.
      if (support.empty())
        DoFTools::map_dofs_to_support_points(*mapping_, dof_handler_, support);
      for (const auto& [dof, p] : support) {
        const unsigned c = component_of_dof_[dof];
        if (bc.components[c] && (!bc.where || bc.where(p)))
          these[dof] = bc.value ? bc.value(p)[c] : 0.0;
      }
      if (these.empty())
        throw std::invalid_argument("no node of the mesh lies where a condition on every node "
                                    "asks");
      values.insert(these.begin(), these.end());
      continue;
    }
    VectorTools::interpolate_boundary_values(*mapping_, dof_handler_, bc.boundary, f, these,
                                             mask_of(bc.components));
    if (bc.where && !these.empty()) {
      if (support.empty())
        DoFTools::map_dofs_to_support_points(*mapping_, dof_handler_, support);
      for (auto it = these.begin(); it != these.end();)
        it = bc.where(support.at(it->first)) ? std::next(it) : these.erase(it);
      if (these.empty()) {
        std::ostringstream msg;
        msg << "no node of boundary " << static_cast<unsigned>(bc.boundary)
            << " lies where a support condition asks";
        throw std::invalid_argument(msg.str());
      }
    }
    if (these.empty()) {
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
  const types::global_dof_index n = dof_handler_.n_dofs();
  // Hanging nodes (a locally refined mesh) follow their parents' face; a prescribed value on a
  // hanging node is implied by its parents' (which are on the same boundary).
  AffineConstraints<double> constraints;
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints);
  for (const auto& [dof, value] : prescribed_values(displacements)) {
    if (constraints.is_constrained(dof))
      continue;
    constraints.add_line(dof);
    constraints.set_inhomogeneity(dof, value);
  }
  constraints.close();

  DynamicSparsityPattern dsp(n);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints, false);
  const IndexSet all = complete_index_set(n);
  TrilinosWrappers::SparseMatrix K;
  K.reinit(all, dsp, MPI_COMM_SELF);
  Vector<double> rhs(n);

  const QGauss<3> quadrature(settings_.degree + 1);
  // The body force's load vector (element_stiffness has its own quadrature).
  FEValues<3> fv(*mapping_, fe_, quadrature,
                 update_values | update_quadrature_points | update_JxW_values);
  const unsigned dpc = fe_.n_dofs_per_cell();
  FullMatrix<double> Ke(dpc, dpc);
  Vector<double> fe_rhs(dpc);
  std::vector<types::global_dof_index> indices(dpc);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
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
  Epetra_MultiVector rigid(K.trilinos_matrix().DomainMap(), 6);
  {
    std::map<types::global_dof_index, Point<3>> x;
    DoFTools::map_dofs_to_support_points(*mapping_, dof_handler_, x);
    for (const auto& [i, p] : x) {
      const unsigned c = component_of_dof_[i];
      rigid[c][i] = 1.0;
      // rotation about axis k: (e_k x p)_c
      for (unsigned k = 0; k < 3; ++k) {
        Tensor<1, 3> e;
        e[k] = 1.0;
        rigid[3 + k][i] = cross_product_3d(e, Tensor<1, 3>(p))[c];
      }
    }
  }
  ml.set("null space: type", "pre-computed");
  ml.set("null space: dimension", rigid.NumVectors());
  ml.set("null space: vectors", rigid.Values());
  amg.initialize(K, ml);

  TrilinosWrappers::MPI::Vector x(all, MPI_COMM_SELF), b(all, MPI_COMM_SELF);
  for (types::global_dof_index i = 0; i < n; ++i) {
    b[i] = rhs[i];
    x[i] = constraints.is_constrained(i) ? constraints.get_inhomogeneity(i) : 0.0;
  }
  b.compress(VectorOperation::insert);
  x.compress(VectorOperation::insert);
  const double b_norm = b.l2_norm();
  SolverControl control(settings_.max_iterations,
                        std::max(settings_.static_tolerance * b_norm, 1e-300));
  SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
  try {
    cg.solve(K, x, b, amg);
  } catch (const SolverControl::NoConvergence& e) {
    std::ostringstream msg;
    msg << "static solve: CG did not converge in " << e.last_step << " iterations (residual "
        << e.last_residual << ", target " << control.tolerance() << ")";
    throw std::runtime_error(msg.str());
  }
  for (types::global_dof_index i = 0; i < n; ++i)
    u_[i] = x[i];
  constraints.distribute(u_);

  StaticSolveReport report;
  report.iterations = control.last_step();
  report.residual = control.last_value();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

void ElasticitySolver::assemble_explicit_operators() {
  if (explicit_ready_)
    return;
  const types::global_dof_index n = dof_handler_.n_dofs();
  DynamicSparsityPattern dsp(n);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp);
  stiffness_.reinit(complete_index_set(n), dsp, MPI_COMM_SELF);
  lumped_mass_.reinit(n);

  // Gauss-Lobatto points are FE_Q's nodes: the mass at this rule is diagonal, with positive
  // entries for p = 1 and 2 (no row-sum needed).
  const QGaussLobatto<3> nodal(settings_.degree + 1);
  FEValues<3> fm(*mapping_, fe_, nodal,
                 update_values | update_quadrature_points | update_JxW_values);
  const unsigned dpc = fe_.n_dofs_per_cell();
  FullMatrix<double> Ke(dpc, dpc);
  std::vector<double> Me(dpc);
  std::vector<types::global_dof_index> indices(dpc);
  double lambda_bound = 0.0;
  Eigen::MatrixXd A(dpc, dpc);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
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
    cell->get_dof_indices(indices);
    stiffness_.add(indices, Ke);
    for (unsigned i = 0; i < dpc; ++i)
      lumped_mass_[indices[i]] += Me[i];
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
  stiffness_.compress(VectorOperation::add);
  for (types::global_dof_index i = 0; i < n; ++i)
    if (!(lumped_mass_[i] > 0.0))
      throw std::logic_error("lumped mass not positive at dof " + std::to_string(i));
  K_start_.assign(n + 1, 0);
  K_column_.clear();
  K_value_.clear();
  for (types::global_dof_index i = 0; i < n; ++i) {
    for (auto e = stiffness_.begin(i); e != stiffness_.end(i); ++e) {
      K_column_.push_back(static_cast<unsigned>(e->column()));
      K_value_.push_back(e->value());
    }
    K_start_[i + 1] = K_column_.size();
  }

  step_bound_.rigorous = 2.0 / std::sqrt(lambda_bound);
  explicit_ready_ = true;
}

ExplicitStepBound ElasticitySolver::stable_time_step() {
  assemble_explicit_operators();
  if (step_bound_.power_iterations > 0)
    return step_bound_;
  // Power iteration on M^-1 K: the Rayleigh quotient approaches lambda_max from below.
  const types::global_dof_index n = dof_handler_.n_dofs();
  Vector<double> x(n), y(n);
  for (types::global_dof_index i = 0; i < n; ++i)
    x[i] =
        1.0 + 0.5 * std::sin(1.0 + 7.3 * static_cast<double>(i)); // not orthogonal to the top mode
  double lambda = 0.0;
  unsigned it = 0;
  for (; it < 200; ++it) {
    stiffness_.vmult(y, x);
    double xKx = 0.0, xMx = 0.0;
    for (types::global_dof_index i = 0; i < n; ++i) {
      xKx += x[i] * y[i];
      xMx += x[i] * lumped_mass_[i] * x[i];
    }
    const double next = xKx / xMx;
    for (types::global_dof_index i = 0; i < n; ++i)
      y[i] /= lumped_mass_[i];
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
  std::map<types::global_dof_index, double> all;
  for (const auto& [dof, value] : prescribed_values(velocities))
    all[dof] = value;
  for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i)
    if (held[component_of_dof_[i]])
      all[i] = 0.0;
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
  const auto n = static_cast<std::ptrdiff_t>(dof_handler_.n_dofs());
  f_.reinit(dof_handler_.n_dofs(), /*omit_zeroing_entries=*/true);
  const std::size_t* start = K_start_.data();
  const unsigned* column = K_column_.data();
  const double* value = K_value_.data();
  const double* u = u_.begin();
  double* f = f_.begin();
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t k = start[i]; k < start[i + 1]; ++k)
      sum += value[k] * u[column[k]];
    f[i] = sum;
  }
  strain_energy_at_step_ = 0.5 * (u_ * f_); // at the level the centred kinetic energy refers to
}

void ElasticitySolver::set_step_limit(double dt_max) {
  if (!(dt_max > 0.0))
    throw std::invalid_argument("ElasticitySolver::set_step_limit: the limit must be positive");
  step_limit_ = dt_max;
}

void ElasticitySolver::update_velocities(double dt,
                                         double velocity_scale,
                                         const Vector<double>* damped_by) {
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
  const types::global_dof_index n = dof_handler_.n_dofs();
  v_prev_ = v_;
  const double c = damping_ * dt / 2.0;
  const double alpha = local_damping_;
  for (types::global_dof_index i = 0; i < n; ++i) {
    // PFC's local damping on this dof's unbalanced force (as dem/local_damping.h)
    const double F = -f_[i];
    const double v = v_[i];
    const double U = damped_by ? (*damped_by)[i] : F;
    const double damped = alpha > 0.0 ? F - alpha * std::abs(U) * ((v > 0.0) - (v < 0.0)) : F;
    v_[i] = ((1.0 - c) * v + dt * damped / lumped_mass_[i]) / (1.0 + c);
  }
  for (const auto& [dof, value] : prescribed_velocity_)
    v_[dof] = velocity_scale * value;
}

void ElasticitySolver::update_positions(double dt) {
  u_.add(dt, v_);
  last_dt_ = dt;
  for (types::global_dof_index i = 0; i < u_.size(); ++i)
    if (!std::isfinite(u_[i])) {
      std::ostringstream msg;
      msg << "explicit step: non-finite displacement at dof " << i << " (time step " << dt << " s)";
      throw std::runtime_error(msg.str());
    }
}

void ElasticitySolver::apply_stiffness(const Vector<double>& u, Vector<double>& f) {
  assemble_explicit_operators();
  f.reinit(u.size(), true);
  stiffness_.vmult(f, u);
}

const Vector<double>& ElasticitySolver::lumped_mass() {
  assemble_explicit_operators();
  return lumped_mass_;
}

std::vector<types::global_dof_index> ElasticitySolver::prescribed_dofs() const {
  std::vector<types::global_dof_index> d;
  for (const auto& [dof, value] : prescribed_velocity_)
    d.push_back(dof);
  std::sort(d.begin(), d.end());
  return d;
}

std::vector<types::global_dof_index> ElasticitySolver::boundary_dofs(types::boundary_id boundary,
                                                                     unsigned component) const {
  std::vector<bool> m(3, false);
  m.at(component) = true;
  std::vector<types::global_dof_index> d;
  for (const auto i : DoFTools::extract_boundary_dofs(dof_handler_, ComponentMask(m), {boundary}))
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
  std::vector<bool> counted(dof_handler_.n_dofs(), false);
  const bool centred = v_prev_.size() == v_.size();
  double e = 0.0;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (where && !where(cell->center()))
      continue;
    element_stiffness(cell, Ke);
    cell->get_dof_indices(indices);
    // u_n = u_{n+1} - dt v_{n+1/2}: the level the centred velocity refers to
    for (unsigned i = 0; i < dpc; ++i)
      ue[i] = u_[indices[i]] - (centred ? last_dt_ * v_[indices[i]] : 0.0);
    Ke.vmult(Ku, ue);
    e += 0.5 * (ue * Ku);
    for (unsigned i = 0; i < dpc; ++i) {
      const auto g = indices[i];
      if (counted[g])
        continue;
      counted[g] = true;
      const double v = centred ? 0.5 * (v_[g] + v_prev_[g]) : v_[g];
      e += 0.5 * lumped_mass_[g] * v * v;
    }
  }
  return e;
}

double ElasticitySolver::kinetic_energy() const {
  // v at the integer step: the mean of the half-step velocities on either side of it.
  double e = 0.0;
  const bool centred = v_prev_.size() == v_.size();
  for (types::global_dof_index i = 0; i < v_.size(); ++i) {
    const double v = centred ? 0.5 * (v_[i] + v_prev_[i]) : v_[i];
    e += 0.5 * lumped_mass_[i] * v * v;
  }
  return e;
}

double ElasticitySolver::leapfrog_energy() {
  if (v_prev_.size() != v_.size())
    return kinetic_energy() + strain_energy();
  double e = 0.0;
  for (types::global_dof_index i = 0; i < v_.size(); ++i)
    e += 0.5 * lumped_mass_[i] * v_prev_[i] * v_[i];
  return e + strain_energy_at_step_;
}

double ElasticitySolver::strain_energy() {
  if (v_prev_.size() == u_.size())
    return strain_energy_at_step_;
  assemble_explicit_operators();
  Vector<double> f(u_.size());
  stiffness_.vmult(f, u_);
  return 0.5 * (u_ * f);
}

Tensor<1, 3> ElasticitySolver::internal_force_on(types::boundary_id boundary) {
  assemble_explicit_operators();
  Vector<double> f(u_.size());
  stiffness_.vmult(f, u_);
  Tensor<1, 3> sum;
  for (unsigned d = 0; d < 3; ++d) {
    std::vector<bool> m(3, false);
    m[d] = true;
    const IndexSet dofs =
        DoFTools::extract_boundary_dofs(dof_handler_, ComponentMask(m), {boundary});
    for (const auto i : dofs)
      sum[d] += f[i];
  }
  return sum;
}

SymmetricTensor<2, 3> ElasticitySolver::stress_at(const Point<3>& p) const {
  const auto found = GridTools::find_active_cell_around_point(*mapping_, dof_handler_, p);
  if (found.first.state() != IteratorState::valid) {
    std::ostringstream msg;
    msg << "stress_at: the point (" << p << ") lies outside the mesh";
    throw std::invalid_argument(msg.str());
  }
  const Quadrature<3> q(GeometryInfo<3>::project_to_unit_cell(found.second));
  FEValues<3> fv(*mapping_, fe_, q, update_gradients | update_quadrature_points);
  fv.reinit(found.first);
  std::vector<Tensor<2, 3>> grad(1);
  fv[FEValuesExtractors::Vector(0)].get_function_gradients(u_, grad);
  return stiffness_at(fv.quadrature_point(0)) * symmetrize(grad[0]);
}

MeshSnapshot ElasticitySolver::mesh_snapshot() const {
  MeshSnapshot m;
  const auto& vertices = triangulation_.get_vertices();
  std::vector<std::int64_t> index(vertices.size(), -1);
  // deal.II numbers a hexahedron's vertices lexicographically; XDMF (as VTK) goes round the bottom
  // face, then the top.
  static constexpr unsigned xdmf_order[8] = {0, 1, 3, 2, 4, 5, 7, 6};
  const QMidpoint<3> centre;
  FEValues<3> fv(*mapping_, fe_, centre, update_gradients | update_quadrature_points);
  std::vector<Tensor<2, 3>> grad(1);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    for (unsigned k = 0; k < 8; ++k) {
      const unsigned v = xdmf_order[k];
      const unsigned vi = cell->vertex_index(v);
      if (index[vi] < 0) {
        index[vi] = static_cast<std::int64_t>(m.weight.size());
        const Point<3>& x = vertices[vi];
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

void ElasticitySolver::write_output(const std::string& directory, const std::string& name) const {
  DataOut<3> out;
  out.attach_dof_handler(dof_handler_);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      3, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(u_, std::vector<std::string>(3, "displacement_m"), DataOut<3>::type_dof_data,
                      vec);
  const StressPostprocessor stress(*this);
  out.add_data_vector(u_, stress);
  out.build_patches(*mapping_, settings_.degree);
  DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(true, true));
  out.write_filtered_data(filter);
  const std::string h5 = name + ".h5";
  const std::filesystem::path dir(directory);
  out.write_hdf5_parallel(filter, (dir / h5).string(), MPI_COMM_SELF);
  std::vector<XDMFEntry> entries{out.create_xdmf_entry(filter, h5, 0.0, MPI_COMM_SELF)};
  out.write_xdmf_file(entries, (dir / (name + ".xdmf")).string(), MPI_COMM_SELF);
}

void ElasticitySolver::save_state(StateArchive& a, const std::string& prefix) const {
  const auto put = [&](const char* name, const dealii::Vector<double>& v) {
    a.put(prefix + "." + name, std::vector<double>(v.begin(), v.end()));
  };
  put("u", u_);
  put("v", v_);
  put("v_prev", v_prev_);
  put("f", f_);
  a.put(prefix + ".scalars", std::vector<double>{last_dt_, strain_energy_at_step_});
}

void ElasticitySolver::restore_state(const StateArchive& a, const std::string& prefix) {
  const std::size_t n = dof_handler_.n_dofs();
  // u and v have this mesh's size; the last step's vectors that too, or none before a step.
  const auto get = [&](const char* name, dealii::Vector<double>& v, bool may_be_empty) {
    const std::string key = prefix + "." + name;
    const std::vector<double>& s = a.get<double>(key);
    if (s.size() != n && !(may_be_empty && s.empty()))
      throw StateMismatch("checkpoint: array '" + key + "' has " + std::to_string(s.size()) +
                          " entries, this run's continuum has " + std::to_string(n) + " dofs");
    v.reinit(s.size(), /*omit_zeroing_entries=*/true);
    std::copy(s.begin(), s.end(), v.begin());
  };
  get("u", u_, false);
  get("v", v_, false);
  get("v_prev", v_prev_, true);
  get("f", f_, true);
  std::vector<double> scalars;
  a.get(prefix + ".scalars", scalars, 2);
  last_dt_ = scalars[0];
  strain_energy_at_step_ = scalars[1];
}

} // namespace fdem::fem
