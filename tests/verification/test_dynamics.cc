// The engine's dynamics against analytic answers: the longitudinal wave speed of the paper lattice
// under uniaxial strain (sqrt(c11 / rho)), conservation of energy in an undamped vibrating bar, and
// the claimed determinism of the coloured, threaded bond loop and of the threaded contact loop (1
// and 2 threads bit-identical).
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

using namespace fdem;
using namespace fdem::dem;

namespace {

constexpr double density = 1800.0; // kg/m^3
constexpr double radius = 0.64e-3; // m: 5 layers in the 6.4 mm plate
constexpr double spacing = 2.0 * radius;

// A bar of nx x ny x nz balls of the paper lattice, bonded with EXTREN 500's calibrated springs.
// The bonds never break: these tests are about elastic dynamics.
struct Bar {
  ContactStiffness stiffness;
  PlateLattice lattice;
  std::vector<BondType> types;
};

Bar make_bar(int nx, int ny, int nz) {
  Bar bar;
  bar.stiffness =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, radius, 1.0});
  LatticeSpec spec;
  spec.kind = LatticeKind::paper;
  spec.layers = static_cast<unsigned>(nz);
  spec.laminae = 1;
  bar.lattice = build_plate_lattice({nx * spacing, ny * spacing, nz * spacing, 0.0}, spec, density);
  BondStrengths unbreakable;
  for (auto& s : unbreakable.by_class)
    s = {1e30, 1e30, 0.0};
  unbreakable.interlaminar = {1e30, 1e30, 0.0};
  bar.types = make_bond_types(bar.stiffness, unbreakable);
  return bar;
}

// The integral of the Airy function from xi to 0, from its Maclaurin series Ai = c1 f - c2 g,
//   f = sum_k 3^k (1/3)_k x^(3k) / (3k)!,   g = sum_k 3^k (2/3)_k x^(3k+1) / (3k+1)!
// (Abramowitz and Stegun 10.4.2), term by term; converges fast for |xi| of order one.
double airy_integral_to_zero(double xi) {
  const double c1 = 1.0 / (std::pow(3.0, 2.0 / 3.0) * std::tgamma(2.0 / 3.0)); // Ai(0)
  const double c2 = 1.0 / (std::pow(3.0, 1.0 / 3.0) * std::tgamma(1.0 / 3.0)); // -Ai'(0)
  double a = 1.0, b = 1.0, sum = 0.0;
  for (int k = 0; k < 30; ++k) {
    if (k > 0) {
      a /= (3.0 * k) * (3.0 * k - 1.0);
      b /= (3.0 * k) * (3.0 * k + 1.0);
    }
    sum += c1 * a * std::pow(xi, 3 * k + 1) / (3 * k + 1) -
           c2 * b * std::pow(xi, 3 * k + 2) / (3 * k + 2);
  }
  return -sum;
}

