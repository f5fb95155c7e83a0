#include "coupling/lattice_continuum.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fdem::coupling {

namespace {

// A ball's place in the plate's cross-section: 0 the lower face's row, 1 inside, 2 the upper
// face's row (or 3: both, a plate one ball across).
int row_kind(int i, int n) {
  if (n == 1)
    return 3;
  return i == 0 ? 0 : (i == n - 1 ? 2 : 1);
}

bool outside(int kind, int d) {
  return (kind == 0 && d < 0) || (kind == 2 && d > 0) || (kind == 3 && d != 0);
}

} // namespace

LatticeContinuum lattice_continuum(const Voigt6& bulk,
                                   dem::LatticeKind kind,
                                   const dem::SpringConstants& springs,
                                   const dem::PlateLattice& lattice) {
  const double R = lattice.radius, h = 2.0 * R;
  const int ny = lattice.cells[1], nz = lattice.cells[2];
  if (!(R > 0.0) || ny < 1 || nz < 1)
    throw std::invalid_argument("lattice_continuum: the lattice has no cells");
  // C by (row kind along y, row kind along z).
  auto table = std::make_shared<std::array<std::array<Voigt6, 4>, 4>>();
  const auto offsets = dem::neighbour_offsets(kind);
  for (int ky = 0; ky < 4; ++ky)
    for (int kz = 0; kz < 4; ++kz) {
      std::vector<dem::NeighbourOffset> missing;
      for (const auto& nb : offsets)
        if (outside(ky, nb.offset[1]) || outside(kz, nb.offset[2]))
          missing.push_back(nb);
      // The normal block only: under shear the lattice's balls rotate and its bonds respond to
      // the displacement gradient, not to the symmetric strain the affine estimate assumes, and
      // a shear wave crosses a bar of the lattice at the bulk's speed (the wave test).
      Voigt6 lacking = dem::affine_stiffness_of(missing, springs, R);
      lacking.bottomRows<3>().setZero();
      lacking.rightCols<3>().setZero();
      const Voigt6 C = bulk - lacking;
      const bool used = (ky == 3) == (ny == 1) && (kz == 3) == (nz == 1) && (ky != 1 || ny > 2) &&
                        (kz != 1 || nz > 2);
      if (used) {
        const double lmin = Eigen::SelfAdjointEigenSolver<Voigt6>(C).eigenvalues().minCoeff();
        if (!(lmin > 0.0)) {
          std::ostringstream msg;
          msg << "lattice_continuum: the stiffness of a surface row is not positive definite "
                 "(smallest eigenvalue "
              << lmin << " Pa): the bulk constants are softer than the bonds its balls lack";
          throw std::invalid_argument(msg.str());
        }
      }
      (*table)[ky][kz] = C;
    }
  const double y0 = lattice.origin[1], z0 = lattice.origin[2];
  const auto index = [h](double x, double x0, int n) {
    return std::clamp(static_cast<int>(std::floor((x - x0) / h + 0.5)), 0, n - 1);
  };
  LatticeContinuum c;
  c.stiffness = [=](const dealii::Point<3>& p) {
    return (*table)[row_kind(index(p[1], y0, ny), ny)][row_kind(index(p[2], z0, nz), nz)];
  };
  // The surface rows' cells span [x0 - h/2, x0 + h/2] and [x0 + (n - 3/2) h, x0 + (n - 1/2) h].
  const auto count = [h](double lo, double hi, double x0, int n) -> unsigned {
    const double face_lo = x0 - 0.5 * h, face_hi = x0 + (n - 0.5) * h, tol = 1e-6 * h;
    const bool touches = lo < face_lo + h - tol || hi > face_hi - h + tol;
    if (!touches)
      return 1;
    return static_cast<unsigned>(std::clamp(std::lround((hi - lo) / h), 1L, 64L));
  };
  c.subdivisions = [=](const dealii::Point<3>& lo, const dealii::Point<3>& hi) {
    return std::array<unsigned, 3>{{1u, count(lo[1], hi[1], y0, ny), count(lo[2], hi[2], z0, nz)}};
  };
  return c;
}

} // namespace fdem::coupling
