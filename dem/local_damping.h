#pragma once

#include "dem/vec3.h"

#include <cmath>

namespace fdem::dem {

/// PFC's local (non-viscous) damping of one degree of freedom: the force F less alpha |F| in the
/// direction of the velocity v, F - alpha |F| sign(v). Balls and rigid bodies (the bolt) share it.
FDEM_INLINE double locally_damped(double F, double v, double alpha) {
  return F - alpha * std::abs(F) * ((v > 0.0) - (v < 0.0));
}

} // namespace fdem::dem
