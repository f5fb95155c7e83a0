#pragma once

#include "dem/bolt_assembly.h"
#include "dem/lap_joint_lattice.h"
#include "dem/stable_time_step.h"

#include <memory>
#include <vector>

namespace fdem::dem {

/// The bolt of a lap joint: a 10 mm (Geometry/hole diameter) shank through both plates with a
/// washer at each end.
struct BoltSpec {
  double washer_diameter = 0.02; ///< m; 0: no washers
  double mass = 0.03;            ///< kg (bolt, nut and washers)
  double friction = 0.5;         ///< Coulomb coefficient of its contacts with the balls
};

/// Everything of a lap joint that is not the engine: the two plates' lattice, the bolt (a free
/// rigid body fitted to the hole as drilled, see hole_wall_reach) and the stable time step with
/// the joint's own contacts (plate on plate, balls on the bolt) in its Gershgorin bound. The
/// bolt's mass is raised when its own row would limit the step (its inertia plays no part in a
/// quasi-static test): bolt_mass_scale says by how much. With StableStepMethod::lanczos the step
/// comes instead from the largest eigenvalue of the whole joint's mass-scaled stiffness (bonds,
/// the plate-on-plate contacts and the bolt with its contacts, spectral_time_step.h), and the
/// bolt keeps its mass. Either way stable.damped_limit is the Lanczos limit under the run's local
/// damping `local_damping` (find_damped_limit).
struct LapJointModel {
  LapJointLattice lattice;
  /// One per bolt of the pattern (LapJointLattice::bolt_axes), each its own rigid body with its
  /// washers; the first is the single-bolt joint's.
  std::vector<std::unique_ptr<BoltAssembly>> bolts;
  double bolt_mass_scale = 1.0; ///< the largest of the bolts'
  StableTimeStep stable;
};

/// One BoltAssembly per axis of the lattice's pattern, fitted to its hole as drilled
/// (hole_wall_reach), each ball's plate told to it (BoltAssembly::force_by_plate).
std::vector<std::unique_ptr<BoltAssembly>> make_bolts(const LapJointLattice& lattice,
                                                      const LapJointGeometry& geometry,
                                                      const BoltSpec& bolt,
                                                      const LinearContactCoefficients& contact);

/// The joint's mass-scaled stiffness (spectral_time_step.h) at its current geometry: the bonds, the
/// plate-on-plate contacts in the lap (interface_contact_pairs) and each bolt with its contacts.
MassScaledStiffness
joint_mass_scaled_stiffness(const LapJointLattice& lattice,
                            const std::vector<std::unique_ptr<BoltAssembly>>& bolts,
                            const std::vector<BondType>& types,
                            const LinearContactCoefficients& contact);

/// `contact`: the ball-ball contact law's default coefficients (plate on plate); the bolt's
/// contacts take the same stiffness with the bolt's friction.
LapJointModel build_lap_joint_model(const LapJointGeometry& geometry,
                                    const LatticeSpec& spec,
                                    double density,
                                    const std::vector<BondType>& types,
                                    const LinearContactCoefficients& contact,
                                    const BoltSpec& bolt,
                                    StableStepMethod method = StableStepMethod::gershgorin,
                                    double local_damping = 0.7);

} // namespace fdem::dem
