#pragma once

namespace fdem::coupling {

/// The bridging-domain weight alpha(x) of Xiao and Belytschko (2004) along one axis: 1 (continuum
/// only) on the continuum side of the overlap, 0 (particles only) on the particle side, linear
/// across the overlap [continuum_end, particle_end] (either order). The continuum's stiffness and
/// mass are scaled by alpha, the particles' by 1 - alpha; both are floored at `floor` so that no
/// mass vanishes inside the overlap.
class BridgingWeight {
public:
  /// `continuum_edge`: coordinate where alpha = 1 stops; `particle_edge`: where alpha reaches 0.
  /// Throws InputError if the two coincide or floor is outside [0, 0.5).
  BridgingWeight(double continuum_edge, double particle_edge, double floor);

  /// alpha(x) in [0, 1], unfloored.
  double alpha(double x) const;
  /// max(alpha, floor): the continuum's weight.
  double continuum_weight(double x) const;
  /// max(1 - alpha, floor): the particles' weight.
  double particle_weight(double x) const;
  bool in_overlap(double x) const;

private:
  double continuum_edge_;
  double particle_edge_;
  double floor_;
};

} // namespace fdem::coupling
