#pragma once

// The continuum far field: linear elasticity of an orthotropic solid on deal.II, static (CG with
// Trilinos' algebraic multigrid) and explicit (central differences with a lumped mass), on one
// process or on a mesh distributed over several (fem/distributed_mesh.h). Included by the fem tests
// and the fem and hybrid commands only: it pulls in deal.II's headers.

#include "common/elastic_constants.h"
#include "common/particle_snapshot.h"
#include "common/state_archive.h"

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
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
#include <deal.II/lac/la_parallel_vector.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fdem::fem {

/// The continuum's vectors (displacement, velocity, force, mass): per dof, the dofs this process
/// owns and, as ghosts, those of the cells round them (on one process: every dof, no ghosts).
/// Indexed by the global dof index (operator[]), owned or ghost.
using DofVector = dealii::LinearAlgebra::distributed::Vector<double>;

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
///
/// On several processes the mesh is a parallel::fullydistributed::Triangulation made from a
/// serial mesh that every process holds (fem::distribute_mesh); the solver takes both. Vectors
/// hold the owned dofs and the ghosts round them (DofVector). Each process assembles the rows of
/// the dofs it owns from every cell that touches them (owned and ghost), adding the cells in the
/// serial mesh's order, and sums each row of f = K u in the serial mesh's dof order: the
/// explicit path's arithmetic (forces, masses, velocities, displacements, the rigorous step
/// bound) is the one-process run's to the last bit, whatever the partition. The sums over
/// boundaries (internal_force_on, sum_in_serial_order) are summed in the serial dof order on
/// every process and agree too; the energies and the power-iteration estimate are MPI sums and
/// differ from the one-process run's in round-off. The static path is distributed as Trilinos
/// distributes it (its CG iterations and round-off depend on the partition). Collective: every
/// member function that is not an accessor must be called on every process.
class ElasticitySolver {
public:
  /// `serial`: on a distributed `triangulation`, the serial mesh it was made from (the same
  /// cells, ids and order: fem::distribute_mesh); nullptr for a serial one. Throws
  /// std::invalid_argument if a distributed mesh comes without its serial one. Raises deal.II's
  /// thread limit (process-wide) to two where it is one: at one, FEValues reuses a translated
  /// neighbour's Jacobians, and a cell's values would depend on the cell evaluated before it.
  ElasticitySolver(const dealii::Triangulation<3>& triangulation,
                   const ElasticSolid& solid,
                   const ElasticitySettings& settings,
                   const dealii::Triangulation<3>* serial = nullptr);
  ~ElasticitySolver();

