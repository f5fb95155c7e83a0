#include "dem/contact_stiffness.h"

#include "common/errors.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fdem::dem {

namespace {

constexpr int idx(BondClass c) {
  return static_cast<int>(c);
}

// Voigt indices (0-based): 0 xx, 1 yy, 2 zz, 3 yz, 4 xz, 5 xy.
struct Cij {
  double c11, c22, c33, c12, c13, c23, c44, c55, c66;
  explicit Cij(const Voigt6& C)
      : c11(C(0, 0))
      , c22(C(1, 1))
      , c33(C(2, 2))
      , c12(C(0, 1))
      , c13(C(0, 2))
      , c23(C(1, 2))
      , c44(C(3, 3))
      , c55(C(4, 4))
      , c66(C(5, 5)) {}
};

std::string describe_c(const Voigt6& C) {
  const Cij c(C);
  std::ostringstream s;
  s << "c11 = " << c.c11 / 1e9 << ", c22 = " << c.c22 / 1e9 << ", c33 = " << c.c33 / 1e9
    << ", c12 = " << c.c12 / 1e9 << ", c13 = " << c.c13 / 1e9 << ", c23 = " << c.c23 / 1e9
    << ", c44 = " << c.c44 / 1e9 << ", c55 = " << c.c55 / 1e9 << ", c66 = " << c.c66 / 1e9
    << " GPa";
  return s.str();
}

// One spring constant with the formula it came from, so that a refusal can quote it.
struct DerivedSpring {
  const char* symbol;
  const char* formula;
  double value;
};

void refuse_non_positive(LatticeKind kind,
                         const std::vector<DerivedSpring>& springs,
                         const Voigt6& C,
                         double delta) {
  std::ostringstream msg;
  int n_bad = 0;
  bool in_plane_shear_bad = false;
  for (const auto& s : springs)
    if (!(s.value > 0.0)) {
      msg << (n_bad++ == 0 ? "" : "; ") << s.symbol << " = " << s.formula << " = " << s.value
          << " N/m is not positive";
      in_plane_shear_bad |= std::string(s.formula).find("(c66 - c12)") != std::string::npos;
    }
  if (n_bad == 0)
    return;
  std::ostringstream full;
  full << "the '" << name(kind) << "' lattice cannot represent this material: " << msg.str()
       << ". Every spring constant must be positive (refused, not clamped). The numbers: "
       << describe_c(C) << ", delta = 2R = " << delta << " m.";
  if (in_plane_shear_bad)
    full << " The in-plane shear springs need c66 > c12, i.e. G12 > nu12 E2 / (1 - nu12 nu21).";
  throw InputError(full.str());
}

// The paper's c_ij (its Section 2.2): out-of-plane Poisson ratios ignored, c55 taken as c44.
Voigt6 paper_target_stiffness(const OrthotropicElasticConstants& m) {
  const double d = 1.0 - m.nu12 * m.nu21();
  Voigt6 C = Voigt6::Zero();
  C(0, 0) = m.E1 / d;
  C(1, 1) = m.E2 / d;
  C(0, 1) = C(1, 0) = m.nu12 * m.E2 / d;
  C(2, 2) = m.E3;
  C(3, 3) = m.G23;
  C(4, 4) = m.G23; // Eq. 8 has no separate xz shear: row 8 of Eq. 6 holds only with c55 = c44
  C(5, 5) = m.G12;
  return C;
}

SpringConstants solve_paper(const Voigt6& C, double delta, std::vector<DerivedSpring>& derived) {
  const Cij c(C);
  SpringConstants k;
  k.kn[idx(BondClass::xx)] = delta / 3.0 * (3.0 * c.c11 + c.c12 - 4.0 * c.c66);
  k.kn[idx(BondClass::yy)] = delta / 3.0 * (c.c12 + 3.0 * c.c22 - 4.0 * c.c66);
  k.kn[idx(BondClass::xy)] = delta / 3.0 * (c.c12 + 2.0 * c.c66);
  const double ks = 2.0 * delta / 3.0 * (c.c66 - c.c12);
  k.ks[idx(BondClass::xx)] = k.ks[idx(BondClass::yy)] = k.ks[idx(BondClass::xy)] = ks;
  k.kn[idx(BondClass::zz)] = delta * c.c33;
  k.ks[idx(BondClass::zz)] = 2.0 * delta * (c.c12 + 2.0 * c.c44 - c.c66);
  derived = std::vector<DerivedSpring>{
      {"kn_xx", "delta/3 (3 c11 + c12 - 4 c66)", k.kn[idx(BondClass::xx)]},
      {"kn_yy", "delta/3 (c12 + 3 c22 - 4 c66)", k.kn[idx(BondClass::yy)]},
      {"kn_xy", "delta/3 (c12 + 2 c66)", k.kn[idx(BondClass::xy)]},
      {"ks_xx = ks_yy = ks_xy", "2 delta/3 (c66 - c12)", ks},
      {"kn_zz", "delta c33", k.kn[idx(BondClass::zz)]},
      {"ks_zz", "2 delta (c12 + 2 c44 - c66)", k.ks[idx(BondClass::zz)]},
  };
  return k;
}

SpringConstants solve_full(const Voigt6& C, double delta, std::vector<DerivedSpring>& derived) {
  const Cij c(C);
  SpringConstants k;
  auto& kn = k.kn;
  auto& ks = k.ks;
  const double s = 0.4 * delta * (c.c66 - c.c12); // (A1): ksxx = ksyy = ksxy = s
  const double asym = delta * ((c.c44 - c.c23) - (c.c55 - c.c13));
  ks[idx(BondClass::xx)] = ks[idx(BondClass::yy)] = ks[idx(BondClass::xy)] = s;
  ks[idx(BondClass::xz)] = s - asym; // (A2): (ksxz + ksyz) / 2 = s
  ks[idx(BondClass::yz)] = s + asym;
  ks[idx(BondClass::zz)] = 2.0 * delta * (c.c44 - c.c23 + c.c55 - c.c13) - 9.0 * s;
  kn[idx(BondClass::xy)] = delta * c.c12 + ks[idx(BondClass::xy)];
  kn[idx(BondClass::xz)] = delta * c.c13 + ks[idx(BondClass::xz)];
  kn[idx(BondClass::yz)] = delta * c.c23 + ks[idx(BondClass::yz)];
  kn[idx(BondClass::xx)] = delta * c.c11 - kn[idx(BondClass::xy)] - kn[idx(BondClass::xz)] -
                           ks[idx(BondClass::xy)] - ks[idx(BondClass::xz)];
  kn[idx(BondClass::yy)] = delta * c.c22 - kn[idx(BondClass::xy)] - kn[idx(BondClass::yz)] -
                           ks[idx(BondClass::xy)] - ks[idx(BondClass::yz)];
  kn[idx(BondClass::zz)] = delta * c.c33 - kn[idx(BondClass::xz)] - kn[idx(BondClass::yz)] -
                           ks[idx(BondClass::xz)] - ks[idx(BondClass::yz)];
  derived = std::vector<DerivedSpring>{
      {"ks_xx = ks_yy = ks_xy", "0.4 delta (c66 - c12)", s},
      {"ks_xz", "ks_xy - delta ((c44 - c23) - (c55 - c13))", ks[idx(BondClass::xz)]},
      {"ks_yz", "ks_xy + delta ((c44 - c23) - (c55 - c13))", ks[idx(BondClass::yz)]},
      {"ks_zz", "2 delta (c44 - c23 + c55 - c13) - 9 ks_xy", ks[idx(BondClass::zz)]},
      {"kn_xy", "delta c12 + ks_xy", kn[idx(BondClass::xy)]},
      {"kn_xz", "delta c13 + ks_xz", kn[idx(BondClass::xz)]},
      {"kn_yz", "delta c23 + ks_yz", kn[idx(BondClass::yz)]},
      {"kn_xx", "delta c11 - kn_xy - kn_xz - ks_xy - ks_xz", kn[idx(BondClass::xx)]},
      {"kn_yy", "delta c22 - kn_xy - kn_yz - ks_xy - ks_yz", kn[idx(BondClass::yy)]},
      {"kn_zz", "delta c33 - kn_xz - kn_yz - ks_xz - ks_yz", kn[idx(BondClass::zz)]},
  };
  return k;
}

// Relative-displacement operator of one neighbour: du = B e for the Voigt strain e
// (xx, yy, zz, gamma_yz, gamma_xz, gamma_xy), du = eps d with eps_ij = gamma_ij / 2.
Eigen::Matrix<double, 3, 6> displacement_operator(const Eigen::Vector3d& d) {
  Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
  B(0, 0) = d.x();
  B(0, 4) = 0.5 * d.z();
  B(0, 5) = 0.5 * d.y();
  B(1, 1) = d.y();
  B(1, 3) = 0.5 * d.z();
  B(1, 5) = 0.5 * d.x();
  B(2, 2) = d.z();
  B(2, 3) = 0.5 * d.y();
  B(2, 4) = 0.5 * d.x();
  return B;
}

} // namespace

