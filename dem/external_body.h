#pragma once

#include "common/state_archive.h"
#include "dem/particles.h"

#include <stdexcept>
#include <string>

namespace fdem::dem {

/// A body outside the lattice that meets the balls (a bolt, a wall): each step it adds its contact
/// forces to the balls after the bonds and the ball-ball contacts have added theirs, and it
/// advances its own motion after the balls have moved. A scene without such a body pays nothing.
class ExternalBody {
public:
  virtual ~ExternalBody() = default;
  /// Adds the contact forces and torques on the balls to p.f and p.t (positions x_n, velocities
  /// at n - 1/2), and keeps the reaction on the body for advance().
  virtual void add_contact_forces(Particles& p, double dt) = 0;
  /// Advances the body over dt under its reaction, with PFC's local damping alpha.
  virtual void advance(double dt, double local_damping) = 0;
  virtual double kinetic_energy() const = 0;
  /// A checkpoint's part for this body (Output/checkpoint interval): its motion and contact
  /// history under `prefix`, and its restoration before a resumed run's first step. A body that
  /// keeps no state between steps may leave both empty; the defaults refuse, so that a new body
  /// is not checkpointed without what it needs to go on exactly.
  virtual void save_state(StateArchive& /*a*/, const std::string& prefix) const {
    throw std::runtime_error(prefix + ": this ExternalBody does not save its state; implement "
                                      "save_state and restore_state to checkpoint a run with it");
  }
  virtual void restore_state(const StateArchive& /*a*/, const std::string& prefix) {
    throw std::runtime_error(prefix + ": this ExternalBody cannot be restored from a checkpoint");
  }
};

} // namespace fdem::dem
