#pragma once

// A rigid wall x = position, pressed into the balls ahead of it (x + R > position) by a linear
// penalty, moved at a prescribed speed: an ExternalBody that the engine calls each step, as it
// calls a bolt (dem/external_body.h). Nothing in the engine changes for it.

#include "dem/external_body.h"

#include <functional>

namespace example {

class RigidWall : public fdem::dem::ExternalBody {
public:
  /// The wall at `position` (m) with normal -x, penalty `stiffness` (N/m per ball), moving at
  /// `speed(t)` (m/s, along -x: into the balls).
  RigidWall(double position, double stiffness, std::function<double(double)> speed)
      : x_(position)
      , k_(stiffness)
      , speed_(std::move(speed)) {}

  void add_contact_forces(fdem::dem::Particles& p, double dt) override;
  void advance(double dt, double local_damping) override;
  double kinetic_energy() const override { return 0.0; } // its motion is prescribed

  double position() const { return x_; }
  /// The force the wall pushes the balls with, last step (N, along -x).
  double force() const { return force_; }

private:
  double x_, k_, t_ = 0.0, force_ = 0.0;
  std::function<double(double)> speed_;
};

} // namespace example
