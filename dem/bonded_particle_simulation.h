#pragma once

#include "common/state_archive.h"
#include "dem/bond_law.h"
#include "dem/bonds.h"
#include "dem/external_body.h"
#include "dem/linear_contact.h"
#include "dem/parallel_bond.h"
#include "dem/particles.h"
#include "dem/vec3.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fdem::dem {

/// Degrees of freedom a boundary condition prescribes (bit mask).
enum PrescribedDof : std::uint8_t {
  prescribe_vx = 1,
  prescribe_vy = 2,
  prescribe_vz = 4,
  prescribe_rotation = 8, ///< all three angular velocities
  prescribe_translation = prescribe_vx | prescribe_vy | prescribe_vz,
  prescribe_all = prescribe_translation | prescribe_rotation,
};

/// A set of particles moved with a prescribed velocity on some degrees of freedom (a grip, a
/// support).
struct BoundaryGroup {
  std::vector<std::uint32_t> particles;
  std::uint8_t dofs = 0;
  Vec3 velocity;         ///< prescribed translational velocity (components not in `dofs` ignored)
  Vec3 angular_velocity; ///< prescribed angular velocity, when `dofs` has prescribe_rotation
};

struct SimulationSettings {
  double time_step = 0.0;     ///< s; must be below the stable step (checked by the caller)
  double local_damping = 0.7; ///< PFC's alpha: F_d = -alpha |F| sign(v) per degree of freedom
  double beta = 1.0;          ///< moment-contribution factor of the bond edge stresses
  int threads = 1;
  std::optional<LinearContactCoefficients> contact; ///< no contact law if empty
  double verlet_skin = 0.0; ///< m; contact candidates within 2R + skin, rebuilt after skin/2 motion
  bool track_energy = false; ///< keep the previous velocities so kinetic_energy() is centred
  /// The bonds' law; empty: PFC's linear parallel bond with `beta` (ParallelBondModel, inlined
  /// into the bond loop). A plugged-in law (dem/bond_law.h) is called per bond instead.
  std::shared_ptr<const BondLaw> bond_law;
  /// The inlined parallel bond's blocks of intact bonds in vector registers
  /// (ParallelBondBlock); false: bond by bond (ParallelBondModel::update), the reference the
  /// vector path is tested against. The same forces either way but for round-off.
  bool vector_bonds = true;
  /// Skip the bonds held at rest inside a clamped boundary group (see
  /// BondedParticleSimulation::refresh_held_bonds()); false: every intact bond is updated every
  /// step. Every ball's motion is the same either way; a clamped group's reaction differs by
  /// round-off.
  bool skip_held_bonds = true;
  /// For a model split into parts each simulated on its own (a hybrid run's particle patches on
  /// several processes): takes each of the n values' maximum over all the parts, in place, and
  /// is called by every part at the same points (collective). The contacts' rebuild then comes
  /// at the same step in every part, on the whole model's cell grid, so that each ball's contact
  /// candidates, and the order its contacts are summed in, are those of the whole model. Empty:
  /// the model is whole.
  std::function<void(double* values, std::size_t n)> max_over_partners;
};

/// A bond that broke, and where.
struct BondBreak {
  std::size_t bond = 0;
  std::uint64_t step = 0;
  BondState mode = BondState::intact;
};

/// The bonded-particle model: particles, their parallel bonds (PFC's linear parallel bond) and the
/// linear frictional contact of touching unbonded pairs, advanced by central differences
/// (leapfrog: v at half steps) with local damping. Boundary groups prescribe velocities.
///
/// One step: bond and contact forces at x_n from the motion over the last step, then
/// v_{n+1/2} = v_{n-1/2} + dt (F + F_damping) / m, prescribed velocities imposed, and
/// x_{n+1} = x_n + dt v_{n+1/2}; the same for rotation.
///
/// Threads: the bonds are edge-coloured once (no two bonds of one colour share a ball) and stored
/// colour by colour; the bonds of one colour are updated in parallel and add their forces to their
/// balls directly. No atomics, no buffer, and every ball sums its bonds in colour order whatever
/// the thread count: 1 and 2 threads give bit-identical results. Bond indices (bonds(),
/// new_breaks()) refer to this order, not to the order the bonds were given in.
class BondedParticleSimulation {
public:
  BondedParticleSimulation(Particles particles,
                           Bonds bonds,
                           std::vector<BondType> types,
                           const SimulationSettings& settings);

