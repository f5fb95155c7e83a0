#include "dem/virtual_material_test.h"

#include "dem/bonded_particle_simulation.h"
#include "dem/plate_lattice.h"
#include "dem/stable_time_step.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace fdem::dem {

namespace {

struct Block {
  PlateLattice lattice;
  std::vector<BondType> types;
  double dt = 0.0;
  double wave_time = 0.0; // time for a wave to cross the block
};

// A block of balls_per_side^3 balls, `elongation` times longer along `long_axis` (-1: a cube).
Block make_block(const ContactStiffness& k,
                 const VirtualTestSettings& s,
                 int long_axis = -1,
                 int elongation = 1) {
  Block b;
  const double R = k.input.radius;
  std::array<int, 3> n{s.balls_per_side, s.balls_per_side, s.balls_per_side};
  if (long_axis >= 0)
    n[long_axis] *= elongation;
  LatticeSpec spec;
  spec.kind = k.input.kind;
  spec.layers = static_cast<unsigned>(n[2]);
  spec.radius_multiplier = k.input.radius_multiplier;
  spec.laminae = 1;
  b.lattice =
      build_plate_lattice({n[0] * 2.0 * R, n[1] * 2.0 * R, n[2] * 2.0 * R, 0.0}, spec, s.density);
  BondStrengths never; // the virtual tests are elastic
  for (auto& c : never.by_class)
    c = {1e30, 1e30, 0.0};
  never.interlaminar = {1e30, 1e30, 0.0};
  b.types = make_bond_types(k, never);
  b.dt =
      0.8 * compute_stable_time_step(b.lattice.particles, b.lattice.bonds, b.types, 0, 0).critical;
  const double cmax = std::sqrt(k.target_stiffness.diagonal().maxCoeff() / s.density);
  b.wave_time = *std::max_element(n.begin(), n.end()) * 2.0 * R / cmax;
  return b;
}

SimulationSettings settings_for(const Block& b, const VirtualTestSettings& s) {
  SimulationSettings ss;
  ss.time_step = b.dt;
  ss.local_damping = 0.7;
  ss.beta = s.beta;
  ss.threads = s.threads;
  return ss;
}

// Smooth ramp of a displacement from 0 to 1 over T: returns the rate d(fraction)/dt at time t.
double ramp_rate(double t, double T) {
  return t < T ? 0.5 * M_PI / T * std::sin(M_PI * t / T) : 0.0;
}

// Runs the ramp, then relaxes until `measure()` (the modulus being measured) has settled.
template <class SetVelocities, class Measure>
double load_and_relax(BondedParticleSimulation& sim,
                      double T,
                      SetVelocities set_velocities,
                      Measure measure) {
  const double dt = sim.settings().time_step;
  const auto ramp_steps = static_cast<std::size_t>(std::ceil(T / dt));
  for (std::size_t s = 0; s < ramp_steps; ++s) {
    set_velocities(ramp_rate((s + 0.5) * dt, T));
    sim.step();
  }
  set_velocities(0.0);
  double previous = measure();
  int settled = 0;
  for (std::size_t s = 1; s <= 50 * ramp_steps; ++s) {
    sim.step();
    if (s % 100 == 0) {
      const double now = measure();
      settled = std::abs(now - previous) < 1e-7 * std::abs(now) ? settled + 1 : 0;
      previous = now;
      if (settled == 3)
        break;
    }
  }
  return previous;
}

// Love-Weber stress averaged over the balls flagged in `inner`: each ball's share of each of its
// bonds, sigma = 1/(2 V) sum_b F_b (on the ball) (x) d_b (to the other ball), V = (2R)^3.
Eigen::Matrix3d
love_weber_stress(const BondedParticleSimulation& sim, const std::vector<bool>& inner, double h) {
  const auto& p = sim.particles();
  const auto& bonds = sim.bonds();
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  const auto n_inner = static_cast<double>(std::count(inner.begin(), inner.end(), true));
  for (std::size_t kb = 0; kb < bonds.size(); ++kb) {
    const int weight = int(inner[bonds.i[kb]]) + int(inner[bonds.j[kb]]);
    if (weight == 0)
      continue;
    const Vec3 F = sim.bond_force_on_i(kb);
    const Vec3 d = Vec3::load(&p.x[3 * bonds.j[kb]]) - Vec3::load(&p.x[3 * bonds.i[kb]]);
    sigma += weight * Eigen::Vector3d(F.x, F.y, F.z) * Eigen::Vector3d(d.x, d.y, d.z).transpose();
  }
  return sigma / (2.0 * h * h * h * n_inner);
}

double displacement(const Particles& p, std::size_t q, int axis) {
  return p.x[3 * q + axis] - p.x0[3 * q + axis];
}

struct Uniaxial {
  double E = 0.0;
  std::array<double, 3> nu{}; // -eps_b / eps_a
};

// The block is 3 n long along a, loaded by its end layers; stress and strain are read in the
// middle third (a gauge, like the paper's video gauge), away from the edge columns next to the
// grips, which are the lattice's weakest spot and do not deform uniformly. The stress is the
// Love-Weber average over the gauge's balls off the free faces: a material constant. (The
// reaction over the n x n section is lower, by about (n_diagonal share) / n, because the edge balls
// of a finite section lack their outer diagonals; that is the plate's structural stiffness, not
// the lattice's modulus.)
Uniaxial uniaxial(const ContactStiffness& k, const VirtualTestSettings& s, int a) {
  constexpr int elongation = 3;
  Block b = make_block(k, s, a, elongation);
  const int n = s.balls_per_side, n_long = elongation * n;
  const double h = 2.0 * k.input.radius;
  const auto& grid = b.lattice.grid_index;
  const std::size_t N = grid.size();
  std::vector<std::uint32_t> lo, hi;
  const int g0 = n, g1 = 2 * n - 1; // gauge layers
  std::vector<bool> gauge_inner(N, false);
  for (std::size_t q = 0; q < N; ++q) {
    if (grid[q][a] == 0)
      lo.push_back(static_cast<std::uint32_t>(q));
    if (grid[q][a] == n_long - 1)
      hi.push_back(static_cast<std::uint32_t>(q));
    bool inside = grid[q][a] >= g0 && grid[q][a] <= g1;
    for (int c = 0; c < 3; ++c)
      if (c != a)
        inside &= grid[q][c] >= 1 && grid[q][c] <= n - 2;
    gauge_inner[q] = inside;
  }
  const auto dof = static_cast<std::uint8_t>(1u << a);
  BondedParticleSimulation sim(b.lattice.particles, b.lattice.bonds, b.types, settings_for(b, s));
  const auto g_hi = sim.add_boundary_group({hi, dof, {}, {}});
  sim.add_boundary_group({lo, dof, {}, {}});
  const double total = s.strain * (n_long - 1) * h;
  const auto& p = sim.particles();
  // mean displacement along `axis` of the gauge balls with grid index `index` on `axis`
  const auto mean = [&](int axis, int index) {
    double sum = 0.0;
    int count = 0;
    for (std::size_t q = 0; q < N; ++q)
      if (grid[q][axis] == index && grid[q][a] >= g0 && grid[q][a] <= g1) {
        sum += displacement(p, q, axis);
        ++count;
      }
    return sum / count;
  };
  const auto eps_a = [&] { return (mean(a, g1) - mean(a, g0)) / ((g1 - g0) * h); };
  Uniaxial u;
  u.E = load_and_relax(
      sim, 30.0 * b.wave_time,
      [&](double rate) {
        Vec3 v;
        (a == 0 ? v.x : a == 1 ? v.y : v.z) = total * rate;
        sim.boundary_group(g_hi).velocity = v;
      },
      [&] { return love_weber_stress(sim, gauge_inner, h)(a, a) / eps_a(); });
  for (int c = 0; c < 3; ++c)
    u.nu[c] = c == a ? 1.0 : -(mean(c, n - 1) - mean(c, 0)) / ((n - 1) * h) / eps_a();
  return u;
}

double shear_modulus(const ContactStiffness& k, const VirtualTestSettings& s, int a, int c) {
  Block b = make_block(k, s);
  const int n = s.balls_per_side;
  const double h = 2.0 * k.input.radius;
  const auto& grid = b.lattice.grid_index;
  const std::size_t N = grid.size();
  const double centre = 0.5 * (n - 1);
  BondedParticleSimulation sim(b.lattice.particles, b.lattice.bonds, b.types, settings_for(b, s));
  // One group per boundary ball: each follows u_a = gamma/2 x_c, u_c = gamma/2 x_a.
  std::vector<std::pair<std::size_t, std::uint32_t>> boundary;
  std::vector<bool> inner(N, false);
  for (std::size_t q = 0; q < N; ++q) {
    bool on_boundary = false, deep = true;
    for (int d = 0; d < 3; ++d) {
      on_boundary |= grid[q][d] == 0 || grid[q][d] == n - 1;
      deep &= grid[q][d] >= 2 && grid[q][d] <= n - 3;
    }
    inner[q] = deep;
    if (on_boundary)
      boundary.emplace_back(
          sim.add_boundary_group({{static_cast<std::uint32_t>(q)}, prescribe_translation, {}, {}}),
          static_cast<std::uint32_t>(q));
  }
  const auto& p = sim.particles();
  std::size_t n_inner = 0;
  for (std::size_t q = 0; q < N; ++q)
    n_inner += inner[q];
  // Shear strain: least-squares displacement gradient of the inner balls.
  const auto gamma = [&] {
    Eigen::Vector3d xbar = Eigen::Vector3d::Zero(), ubar = Eigen::Vector3d::Zero();
    for (std::size_t q = 0; q < N; ++q)
      if (inner[q])
        for (int d = 0; d < 3; ++d) {
          xbar[d] += p.x0[3 * q + d];
          ubar[d] += displacement(p, q, d);
        }
    xbar /= double(n_inner);
    ubar /= double(n_inner);
    Eigen::Matrix3d UX = Eigen::Matrix3d::Zero(), XX = Eigen::Matrix3d::Zero();
    for (std::size_t q = 0; q < N; ++q) {
      if (!inner[q])
        continue;
      Eigen::Vector3d xq, uq;
      for (int d = 0; d < 3; ++d) {
        xq[d] = p.x0[3 * q + d] - xbar[d];
        uq[d] = displacement(p, q, d) - ubar[d];
      }
      UX += uq * xq.transpose();
      XX += xq * xq.transpose();
    }
    const Eigen::Matrix3d grad = UX * XX.inverse();
    return grad(a, c) + grad(c, a);
  };
  return load_and_relax(
      sim, 30.0 * b.wave_time,
      [&](double rate) {
        for (const auto& [g, q] : boundary) {
          double v[3] = {0, 0, 0};
          v[a] = 0.5 * s.strain * (grid[q][c] - centre) * h * rate;
          v[c] = 0.5 * s.strain * (grid[q][a] - centre) * h * rate;
          sim.boundary_group(g).velocity = {v[0], v[1], v[2]};
        }
      },
      [&] {
        const Eigen::Matrix3d sigma = love_weber_stress(sim, inner, h);
        return 0.5 * (sigma(a, c) + sigma(c, a)) / gamma();
      });
}

} // namespace

MeasuredElasticConstants measure_elastic_constants(const ContactStiffness& k,
                                                   const VirtualTestSettings& s) {
  MeasuredElasticConstants m;
  const Uniaxial ux = uniaxial(k, s, 0), uy = uniaxial(k, s, 1), uz = uniaxial(k, s, 2);
  m.E1 = ux.E;
  m.E2 = uy.E;
  m.E3 = uz.E;
  m.nu12 = ux.nu[1];
  m.nu13 = ux.nu[2];
  m.nu23 = uy.nu[2];
  m.nu21 = uy.nu[0];
  m.nu31 = uz.nu[0];
  m.nu32 = uz.nu[1];
  m.G12 = shear_modulus(k, s, 0, 1);
  m.G13 = shear_modulus(k, s, 0, 2);
  m.G23 = shear_modulus(k, s, 1, 2);
  return m;
}

} // namespace fdem::dem
