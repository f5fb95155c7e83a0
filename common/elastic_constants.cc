#include "common/elastic_constants.h"

#include "common/errors.h"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>

namespace fdem {

namespace {
std::string gpa(double value_Pa) {
  std::ostringstream s;
  s << value_Pa / 1e9 << " GPa";
  return s.str();
}
} // namespace

void OrthotropicElasticConstants::check_admissible() const {
  const std::pair<const char*, double> moduli[] = {{"E1", E1},   {"E2", E2},   {"E3", E3},
                                                   {"G12", G12}, {"G13", G13}, {"G23", G23}};
  for (const auto& [name, value] : moduli)
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream msg;
      msg << "elastic constant " << name << " = " << value
          << " Pa is not admissible: every modulus "
          << "must be positive and finite";
      throw InputError(msg.str());
    }
  const std::pair<const char*, double> ratios[] = {{"nu12", nu12}, {"nu13", nu13}, {"nu23", nu23}};
  for (const auto& [name, value] : ratios)
    if (!std::isfinite(value)) {
      std::ostringstream msg;
      msg << "Poisson ratio " << name << " = " << value << " is not finite";
      throw InputError(msg.str());
    }

  // Positive definiteness of the compliance, written out so that the message can say which
  // condition fails: each pair 1 - nu_ij nu_ji > 0, then the determinant condition.
  struct PairCondition {
    const char* name;
    double nu;
    double Ei, Ej;
  };
  const PairCondition pairs[] = {
      {"nu12", nu12, E1, E2}, {"nu13", nu13, E1, E3}, {"nu23", nu23, E2, E3}};
  for (const auto& p : pairs) {
    const double limit = std::sqrt(p.Ei / p.Ej);
    if (!(std::abs(p.nu) < limit)) {
      std::ostringstream msg;
      msg << "Poisson ratio " << p.name << " = " << p.nu
          << " is not admissible: the compliance is positive definite only for |" << p.name
          << "| < sqrt(Ei/Ej) = " << limit << " (" << describe() << ")";
      throw InputError(msg.str());
    }
  }
  const double det =
      1.0 - nu12 * nu21() - nu23 * nu32() - nu13 * nu31() - 2.0 * nu21() * nu32() * nu13;
  if (!(det > 0.0)) {
    std::ostringstream msg;
    msg << "elastic constants are not admissible: 1 - nu12 nu21 - nu23 nu32 - nu13 nu31 - 2 nu21 "
           "nu32 nu13 = "
        << det << " must be positive for a positive definite compliance (" << describe() << ")";
    throw InputError(msg.str());
  }
}

Voigt6 OrthotropicElasticConstants::compliance() const {
  Voigt6 S = Voigt6::Zero();
  S(0, 0) = 1.0 / E1;
  S(1, 1) = 1.0 / E2;
  S(2, 2) = 1.0 / E3;
  S(0, 1) = S(1, 0) = -nu12 / E1;
  S(0, 2) = S(2, 0) = -nu13 / E1;
  S(1, 2) = S(2, 1) = -nu23 / E2;
  S(3, 3) = 1.0 / G23;
  S(4, 4) = 1.0 / G13;
  S(5, 5) = 1.0 / G12;
  return S;
}

Voigt6 OrthotropicElasticConstants::stiffness() const {
  check_admissible();
  const Voigt6 S = compliance();
  // S is symmetric positive definite here; LDLT is exact enough and keeps C symmetric.
  Voigt6 C = S.ldlt().solve(Voigt6::Identity());
  return 0.5 * (C + C.transpose());
}

std::string OrthotropicElasticConstants::describe() const {
  std::ostringstream s;
  s << "E1 = " << gpa(E1) << ", E2 = " << gpa(E2) << ", E3 = " << gpa(E3) << ", G12 = " << gpa(G12)
    << ", G13 = " << gpa(G13) << ", G23 = " << gpa(G23) << ", nu12 = " << nu12
    << ", nu13 = " << nu13 << ", nu23 = " << nu23;
  return s.str();
}

OrthotropicElasticConstants OrthotropicElasticConstants::from_stiffness(const Voigt6& C) {
  const Voigt6 S = C.inverse();
  OrthotropicElasticConstants m;
  m.E1 = 1.0 / S(0, 0);
  m.E2 = 1.0 / S(1, 1);
  m.E3 = 1.0 / S(2, 2);
  m.nu12 = -S(0, 1) * m.E1;
  m.nu13 = -S(0, 2) * m.E1;
  m.nu23 = -S(1, 2) * m.E2;
  m.G23 = 1.0 / S(3, 3);
  m.G13 = 1.0 / S(4, 4);
  m.G12 = 1.0 / S(5, 5);
  return m;
}

OrthotropicElasticConstants OrthotropicElasticConstants::turned_about_z() const {
  OrthotropicElasticConstants t;
  t.E1 = E2;
  t.E2 = E1;
  t.E3 = E3;
  t.G12 = G12;
  t.G13 = G23;
  t.G23 = G13;
  t.nu12 = nu21(); // new 1 = old 2
  t.nu13 = nu23;
  t.nu23 = nu13;
  return t;
}

OrthotropicElasticConstants TransverselyIsotropicConstants::to_orthotropic() const {
  OrthotropicElasticConstants c;
  c.E1 = E_axial;
  c.E2 = c.E3 = E_transverse;
  c.G12 = c.G13 = G_axial;
  c.G23 = E_transverse / (2.0 * (1.0 + nu_transverse));
  c.nu12 = c.nu13 = nu_axial;
  c.nu23 = nu_transverse;
  return c;
}

} // namespace fdem
