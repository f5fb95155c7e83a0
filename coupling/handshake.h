#pragma once

// The bridging-domain constraint between the particles of the overlap and the continuum: the
// interpolation operator N, the multiplier matrix A and the velocity correction the coupled time
// loop applies each step (Xiao and Belytschko 2004).

#include "coupling/multiplier_solver.h"
#include "coupling/options.h"
#include "dem/particles.h"
#include "fem/elasticity_solver.h"

#include <Eigen/Sparse>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fdem::coupling {

/// Rows of the continuum's interpolation at points: for each point three rows (x, y, z), row
/// 3 q + d holding N_J(x_q) at the dofs J of component d of the cell that contains x_q (of several,
/// a point on a face, the first in the serial mesh's order), so that (N u)_{3q+d} = u_d(x_q). The
/// columns are the dofs' local indices in the continuum's vectors (owned, then ghosts; the global
/// index on one process). `curl_rows`, if given, gets the rows of half the curl of the field
/// at the points (omega_x, omega_y, omega_z per point). Throws InputError naming the point if one
/// lies outside the mesh (on several processes: outside this process's cells).
Eigen::SparseMatrix<double, Eigen::RowMajor>
interpolation_rows(const fem::ElasticitySolver& continuum,
                   const std::vector<dealii::Point<3>>& points,
                   Eigen::SparseMatrix<double, Eigen::RowMajor>* curl_rows = nullptr);

/// The constraint v_D = N v_C for the constrained particles and its Lagrange multipliers:
///   A mu = v_D - N v_C,  A = N M_C^-1 N^T + M_D^-1,  v_D -= M_D^-1 mu,  v_C += M_C^-1 N^T mu,
/// (`full` solves it each step as A^-1 = M_D - M_D N S^-1 N^T M_D, S = M_C + N^T M_D N: S has a
/// row per continuum dof of the overlap, a few times fewer than A's per ball),
/// with M_D the particles' (weighted) masses and moments of inertia and M_C the continuum's
/// (weighted) lumped mass. A continuum dof a boundary prescribes has no inverse mass (its velocity
/// is the boundary's), and a particle dof a boundary prescribes is not constrained (its row is
/// left out: the boundary sets it). N is built once, from the
/// particles' reference positions, and so is A's factor: neither the constrained set nor the
/// prescribed dofs change during a run.
///
/// On several processes each holds the handshake of its own particles; the continuum's dofs its
/// rows touch may be owned elsewhere (ghosts). N's columns are those dofs in the serial mesh's
/// order, so A and S are the same matrices on any partition, and the increments N^T mu (and the
/// forces N^T F) are summed per dof first, then added to the dof's value by its owner (one
/// exchange): the same arithmetic on one process and on several, as long as one process's rows
/// are all that touch a dof (each particle patch and the cells of its overlap on one process).
class Handshake {
public:
  /// `constrained`: the particle indices; `particle_prescribed`: per particle (all of them, or
  /// empty: none) the dem::PrescribedDof mask of what a boundary prescribes.
  Handshake(fem::ElasticitySolver& continuum,
            const dem::Particles& particles,
            const std::vector<std::uint32_t>& constrained,
            const std::vector<std::uint8_t>& particle_prescribed,
            MultiplierKind kind,
            OverlapRotations rotations);

  /// The multiplier step on the velocities the integrator has just formed (after each model's
  /// own kick, before the positions move).
  void correct(dem::Particles& particles, fem::DofVector& continuum_velocity);

  /// f += N^T F_D: the constrained particles' own forces (and, tied, moments) on the continuum's
  /// dofs, as the constraint passes them on.
  void transmit(const dem::Particles& particles, fem::DofVector& f) const;
  /// Per particle, the PrescribedDof bits of what the handshake constrains (translation; and
  /// rotation when tied).
  std::vector<std::uint8_t> constrained_masks(std::size_t n_particles) const;

  /// max over the constrained particles and components of |v_D - N v_C| (m/s), translations.
  double velocity_residual(const dem::Particles& particles,
                           const fem::DofVector& continuum_velocity) const;
  /// The same for the displacements, max |u_D - N u_C| (m): the drift of the constraint.
  double displacement_residual(const dem::Particles& particles,
                               const fem::DofVector& continuum_displacement) const;

