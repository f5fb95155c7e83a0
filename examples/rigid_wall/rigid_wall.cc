#include "rigid_wall.h"

namespace example {

void RigidWall::add_contact_forces(fdem::dem::Particles& p, double) {
  force_ = 0.0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double overlap = p.x[3 * q] + p.radius[q] - x_;
    if (overlap > 0.0) {
      p.f[3 * q] -= k_ * overlap;
      force_ += k_ * overlap;
    }
  }
}

void RigidWall::advance(double dt, double) {
  x_ -= speed_(t_) * dt;
  t_ += dt;
}

} // namespace example