  /// Adds a boundary group; returns its index (its velocity can be changed between steps).
  std::size_t add_boundary_group(BoundaryGroup g);
  BoundaryGroup& boundary_group(std::size_t k) { return groups_[k]; }

  /// Adds a body that meets the balls (a bolt); not owned, it must outlive the simulation.
  void add_body(ExternalBody* body) { bodies_.push_back(body); }

  /// Advances one step. Throws std::runtime_error naming the step and the particle if a position,
  /// velocity or force becomes non-finite.
  void step();

  /// The same step in three parts, for a model coupled to another one (the bridging domain),
  /// which corrects the velocities between the second and the third:
  ///  - compute_forces(): bond, contact and body forces at x_n (from the motion over the last
  ///    step) into particles().f and .t;
  ///  - update_velocities(): v_{n+1/2} = v_{n-1/2} + dt (F + F_damping) / m and the same for
  ///    rotation (local damping on these forces only), prescribed velocities imposed;
  ///  - update_positions(): x_{n+1} = x_n + dt v_{n+1/2}, the finite check, the bodies' motion,
  ///    and the step count.
  /// step() is these three in one pass over the particles (the same arithmetic).
  void compute_forces();
  void update_velocities();
  void update_positions();

  /// The state between two steps, for a checkpoint, under `prefix`: the balls' motion and forces,
  /// the bonds' state, forces and moments, the contact candidates with their shear forces, the
  /// boundary groups' velocities, the counters, and each body's own (ExternalBody::save_state).
  void save_state(StateArchive& a, const std::string& prefix) const;
  /// Before the next step: the state save_state() wrote for this same model (the same scene: the
  /// bonds are compared). Throws StateMismatch naming the array that does not fit.
  void restore_state(const StateArchive& a, const std::string& prefix);

  /// Sum over a group's particles of the internal (bond + contact) force at the last step. The
  /// reaction the boundary applies is its negative.
  Vec3 internal_force_on(std::size_t group) const;

  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  /// The bonds in the simulation's order (by colour). Their `length0` is empty where every bond
  /// of a type has one reference length (a regular lattice): read bond_length0().
  const Bonds& bonds() const { return b_; }
  /// Bond k's reference centre distance (m).
  double bond_length0(std::size_t k) const {
    return b_.length0.empty() ? type_length0_[b_.type[k]] : b_.length0[k];
  }
  const std::vector<BondType>& bond_types() const { return types_; }
  const SimulationSettings& settings() const { return settings_; }
  std::uint64_t steps_done() const { return step_; }
  double time() const { return step_ * settings_.time_step; }

  /// Force of bond k on its particle i (zero once broken): the normal force at the current
  /// positions plus the shear force of the last update.
  Vec3 bond_force_on_i(std::size_t k) const;
  /// Bytes the model's arrays hold (allocated): the balls', the bonds', the contact candidates'
  /// and the engine's own bookkeeping (bond colours, boundary masks, the bond CSR of a model with
  /// contact); not the bodies'.
  std::size_t memory_bytes() const;
  /// The order the simulation puts `bonds` in (of balls [0, n_particles)): bond k of the
  /// simulation is bonds' order[k]. The colouring is greedy in the bonds' order, so a set of
  /// bonds that shares no ball with the others (a particle patch) gets the same colours alone as
  /// among them, and its bonds keep their order among themselves.
  static std::vector<std::size_t> bond_order(std::size_t n_particles, const Bonds& bonds);
  /// Number of bond colours (parallel sweeps per step).
  std::size_t bond_colour_count() const { return colour_offsets_.size() - 1; }

  /// Bonds broken in the last step, in bond order.
  const std::vector<BondBreak>& new_breaks() const { return new_breaks_; }
  std::size_t broken_bond_count() const { return n_broken_; }
  /// Bonds past their strength that soften and still hold (0 < damage < 1); 0 for brittle bonds.
  std::size_t softening_bond_count() const;
  std::size_t contact_count() const { return contacts_i_.size(); }
  /// Bond updates (intact bonds visited, the held ones not: held_bond_count()) and ball-ball
  /// contact-pair updates over all steps so far.
  std::uint64_t bond_updates() const { return bond_updates_; }
  /// Intact bonds the last step did not visit: held at rest in a rigid group (see
  /// refresh_held_bonds()).
  std::size_t held_bond_count() const { return n_held_skipped_; }
  std::uint64_t contact_updates() const { return contact_updates_; }
  std::size_t touching_contact_count() const { return n_touching_; }

