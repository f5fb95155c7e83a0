#pragma once

#include <Eigen/Core>

#include <string>

namespace fdem {

/// 6x6 matrix in Voigt order (xx, yy, zz, yz, xz, xy) with engineering shear strains
/// (gamma_ij = 2 eps_ij), so that stress = C * strain and the strain energy density is
/// U = 1/2 strain^T C strain. Index 3 is yz (c44 = G23), 4 is xz (c55 = G13), 5 is xy (c66 = G12),
/// the numbering the paper uses in its Eq. 6 and 8.
using Voigt6 = Eigen::Matrix<double, 6, 6>;

/// Elastic constants of an orthotropic material in its own axes: 1 = x (the rovings, longitudinal),
/// 2 = y (transverse, in the plate plane), 3 = z (through the thickness).
///
/// Poisson ratios follow the usual convention nu_ij = -eps_j / eps_i under a uniaxial stress along
/// i, so nu12 is the *major* in-plane ratio: the contraction along y when the plate is pulled along
/// the rovings. The paper calls this ratio "mu21" (= 0.303 for EXTREN 500); its Table 2 is
/// reproduced only when 0.303 is read as the major ratio (see shared/reference/targets.md). The
/// minor ratios follow from symmetry of the compliance: nu_ji = nu_ij E_j / E_i.
struct OrthotropicElasticConstants {
  double E1 = 0.0;   ///< Pa, Young's modulus along x
  double E2 = 0.0;   ///< Pa, along y
  double E3 = 0.0;   ///< Pa, along z
  double G12 = 0.0;  ///< Pa, shear modulus in the xy plane
  double G13 = 0.0;  ///< Pa, xz plane
  double G23 = 0.0;  ///< Pa, yz plane
  double nu12 = 0.0; ///< major in-plane Poisson ratio (the paper's "mu21")
  double nu13 = 0.0; ///< contraction along z under load along x
  double nu23 = 0.0; ///< contraction along z under load along y

  double nu21() const { return nu12 * E2 / E1; }
  double nu31() const { return nu13 * E3 / E1; }
  double nu32() const { return nu23 * E3 / E2; }

  /// Throws InputError naming the offending value when a modulus is not positive or the compliance
  /// is not positive definite (the energy would not be positive for every strain).
  void check_admissible() const;

  /// Voigt compliance S (strain = S * stress). Does not check admissibility.
  Voigt6 compliance() const;

  /// Voigt stiffness C = S^-1. Checks admissibility first.
  Voigt6 stiffness() const;

  /// The nine constants of an orthotropic stiffness in these axes (from its compliance S = C^-1:
  /// E_i = 1 / S_ii, nu_ij = -S_ij E_i, G_ij = 1 / S_kk for the shear rows). Does not check it.
  static OrthotropicElasticConstants from_stiffness(const Voigt6& C);

  /// The same material turned by 90 degrees about z: its 1-axis now along y. (A coupon cut across
  /// the rovings, described in the coupon's axes.)
  OrthotropicElasticConstants turned_about_z() const;

  /// One-line description with the values in GPa, for logs and error messages.
  std::string describe() const;
};

/// The common shorthand for a unidirectional lamina: isotropic in the plane normal to the fibres
/// (the y-z plane), so E3 = E2, G13 = G12, nu13 = nu12 and G23 = E2 / (2 (1 + nu23)).
/// Note that the paper's EXTREN 500 lamina is *not* of this kind: it takes G23 = G12 and ignores
/// the out-of-plane Poisson ratios, so it is given as a full orthotropic set
/// (apps/scenes/materials/extren500.prm).
struct TransverselyIsotropicConstants {
  double E_axial = 0.0;       ///< Pa, E1 (fibre direction)
  double E_transverse = 0.0;  ///< Pa, E2 = E3
  double G_axial = 0.0;       ///< Pa, G12 = G13
  double nu_axial = 0.0;      ///< nu12 = nu13 (major)
  double nu_transverse = 0.0; ///< nu23

  OrthotropicElasticConstants to_orthotropic() const;
};

} // namespace fdem
