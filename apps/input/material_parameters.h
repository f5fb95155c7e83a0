#pragma once

#include "common/elastic_constants.h"

#include <string>

namespace dealii {
class ParameterHandler;
}

namespace fdem::input {

/// subsection Material: a lamina's name, density and elastic constants (SI units).
struct MaterialParameters {
  std::string name;
  double density = 0.0;                ///< kg/m^3
  std::string symmetry;                ///< "orthotropic" or "transversely isotropic"
  OrthotropicElasticConstants elastic; ///< as derived from the entries (shorthand expanded)

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads the entries and checks admissibility (InputError naming the value otherwise).
  void parse_parameters(dealii::ParameterHandler& prm);
};

} // namespace fdem::input