Voigt6 affine_stiffness_of(const std::vector<NeighbourOffset>& neighbours,
                           const SpringConstants& k,
                           double radius) {
  const double spacing = 2.0 * radius;
  const double volume = spacing * spacing * spacing;
  Voigt6 C = Voigt6::Zero();
  for (const auto& nb : neighbours) {
    const Eigen::Vector3d d = spacing * Eigen::Vector3d(nb.offset[0], nb.offset[1], nb.offset[2]);
    const Eigen::Vector3d n = d.normalized();
    const Eigen::Matrix3d nn = n * n.transpose();
    const Eigen::Matrix3d K =
        k.normal(nb.bond_class) * nn + k.shear(nb.bond_class) * (Eigen::Matrix3d::Identity() - nn);
    const auto B = displacement_operator(d);
    // U = 1/V * 1/4 du^T K du per neighbour  =>  C += 1/(2V) B^T K B.
    C += B.transpose() * K * B / (2.0 * volume);
  }
  return C;
}

double Eq6Balance::relative_residual() const {
  double num = 0.0, den = 0.0;
  for (int i = 0; i < 9; ++i) {
    num = std::max(num, std::abs(lhs[i] - rhs[i]));
    den = std::max(den, std::abs(rhs[i]));
  }
  return den > 0.0 ? num / den : num;
}

