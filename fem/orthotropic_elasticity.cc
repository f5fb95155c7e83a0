#include "fem/orthotropic_elasticity.h"

#include <array>
#include <utility>

namespace fdem::fem {

dealii::SymmetricTensor<4, 3> elasticity_tensor(const Voigt6& C) {
  // Voigt index -> tensor index pair.
  static constexpr std::array<std::pair<unsigned, unsigned>, 6> pair = {
      {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}};
  dealii::SymmetricTensor<4, 3> T;
  for (unsigned I = 0; I < 6; ++I)
    for (unsigned J = 0; J < 6; ++J)
      T[pair[I].first][pair[I].second][pair[J].first][pair[J].second] = C(I, J);
  return T;
}

} // namespace fdem::fem
