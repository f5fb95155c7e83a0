#include "dem/spectral_time_step.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fdem::dem {

MassScaledStiffness::MassScaledStiffness(const Particles& p) {
  nodes_.reserve(p.size() + 1);
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double s = 1.0 / std::sqrt(p.inertia[q]);
    nodes_.push_back({1.0 / std::sqrt(p.mass[q]), s, s, Vec3{0.0, 0.0, 1.0}});
  }
}

std::size_t MassScaledStiffness::add_rigid_body(double mass,
                                                double axial,
                                                double transverse,
                                                const Vec3& axis) {
  if (!(mass > 0.0) || !(axial > 0.0) || !(transverse > 0.0))
    throw std::invalid_argument("MassScaledStiffness: a rigid body needs a positive mass and "
                                "moments of inertia");
  nodes_.push_back({1.0 / std::sqrt(mass), 1.0 / std::sqrt(axial), 1.0 / std::sqrt(transverse),
                    axis * (1.0 / axis.norm())});
  return nodes_.size() - 1;
}

void MassScaledStiffness::add_springs(std::size_t a,
                                      std::size_t b,
                                      const Vec3& n,
                                      const Vec3& ra,
                                      const Vec3& rb,
                                      double kn,
                                      double ks,
                                      double kt,
                                      double kb) {
  if (a >= nodes_.size() || b >= nodes_.size() || a == b)
    throw std::invalid_argument("MassScaledStiffness: a spring set needs two distinct nodes");
  springs_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b),
                      n * (1.0 / n.norm()), ra, rb, kn, ks, kt, kb});
}

void MassScaledStiffness::add_bonds(const Particles& p,
                                    const Bonds& b,
                                    const std::vector<BondType>& types,
                                    double contact_kn,
                                    double contact_ks) {
  springs_.reserve(springs_.size() + b.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.state[k] != BondState::intact)
      continue;
    const std::uint32_t i = b.i[k], j = b.j[k];
    const BondType& t = types[b.type[k]];
    const Vec3 d = Vec3::load(&p.x[3 * j]) - Vec3::load(&p.x[3 * i]);
    const double L = d.norm();
    const Vec3 n = d * (1.0 / L);
    const double a = 0.5 * (L + p.radius[i] - p.radius[j]);
    const bool face = is_face_bond(b.bond_class(k));
    const double w = b.weight.empty() ? 1.0 : b.weight[k]; // as in compute_stable_time_step
    add_springs(
        i, j, n, n * a, n * (a - L), w * (face ? std::max(t.kn_area, contact_kn) : t.kn_area),
        w * (face ? std::max(t.ks_area, contact_ks) : t.ks_area), w * t.ks_polar, w * t.kn_inertia);
  }
}

void MassScaledStiffness::apply(const std::vector<double>& x, std::vector<double>& y) const {
  const std::size_t n_nodes = nodes_.size();
  if (x.size() != size())
    throw std::invalid_argument("MassScaledStiffness::apply: wrong vector size");
  // z = M^-1/2 x: the displacement and rotation of each node.
  std::vector<double> z(size());
  for (std::size_t q = 0; q < n_nodes; ++q) {
    const Node& node = nodes_[q];
    for (int c = 0; c < 3; ++c)
      z[6 * q + c] = x[6 * q + c] * node.inv_sqrt_mass;
    scale_rotation(node, Vec3::load(&x[6 * q + 3])).store(&z[6 * q + 3]);
  }
  // g = K z: forces and moments of the springs.
  std::vector<double> g(size(), 0.0);
  for (const SpringSet& s : springs_) {
    const Vec3 ua = Vec3::load(&z[6 * s.a]), ta = Vec3::load(&z[6 * s.a + 3]);
    const Vec3 ub = Vec3::load(&z[6 * s.b]), tb = Vec3::load(&z[6 * s.b + 3]);
    // Relative displacement at the contact point, and relative rotation.
    const Vec3 du = (ub + tb.cross(s.rb)) - (ua + ta.cross(s.ra));
    const double dn = du.dot(s.n);
    const Vec3 f_b = s.n * (s.kn * dn) + (du - s.n * dn) * s.ks;
    const Vec3 dth = tb - ta;
    const double dtn = dth.dot(s.n);
    const Vec3 m_b = s.n * (s.kt * dtn) + (dth - s.n * dtn) * s.kb;
    (-f_b).add_to(&g[6 * s.a]);
    (-(s.ra.cross(f_b) + m_b)).add_to(&g[6 * s.a + 3]);
    f_b.add_to(&g[6 * s.b]);
    (s.rb.cross(f_b) + m_b).add_to(&g[6 * s.b + 3]);
  }
  // y = M^-1/2 g.
  y.resize(size());
  for (std::size_t q = 0; q < n_nodes; ++q) {
    const Node& node = nodes_[q];
    for (int c = 0; c < 3; ++c)
      y[6 * q + c] = g[6 * q + c] * node.inv_sqrt_mass;
    scale_rotation(node, Vec3::load(&g[6 * q + 3])).store(&y[6 * q + 3]);
  }
}

EigenvalueEstimate
largest_eigenvalue(const MassScaledStiffness& A, unsigned max_iterations, double tolerance) {
  return fdem::largest_eigenvalue(
      A.size(), [&A](const std::vector<double>& x, std::vector<double>& y) { A.apply(x, y); },
      max_iterations, tolerance);
}

void find_damped_limit(StableTimeStep& s, const MassScaledStiffness& A, double local_damping) {
  if (!(local_damping >= 0.0) || !(local_damping < 1.0))
    throw std::invalid_argument("find_damped_limit: local damping must lie in [0, 1)");
  const EigenvalueEstimate e = largest_eigenvalue(A);
  double lambda = e.upper();
  const double gershgorin = s.lanczos ? s.gershgorin_critical : s.critical;
  if (gershgorin > 0.0) // the Gershgorin bound's eigenvalue, 4 / dt^2, bounds it from above
    lambda = std::min(lambda, 4.0 / (gershgorin * gershgorin));
  s.damped_limit = lambda > 0.0 ? 2.0 / std::sqrt((1.0 + local_damping) * lambda) : 0.0;
  s.lanczos_iterations = e.iterations;
}

void refine_with_lanczos(StableTimeStep& s, const MassScaledStiffness& A, double local_damping) {
  find_damped_limit(s, A, local_damping);
  s.gershgorin_critical = s.critical;
  if (s.damped_limit > 0.0)
    s.critical = s.damped_limit;
  s.lanczos = true;
}

} // namespace fdem::dem
