#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fdem::dem {

/// Particle data as a structure of arrays: every per-particle quantity is one flat array, xyz
/// interleaved for vectors (particle p's x velocity is v[3p]). SI units.
struct Particles {
  std::vector<double> x;  ///< current position (3N)
  std::vector<double> x0; ///< reference position (3N), for displacements
  std::vector<double> v;  ///< translational velocity (3N), at the half step
  std::vector<double> w;  ///< angular velocity (3N), at the half step
  std::vector<double> f;  ///< force (3N) of the current step
  std::vector<double> t;  ///< torque (3N) of the current step
  std::vector<double> radius;
  std::vector<double> mass;         ///< inertial mass (density-scaled when scaling is on)
  std::vector<double> inertia;      ///< moment of inertia (a sphere's 2/5 m R^2, scaled with mass)
  std::vector<std::uint8_t> lamina; ///< index of the lamina (layer group) the ball belongs to

  std::size_t size() const { return radius.size(); }
  /// The balls `kept` (indices, in the order given): ball k becomes old ball kept[k]. Every
  /// per-ball array is taken here, beside the list of arrays, so a new array cannot be forgotten.
  Particles select(const std::vector<std::uint32_t>& kept) const {
    Particles out;
    take(x, out.x, kept, 3);
    take(x0, out.x0, kept, 3);
    take(v, out.v, kept, 3);
    take(w, out.w, kept, 3);
    take(f, out.f, kept, 3);
    take(t, out.t, kept, 3);
    take(radius, out.radius, kept, 1);
    take(mass, out.mass, kept, 1);
    take(inertia, out.inertia, kept, 1);
    take(lamina, out.lamina, kept, 1);
    return out;
  }

  /// Appends a ball at rest; f, t, v, w start at zero.
  void add(double px, double py, double pz, double r, double m, double I, std::uint8_t lam) {
    for (double c : {px, py, pz}) {
      x.push_back(c);
      x0.push_back(c);
      v.push_back(0.0);
      w.push_back(0.0);
      f.push_back(0.0);
      t.push_back(0.0);
    }
    radius.push_back(r);
    mass.push_back(m);
    inertia.push_back(I);
    lamina.push_back(lam);
  }

private:
  template <class T>
  static void take(const std::vector<T>& from,
                   std::vector<T>& to,
                   const std::vector<std::uint32_t>& kept,
                   std::size_t per) {
    to.resize(per * kept.size());
    for (std::size_t k = 0; k < kept.size(); ++k)
      for (std::size_t c = 0; c < per; ++c)
        to[per * k + c] = from[per * kept[k] + c];
  }
};

} // namespace fdem::dem