  /// The mass-scaled projection onto the constrained velocities, y -= G_s^T A^-1 G_s y with
  /// G_s = [E M_D^-1/2, -N M_C^-1/2] (E picks a particle's row), on y_D with 6 entries per
  /// particle (translation, rotation: dem::MassScaledStiffness's layout) and y_C per dof. Exact
  /// (with A's factor) whatever the kind, for the coupled pair's stable step.
  /// y_C's owned entries are read and written.
  void project_mass_scaled(std::vector<double>& y_D, fem::DofVector& y_C) const;

  std::size_t n_constrained() const { return constrained_.size(); }
  std::size_t n_rows() const { return row_particle_.size(); }
  const std::vector<std::uint32_t>& constrained() const { return constrained_; }
  MultiplierKind kind() const { return kind_; }
  OverlapRotations rotations() const { return rotations_; }
  /// Non-zeros of N and of the factor the step solves with (full: that of S = M_C' + N'^T M_D N',
  /// the Woodbury identity's continuum-side matrix) or of A's diagonal (lumped).
  std::size_t n_nonzeros_N() const { return static_cast<std::size_t>(N_.nonZeros()); }
  std::size_t n_nonzeros_factor() const {
    return woodbury_ ? woodbury_->factor_nonzeros() : static_cast<std::size_t>(lumped_.size());
  }
  /// Independent blocks and distinct factors (MultiplierSolver) of the matrix the step solves
  /// with: S (full) or A (lumped: A's blocks, though only its diagonal is used).
  std::size_t n_blocks() const { return (woodbury_ ? woodbury_ : cholesky_)->n_blocks(); }
  std::size_t n_factors() const { return (woodbury_ ? woodbury_ : cholesky_)->n_factors(); }
  /// Threads for the multipliers' solve (one per distinct factor at most).
  void set_threads(int threads) {
    cholesky_->set_threads(threads);
    if (woodbury_)
      woodbury_->set_threads(threads);
  }

private:
  void correct_by_woodbury(dem::Particles& particles, fem::DofVector& continuum_velocity);
  double row_velocity(const dem::Particles& p, std::size_t r) const;
  /// max |x_D - N x_C| over the translation rows, all processes (x: v, or u with `displacement`).
  double
  largest_row_misfit(const dem::Particles& p, const fem::DofVector& x, bool displacement) const;
  /// x's ghosts current (several processes), and back to owned entries only.
  void read_ghosts(const fem::DofVector& x) const;
  void drop_ghosts(const fem::DofVector& x) const;
  /// x += the increments summed per dof (increments_), each by the dof's owner; zeroes them.
  void add_increments(fem::DofVector& x) const;

  std::vector<std::uint32_t> constrained_;
  MultiplierKind kind_;
  OverlapRotations rotations_;
  /// Per active row: the particle, and dof 0-2 (translation) or 3-5 (rotation).
  std::vector<std::uint32_t> row_particle_;
  std::vector<std::uint8_t> row_dof_;
  Eigen::VectorXd inv_mass_D_;                     ///< per row
  Eigen::VectorXd inv_mass_C_;                     ///< per column of N
  Eigen::SparseMatrix<double, Eigen::RowMajor> N_; ///< active rows x touched dofs (serial order)
  std::vector<unsigned> column_local_;             ///< per column of N, the dof's local index
  std::vector<int> nonzero_local_;                 ///< per non-zero of N, its dof's local index
  MPI_Comm communicator_;
  unsigned n_processes_ = 1;
  /// Per dof (local index), the increments to add (zero between uses), and the owned dofs that
  /// some process's rows add to.
  mutable fem::DofVector increments_;
  std::vector<unsigned> receivers_;
  std::unique_ptr<MultiplierSolver> cholesky_; ///< A's factor: the stable step's projection
  // full: the step's solve by the Woodbury identity (correct_by_woodbury())
  Eigen::VectorXd mass_D_;          ///< per row, 1 / inv_mass_D_
  std::vector<int> compact_column_; ///< per non-zero of N_: its column in S, or (a prescribed
                                    ///< dof's) the spare last entry of z_
  std::unique_ptr<MultiplierSolver> woodbury_; ///< S = M_C' + N'^T M_D N'
  Eigen::VectorXd Nv_, z_;                     ///< work vectors of correct_by_woodbury()
  Eigen::VectorXd lumped_;
  // work vectors of correct()
  Eigen::VectorXd g_;
};

} // namespace fdem::coupling