Eq6Balance eq6_balance(const SpringConstants& k, const Voigt6& C, double delta) {
  using B = BondClass;
  const auto n = [&](B b) { return k.normal(b); };
  const auto s = [&](B b) { return k.shear(b); };
  const Cij c(C);
  Eq6Balance e;
  // Written exactly as the paper's Eq. 6 (its "ksyx" read as ks_yz, the only consistent reading).
  e.lhs = {n(B::xx) + n(B::xy) + n(B::xz) + s(B::xy) + s(B::xz),
           n(B::xy) + n(B::yy) + n(B::yz) + s(B::xy) + s(B::yz),
           n(B::xz) + n(B::yz) + n(B::zz) + s(B::xz) + s(B::yz),
           n(B::xy) - s(B::xy),
           n(B::yz) - s(B::yz),
           n(B::xz) - s(B::xz),
           4 * n(B::yz) + 2 * s(B::xy) + 2 * s(B::xz) + s(B::yy) + s(B::zz),
           4 * n(B::xz) + 2 * s(B::xy) + 2 * s(B::yz) + s(B::xx) + s(B::zz),
           4 * n(B::xy) + 2 * s(B::xz) + 2 * s(B::yz) + s(B::xx) + s(B::yy)};
  e.rhs = {delta * c.c11, delta * c.c22,     delta * c.c33,     delta * c.c12,    delta * c.c23,
           delta * c.c13, 4 * delta * c.c44, 4 * delta * c.c55, 4 * delta * c.c66};
  return e;
}

Eq7Balance eq7_balance(const SpringConstants& k, const Voigt6& C, double delta) {
  using B = BondClass;
  const Cij c(C);
  Eq7Balance e;
  e.lhs = {k.normal(B::xx) + k.normal(B::xy) + k.shear(B::xy),
           k.normal(B::xy) + k.normal(B::yy) + k.shear(B::xy), k.normal(B::xy) - k.shear(B::xy),
           4 * k.normal(B::xy) + k.shear(B::xx) + k.shear(B::yy)};
  e.rhs = {delta * c.c11, delta * c.c22, delta * c.c12, 4 * delta * c.c66};
  return e;
}

Voigt6 affine_lattice_stiffness(LatticeKind kind, const SpringConstants& k, double radius) {
  return affine_stiffness_of(neighbour_offsets(kind), k, radius);
}