// The xi < 0 at which the Airy step front int_xi^inf Ai = 1/3 + int_xi^0 Ai reaches 1/2.
double airy_half_point() {
  double lo = -2.0, hi = 0.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (airy_integral_to_zero(mid) > 1.0 / 6.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double critical_step(const Bar& bar) {
  return compute_stable_time_step(bar.lattice.particles, bar.lattice.bonds, bar.types, 0, 0)
      .critical;
}

} // namespace

// A velocity step at one end of a long bar held in uniaxial strain (vy = vz = 0 everywhere) sends a
// longitudinal front down the bar at c = sqrt(c11 / rho): the paper lattice's uniaxial-strain
// modulus is c11 exactly, by the energy match of Eq. 6 (the balls do not rotate under a uniform
// eps_xx: at every ball, the edge rows' included, the torques of the forward and the backward xy
// diagonal on the same side cancel).
//
// The section's edge rows bias it. Between two x layers a section of ny rows (per z layer) carries
// ny xx bonds but only 2 (ny - 1) xy diagonals, not 2 ny: the rows iy = 0 and iy = ny - 1 lack the
// diagonals that would lead out of the section. A diagonal under eps_xx carries (kn_xy + ks_xy) / 2
// axially (half of its stretch is normal, half shear), so the section's long-wave modulus is
//   c_section = c11 - (kn_xy + ks_xy) / (ny delta),   delta = 2R,
// since delta c11 = kn_xx + kn_xy + ks_xy (Eq. 7, row 1). For EXTREN 500 (kn_xy + ks_xy) / (delta
// c11) = 0.185, so at ny = 16 the modulus is 1.16 % low and the speed 0.58 % low: well inside the
// 2 % tolerance (at ny = 4 it would be 2.3 %).
//
// The front itself disperses. In the rows-in-unison mode the section is a chain of x layers joined
// to their nearest layers only (xx bonds and xy diagonals both reach ix +- 1), whose leapfrog
// dispersion is omega = c k (1 - k^2 (h^2 - c^2 dt^2) / 24), h = 2R. A velocity step therefore
// spreads into the Airy front v / V = int_xi^inf Ai(s) ds, xi = (x - c t) / a with
// a^3 = c t (h^2 - c^2 dt^2) / 8: its half-amplitude point trails c t by |xi_h| a, where
// int_xi_h^0 Ai = 1/6 (xi_h = -0.41), and the trail grows as t^(1/3). Between stations n = 60 and
// n = 160 spacings from the driven end it grows by ~0.3 spacing, so the two-station speed reads
// ~0.3 % low: also well inside the 2 % tolerance. The test computes both corrections and checks the
// measured speed against the corrected prediction to 0.3 % as well.
TEST(Dynamics, LongitudinalWaveSpeedIsSqrtC11OverRho) {
  const int nx = 240, ny = 16, nz = 2;
  const Bar bar = make_bar(nx, ny, nz);
  const double c11 = test_materials::extren500().stiffness()(0, 0);
  const double c_ideal = std::sqrt(c11 / density);
  const double k_diag =
      bar.stiffness.springs.normal(BondClass::xy) + bar.stiffness.springs.shear(BondClass::xy);
  const double c_section = std::sqrt((c11 - k_diag / (ny * spacing)) / density);

  SimulationSettings settings;
  settings.time_step = 0.5 * critical_step(bar);
  settings.local_damping = 0.0;
  BondedParticleSimulation sim(bar.lattice.particles, bar.lattice.bonds, bar.types, settings);

  // The driven end layer moves along x at V; every other ball is held in y and z only.
  const double V = 0.01; // m/s: strain V / c ~ 3e-6
  const int station[2] = {60, 160};
  BoundaryGroup end{{}, prescribe_translation, {V, 0.0, 0.0}, {}};
  BoundaryGroup rest{{}, prescribe_vy | prescribe_vz, {}, {}};
  std::vector<std::uint32_t> layer[2];
  for (std::size_t q = 0; q < bar.lattice.grid_index.size(); ++q) {
    const int ix = bar.lattice.grid_index[q][0];
    (ix == 0 ? end : rest).particles.push_back(static_cast<std::uint32_t>(q));
    for (int s = 0; s < 2; ++s)
      if (ix == station[s])
        layer[s].push_back(static_cast<std::uint32_t>(q));
  }
  sim.add_boundary_group(end);
  sim.add_boundary_group(rest);

  const auto mean_vx = [&](int s) {
    double sum = 0.0;
    for (auto q : layer[s])
      sum += sim.particles().v[3 * q];
    return sum / layer[s].size();
  };
  // Arrival: the first time the layer's mean vx reaches V / 2, interpolated between steps. The
  // velocities after step n are those of the half step n - 1/2; a common offset drops out of the
  // time difference.
  double arrival[2] = {-1.0, -1.0};
  double previous[2] = {0.0, 0.0};
  const double dt = settings.time_step;
  const auto max_steps = static_cast<std::size_t>(1.5 * station[1] * spacing / c_ideal / dt);
  for (std::size_t n = 1; n <= max_steps && arrival[1] < 0.0; ++n) {
    sim.step();
    for (int s = 0; s < 2; ++s) {
      const double now = mean_vx(s);
      if (arrival[s] < 0.0 && now >= 0.5 * V)
        arrival[s] = dt * ((n - 1) + (0.5 * V - previous[s]) / (now - previous[s]));
      previous[s] = now;
    }
  }
  ASSERT_GT(arrival[0], 0.0) << "the front never reached station " << station[0];
  ASSERT_GT(arrival[1], 0.0) << "the front never reached station " << station[1];
  const double c_measured = (station[1] - station[0]) * spacing / (arrival[1] - arrival[0]);
  // The two-station speed predicted with the edge rows and the Airy trail of the front.
  const double a_per_time = c_section * (spacing * spacing - std::pow(c_section * dt, 2)) / 8.0;
  double predicted_arrival[2];
  for (int s = 0; s < 2; ++s) {
    const double t = station[s] * spacing / c_section;
    predicted_arrival[s] = t - airy_half_point() * std::cbrt(a_per_time * t) / c_section;
  }
  const double c_predicted =
      (station[1] - station[0]) * spacing / (predicted_arrival[1] - predicted_arrival[0]);
  std::printf("wave speed over stations %d-%d of a %d x %d x %d bar, %zu steps of %.4g s:\n"
              "  measured %.2f m/s\n"
              "  sqrt(c11/rho) = %.2f m/s: measured / it = %.4f\n"
              "  edge-row corrected sqrt(c_section/rho) = %.2f m/s: measured / it = %.4f\n"
              "  edge rows and front dispersion: %.2f m/s: measured / it = %.4f\n",
              station[0], station[1], nx, ny, nz, sim.steps_done(), dt, c_measured, c_ideal,
              c_measured / c_ideal, c_section, c_measured / c_section, c_predicted,
              c_measured / c_predicted);
  EXPECT_NEAR(c_measured / c_ideal, 1.0, 0.02);
  EXPECT_NEAR(c_measured / c_predicted, 1.0, 0.003);
}

namespace {

// The elastic energy of the intact bonds at the time level of the bond state: the normal springs
// from the positions x at which step() last evaluated the bonds, the shear, twist and bending
// springs from the stored (incremental) bond state, which step() updated at those positions.
double strain_energy_at(const BondedParticleSimulation& sim, const std::vector<double>& x) {
  const auto& b = sim.bonds();
  double e = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.state[k] != BondState::intact)
      continue;
    const BondType& t = sim.bond_types()[b.type[k]];
    const double stretch =
        (Vec3::load(&x[3 * b.j[k]]) - Vec3::load(&x[3 * b.i[k]])).norm() - sim.bond_length0(k);
    e += 0.5 * t.kn_area * stretch * stretch;
    e += 0.5 * Vec3::load(&b.fs[3 * k]).norm2() / t.ks_area;
    if (t.ks_polar > 0.0)
      e += 0.5 * b.mt[k] * b.mt[k] / t.ks_polar;
    if (t.kn_inertia > 0.0)
      e += 0.5 * Vec3::load(&b.mb[3 * k]).norm2() / t.kn_inertia;
  }
  return e;
}