  unsigned n_dofs() const { return dof_handler_.n_dofs(); }
  /// The dofs this process owns (every dof on one process).
  const dealii::IndexSet& locally_owned_dofs() const { return dof_handler_.locally_owned_dofs(); }
  MPI_Comm communicator() const { return communicator_; }
  unsigned n_processes() const { return n_processes_; }
  const dealii::DoFHandler<3>& dof_handler() const { return dof_handler_; }
  /// u, with its ghost entries current (after a static solve, a step, a restore).
  const DofVector& displacement() const { return u_; }
  /// For writing an initial state into the owned entries: the ghosts are brought up to date by
  /// the next force evaluation.
  DofVector& displacement() {
    u_ghosts_current_ = false;
    return u_;
  }
  const DofVector& velocity() const { return v_; }
  const dealii::Mapping<3>& mapping() const { return *mapping_; }
  /// The serial mesh's index of a dof (global index; owned or ghost): the order the rows and the
  /// boundary sums are summed in. The dof itself on one process.
  dealii::types::global_dof_index serial_index(dealii::types::global_dof_index dof) const;
  /// The serial mesh's active index of a cell this process holds (owned or ghost): the order
  /// in which a point on a face picks its cell. The cell's own index on one process.
  unsigned serial_cell(const dealii::CellAccessor<3>& cell) const {
    return serial_cell_of_active_.empty() ? cell.active_cell_index()
                                          : serial_cell_of_active_[cell.active_cell_index()];
  }
  /// Per local index (owned, then ghosts), the component (0, 1, 2) of the dof.
  unsigned component_of_local(unsigned local) const { return component_of_local_[local]; }
  /// The sum of v over `dofs` (global indices, each listed once, on one process only: each
  /// process lists some of those it owns), added in the serial dof order: the same on every
  /// process and for every partition.
  double sum_in_serial_order(const std::vector<dealii::types::global_dof_index>& dofs,
                             const DofVector& v) const;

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
  void
  update_velocities(double dt, double velocity_scale = 1.0, const DofVector* damped_by = nullptr);
  void update_positions(double dt);
  /// f = K u with the (weighted) stiffness of the explicit path, no constraints (u's owned
  /// entries are read; f gets this solver's layout, its owned entries written).
  void apply_stiffness(const DofVector& u, DofVector& f);
  /// K u at the last compute_internal_forces() (N, per owned dof).
  const DofVector& internal_force() const { return f_; }
  /// The lumped (weighted) mass per dof (kg; owned and ghosts); assembles the explicit operators
  /// on first use.
  const DofVector& lumped_mass();
  DofVector& velocity() { return v_; }
  /// The dofs whose velocity the explicit conditions prescribe (sorted; those this process owns).
  std::vector<dealii::types::global_dof_index> prescribed_dofs() const;
  /// The dofs of a boundary's component `component` (0, 1, 2) that this process owns, sorted;
  /// empty if none.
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
  /// the last step, the last force, the energy at it), under `prefix`. One process only (throws
  /// std::logic_error on several: distributed checkpoints are not written yet).
  void save_state(StateArchive& a, const std::string& prefix) const;
  /// The state save_state() wrote for this same mesh and degree (before the next step). Throws
  /// StateMismatch naming the array whose size is not this solver's.
  void restore_state(const StateArchive& a, const std::string& prefix);

  // --- results ---
  /// Internal force K u summed over the dofs of a boundary, by component (N), in the serial dof
  /// order: the reaction the supports apply is its negative. (Assembles the stiffness on first
  /// use.)
  dealii::Tensor<1, 3> internal_force_on(dealii::types::boundary_id boundary);
  /// Stress at a point inside the solid (Pa), from the cell that holds it: of several (a point on
  /// a face), the first in the serial mesh's order, whatever the partition (its owner's value,
  /// sent to all). Throws std::invalid_argument if the point lies outside the mesh.
  dealii::SymmetricTensor<2, 3> stress_at(const dealii::Point<3>& p) const;
  /// The process that owns the cell stress_at() would evaluate p in (the first in the serial
  /// mesh's order that holds it), the same on every process; n_processes() if p lies outside the
  /// mesh. Collective.
  unsigned owner_of_point(const dealii::Point<3>& p) const;
  /// Displacement at a point inside the solid (m), as stress_at() finds it.
  dealii::Tensor<1, 3> displacement_at(const dealii::Point<3>& p) const;
  /// The mesh in its current shape with the displacement and the weight at its vertices and the
  /// stress at its cells' centres, for a hybrid run's snapshot series (this process's cells).
  MeshSnapshot mesh_snapshot() const;
  /// The whole continuum's mesh_snapshot() on process 0, empty on the others: each process's
  /// cells in process order, a vertex two processes share kept once. Updates the displacement's
  /// ghosts first. Collective.
  MeshSnapshot gathered_mesh_snapshot();
  /// Displacement and stress (six components) as HDF5 with an XDMF index: DIR/NAME.h5, NAME.xdmf
  /// (parallel HDF5: one file for all processes).
  void write_output(const std::string& directory, const std::string& name) const;

