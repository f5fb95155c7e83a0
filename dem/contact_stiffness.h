#pragma once

#include "common/elastic_constants.h"
#include "dem/lattice.h"

#include <array>
#include <string>
#include <vector>

namespace fdem::dem {

/// Spring constants of the lattice, per bond class, in N/m: a bond of class c carries a normal
/// force kn[c] * (normal relative displacement) and a shear force ks[c] * (shear relative
/// displacement). Classes the lattice does not have are zero.
struct SpringConstants {
  std::array<double, n_bond_classes> kn{};
  std::array<double, n_bond_classes> ks{};

  double normal(BondClass c) const { return kn[static_cast<int>(c)]; }
  double shear(BondClass c) const { return ks[static_cast<int>(c)]; }
};

/// The nine equations of the paper's Eq. 6 (the energy match of the 19-ball unit), in the paper's
/// order: rows 1-3 normal (c11, c22, c33), rows 4-6 coupling (c12, c23, c13), rows 7-9 shear
/// (4 c44, 4 c55, 4 c66). `lhs` is the spring side (N/m), `rhs` = delta * (the C side).
struct Eq6Balance {
  std::array<double, 9> lhs{};
  std::array<double, 9> rhs{};
  /// max_i |lhs_i - rhs_i| / max_i |rhs_i|
  double relative_residual() const;
};
Eq6Balance eq6_balance(const SpringConstants& k, const Voigt6& C, double delta);

/// The 2D reduction, the paper's Eq. 7 (xx, yy and xy bonds only):
///   knxx + knxy + ksxy = delta c11, knxy + knyy + ksxy = delta c22, knxy - ksxy = delta c12,
///   4 knxy + ksxx + ksyy = 4 delta c66.
struct Eq7Balance {
  std::array<double, 4> lhs{};
  std::array<double, 4> rhs{};
};
Eq7Balance eq7_balance(const SpringConstants& k, const Voigt6& C, double delta);

/// The macroscopic stiffness that the lattice's springs give under an affine (uniform-strain)
/// deformation, computed directly from the paper's Eq. 1-3: the energy density of one ball,
///   U = 1/V sum_j 1/2 [ 1/2 kn (du . n)^2 + 1/2 ks (|du|^2 - (du . n)^2) ],  du = eps d_j,
/// over its neighbours j (each bond shared by two balls), with V = (2R)^3. It does not use Eq. 6,
/// so comparing the two checks the paper's algebra, and comparing it with the material's C checks
/// a calibration. Like Eq. 6 it ignores ball rotation (an affine, rotation-free estimate).
Voigt6 affine_lattice_stiffness(LatticeKind kind, const SpringConstants& k, double radius);

/// The same energy density for any set of one ball's neighbours (affine_lattice_stiffness() is
/// this over neighbour_offsets(kind)): a surface ball's missing neighbours give the stiffness its
/// cell lacks.
Voigt6 affine_stiffness_of(const std::vector<NeighbourOffset>& neighbours,
                           const SpringConstants& k,
                           double radius);

/// The lattice's stiffness with its balls free to rotate: the infinite lattice under a uniform
/// strain e, every ball turned by the same theta (one ball per cell: the only internal freedom a
/// simple cubic lattice has), each bond's shear spring stretched at its contact point by
/// (e d - theta x d) less its normal part, the energy minimised over theta:
///   C = C_ee - C_et C_tt^-1 C_te   (C_ee = affine_lattice_stiffness).
/// The bonds' bending and twisting springs are not strained (no relative rotation). This is what
/// the virtual material test measures (its G13, G23 below the affine ones), without running it.
Voigt6
rotation_relaxed_lattice_stiffness(LatticeKind kind, const SpringConstants& k, double radius);

/// The same for the planar 9-disc lattice (a layer of the xx, yy, xy bonds only, per volume
/// (2R)^3): its in-plane entries obey Eq. 7.
Voigt6 affine_planar_lattice_stiffness(const SpringConstants& k, double radius);

/// Inputs of a calibration.
struct CalibrationInput {
  LatticeKind kind = LatticeKind::paper;
  double radius = 0.0;            ///< m, ball radius R (lattice spacing 2R)
  double radius_multiplier = 1.0; ///< lambda: bond radius Rb = lambda R, bond area pi Rb^2
};

/// Result of turning elastic constants into the lattice's contact stiffness.
struct ContactStiffness {
  CalibrationInput input;
  double delta = 0.0;      ///< m, = 2R (the paper's V / (4R^2))
  double bond_area = 0.0;  ///< m^2, pi (lambda R)^2
  Voigt6 target_stiffness; ///< the C the springs were matched to (for `paper`: the paper's c_ij)
  SpringConstants springs; ///< N/m
  /// Per unit bond area, Pa/m: k / bond_area (PFC's parallel-bond kn, ks). Zero where absent.
  std::array<double, n_bond_classes> normal_per_area{};
  std::array<double, n_bond_classes> shear_per_area{};
  /// Eq. 6 against the material's full Voigt stiffness (not the target): what the lattice really
  /// matches of the material, zero for every row it represents exactly.
  Eq6Balance balance_against_material;
  /// What the lattice leaves out of the material, one sentence each (empty when nothing).
  std::vector<std::string> notes;
};

/// The paper's Eq. 8 (kind = paper) or the 18-neighbour solution of Eq. 6 (kind = full).
///
/// `paper` uses the paper's c_ij exactly: c11 = E1 / (1 - nu12 nu21), c22 = E2 / (1 - nu12 nu21),
/// c12 = nu12 E2 / (1 - nu12 nu21), c33 = E3, c44 = G23, c66 = G12 -- the stiffness of the material
/// with its out-of-plane Poisson ratios ignored (the paper's Section 2.2), and with c55 (G13) taken
/// equal to c44, which Eq. 8 assumes. Its shear springs satisfy ksxx = ksyy = ksxy.
///
/// `full` matches the material's complete Voigt stiffness with all 12 spring constants. Eq. 6 has 9
/// equations for 12 unknowns; the three extra assumptions are
///   (A1) ksxx = ksyy = ksxy  (the paper's own assumption in the lamina plane), and
///   (A2) (ksxz + ksyz) / 2 = ksxy  (the out-of-plane diagonals carry, on average, the in-plane
///        diagonal's shear spring).
/// They give a unique solution for every orthotropic material, and for an isotropic one every shear
/// spring comes out equal (0.4 delta (mu - lambda)), so the lattice keeps cubic symmetry:
///   ksxy = 0.4 delta (c66 - c12),  ksyz - ksxz = 2 delta [(c44 - c23) - (c55 - c13)],
///   ksyz + ksxz = 2 ksxy,          kszz = 2 delta (c44 - c23 + c55 - c13) - 9 ksxy,
///   kn_ij = delta c_ij + ks_ij for the diagonals, and rows 1-3 of Eq. 6 give knxx, knyy, knzz.
///
/// Never clamps: a spring constant that comes out zero or negative means the lattice cannot
/// represent the material, and an InputError names the spring, its value, the constraint it
/// needs and the numbers.
ContactStiffness calibrate_contact_stiffness(const OrthotropicElasticConstants& material,
                                             const CalibrationInput& input);

/// The nine constants a calibrated lattice delivers, its balls free to rotate: those of
/// rotation_relaxed_lattice_stiffness() for its kind, springs and radius.
OrthotropicElasticConstants delivered_elastic_constants(const ContactStiffness& k);

} // namespace fdem::dem
