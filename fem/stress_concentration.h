#pragma once

// Closed-form stress concentrations at a circular hole in an orthotropic plate loaded along its
// axis 1, the references the continuum's hole stresses are checked against. No deal.II here.

#include "common/elastic_constants.h"

namespace fdem::fem {

/// Lekhnitskii's infinite plate: sigma_11 at the hole's edge over the remote stress,
/// 1 + sqrt(2 (sqrt(E1/E2) - nu12) + E1/G12) (plane stress, load along axis 1). 3 for an
/// isotropic plate.
double lekhnitskii_stress_concentration(const OrthotropicElasticConstants& m);

/// Tan's finite-width correction (S. C. Tan, J. Compos. Mater. 22 (1988) 1080) for a central
/// hole of diameter D in a strip of width W: K / K_inf, both over the remote (gross) stress,
///   K_inf / K = 3 (1 - l) / (2 + (1 - l)^3) + (l M)^6 (K_inf - 3) (1 - (l M)^2) / 2, l = D / W,
///   M^2 = (sqrt(1 - 8 (3 (1 - l) / (2 + (1 - l)^3) - 1)) - 1) / (2 l^2).
/// Its isotropic part is Heywood's; the formula is an approximation, exact as l -> 0. Throws
/// std::invalid_argument for D/W outside [0, 1).
double tan_finite_width_factor(double K_inf, double diameter_over_width);

} // namespace fdem::fem