struct VibratingBar {
  double E0 = 0.0;
  double max_deviation = 0.0;     // max |E - E0| / E0, E = kinetic_energy() + bond_strain_energy()
  double drift = 0.0;             // (mean E over the last 1000 steps - over the first 1000) / E0
  double max_account_error = 0.0; // max |bond_strain_energy() - strain_energy_at(x_n)| / E0
  std::vector<double> x;          // final positions
};

// A free bar (no boundary groups) set vibrating by v_x = v0 sin(pi x / L), with a tenth of that
// across (v_z) to excite bending and with it the balls' rotation, run undamped at the automatic
// step 0.8 x critical.
VibratingBar run_vibrating_bar(int threads, std::size_t steps) {
  const int nx = 30, ny = 4, nz = 3;
  const std::size_t window = std::min<std::size_t>(1000, steps / 2);
  Bar bar = make_bar(nx, ny, nz);
  const double v0 = 0.1; // m/s: strain ~ v0 / c ~ 3e-5
  auto& p = bar.lattice.particles;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double s = std::sin(M_PI * (bar.lattice.grid_index[q][0] + 0.5) / nx);
    p.v[3 * q] = v0 * s;
    p.v[3 * q + 2] = 0.1 * v0 * s;
  }
  SimulationSettings settings;
  settings.time_step = 0.8 * critical_step(bar);
  settings.local_damping = 0.0;
  settings.threads = threads;
  settings.track_energy = true;
  BondedParticleSimulation sim(bar.lattice.particles, bar.lattice.bonds, bar.types, settings);

  // At t = 0 the lattice is unstrained, so the force is zero and v_{-1/2} = v_{+1/2}: E0 is the
  // initial kinetic energy exactly.
  VibratingBar r;
  r.E0 = 0.0;
  for (std::size_t q = 0; q < p.size(); ++q)
    for (int d = 0; d < 3; ++d)
      r.E0 += 0.5 * p.mass[q] * p.v[3 * q + d] * p.v[3 * q + d];
  double first = 0.0, last = 0.0;
  std::vector<double> x_n;
  for (std::size_t n = 0; n < steps; ++n) {
    x_n = sim.particles().x;
    sim.step(); // bonds evaluated at x_n; v_{n+1/2}; x_{n+1}
    // Both at time level n: the kinetic energy centred on it, the strain energy of the bonds as
    // step() evaluated them at x_n.
    const double E = sim.kinetic_energy() + sim.bond_strain_energy();
    r.max_deviation = std::max(r.max_deviation, std::abs(E - r.E0) / r.E0);
    r.max_account_error =
        std::max(r.max_account_error,
                 std::abs(sim.bond_strain_energy() - strain_energy_at(sim, x_n)) / r.E0);
    if (n < window)
      first += E / window;
    if (n >= steps - window)
      last += E / window;
  }
  r.drift = (last - first) / r.E0;
  r.x = sim.particles().x;
  return r;
}

} // namespace

