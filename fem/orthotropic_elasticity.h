#pragma once

#include "common/elastic_constants.h"

#include <deal.II/base/symmetric_tensor.h>

namespace fdem::fem {

/// The rank-4 elasticity tensor C_ijkl of a Voigt 6x6 stiffness (common/elastic_constants.h order:
/// xx, yy, zz, yz, xz, xy with engineering shear strains), so that sigma = C : eps with the tensor
/// strain eps_ij. Shear entries are not halved: deal.II's SymmetricTensor stores each symmetric
/// pair once and the double contraction counts both (i,j) and (j,i).
dealii::SymmetricTensor<4, 3> elasticity_tensor(const Voigt6& C);

} // namespace fdem::fem