  /// The stiffness at a point: alpha(x) C.
  dealii::SymmetricTensor<4, 3> stiffness_at(const dealii::Point<3>& p) const;

private:
  /// K_e of a cell, with the cell's quadrature (ElasticitySettings::subdivisions).
  void element_stiffness(const dealii::DoFHandler<3>::active_cell_iterator& cell,
                         dealii::FullMatrix<double>& Ke) const;
  /// Of this process's owned cells that hold p, the first in the serial mesh's order: its serial
  /// position (max() if none), and the cell and p in its reference cell.
  unsigned first_owned_cell_holding(const dealii::Point<3>& p,
                                    dealii::DoFHandler<3>::active_cell_iterator& cell,
                                    dealii::Point<3>& reference) const;
  /// From each process's first_owned_cell_holding(): the process that has the first position
  /// over all processes (n_processes() where none holds the point). Collective.
  unsigned owner_of_first(unsigned mine) const;
  /// `evaluate` on FEValues (with `flags`) at p in the cell that holds it (the first in the serial
  /// mesh's order), on the process that owns that cell; the result sent to every process.
  std::vector<double>
  evaluate_at(const dealii::Point<3>& p,
              const char* what,
              const std::function<std::vector<double>(const dealii::FEValues<3>&)>& evaluate,
              dealii::UpdateFlags flags) const;
  void setup_system(const dealii::Triangulation<3>* serial);
  void assemble_explicit_operators();
  /// f (owned rows) = K u, u's owned and ghost entries read (local indices).
  void apply_rows(const DofVector& u, DofVector& f) const;
  /// u's ghost entries brought up to date if something may have written u since.
  void update_displacement_ghosts();
  /// K u (owned rows) with the explicit path's operators, u's ghosts brought up to date.
  DofVector stiffness_times_displacement();
  /// The ghosted layout of every DofVector of this solver.
  void reinit_vector(DofVector& v) const;
  double weight_at(const dealii::Point<3>& p) const;
  std::vector<std::pair<dealii::types::global_dof_index, double>>
  prescribed_values(const std::vector<BoundaryCondition>& conditions) const;

  const dealii::Triangulation<3>& triangulation_;
  MPI_Comm communicator_;
  unsigned n_processes_ = 1, rank_ = 0;
  ElasticSolid solid_;
  ElasticitySettings settings_;
  dealii::SymmetricTensor<4, 3> C_;
  dealii::FESystem<3> fe_;
  std::unique_ptr<dealii::MappingQ<3>> mapping_;
  dealii::DoFHandler<3> dof_handler_;

  dealii::IndexSet relevant_dofs_; ///< owned and ghosts
  /// Per local index (owned, then ghosts): the component (0, 1, 2: x, y, z), and on several
  /// processes the serial mesh's dof index (empty on one: the global index).
  std::vector<unsigned char> component_of_local_;
  std::vector<dealii::types::global_dof_index> serial_of_local_;
  /// Per active cell this process holds (active_cell_index), its serial mesh's active index
  /// (empty on one process: the same).
  std::vector<unsigned> serial_cell_of_active_;
  /// The active cells this process holds (owned and ghost) in the serial mesh's order.
  std::vector<dealii::DoFHandler<3>::active_cell_iterator> cells_in_serial_order_;
  DofVector u_, v_;
  DofVector v_prev_; ///< velocities before the last explicit step (centred energy)
  bool u_ghosts_current_ = true;

  // explicit path
  bool explicit_ready_ = false;
  bool has_hanging_nodes_ = false; ///< locally refined: the static path constrains them
  /// Throws std::invalid_argument (naming `what`) on a locally refined mesh.
  void require_conforming_mesh(const char* what) const;
  /// K without constraints, the rows this process owns (compressed sparse rows: columns as local
  /// indices, each row in the serial dof order), for f = K u on threads_ threads.
  std::vector<std::size_t> K_start_;
  std::vector<unsigned> K_column_;
  std::vector<double> K_value_;
  int threads_ = 1;
  DofVector lumped_mass_;
  ExplicitStepBound step_bound_;
  /// (local index, value) of the owned dofs the explicit conditions prescribe.
  std::vector<std::pair<unsigned, double>> prescribed_velocity_;
  double damping_ = 0.0;
  double local_damping_ = 0.0;
  double step_limit_ = 0.0; ///< set_step_limit(); 0: the rigorous bound
  double last_dt_ = 0.0;    ///< of the last update_positions()
  double strain_energy_at_step_ = 0.0;
  DofVector f_; ///< K u at the last force evaluation
  /// The stiffness's FEValues by sub-intervals (x, y, z) of the Gauss rule.
  mutable std::map<std::array<unsigned, 3>, std::unique_ptr<dealii::FEValues<3>>> stiffness_values_;
};

} // namespace fdem::fem