// Central differences conserve the energy of a linear system up to a bounded oscillation, not a
// drift: for a mode of frequency omega the centred velocity (v_{n-1/2} + v_{n+1/2}) / 2 carries
// the kinetic energy times 1 - (omega dt)^2 / 4, so E oscillates by up to (omega dt)^2 / 4 of the
// mode's energy as it swaps between kinetic and strain. The tolerance 0.1 % bounds that; the mean
// of E over the first and the last 1000 steps must agree ten times more closely.
//
// E is the engine's own account, kinetic_energy() + bond_strain_energy(), and both must be at one
// time level: the strain energy is checked against the test's own evaluation at x_n. (Taking the
// normal springs at x_{n+1} instead, one step off the kinetic energy, puts a 1.7 % oscillation
// into E for this bar.)
TEST(Dynamics, UndampedBarConservesEnergy) {
  const VibratingBar r = run_vibrating_bar(1, 10000);
  std::printf("vibrating bar 30 x 4 x 3, 10^4 steps at 0.8 x critical, E0 = %.4g J:\n"
              "  max |E - E0| / E0 = %.3e, drift of the mean %.2e; strain energy account off its "
              "time level by at most %.1e E0\n",
              r.E0, r.max_deviation, r.drift, r.max_account_error);
  EXPECT_LT(r.max_deviation, 1e-3);
  EXPECT_LT(std::abs(r.drift), 1e-4);
  EXPECT_LT(r.max_account_error, 1e-9)
      << "bond_strain_energy() is not the strain energy at the time level kinetic_energy() is "
         "centred on (the positions at which step() last evaluated the bonds)";
}

// The engine claims a deterministic sum: every particle adds its bonds colour by colour, whatever
// thread updates them. A different summation order would show in the last bits within the first
// steps and persist, so 100 steps tell. Not more: when another process holds one of the cores,
// each of the step's parallel sweeps can wait a scheduler time slice (~2 ms) for its second thread.
TEST(Dynamics, OneAndTwoThreadsGiveBitIdenticalPositions) {
  const std::size_t steps = 100;
  const VibratingBar one = run_vibrating_bar(1, steps);
  const VibratingBar two = run_vibrating_bar(2, steps);
  ASSERT_EQ(one.x.size(), two.x.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < one.x.size(); ++k)
    differing += std::memcmp(&one.x[k], &two.x[k], sizeof(double)) != 0;
  EXPECT_EQ(differing, 0u) << "final positions differ between 1 and 2 threads in " << differing
                           << " of " << one.x.size() << " coordinates after " << steps << " steps";
}

