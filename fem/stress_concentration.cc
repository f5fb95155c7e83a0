#include "fem/stress_concentration.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fdem::fem {

double lekhnitskii_stress_concentration(const OrthotropicElasticConstants& m) {
  return 1.0 + std::sqrt(2.0 * (std::sqrt(m.E1 / m.E2) - m.nu12) + m.E1 / m.G12);
}

double tan_finite_width_factor(double K_inf, double l) {
  if (!(l >= 0.0 && l < 1.0)) {
    std::ostringstream msg;
    msg << "tan_finite_width_factor: D/W = " << l << " must lie in [0, 1)";
    throw std::invalid_argument(msg.str());
  }
  if (l == 0.0)
    return 1.0;
  const double q = 1.0 - l;
  const double heywood = 3.0 * q / (2.0 + q * q * q);
  const double M = std::sqrt((std::sqrt(1.0 - 8.0 * (heywood - 1.0)) - 1.0) / (2.0 * l * l));
  const double lm2 = (l * M) * (l * M);
  return 1.0 / (heywood + 0.5 * lm2 * lm2 * lm2 * (K_inf - 3.0) * (1.0 - lm2));
}

} // namespace fdem::fem
