#pragma once

// The continuum far field: linear elasticity of an orthotropic solid on deal.II, static (CG with
// Trilinos' algebraic multigrid) and explicit (central differences with a lumped mass). Included by
// the fem tests and the fem run command only: it pulls in deal.II's headers.

#include "common/elastic_constants.h"
#include "common/particle_snapshot.h"
#include "common/state_archive.h"

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fdem::fem {

/// The solid: its Voigt stiffness in the global axes (turn the lamina constants first, see
/// OrthotropicElasticConstants::turned_about_z) and its density.
struct ElasticSolid {
  Voigt6 stiffness = Voigt6::Zero();
  double density = 0.0; ///< kg/m^3
};

/// The BoundaryCondition::boundary that selects every node of the mesh (with `where`: a region of
/// the solid, as a grip that holds a plate's whole end).
constexpr dealii::types::boundary_id every_node = dealii::numbers::invalid_boundary_id;

/// A displacement (static) or velocity (explicit) prescribed on some components of a boundary
/// (or, with boundary = every_node, of the nodes where `where` holds).
struct BoundaryCondition {
  dealii::types::boundary_id boundary = 0;
  std::array<bool, 3> components{{true, true, true}};
  /// Value per component at a point (displacement in m, or velocity in m/s); empty: zero.
  std::function<dealii::Tensor<1, 3>(const dealii::Point<3>&)> value;
  /// Only the boundary's nodes where this holds (a line or point support); empty: all of them.
  std::function<bool(const dealii::Point<3>&)> where;
};

struct ElasticitySettings {
  unsigned degree = 1; ///< FE_Q degree, 1 or 2
  /// Weight alpha(x) in (0, 1] on stiffness and mass (the handshake's partition of unity);
  /// empty: 1.
  std::function<double(const dealii::Point<3>&)> weight;
  /// A stiffness that varies through the solid (Voigt, global axes): it replaces the solid's
  /// wherever given (empty: the solid's everywhere). The density stays the solid's.
  std::function<Voigt6(const dealii::Point<3>&)> stiffness;
  /// Where such a stiffness jumps inside a cell, the cell's Gauss rule can be iterated: for a cell
  /// with corners lo, hi it returns the number of equal sub-intervals along x, y, z (empty: one).
  std::function<std::array<unsigned, 3>(const dealii::Point<3>& lo, const dealii::Point<3>& hi)>
      subdivisions;
  double static_tolerance = 1e-10; ///< CG: |r| <= tolerance |b|
  unsigned max_iterations = 5000;
};

struct StaticSolveReport {
  unsigned iterations = 0;
  double residual = 0.0; ///< final |r|
  double wall_time_s = 0.0;
};

/// Stable explicit step of the lumped-mass central difference: 2 / omega_max.
struct ExplicitStepBound {
  double rigorous = 0.0; ///< from max over cells of lambda_max(K_e, M_e) (an upper bound on
                         ///< omega_max^2: Irons and Treharne), so the step is safe
  double estimate = 0.0; ///< from a power iteration on M^-1 K (a lower bound on omega_max^2)
  unsigned power_iterations = 0;
};

/// Orthotropic linear elasticity in 3D: FESystem of FE_Q(p)^3 on a hexahedral mesh, stiffness
/// C : eps with C scaled by the weight alpha(x) at every quadrature point, lumped mass
/// (Gauss-Lobatto nodal quadrature: diagonal and positive for p = 1 and 2) scaled the same way.
///
/// Static: K u = f with prescribed displacements and hanging nodes (a locally refined mesh) as
/// constraints (the matrix stays symmetric), CG preconditioned by Trilinos ML (the six rigid-body
/// modes as its near null space).
/// Explicit: M v' = -K u - c M v, leapfrog (v at half steps), prescribed velocities on boundary
/// components, optional mass-proportional damping c or PFC's local damping; conforming meshes
/// only (a locally refined one is refused with std::invalid_argument).
class ElasticitySolver {
public:
  ElasticitySolver(const dealii::Triangulation<3>& triangulation,
                   const ElasticSolid& solid,
                   const ElasticitySettings& settings);
  ~ElasticitySolver();

  unsigned n_dofs() const { return dof_handler_.n_dofs(); }
  const dealii::DoFHandler<3>& dof_handler() const { return dof_handler_; }
  const dealii::Vector<double>& displacement() const { return u_; }
  dealii::Vector<double>& displacement() { return u_; }
  const dealii::Vector<double>& velocity() const { return v_; }
  const dealii::Mapping<3>& mapping() const { return *mapping_; }

  // --- static ---
  /// Solves K u = f for the given prescribed displacements and body force (N/m^3; empty: none).
  /// Throws std::runtime_error if CG does not converge, with the iterations and the residual.
  StaticSolveReport
  solve_static(const std::vector<BoundaryCondition>& displacements,
               const std::function<dealii::Tensor<1, 3>(const dealii::Point<3>&)>& body_force = {});

  // --- explicit ---
  /// The stable step bounds (assembles the explicit operators on first use; the power-iteration
  /// estimate is computed on the first call, the rigorous bound with the operators).
  ExplicitStepBound stable_time_step();
  /// Replaces the rigorous element bound as the largest step the explicit path accepts, for a
  /// caller that has bounded the step of the system this solver is part of more sharply (the
  /// hybrid model: Lanczos on the coupled pair, whose eigenvalues include this mesh's own).
  void set_step_limit(double dt_max);
  /// Sets the prescribed velocities of the explicit path and the damping coefficient c (1/s).
  /// `held` components (x, y, z) are held at zero velocity at every node, inside too (a bar
  /// confined to a plane wave).
  void set_explicit_conditions(const std::vector<BoundaryCondition>& velocities,
                               double damping,
                               const std::array<bool, 3>& held = {{false, false, false}});
  /// PFC's local damping on the explicit path instead of (or with) the mass-proportional one:
  /// each dof's force, f = -K u, less alpha |f| sign(v), as the particle model damps its balls
  /// (dem/local_damping.h). alpha in [0, 1); 0: off (the default).
  void set_local_damping(double alpha);
  /// Threads for the explicit path's f = K u (rows split among them; each row summed in the
  /// matrix's order, so the result does not depend on the count). Default 1.
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  /// One step of length dt, the prescribed velocities times `velocity_scale` (a ramp). Throws
  /// std::invalid_argument if dt exceeds the rigorous stable step, std::runtime_error (naming the
  /// dof) if a displacement becomes non-finite.
  void explicit_step(double dt, double velocity_scale = 1.0);
  /// The same step in three parts, for a model coupled to another one (the bridging domain),
  /// which corrects the velocities between the second and the third:
  ///  - compute_internal_forces(): f = K u_n (internal_force());
  ///  - update_velocities(dt, scale, damped_by): v_{n+1/2} from v_{n-1/2} and -f with the
  ///    damping, the prescribed velocities imposed (checks dt as explicit_step does). The local
  ///    damping takes its magnitude and sign from `damped_by` where given (a coupled model's
  ///    unbalanced force on each dof: the elements' and that of what is tied to the dof), from
  ///    -f otherwise;
  ///  - update_positions(dt): u_{n+1} = u_n + dt v_{n+1/2}, the finite check.
  void compute_internal_forces();
  void update_velocities(double dt,
                         double velocity_scale = 1.0,
                         const dealii::Vector<double>* damped_by = nullptr);
  void update_positions(double dt);
  /// f = K u with the (weighted) stiffness of the explicit path, no constraints.
  void apply_stiffness(const dealii::Vector<double>& u, dealii::Vector<double>& f);
  /// K u at the last compute_internal_forces() (N, per dof).
  const dealii::Vector<double>& internal_force() const { return f_; }
  /// The lumped (weighted) mass per dof (kg); assembles the explicit operators on first use.
  const dealii::Vector<double>& lumped_mass();
  dealii::Vector<double>& velocity() { return v_; }
  /// The dofs whose velocity the explicit conditions prescribe (sorted).
  std::vector<dealii::types::global_dof_index> prescribed_dofs() const;
  /// The dofs of a boundary's component `component` (0, 1, 2), sorted; empty if none.
  std::vector<dealii::types::global_dof_index> boundary_dofs(dealii::types::boundary_id boundary,
                                                             unsigned component) const;
  /// Kinetic and strain energy (J) of the cells whose centre satisfies `where`: 1/2 u_e.K_e u_e
  /// over them, and 1/2 M v^2 over their nodes (each node once), both at the time level of the
  /// last force evaluation (v centred as in kinetic_energy(), u = u_{n+1} - dt v_{n+1/2}). Of
  /// every cell when `where` is empty.
  double energy_in(const std::function<bool(const dealii::Point<3>&)>& where) const;
  /// After an explicit step: 1/2 v.M v with v the mean of the half-step velocities either side of
  /// the last force evaluation, and 1/2 u.K u at that evaluation (the same time level, so their
  /// sum is the conserved energy of the leapfrog). Before any step: at the current state.
  double kinetic_energy() const;
  double strain_energy(); ///< assembles the stiffness on first use
  /// The leapfrog's exact invariant without damping, 1/2 v_{n-1/2}.M v_{n+1/2} + 1/2 u_n.K u_n
  /// (after a step): constant to round-off while the step is stable, growing geometrically when
  /// it is not, whatever modes the initial state excites.
  double leapfrog_energy();

  // --- checkpoints ---
  /// The explicit path's state between two steps (u, the half-step velocities before and after
  /// the last step, the last force, the energy at it), under `prefix`.
  void save_state(StateArchive& a, const std::string& prefix) const;
  /// The state save_state() wrote for this same mesh and degree (before the next step). Throws
  /// StateMismatch naming the array whose size is not this solver's.
  void restore_state(const StateArchive& a, const std::string& prefix);

  // --- results ---
  /// Internal force K u summed over the dofs of a boundary, by component (N): the reaction the
  /// supports apply is its negative.
  /// (Assembles the stiffness on first use.)
  dealii::Tensor<1, 3> internal_force_on(dealii::types::boundary_id boundary);
  /// Stress at a point inside the solid (Pa), from the cell that holds it.
  dealii::SymmetricTensor<2, 3> stress_at(const dealii::Point<3>& p) const;
  /// The mesh in its current shape with the displacement and the weight at its vertices and the
  /// stress at its cells' centres, for a hybrid run's snapshot series.
  MeshSnapshot mesh_snapshot() const;
  /// Displacement and stress (six components) as HDF5 with an XDMF index: DIR/NAME.h5, NAME.xdmf.
  void write_output(const std::string& directory, const std::string& name) const;

  /// The stiffness at a point: alpha(x) C.
  dealii::SymmetricTensor<4, 3> stiffness_at(const dealii::Point<3>& p) const;

private:
  /// K_e of a cell, with the cell's quadrature (ElasticitySettings::subdivisions).
  void element_stiffness(const dealii::DoFHandler<3>::active_cell_iterator& cell,
                         dealii::FullMatrix<double>& Ke) const;
  void setup_system();
  void assemble_explicit_operators();
  double weight_at(const dealii::Point<3>& p) const;
  std::vector<std::pair<dealii::types::global_dof_index, double>>
  prescribed_values(const std::vector<BoundaryCondition>& conditions) const;

  const dealii::Triangulation<3>& triangulation_;
  ElasticSolid solid_;
  ElasticitySettings settings_;
  dealii::SymmetricTensor<4, 3> C_;
  dealii::FESystem<3> fe_;
  std::unique_ptr<dealii::MappingQ<3>> mapping_;
  dealii::DoFHandler<3> dof_handler_;

  std::vector<unsigned char> component_of_dof_; ///< 0, 1, 2: x, y, z
  dealii::Vector<double> u_, v_;
  dealii::Vector<double> v_prev_; ///< velocities before the last explicit step (centred energy)

  // explicit path
  bool explicit_ready_ = false;
  bool has_hanging_nodes_ = false; ///< locally refined: the static path constrains them
  /// Throws std::invalid_argument (naming `what`) on a locally refined mesh.
  void require_conforming_mesh(const char* what) const;
  dealii::TrilinosWrappers::SparseMatrix stiffness_; ///< K without constraints
  /// K's rows (compressed sparse rows, copied from stiffness_ once) for the explicit step's
  /// f = K u on threads_ threads.
  std::vector<std::size_t> K_start_;
  std::vector<unsigned> K_column_;
  std::vector<double> K_value_;
  int threads_ = 1;
  dealii::Vector<double> lumped_mass_;
  ExplicitStepBound step_bound_;
  std::vector<std::pair<dealii::types::global_dof_index, double>> prescribed_velocity_;
  double damping_ = 0.0;
  double local_damping_ = 0.0;
  double step_limit_ = 0.0; ///< set_step_limit(); 0: the rigorous bound
  double last_dt_ = 0.0;    ///< of the last update_positions()
  double strain_energy_at_step_ = 0.0;
  dealii::Vector<double> f_; ///< K u at the last force evaluation
  /// The stiffness's FEValues by sub-intervals (x, y, z) of the Gauss rule.
  mutable std::map<std::array<unsigned, 3>, std::unique_ptr<dealii::FEValues<3>>> stiffness_values_;
};

} // namespace fdem::fem