  /// Kinetic energy with the mid-step velocities averaged to the current time level (call after
  /// step(); uses the velocities before and after the last update), with the bodies' own.
  double kinetic_energy() const;
  /// With track_energy, after a step: 1/2 sum (m v_{n-1/2}.v_{n+1/2} + I w_{n-1/2}.w_{n+1/2}),
  /// the kinetic part of the leapfrog's invariant (with bond_strain_energy(), constant to
  /// round-off for a linear undamped system while the step is stable); the bodies' own kinetic
  /// energy is added. Before any step: the plain kinetic energy.
  double leapfrog_kinetic_energy() const;
  /// Linear momentum of the balls, sum m v at the half step (kg m/s).
  Vec3 momentum() const;
  /// Degrees of freedom (PrescribedDof bits, per particle; empty: none) that local damping leaves
  /// alone: those a coupled model ties to another one, whose own force is not their unbalanced
  /// force (the coupled model damps the dofs they are tied to with the whole force instead).
  void set_undamped(std::vector<std::uint8_t> mask);
  /// Elastic energy stored in the intact bonds: normal, shear, twist and bending springs. With
  /// track_energy it is the value at the time level of the last force evaluation (the level
  /// kinetic_energy() is centred on); without, it is evaluated at the current positions.
  double bond_strain_energy() const;

private:
  void compute_bond_forces();
  /// The bonds [k0, k1): forces, state, breaks (appended to `broken`); returns their strain energy
  /// when `energy`.
  double update_bonds(std::size_t k0, std::size_t k1, bool energy, std::vector<BondBreak>& broken);
  double
  update_bonds_avx2(std::size_t k0, std::size_t k1, bool energy, std::vector<BondBreak>& broken);
  double
  update_bonds_avx512(std::size_t k0, std::size_t k1, bool energy, std::vector<BondBreak>& broken);
  /// `weighted`: the bonds carry bridging-domain weights (Bonds::weight); `plugged`: the bonds
  /// follow SimulationSettings::bond_law, not the inlined parallel bond.
  template <bool energy, bool weighted, bool plugged>
  double update_bonds_impl(std::size_t k0, std::size_t k1, std::vector<BondBreak>& broken);
  /// One intact bond k: its update, its forces added to its balls, its break recorded; returns
  /// its strain energy when `energy`.
  template <bool energy, bool weighted, bool plugged>
  double update_bond(std::size_t k, std::vector<BondBreak>& broken);
  /// The simd::lanes intact bonds from k on in vector lanes; false (nothing changed) when one
  /// of them breaks.
  template <bool weighted>
  bool update_bond_block(std::size_t k);
  template <bool energy>
  double update_bonds_dispatch(std::size_t k0, std::size_t k1, std::vector<BondBreak>& broken);
  void colour_bonds();
  /// A bond whose two balls are in one boundary group that prescribes every dof and no angular
  /// velocity (a clamped grip) has no relative motion: its springs stay as they are. Those of
  /// them at rest (no shear, twist or bending, no damage, at their reference length
  /// to 1e-9 relative) carry nothing and are held: the step skips every run of simd::lanes of
  /// them (the bond loop's unit), in every path alike. What that changes: the held bonds'
  /// round-off forces, equal and opposite on two balls of one group, leave the group's balls'
  /// forces, so the group's reaction (internal_force_on) moves by round-off; every ball's motion
  /// is the same to the last bit. The test is invariant while the group stays clamped (its
  /// bonds' springs stay exactly zero; the lengths drift by the drift's round-off, orders below
  /// the tolerance), so a run resumed from a checkpoint holds the same bonds as the
  /// uninterrupted one. A bond is held only once its two balls move alike and do not turn (a
  /// group clamped between two steps has not yet given its balls its velocities; its bonds are
  /// looked at again at the next step). Recomputed when a group is added or changes its kind,
  /// and after restore_state(). Only with the inlined parallel bond: a plugged-in law
  /// (SimulationSettings::bond_law) may change a bond at rest.
  void refresh_held_bonds();
  /// Bonds [k, e) all held.
  bool all_held(std::size_t k, std::size_t e) const;
  void compute_contact_forces();
  /// The kick (velocity) and drift (position) of the leapfrog over the particles [q0, q1); each
  /// returns false if a value became non-finite.
  bool kick(std::size_t q0, std::size_t q1);
  /// ... and the largest squared move since the last contact rebuild (0 without contact).
  bool drift(std::size_t q0, std::size_t q1, double& max_move2);
  /// Throws the non-finite error, naming the first bad particle.
  [[noreturn]] void report_non_finite() const;
  void rebuild_if_moved(double max_move2);
  /// With track_energy, the velocities before this step's kick (for leapfrog_kinetic_energy()).
  void keep_previous_velocities();
  /// The end of a step after the drift: the contact rebuild if the balls moved far enough, the
  /// bodies' motion, the step count.
  void finish_step(double max_move2);
  void rebuild_contact_candidates();
  /// contact_entries_ from the candidates.
  void index_contacts();
  bool bonded_intact(std::uint32_t a, std::uint32_t b) const;
  /// The type of the broken bond between a and b, or nullptr if they have none (or it is intact);
  /// `weight` gets the bond's bridging-domain weight when they have one.
  const BondType* broken_bond_type(std::uint32_t a, std::uint32_t b, double& weight) const;

