#include "coupling/bridging_weight.h"

#include "common/errors.h"

#include <algorithm>
#include <sstream>

namespace fdem::coupling {

BridgingWeight::BridgingWeight(double continuum_edge, double particle_edge, double floor)
    : continuum_edge_(continuum_edge)
    , particle_edge_(particle_edge)
    , floor_(floor) {
  if (!(continuum_edge != particle_edge)) {
    std::ostringstream msg;
    msg << "bridging overlap has zero width: continuum edge = particle edge = " << continuum_edge
        << " m";
    throw InputError(msg.str());
  }
  if (!(floor >= 0.0 && floor < 0.5)) {
    std::ostringstream msg;
    msg << "bridging weight floor = " << floor << " must lie in [0, 0.5)";
    throw InputError(msg.str());
  }
}

double BridgingWeight::alpha(double x) const {
  const double t = (x - continuum_edge_) / (particle_edge_ - continuum_edge_);
  return std::clamp(1.0 - t, 0.0, 1.0);
}

double BridgingWeight::continuum_weight(double x) const {
  return std::max(alpha(x), floor_);
}

double BridgingWeight::particle_weight(double x) const {
  return std::max(1.0 - alpha(x), floor_);
}

bool BridgingWeight::in_overlap(double x) const {
  const double lo = std::min(continuum_edge_, particle_edge_);
  const double hi = std::max(continuum_edge_, particle_edge_);
  return x > lo && x < hi;
}

} // namespace fdem::coupling
