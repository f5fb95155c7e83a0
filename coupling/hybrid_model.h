#pragma once

// The coupled time loop of the hybrid model: the particle model and the continuum advanced by one
// leapfrog with one step, the handshake correcting every velocity the integrator forms.

#include "coupling/handshake.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/spectral_time_step.h"
#include "fem/elasticity_solver.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fdem::coupling {

/// The stable step of the coupled pair. With every overlap particle moving with the continuum,
/// the pair is the constrained system: its leapfrog is the leapfrog of the reduced system, whose
/// eigenvalues are those of Z P B P Z, with B = diag(M_D^-1/2 K_D M_D^-1/2, M_C^-1/2 K_C M_C^-1/2)
/// the two models' mass-scaled stiffnesses (weighted), P the mass-scaled projection onto the
/// constrained velocities (Handshake::project_mass_scaled) and Z the zeroing of prescribed dofs.
/// Its largest eigenvalue (Lanczos) is at most either model's own (Courant-Fischer: a subspace's
/// largest Rayleigh quotient is at most the space's), so the pair is never stiffer than its
/// stiffer part, and the light particles of the overlap, whose weighted bonds alone would need
/// a far smaller step, do not set it. On several processes (collective) the iteration is the
/// one-process run's to the last bit while one process holds every particle: its vectors and
/// dot products are taken in the one-process run's order.
struct CoupledStepBound {
  double lambda_max = 0.0; ///< largest eigenvalue of Z P B P Z (Lanczos, upper estimate), 1/s^2
  double undamped = 0.0;   ///< 2 / sqrt(lambda_max), s
  double damped = 0.0;     ///< 2 / sqrt((1 + alpha) lambda_max): the limit under local damping
  unsigned iterations = 0;
};

/// `particles`: the particle model's mass-scaled stiffness (weighted masses and bonds, with the
/// contacts its bound counts); `particle_prescribed`: per particle its PrescribedDof mask.
/// With `n_patches` > 1 the particles are patches (`node_patch`: per node of `particles`, its
/// patch; a process holds whole patches) and the iteration is the same whichever process holds
/// which patch: its particle entries are numbered patch by patch (each patch's nodes in this
/// process's order) and each dot product sums each patch's entries, then the patches in order,
/// then the continuum's dofs in the serial order.
CoupledStepBound coupled_stable_step(const dem::MassScaledStiffness& particles,
                                     const std::vector<std::uint8_t>& particle_prescribed,
                                     fem::ElasticitySolver& continuum,
                                     const Handshake& handshake,
                                     double local_damping,
                                     const std::vector<std::uint32_t>& node_patch = {},
                                     std::size_t n_patches = 1);

/// One step of the hybrid model (leapfrog, v at half steps):
///   forces of both models at x_n; each model's own kick; the handshake's correction of both
///   velocities (the multiplier forces, undamped); both positions to x_{n+1}.
/// Local damping (PFC's, -alpha |F| sign(v)) acts on each dof's unbalanced force and never on
/// the multipliers: a free ball's own force; a node's, the force of its elements and of the
/// balls tied to it (-K u + N^T F_D); a tied ball's dofs are not damped themselves, they move
/// with the nodes. (A tied ball's own force is not zero in equilibrium, the multiplier balances
/// it: damped on its own, it would act as a friction of alpha |F| on the coupled system and hold
/// it short of equilibrium.)
/// The particle model's step (its SimulationSettings::time_step) is the pair's.
class HybridModel {
public:
  /// `bound`: the pair's stable step (coupled_stable_step); the step must not exceed its
  /// undamped limit, nor its damped one under local damping. Throws std::invalid_argument naming
  /// both otherwise.
  HybridModel(dem::BondedParticleSimulation& particles,
              fem::ElasticitySolver& continuum,
              Handshake& handshake,
              const CoupledStepBound& bound);

  /// `continuum_velocity_scale` multiplies the continuum's prescribed velocities (its grips).
  void step(double continuum_velocity_scale = 1.0);

  double time_step() const { return particles_.settings().time_step; }
  std::uint64_t steps_done() const { return particles_.steps_done(); }

  /// The coupled leapfrog's invariant: both models' 1/2 v_{n-1/2}.M v_{n+1/2} and their elastic
  /// energies at x_n (the particle model needs SimulationSettings::track_energy).
  double leapfrog_energy();
  /// Linear momentum of both models (weighted masses), kg m/s.
  dem::Vec3 momentum();
  /// Seconds spent in the handshake (the unbalanced forces for the damping, the correction, the
  /// residual) and in the continuum's own step so far.
  double coupling_seconds() const { return coupling_seconds_; }
  double continuum_seconds() const { return continuum_seconds_; }
  /// Largest velocity residual max |v_D - N v_C| seen after a correction (m/s), sampled every
  /// `residual_every` steps.
  double max_velocity_residual() const { return max_residual_; }
  std::uint64_t residual_every = 100;

  /// Both models' state between two steps, and the residual and the time so far, under `prefix`
  /// (the handshake holds none: its operators are built from the reference state).
  void save_state(StateArchive& a, const std::string& prefix) const;
  /// Before the next step: the state save_state() wrote for this same model.
  void restore_state(const StateArchive& a, const std::string& prefix);

  dem::BondedParticleSimulation& particles() { return particles_; }
  const dem::BondedParticleSimulation& particles() const { return particles_; }
  fem::ElasticitySolver& continuum() { return continuum_; }
  const fem::ElasticitySolver& continuum() const { return continuum_; }
  Handshake& handshake() { return handshake_; }
  const Handshake& handshake() const { return handshake_; }

private:
  dem::BondedParticleSimulation& particles_;
  fem::ElasticitySolver& continuum_;
  Handshake& handshake_;
  double coupling_seconds_ = 0.0, continuum_seconds_ = 0.0;
  double max_residual_ = 0.0;
  bool damped_ = false;
  fem::DofVector unbalanced_; ///< the nodes' unbalanced forces, for their damping
};

} // namespace fdem::coupling
