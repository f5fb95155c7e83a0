#pragma once

#include "coupling/options.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace fdem::coupling {

struct BridgingDomainSpec {
  RegionKind region = RegionKind::band;
  double x0 = 0.0, x1 = 0.0;                    ///< band: the particle-only region, m
  double cx = 0.0, cy = 0.0, radius = 0.0;      ///< around an axis: the particle-only disc, m
  std::vector<std::array<double, 2>> more_axes; ///< around axes: the other discs' centres, m
  double overlap_width = 0.0;                   ///< m, beyond the particle-only region's edge
  WeightShape shape = WeightShape::linear;
  double floor = 1e-3; ///< the least weight either model keeps in the overlap, (0, 0.5]

  /// Around axes: every disc's centre, (cx, cy) first.
  std::vector<std::array<double, 2>> axes() const {
    std::vector<std::array<double, 2>> all = {{cx, cy}};
    all.insert(all.end(), more_axes.begin(), more_axes.end());
    return all;
  }
};

/// The bridging-domain partition of Xiao and Belytschko (2004): the continuum's weight alpha(x)
/// is 0 in the particle-only region, rises to 1 across the overlap (a shell of `overlap_width`
/// around that region) and is 1 beyond, where there are elements only. The continuum's stiffness
/// and mass carry max(alpha, floor), each particle's mass and inertia and each bond's stiffness
/// (at its midpoint) max(1 - alpha, floor): both stay at or above the floor, so no mass vanishes
/// (the contract fem::ElasticitySolver checks, alpha in (0, 1]).
///
/// Both models cover the closed overlap: particles exist where alpha <= 1 within it (up to the
/// continuum's edge, where they keep only the floor) and in the particle-only region, elements
/// from the particle-only region's edge outward; every particle of the closed overlap is
/// constrained to the continuum's motion, the ones on the particle-only region's edge included.
/// So every bond a free particle has is whole (its midpoint lies in the particle-only region),
/// and a lattice that is cut only at the continuum's edge keeps bonds of the floor's weight
/// there. With the overlap's edges and the element boundaries on lattice planes (as
/// build_hybrid_plate puts them for a band), the weighted forces of the two models then balance
/// exactly under a uniform strain, up to the floor: a chain's sum over a linear element of the
/// particles' weight differences equals the element's integral of the weight's slope.
class BridgingDomain {
public:
  /// Throws InputError naming the entry (Coupling/...) for an overlap of zero width, a floor
  /// outside (0, 0.5], a band with x1 < x0 or a disc of negative radius.
  explicit BridgingDomain(const BridgingDomainSpec& spec);

  const BridgingDomainSpec& spec() const { return spec_; }

  /// alpha at a point, unfloored, in [0, 1].
  double alpha(double x, double y) const;
  /// max(alpha, floor): the continuum's weight.
  double continuum_weight(double x, double y) const;
  /// max(1 - alpha, floor): the particles' weight.
  double particle_weight(double x, double y) const;
  /// Signed distance (m) in plan from the particle-only region's edge: negative inside it, 0 on
  /// its edge, overlap width at the continuum's edge.
  double signed_distance(double x, double y) const;
  /// The particle model is present: in the particle-only region or the closed overlap.
  bool has_particles(double x, double y) const {
    return signed_distance(x, y) <= spec_.overlap_width + tolerance_;
  }
  /// The continuum is present: in the closed overlap or beyond.
  bool has_continuum(double x, double y) const { return signed_distance(x, y) >= -tolerance_; }
  /// In the closed overlap: both are present, and a particle there is constrained.
  bool in_overlap(double x, double y) const { return has_particles(x, y) && has_continuum(x, y); }
  /// Distance (m) in plan from the particle-only region's edge, 0 inside it.
  double distance_from_particle_region(double x, double y) const {
    return std::max(signed_distance(x, y), 0.0);
  }

private:
  BridgingDomainSpec spec_;
  double tolerance_ = 0.0; ///< of the region's edges: 1e-9 of the overlap width
};

} // namespace fdem::coupling
