// A lattice block under virtual uniaxial and shear tests against the constants it was calibrated
// from. Eq. 6 / Eq. 8 are a rotation-free energy match; the block measures what the particle
// model (translation, rotation, bond bending and twist) really delivers.
#include "dem/virtual_material_test.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <utility>
#include <vector>

using namespace fdem;
using namespace fdem::dem;

TEST(LatticeElasticConstants, PaperLatticeRecoversTheInPlaneConstants) {
  const auto material = test_materials::extren500();
  const auto k = calibrate_contact_stiffness(material, {LatticeKind::paper, 0.64e-3, 1.0});
  const auto m = measure_elastic_constants(k, {});
  const double nu21 = material.nu21();
  std::printf("paper lattice, EXTREN 500, measured / target:\n"
              "  E1 %.4g / %.4g GPa, E2 %.4g / %.4g GPa, E3 %.4g / %.4g GPa\n"
              "  nu12 %.4f / %.4f, nu21 %.4f / %.4f, nu13 %.4f / 0, nu23 %.4f / 0\n"
              "  G12 %.4g / %.4g GPa, G13 %.4g / %.4g GPa, G23 %.4g / %.4g GPa\n",
              m.E1 / 1e9, material.E1 / 1e9, m.E2 / 1e9, material.E2 / 1e9, m.E3 / 1e9,
              material.E3 / 1e9, m.nu12, material.nu12, m.nu21, nu21, m.nu13, m.nu23, m.G12 / 1e9,
              material.G12 / 1e9, m.G13 / 1e9, material.G13 / 1e9, m.G23 / 1e9, material.G23 / 1e9);
  EXPECT_NEAR(m.E1 / material.E1, 1.0, 0.02);
  EXPECT_NEAR(m.E2 / material.E2, 1.0, 0.02);
  EXPECT_NEAR(m.nu12 / material.nu12, 1.0, 0.02);
  EXPECT_NEAR(m.nu21 / nu21, 1.0, 0.02);
  EXPECT_NEAR(m.G12 / material.G12, 1.0, 0.02);
  // Through the thickness: E3 has no Poisson coupling to lose (nu13 = nu23 = 0) and is exact.
  EXPECT_NEAR(m.E3 / material.E3, 1.0, 0.02);
  EXPECT_NEAR(m.nu13, 0.0, 1e-3);
  EXPECT_NEAR(m.nu23, 0.0, 1e-3);

  // G13 and G23 the lattice cannot deliver. Under shear in the x-z plane every ball rotates by the
  // same angle theta about y, which the bending springs do not resist (no relative rotation). The
  // xx bonds and the 4 xy diagonals then shear by R (gamma + 2 theta), the zz bonds by
  // R (gamma - 2 theta); minimising the energy over theta gives, with A = ks_xx + 2 ks_xy and
  // B = ks_zz,  G13 = A B / (delta (A + B))  instead of Eq. 6's affine (A + B) / (4 delta) = c55.
  // The same holds for G23 with ks_yy.
  const double delta = 2 * 0.64e-3;
  const double A = k.springs.shear(BondClass::xx) + 2 * k.springs.shear(BondClass::xy);
  const double B = k.springs.shear(BondClass::zz);
  const double G_relaxed = A * B / (delta * (A + B));
  std::printf("  rotation-relaxed G13 = G23 = %.4g GPa: %.1f %% below the target\n",
              G_relaxed / 1e9, 100 * (1 - G_relaxed / material.G13));
  EXPECT_NEAR(m.G13 / G_relaxed, 1.0, 0.02);
  EXPECT_NEAR(m.G23 / G_relaxed, 1.0, 0.02);
  EXPECT_LT(m.G13, 0.7 * material.G13);

  // The condensation over a uniform rotation in general (every strain, every rotation axis):
  // the closed form above, and every constant the block measured (G13, G23 within 1 %: the
  // block's held faces hold its outer balls' rotations, stiffening its shear by 0.8 %).
  const auto r = OrthotropicElasticConstants::from_stiffness(
      rotation_relaxed_lattice_stiffness(LatticeKind::paper, k.springs, 0.64e-3));
  std::printf("  rotation-relaxed stiffness: E1 %.4g E2 %.4g E3 %.4g GPa, nu12 %.4f nu13 %.2g "
              "nu23 %.2g, G12 %.4g G13 %.4g G23 %.4g GPa\n",
              r.E1 / 1e9, r.E2 / 1e9, r.E3 / 1e9, r.nu12, r.nu13, r.nu23, r.G12 / 1e9, r.G13 / 1e9,
              r.G23 / 1e9);
  EXPECT_NEAR(r.G13 / G_relaxed, 1.0, 1e-10);
  EXPECT_NEAR(r.G23 / G_relaxed, 1.0, 1e-10);
  for (auto [a, b] : std::vector<std::pair<double, double>>{
           {r.E1, m.E1}, {r.E2, m.E2}, {r.E3, m.E3}, {r.G12, m.G12}, {r.nu12, m.nu12}})
    EXPECT_NEAR(a / b, 1.0, 2e-3);
  EXPECT_NEAR(r.G13 / m.G13, 1.0, 1e-2);
  EXPECT_NEAR(r.G23 / m.G23, 1.0, 1e-2);
  EXPECT_NEAR(r.nu13, m.nu13, 1e-3);
  EXPECT_NEAR(r.nu23, m.nu23, 1e-3);
}
