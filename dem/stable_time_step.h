#pragma once

#include "dem/bonds.h"
#include "dem/options.h"
#include "dem/parallel_bond.h"
#include "dem/particles.h"

#include <cstddef>
#include <string>
#include <vector>

namespace fdem::dem {

/// A rigorous bound on the stable explicit step of a bonded assembly.
///
/// Each bond is a set of springs between the 6 + 6 degrees of freedom of its two balls (normal and
/// two shear springs acting at the contact point, with their lever arms to both centres, plus the
/// twist and bending springs); its 12 x 12 stiffness is K_b = sum_m k_m a_m a_m^T. Gershgorin's
/// theorem on the mass-scaled stiffness M^-1/2 K M^-1/2 (M the diagonal of masses and moments of
/// inertia; same eigenvalues as M^-1 K) bounds the largest eigenvalue:
///   omega_max^2 <= max_a sum_b sum_c |K_b(a, c)| / sqrt(M_a M_c),
/// so central differences are stable for dt < 2 / omega_max. Translation, rotation, bending and
/// twist are all in it. A broken bond's pair keeps its bond's stiffness as a contact; a pair of
/// face neighbours (distance 2R) may also touch as a plain contact with the default coefficients,
/// so for face bonds the larger of the bond's and the contact's stiffness is taken.
struct StableTimeStep {
  double critical = 0.0;             ///< 2 / sqrt(bound on omega_max^2), s
  std::size_t limiting_particle = 0; ///< of the Gershgorin bound
  bool limited_by_rotation = false;  ///< of the Gershgorin bound
  /// How `critical` was found: the Gershgorin bound, or Lanczos iteration on the assembly's
  /// mass-scaled stiffness (spectral_time_step.h, refine_with_lanczos).
  bool lanczos = false;
  double gershgorin_critical = 0.0; ///< the Gershgorin bound's step (= critical unless lanczos)
  /// The step central differences with local damping alpha must stay below whatever the method,
  /// 2 / sqrt((1 + alpha) lambda_max) with lambda_max by Lanczos (find_damped_limit); 0: not
  /// computed. The Gershgorin bound leaves the factor 1 + alpha out (see automatic_time_step).
  double damped_limit = 0.0;
  unsigned lanczos_iterations = 0;
  /// Per particle: the largest Gershgorin row sum (1/s^2) over its degrees of freedom.
  std::vector<double> bound;
};

/// The automatic step: `safety` times the stable step, or, where that would exceed the damped
/// limit (known), `safety` times the limit. Under the Gershgorin bound with local damping alpha
/// that happens where the bound overestimates lambda_max by less than (1 + alpha) safety^2:
/// in a lattice as strongly orthotropic as E1 / E2 = 50, not in the EXTREN 500 ones (the ratios
/// measured: StabilityMatrix.* in tests/verification, docs/theory.md). `reduced` (optional) says
/// whether it did.
double automatic_time_step(const StableTimeStep& s, double safety, bool* reduced = nullptr);

StableTimeStep compute_stable_time_step(const Particles& p,
                                        const Bonds& b,
                                        const std::vector<BondType>& types,
                                        double contact_kn,
                                        double contact_ks);

/// Density scaling for quasi-static runs: raises the mass (and the moment of inertia, in
/// proportion) of the balls whose Gershgorin row would need a step below `dt_target`, until
/// dt_target <= safety * critical everywhere. Returns the number of balls scaled; throws
/// std::runtime_error if it cannot get there in a few passes.
std::size_t apply_density_scaling(Particles& p,
                                  const Bonds& b,
                                  const std::vector<BondType>& types,
                                  double contact_kn,
                                  double contact_ks,
                                  double dt_target,
                                  double safety);

} // namespace fdem::dem