namespace {
// Cubes of 8 x 8 x 8 unbonded balls side by side along x, about 20 spacings apart, each packed
// 0.2 % closer than touching with its balls jittered by 5 % of a spacing, and shaken (cube c by
// its own velocity field) inside its held outer shell.
Particles shaken_packings(const std::vector<int>& cubes) {
  const int n = 8;
  const double m = density * 8.0 * radius * radius * radius;
  Particles p;
  for (const int c : cubes)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::size_t seed = static_cast<std::size_t>((k * n + j) * n + i) + 1000 * c;
          // jittered, and the cubes 20.37 spacings apart: the cubes' own cell grids are not
          // the whole's
          p.add(spacing * (0.998 * i + 20.37 * c + 0.05 * std::sin(3.1 * seed)),
                spacing * (0.998 * j + 0.05 * std::sin(4.3 * seed)),
                spacing * (0.998 * k + 0.05 * std::sin(5.7 * seed)), radius, m,
                0.4 * m * radius * radius, 0);
          const std::size_t q = p.size() - 1;
          p.v[3 * q] = 0.1 * std::sin(1.7 * seed);
          p.v[3 * q + 1] = 0.1 * std::cos(2.3 * seed);
          p.w[3 * q + 2] = 50.0 * std::sin(0.9 * seed);
        }
  return p;
}

/// The cubes' simulation: the contact law, each cube's shell held.
BondedParticleSimulation shaken_simulation(const std::vector<int>& cubes,
                                           std::function<void(double*, std::size_t)> partners) {
  const int n = 8;
  const double m = density * 8.0 * radius * radius * radius, kn = 1e4;
  SimulationSettings s;
  s.contact = LinearContactCoefficients{kn, 0.5 * kn, 0.5};
  s.verlet_skin = 0.2 * radius;
  s.time_step = 0.1 * std::sqrt(m / kn);
  s.local_damping = 0.0;
  s.max_over_partners = std::move(partners);
  BondedParticleSimulation sim(shaken_packings(cubes), Bonds{}, {}, s);
  BoundaryGroup shell{{}, prescribe_all, {}, {}};
  for (std::size_t c = 0; c < cubes.size(); ++c)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          if (i == 0 || j == 0 || k == 0 || i == n - 1 || j == n - 1 || k == n - 1)
            shell.particles.push_back(
                static_cast<std::uint32_t>(c * n * n * n + (k * n + j) * n + i));
  sim.add_boundary_group(shell);
  return sim;
}

/// The maximum over two partners, each calling from its own thread (a two-process
/// MPI_Allreduce's stand-in).
class TwoPartnerMax {
public:
  void operator()(double* v, std::size_t n) {
    std::unique_lock<std::mutex> lock(m_);
    const std::uint64_t round = round_;
    if (arrived_ == 0)
      acc_.assign(v, v + n);
    else
      for (std::size_t k = 0; k < n; ++k)
        acc_[k] = std::max(acc_[k], v[k]);
    if (++arrived_ == 2) {
      result_ = acc_;
      arrived_ = 0;
      ++round_;
      done_.notify_all();
    } else
      done_.wait(lock, [&] { return round_ != round; });
    std::copy(result_.begin(), result_.end(), v);
  }

private:
  std::mutex m_;
  std::condition_variable done_;
  int arrived_ = 0;
  std::uint64_t round_ = 0;
  std::vector<double> acc_, result_;
};
} // namespace