Voigt6
rotation_relaxed_lattice_stiffness(LatticeKind kind, const SpringConstants& k, double radius) {
  const double spacing = 2.0 * radius;
  const double volume = spacing * spacing * spacing;
  // The energy density 1/2 [e; theta]^T Q [e; theta], Q from each neighbour's
  // du = B e + [d]x theta (theta x d = -d x theta enters with the contact point's motion).
  Eigen::Matrix<double, 9, 9> Q = Eigen::Matrix<double, 9, 9>::Zero();
  for (const auto& nb : neighbour_offsets(kind)) {
    const Eigen::Vector3d d = spacing * Eigen::Vector3d(nb.offset[0], nb.offset[1], nb.offset[2]);
    const Eigen::Vector3d n = d.normalized();
    const Eigen::Matrix3d nn = n * n.transpose();
    const Eigen::Matrix3d K =
        k.normal(nb.bond_class) * nn + k.shear(nb.bond_class) * (Eigen::Matrix3d::Identity() - nn);
    Eigen::Matrix<double, 3, 9> D;
    D.leftCols<6>() = displacement_operator(d);
    Eigen::Matrix3d cross;
    cross << 0.0, -d.z(), d.y(), d.z(), 0.0, -d.x(), -d.y(), d.x(), 0.0;
    D.rightCols<3>() = cross;
    Q += D.transpose() * K * D / (2.0 * volume);
  }
  const Voigt6 Cee = Q.topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 6, 3> Cet = Q.topRightCorner<6, 3>();
  const Eigen::Matrix3d Ctt = Q.bottomRightCorner<3, 3>();
  // A rotation no shear spring resists (ks = 0 in every class about some axis) relaxes nothing.
  const Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix3d> inv(Ctt);
  const Voigt6 C = Cee - Cet * inv.solve(Cet.transpose());
  return 0.5 * (C + C.transpose());
}

Voigt6 affine_planar_lattice_stiffness(const SpringConstants& k, double radius) {
  std::vector<NeighbourOffset> planar;
  for (const auto& nb : neighbour_offsets(LatticeKind::paper))
    if (nb.offset[2] == 0)
      planar.push_back(nb);
  return affine_stiffness_of(planar, k, radius);
}

ContactStiffness calibrate_contact_stiffness(const OrthotropicElasticConstants& material,
                                             const CalibrationInput& input) {
  if (!(input.radius > 0.0) || !std::isfinite(input.radius)) {
    std::ostringstream msg;
    msg << "ball radius R = " << input.radius << " m is not admissible: it must be positive";
    throw InputError(msg.str());
  }
  if (!(input.radius_multiplier > 0.0) || !std::isfinite(input.radius_multiplier)) {
    std::ostringstream msg;
    msg << "bond radius multiplier lambda = " << input.radius_multiplier
        << " is not admissible: it must be positive";
    throw InputError(msg.str());
  }
  const Voigt6 C_material = material.stiffness(); // checks admissibility

  ContactStiffness r;
  r.input = input;
  r.delta = 2.0 * input.radius;
  const double Rb = input.radius_multiplier * input.radius;
  r.bond_area = M_PI * Rb * Rb;

  std::vector<DerivedSpring> derived;
  if (input.kind == LatticeKind::paper) {
    r.target_stiffness = paper_target_stiffness(material);
    r.springs = solve_paper(r.target_stiffness, r.delta, derived);
    if (material.nu13 != 0.0 || material.nu23 != 0.0)
      r.notes.push_back(
          "Eq. 8 ignores the out-of-plane Poisson ratios (nu13 = " + std::to_string(material.nu13) +
          ", nu23 = " + std::to_string(material.nu23) + "): the lattice has c13 = c23 = 0");
    if (material.G13 != material.G23)
      r.notes.push_back("Eq. 8 has one out-of-plane shear modulus: it matches G23 = " +
                        std::to_string(material.G23 / 1e9) +
                        " GPa, not G13 = " + std::to_string(material.G13 / 1e9) + " GPa");
  } else {
    r.target_stiffness = C_material;
    r.springs = solve_full(r.target_stiffness, r.delta, derived);
  }
  refuse_non_positive(input.kind, derived, r.target_stiffness, r.delta);

  for (BondClass c : all_bond_classes) {
    if (!lattice_has_class(input.kind, c))
      continue;
    r.normal_per_area[idx(c)] = r.springs.normal(c) / r.bond_area;
    r.shear_per_area[idx(c)] = r.springs.shear(c) / r.bond_area;
  }
  r.balance_against_material = eq6_balance(r.springs, C_material, r.delta);
  return r;
}

OrthotropicElasticConstants delivered_elastic_constants(const ContactStiffness& k) {
  return OrthotropicElasticConstants::from_stiffness(
      rotation_relaxed_lattice_stiffness(k.input.kind, k.springs, k.input.radius));
}

} // namespace fdem::dem
