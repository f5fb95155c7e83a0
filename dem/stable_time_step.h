#pragma once

#include "dem/bonds.h"
#include "dem/parallel_bond.h"
#include "dem/particles.h"

#include <cstddef>
#include <vector>

namespace fdem::dem {

/// A rigorous bound on the stable explicit step of a bonded assembly.
///
/// Each bond is a set of springs between the 6 + 6 degrees of freedom of its two balls (normal and
/// two shear springs acting at the contact point, with their lever arms to both centres, plus the
/// twist and bending springs); its 12 x 12 stiffness is K_b = sum_m k_m a_m a_m^T. Gershgorin's
/// theorem on M^-1 K (M the diagonal of masses and moments of inertia) bounds the largest
/// eigenvalue: omega_max^2 <= max over degrees of freedom a of (sum_b sum_c |K_b(a, c)|) / M_a,
/// so central differences are stable for dt < 2 / omega_max. Translation, rotation, bending and
/// twist are all in it. Springs that a broken bond's pair may later get from the contact law are
/// included by taking, per bond, the larger of the bond's and the contact's stiffness.
struct StableTimeStep {
  double critical = 0.0; ///< 2 / sqrt(bound on omega_max^2), s
  std::size_t limiting_particle = 0;
  bool limited_by_rotation = false;
  /// Per particle: the largest Gershgorin row sum over its translational / rotational degrees of
  /// freedom (N/m, N m/rad), for density scaling.
  std::vector<double> translational_stiffness;
  std::vector<double> rotational_stiffness;
};

StableTimeStep compute_stable_time_step(const Particles& p,
                                        const Bonds& b,
                                        const std::vector<BondType>& types,
                                        double contact_kn,
                                        double contact_ks);

/// Density scaling for quasi-static runs: raises the mass (and inertia, in proportion) of every
/// ball whose own bound would need a step below `dt_target / safety`, so that `dt_target` is
/// stable everywhere. Returns the number of balls scaled.
std::size_t
apply_density_scaling(Particles& p, const StableTimeStep& s, double dt_target, double safety);

} // namespace fdem::dem
