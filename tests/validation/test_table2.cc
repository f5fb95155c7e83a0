// The paper's Table 2 (contact stiffness per unit bond area, MPa/m) from its Eq. 8 and Table 1.
// Table 2 corresponds to R = 0.5093 mm (delta / A = 1250 1/m, shared/reference/targets.md).
#include "common/units.h"
#include "dem/contact_stiffness.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace fdem;
using namespace fdem::dem;

namespace {
struct Table2Entry {
  BondClass cls;
  bool normal;
  double MPa_per_m; // the paper's value
};
// k_nxx, k_nyy, k_nxy, k_nzz, k_sxx = k_syy = k_sxy, k_szz
const Table2Entry table2[] = {
    {BondClass::xx, true, 18.318e6}, {BondClass::yy, true, 2.941e6},
    {BondClass::xy, true, 3.159e6},  {BondClass::zz, true, 6.900e6},
    {BondClass::xx, false, 1.006e6}, {BondClass::yy, false, 1.006e6},
    {BondClass::xy, false, 1.006e6}, {BondClass::zz, false, 11.631e6},
};
// Four significant digits, relative: 5e-4. The inputs themselves carry that much: Table 1's
// E1 = 17.46 GPa is known to +-0.005 GPa (2.9e-4), and k_nxx, the entry most sensitive to E1, comes
// out 3.5e-4 below the printed 18.318e6 (the paper's c11 would be 17.987 GPa, ours is 17.982 GPa);
// every other entry agrees within 2e-4.
constexpr double four_digits = 5e-4;

double value_of(const ContactStiffness& k, const Table2Entry& e) {
  const int i = static_cast<int>(e.cls);
  return (e.normal ? k.normal_per_area[i] : k.shear_per_area[i]) / units::MPa_per_m;
}
} // namespace

TEST(Table2, PaperLatticeReproducesEveryEntryAtR0p5093mm) {
  const auto k = calibrate_contact_stiffness(test_materials::extren500(),
                                             {LatticeKind::paper, 0.5093e-3, 1.0});
  for (const auto& e : table2) {
    const double v = value_of(k, e);
    std::printf("k_%s%s: %.4e MPa/m (paper %.4e, %+.2e relative)\n", e.normal ? "n" : "s",
                name(e.cls), v, e.MPa_per_m, v / e.MPa_per_m - 1.0);
    EXPECT_NEAR(v / e.MPa_per_m, 1.0, four_digits)
        << name(e.cls) << (e.normal ? " normal" : " shear");
  }
  EXPECT_NEAR(k.delta / k.bond_area, 1250.0, 1250.0 * four_digits);
}

TEST(Table2, OtherRadiusScalesEveryEntryByTheRadiusRatio) {
  const double R = 0.64e-3; // 5 layers through 6.4 mm
  const auto k =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  for (const auto& e : table2)
    EXPECT_NEAR(value_of(k, e) / (e.MPa_per_m * 0.5093e-3 / R), 1.0, four_digits)
        << name(e.cls) << (e.normal ? " normal" : " shear");
}
