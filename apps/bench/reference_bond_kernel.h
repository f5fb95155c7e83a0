#pragma once
// The baseline dem_bench measures the engine against: one step of the bonded lattice written the
// plain way, as a first implementation of the paper's model would be. The bonds are an array of
// structs in the lattice's order (no colouring), updated by one serial loop that adds each bond's
// force to both balls; the law is the engine's brittle parallel bond (dem/parallel_bond.h) with
// the textbook rotation into the new contact plane (a square root per spring), both criteria with
// their square roots; then the leapfrog with local damping and the grips' prescribed velocities.
// Bench code only: no softening, no weights, no contact, no bodies.
#include "dem/bonds.h"
#include "dem/parallel_bond.h"
#include "dem/particles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace fdem::bench {

class ReferenceBondKernel {
public:
  struct Bond {
    std::uint32_t i = 0, j = 0;
    const dem::BondType* type = nullptr;
    double length0 = 0.0;
    double fs[3] = {0.0, 0.0, 0.0};
    double mt = 0.0;
    double mb[3] = {0.0, 0.0, 0.0};
    bool intact = true;
  };

  /// `prescribed[q]`: ball q's velocity is held at `velocity[q]` (3 components, w = 0).
  ReferenceBondKernel(const dem::Particles& particles,
                      const dem::Bonds& bonds,
                      const std::vector<dem::BondType>& types,
                      double dt,
                      double alpha,
                      double beta,
                      std::vector<bool> prescribed,
                      std::vector<double> velocity)
      : p_(particles)
      , types_(types)
      , dt_(dt)
      , alpha_(alpha)
      , beta_(beta)
      , prescribed_(std::move(prescribed))
      , velocity_(std::move(velocity)) {
    for (std::size_t k = 0; k < bonds.size(); ++k) {
      Bond b;
      b.i = bonds.i[k];
      b.j = bonds.j[k];
      b.type = &types_[bonds.type[k]];
      b.length0 = bonds.length0[k];
      bonds_.push_back(b);
    }
  }

  void step() {
    std::fill(p_.f.begin(), p_.f.end(), 0.0);
    std::fill(p_.t.begin(), p_.t.end(), 0.0);
    for (Bond& b : bonds_)
      if (b.intact)
        update(b);
    const std::size_t N = p_.size();
    for (std::size_t q = 0; q < N; ++q) {
      for (int d = 0; d < 3; ++d) {
        const std::size_t k = 3 * q + d;
        if (prescribed_[q]) {
          p_.v[k] = velocity_[k];
          p_.w[k] = 0.0;
        } else {
          p_.v[k] += dt_ * damped(p_.f[k], p_.v[k]) / p_.mass[q];
          p_.w[k] += dt_ * damped(p_.t[k], p_.w[k]) / p_.inertia[q];
        }
        p_.x[k] += dt_ * p_.v[k];
      }
    }
  }

  const dem::Particles& particles() const { return p_; }
  std::size_t bond_count() const { return bonds_.size(); }

private:
  double damped(double F, double v) const {
    const double sign = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
    return F - alpha_ * std::abs(F) * sign;
  }

  static double dot(const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }
  static void cross(const double* a, const double* b, double* c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  }
  /// Projects s onto the plane normal to n and restores its length.
  static void rotate_into_plane(double* s, const double* n) {
    const double before = std::sqrt(dot(s, s));
    const double sn = dot(s, n);
    for (int d = 0; d < 3; ++d)
      s[d] -= sn * n[d];
    const double after = std::sqrt(dot(s, s));
    if (after > 0.0)
      for (int d = 0; d < 3; ++d)
        s[d] *= before / after;
  }

  void update(Bond& b) {
    const dem::BondType& t = *b.type;
    const double* xi = &p_.x[3 * b.i];
    const double* xj = &p_.x[3 * b.j];
    const double *vi = &p_.v[3 * b.i], *vj = &p_.v[3 * b.j];
    const double *wi = &p_.w[3 * b.i], *wj = &p_.w[3 * b.j];
    double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    const double L = std::sqrt(dot(d, d));
    const double n[3] = {d[0] / L, d[1] / L, d[2] / L};
    const double a = 0.5 * (L + p_.radius[b.i] - p_.radius[b.j]);
    const double ri[3] = {a * n[0], a * n[1], a * n[2]};
    const double rj[3] = {(a - L) * n[0], (a - L) * n[1], (a - L) * n[2]};
    double wri[3], wrj[3];
    cross(wi, ri, wri);
    cross(wj, rj, wrj);
    double vc[3];
    for (int k = 0; k < 3; ++k)
      vc[k] = (vj[k] + wrj[k]) - (vi[k] + wri[k]);
    const double vcn = dot(vc, n);

    rotate_into_plane(b.fs, n);
    rotate_into_plane(b.mb, n);
    double dtheta[3];
    for (int k = 0; k < 3; ++k)
      dtheta[k] = (wj[k] - wi[k]) * dt_;
    const double dtheta_n = dot(dtheta, n);
    for (int k = 0; k < 3; ++k) {
      b.fs[k] += t.ks_area * (vc[k] - vcn * n[k]) * dt_;
      b.mb[k] += t.kn_inertia * (dtheta[k] - dtheta_n * n[k]);
    }
    b.mt += t.ks_polar * dtheta_n;

    const double fn = t.kn_area * (L - b.length0);
    const double sigma =
        fn / t.area + beta_ * std::sqrt(dot(b.mb, b.mb)) * t.bond_radius / t.inertia;
    const double tau =
        std::sqrt(dot(b.fs, b.fs)) / t.area + beta_ * std::abs(b.mt) * t.bond_radius / t.polar;
    const double shear_strength =
        t.cohesion - std::min(fn / t.area, t.tensile_strength) * t.tan_friction;
    if (sigma >= t.tensile_strength || tau >= shear_strength) {
      b.intact = false;
      return;
    }
    double F[3], Mi[3], Mj[3], rixF[3], rjxF[3];
    for (int k = 0; k < 3; ++k)
      F[k] = fn * n[k] + b.fs[k];
    cross(ri, F, rixF);
    cross(rj, F, rjxF);
    for (int k = 0; k < 3; ++k) {
      const double m = b.mt * n[k] + b.mb[k];
      Mi[k] = rixF[k] + m;
      Mj[k] = -rjxF[k] - m;
      p_.f[3 * b.i + k] += F[k];
      p_.f[3 * b.j + k] -= F[k];
      p_.t[3 * b.i + k] += Mi[k];
      p_.t[3 * b.j + k] += Mj[k];
    }
  }

  dem::Particles p_;
  std::vector<dem::BondType> types_;
  std::vector<Bond> bonds_;
  double dt_, alpha_, beta_;
  std::vector<bool> prescribed_;
  std::vector<double> velocity_;
};

} // namespace fdem::bench