// A model in two parts that share no contact (two packings apart), each simulated on its own with
// max_over_partners joining them, is the whole model's simulation to the last bit: its contacts
// rebuilt at the same steps, on the whole model's grid, so each ball's contacts come and are
// summed in the same order (what a hybrid run's particle patches on several processes rest on).
TEST(Dynamics, APartSimulatedAloneWithItsPartnersIsTheWholeModelToTheLastBit) {
  const int steps = 300;
  BondedParticleSimulation whole = shaken_simulation({0, 1}, {});
  for (int step = 0; step < steps; ++step)
    whole.step();
  TwoPartnerMax partners;
  const auto join = [&](double* v, std::size_t n) { partners(v, n); };
  std::vector<double> x[2];
  std::uint64_t touching[2] = {0, 0};
  std::thread parts[2];
  for (int c = 0; c < 2; ++c)
    parts[c] = std::thread([&, c] {
      BondedParticleSimulation part = shaken_simulation({c}, join);
      for (int step = 0; step < steps; ++step) {
        part.step();
        touching[c] += part.touching_contact_count();
      }
      x[c] = part.particles().x;
    });
  for (auto& t : parts)
    t.join();
  std::vector<double> joined(x[0]);
  joined.insert(joined.end(), x[1].begin(), x[1].end());
  ASSERT_EQ(joined.size(), whole.particles().x.size());
  EXPECT_GT(touching[0] + touching[1], std::uint64_t(steps) * 1024) << "the packings should touch";
  std::size_t differing = 0;
  for (std::size_t k = 0; k < joined.size(); ++k)
    differing += std::memcmp(&joined[k], &whole.particles().x[k], sizeof(double)) != 0;
  EXPECT_EQ(differing, 0u) << "the parts' positions differ from the whole's in " << differing
                           << " of " << joined.size() << " coordinates after " << steps << " steps";
}

namespace {
// A cube of 8 x 8 x 8 unbonded balls, packed 0.2 % closer than touching and shaken by a velocity
// field inside its held outer shell, for 200 steps: each ball meets its neighbours through the
// contact law only, no bond holds it. Returns the final positions.
std::vector<double> run_shaken_packing(int threads) {
  const int n = 8;
  const double m = density * 8.0 * radius * radius * radius;
  Particles p;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        p.add(0.998 * spacing * i, 0.998 * spacing * j, 0.998 * spacing * k, radius, m,
              0.4 * m * radius * radius, 0);
  for (std::size_t q = 0; q < p.size(); ++q) {
    p.v[3 * q] = 0.1 * std::sin(1.7 * q);
    p.v[3 * q + 1] = 0.1 * std::cos(2.3 * q);
    p.w[3 * q + 2] = 50.0 * std::sin(0.9 * q);
  }
  const double kn = 1e4;
  SimulationSettings s;
  s.contact = LinearContactCoefficients{kn, 0.5 * kn, 0.5};
  s.verlet_skin = 0.2 * radius;
  s.time_step = 0.1 * std::sqrt(m / kn);
  s.local_damping = 0.0;
  s.threads = threads;
  BondedParticleSimulation sim(p, Bonds{}, {}, s);
  // the outer shell held: the compressed interior pushes on it and rattles inside
  BoundaryGroup shell{{}, prescribe_all, {}, {}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (i == 0 || j == 0 || k == 0 || i == n - 1 || j == n - 1 || k == n - 1)
          shell.particles.push_back(static_cast<std::uint32_t>((k * n + j) * n + i));
  sim.add_boundary_group(shell);
  std::size_t in_contact_steps = 0;
  for (int step = 0; step < 200; ++step) {
    sim.step();
    in_contact_steps += sim.touching_contact_count() > p.size();
  }
  EXPECT_EQ(in_contact_steps, 200u) << "the packing should stay in contact throughout";
  return sim.particles().x;
}
} // namespace

// The contact loop's claim: each ball sums its contacts in contact order whatever thread updates
// them, so 1 and 2 threads agree to the last bit.
TEST(Dynamics, ContactsOnOneAndTwoThreadsGiveBitIdenticalPositions) {
  const std::vector<double> one = run_shaken_packing(1), two = run_shaken_packing(2);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < one.size(); ++k)
    differing += std::memcmp(&one[k], &two[k], sizeof(double)) != 0;
  EXPECT_EQ(differing, 0u) << "final positions differ between 1 and 2 threads in " << differing
                           << " of " << one.size() << " coordinates";
}
