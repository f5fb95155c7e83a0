#include "coupling/bridging_domain.h"

#include "common/errors.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fdem::coupling {

const char* name(RegionKind k) {
  return k == RegionKind::band ? "band" : "around axis";
}

const char* name(WeightShape s) {
  return s == WeightShape::linear ? "linear" : "smooth";
}

BridgingDomain::BridgingDomain(const BridgingDomainSpec& spec)
    : spec_(spec) {
  std::ostringstream msg;
  if (!(spec.overlap_width > 0.0))
    msg << "{domain.overlap_width} = " << spec.overlap_width
        << " m: the overlap must have a positive width";
  else if (!(spec.floor > 0.0 && spec.floor <= 0.5))
    msg << "{domain.floor} = " << spec.floor << " must lie in (0, 0.5]";
  else if (spec.region == RegionKind::band && !(spec.x1 >= spec.x0))
    msg << "{domain.band}: the particle band [" << spec.x0 << ", " << spec.x1
        << "] m has its end before its start";
  else if (spec.region == RegionKind::around_axis && !(spec.radius >= 0.0))
    msg << "{domain.radius} = " << spec.radius << " m must not be negative";
  if (!msg.str().empty())
    throw InputError(msg.str());
  tolerance_ = 1e-9 * spec.overlap_width;
}

double BridgingDomain::signed_distance(double x, double y) const {
  if (spec_.region == RegionKind::band)
    return std::max(spec_.x0 - x, x - spec_.x1);
  double d = std::hypot(x - spec_.cx, y - spec_.cy);
  for (const auto& a : spec_.more_axes)
    d = std::min(d, std::hypot(x - a[0], y - a[1]));
  return d - spec_.radius;
}

double BridgingDomain::alpha(double x, double y) const {
  const double t = std::min(distance_from_particle_region(x, y) / spec_.overlap_width, 1.0);
  return spec_.shape == WeightShape::linear ? t : t * t * (3.0 - 2.0 * t);
}

double BridgingDomain::continuum_weight(double x, double y) const {
  return std::max(alpha(x, y), spec_.floor);
}

double BridgingDomain::particle_weight(double x, double y) const {
  return std::max(1.0 - alpha(x, y), spec_.floor);
}

} // namespace fdem::coupling
