#include "dem/stable_time_step.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fdem::dem {

namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

Eigen::Vector3d e3(const double* p) {
  return {p[0], p[1], p[2]};
}

// Orthonormal pair perpendicular to n.
void tangents(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  t1 = n.cross(helper).normalized();
  t2 = n.cross(t1);
}

} // namespace

double automatic_time_step(const StableTimeStep& s, double safety, bool* reduced) {
  const bool over = s.damped_limit > 0.0 && safety * s.critical > s.damped_limit;
  if (reduced)
    *reduced = over;
  return safety * (over ? s.damped_limit : s.critical);
}

const char* name(StableStepMethod m) {
  return m == StableStepMethod::gershgorin ? "gershgorin" : "lanczos";
}

StableTimeStep compute_stable_time_step(const Particles& p,
                                        const Bonds& b,
                                        const std::vector<BondType>& types,
                                        double contact_kn,
                                        double contact_ks) {
  const std::size_t N = p.size();
  std::vector<double> row(6 * N, 0.0); // Gershgorin row sums, dofs (ux uy uz wx wy wz) per ball
  for (std::size_t k = 0; k < b.size(); ++k) {
    const std::uint32_t i = b.i[k], j = b.j[k];
    const BondType& t = types[b.type[k]];
    const Eigen::Vector3d xi = e3(&p.x[3 * i]), xj = e3(&p.x[3 * j]);
    const Eigen::Vector3d d = xj - xi;
    const double L = d.norm();
    const Eigen::Vector3d n = d / L;
    const double a = 0.5 * (L + p.radius[i] - p.radius[j]);
    const Eigen::Vector3d ri = a * n, rj = (a - L) * n;
    Eigen::Vector3d t1, t2;
    tangents(n, t1, t2);
    const bool face = is_face_bond(b.bond_class(k));
    // a weighted bond (the bridging domain) and, once broken, its pair's contact carry its weight
    const double w = b.weight.empty() ? 1.0 : b.weight[k];
    const double kn = w * (face ? std::max(t.kn_area, contact_kn) : t.kn_area);
    const double ks = w * (face ? std::max(t.ks_area, contact_ks) : t.ks_area);
    Mat12 K = Mat12::Zero();
    const auto add_mode = [&](double stiffness, const Vec12& mode) {
      K += stiffness * mode * mode.transpose();
    };
    Vec12 v;
    // normal spring: delta = n . (u_j - u_i)
    v.setZero();
    v.segment<3>(0) = -n;
    v.segment<3>(3) = n;
    add_mode(kn, v);
    // shear springs at the contact point: delta = t . (u_j + th_j x r_j - u_i - th_i x r_i)
    for (const Eigen::Vector3d& tt : {t1, t2}) {
      v.setZero();
      v.segment<3>(0) = -tt;
      v.segment<3>(3) = tt;
      v.segment<3>(6) = -ri.cross(tt);
      v.segment<3>(9) = rj.cross(tt);
      add_mode(ks, v);
    }
    // twist and bending: relative rotation
    v.setZero();
    v.segment<3>(6) = -n;
    v.segment<3>(9) = n;
    add_mode(w * t.ks_polar, v);
    for (const Eigen::Vector3d& tt : {t1, t2}) {
      v.setZero();
      v.segment<3>(6) = -tt;
      v.segment<3>(9) = tt;
      add_mode(w * t.kn_inertia, v);
    }
    const std::size_t dof[12] = {6 * i,     6 * i + 1, 6 * i + 2, 6 * j,     6 * j + 1, 6 * j + 2,
                                 6 * i + 3, 6 * i + 4, 6 * i + 5, 6 * j + 3, 6 * j + 4, 6 * j + 5};
    double sqrt_m[12];
    for (int r = 0; r < 12; ++r) {
      const std::size_t ball = dof[r] / 6;
      sqrt_m[r] = std::sqrt(dof[r] % 6 < 3 ? p.mass[ball] : p.inertia[ball]);
    }
    for (int r = 0; r < 12; ++r) {
      double sum = 0.0;
      for (int c = 0; c < 12; ++c)
        sum += std::abs(K(r, c)) / sqrt_m[c];
      row[dof[r]] += sum / sqrt_m[r];
    }
  }
  StableTimeStep s;
  s.bound.assign(N, 0.0);
  double lambda_max = 0.0;
  for (std::size_t q = 0; q < N; ++q) {
    for (int d = 0; d < 6; ++d) {
      const double l = row[6 * q + d];
      s.bound[q] = std::max(s.bound[q], l);
      if (l > lambda_max) {
        lambda_max = l;
        s.limiting_particle = q;
        s.limited_by_rotation = d >= 3;
      }
    }
  }
  s.critical = lambda_max > 0.0 ? 2.0 / std::sqrt(lambda_max) : 1e30;
  s.gershgorin_critical = s.critical;
  return s;
}

std::size_t apply_density_scaling(Particles& p,
                                  const Bonds& b,
                                  const std::vector<BondType>& types,
                                  double contact_kn,
                                  double contact_ks,
                                  double dt_target,
                                  double safety) {
  // Need bound_q <= (2 safety / dt_target)^2 for every ball. Scaling a ball's mass by f divides
  // its own terms by f and its neighbours' cross terms by sqrt(f): a few passes settle it.
  const double allowed = std::pow(2.0 * safety / dt_target, 2);
  std::vector<bool> touched(p.size(), false);
  for (int pass = 0; pass < 30; ++pass) {
    const StableTimeStep s = compute_stable_time_step(p, b, types, contact_kn, contact_ks);
    bool any = false;
    for (std::size_t q = 0; q < p.size(); ++q)
      if (s.bound[q] > allowed) {
        const double f = 1.0001 * s.bound[q] / allowed;
        p.mass[q] *= f;
        p.inertia[q] *= f;
        touched[q] = any = true;
      }
    if (!any)
      return static_cast<std::size_t>(std::count(touched.begin(), touched.end(), true));
  }
  throw std::runtime_error("density scaling did not reach the target time step in 30 passes");
}

} // namespace fdem::dem