  Particles p_;
  Bonds b_;
  std::vector<BondType> types_;
  SimulationSettings settings_;
  ParallelBondModel bond_model_;
  std::optional<LinearContactModel> contact_model_;
  std::vector<BoundaryGroup> groups_;
  std::vector<ExternalBody*> bodies_;
  /// Per particle: the boundary group it belongs to (its prescribed dofs are the group's), or
  /// no_group. Two bytes: a scene has a few grips, the virtual material test a group per
  /// boundary ball (add_boundary_group refuses the 65 535th).
  std::vector<std::uint16_t> group_of_;
  static constexpr std::uint16_t no_group = 0xffff;
  std::vector<std::uint8_t> undamped_; ///< per particle (or empty): set_undamped()
  /// Per bond type, its bonds' one reference length, where each type has one (b_.length0 then
  /// empty); empty otherwise.
  std::vector<double> type_length0_;
  /// Bit k: bond k is held (refresh_held_bonds()); empty: none is.
  std::vector<std::uint64_t> held_;
  /// Per group, at the last step: 1 if it was rigid (every dof, no angular velocity).
  std::vector<std::uint8_t> rigid_groups_;
  bool held_fresh_ = false;
  std::size_t n_held_skipped_ = 0; ///< held bonds in the runs the step skips

  // Per-particle list of its bonds (CSR), each entry bond index * 2 + (0: is i, 1: is j).
  std::vector<std::uint32_t> bond_offsets_, bond_entries_;
  std::vector<std::size_t> colour_offsets_; ///< bonds of colour c: [offsets[c], offsets[c + 1])
  static constexpr std::size_t bond_block = 128; ///< bonds per block of parallel work
  std::vector<std::size_t> colour_first_block_;  ///< colour c's blocks: [first[c], first[c + 1])
  std::vector<double> block_energy_;             ///< strain energy per block, last step

  // Contact candidates (unbonded pairs within reach), sorted, with their shear force.
  std::vector<std::uint32_t> contacts_i_, contacts_j_;
  std::vector<double> contacts_fs_;
  std::vector<double> contacts_kn_, contacts_ks_;
  std::vector<double> x_at_rebuild_;
  // The contacts' forces in parallel (compute_contact_forces): each contact's result (force on
  // i, torque on i, torque on j), then each ball's sum of them from its entries, (ball << 32) |
  // (2 contact + 0 for i, 1 for j), sorted: a ball's contacts in contact order.
  std::vector<double> contact_results_;
  std::vector<std::uint8_t> contact_touching_;
  std::vector<std::uint64_t> contact_entries_;
  bool contacts_indexed_ = false; ///< contact_entries_ holds the current candidates
  std::size_t n_touching_ = 0;

  std::vector<double> v_prev_, w_prev_; ///< velocities before the last update (for energy)
  std::vector<BondBreak> new_breaks_;
  std::size_t n_broken_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t bond_updates_ = 0, contact_updates_ = 0;
  double strain_energy_ = 0.0;
};

} // namespace fdem::dem
