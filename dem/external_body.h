#pragma once

#include "dem/particles.h"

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
};

} // namespace fdem::dem
