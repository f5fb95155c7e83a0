// Stability on stiff and extreme cases: under the automatic time step (0.8 x the Gershgorin bound
// of dem/stable_time_step.h) every case runs 10^4 undamped steps with bounded energy that does not
// grow, and no non-finite value. The bound is rigorous for the linear system; an unstable step
// would grow the energy exponentially within a few hundred steps.
#include "dem/bonded_particle_simulation.h"
#include "dem/plate_lattice.h"
#include "dem/plate_tension_test.h"
#include "dem/spectral_time_step.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using namespace fdem;
using namespace fdem::dem;

namespace {

struct Case {
  OrthotropicElasticConstants material = test_materials::extren500();
  unsigned layers = 3;
  double shear_scale = 1.0;     // multiplies every bond's shear and twist stiffness
  double light_ball_mass = 1.0; // every other ball's mass (and inertia) times this
  bool density_scaling = false;
};

struct Outcome {
  double max_energy_change = 0.0; // max |E - E0| / E0
  double early = 0.0, late = 0.0; // the same over the first and the last 1000 steps
  double dt = 0.0;
  std::size_t scaled = 0;
};

struct Assembly {
  PlateLattice lattice;
  std::vector<BondType> types;
  StableTimeStep stable; ///< the Gershgorin bound, after density scaling where the case asks
  std::size_t scaled = 0;
};

// A 16 x 6 x (layers) block of the case, unbreakable.
Assembly build(const Case& c) {
  const double R = 0.5e-3;
  const double t = 2.0 * R * c.layers;
  LatticeSpec spec;
  spec.layers = c.layers;
  spec.laminae = 1;
  auto lattice = build_plate_lattice({16 * 2 * R, 6 * 2 * R, t, 0.0}, spec, 1800.0);
  const auto k = calibrate_contact_stiffness(c.material, {LatticeKind::paper, R, 1.0});
  BondStrengths never;
  for (auto& s : never.by_class)
    s = {1e30, 1e30, 0.0};
  never.interlaminar = {1e30, 1e30, 0.0};
  auto types = make_bond_types(k, never);
  for (auto& bt : types) {
    bt.ks_area *= c.shear_scale;
    bt.ks_polar *= c.shear_scale;
  }
  auto& p = lattice.particles;
  for (std::size_t q = 0; q < p.size(); q += 2) {
    p.mass[q] *= c.light_ball_mass;
    p.inertia[q] *= c.light_ball_mass;
  }
  auto stable = compute_stable_time_step(p, lattice.bonds, types, 0.0, 0.0);
  std::size_t scaled = 0;
  if (c.density_scaling) {
    // target: the step the unscaled (heavy) balls allow
    const double target = 0.8 * stable.critical * std::sqrt(1.0 / c.light_ball_mass);
    scaled = apply_density_scaling(p, lattice.bonds, types, 0.0, 0.0, target, 0.8);
    stable = compute_stable_time_step(p, lattice.bonds, types, 0.0, 0.0);
  }
  return {std::move(lattice), std::move(types), std::move(stable), scaled};
}

Outcome run(const Case& c, std::size_t steps = 10000) {
  const double R = 0.5e-3;
  Assembly a = build(c);
  auto& lattice = a.lattice;
  auto& types = a.types;
  auto& p = lattice.particles;
  const StableTimeStep& stable = a.stable;
  Outcome o;
  o.scaled = a.scaled;
  SimulationSettings s;
  s.time_step = o.dt = 0.8 * stable.critical;
  s.local_damping = 0.0;
  s.track_energy = true;
  // Random initial velocities and spins (momentum left in: the block is free).
  std::mt19937 gen(7);
  std::normal_distribution<double> n01;
  for (std::size_t q = 0; q < p.size(); ++q)
    for (int d = 0; d < 3; ++d) {
      p.v[3 * q + d] = 1e-3 * n01(gen);
      p.w[3 * q + d] = 1e-3 / R * n01(gen);
    }
  double E0 = 0.0;
  for (std::size_t q = 0; q < p.size(); ++q)
    for (int d = 0; d < 3; ++d)
      E0 += 0.5 * (p.mass[q] * p.v[3 * q + d] * p.v[3 * q + d] +
                   p.inertia[q] * p.w[3 * q + d] * p.w[3 * q + d]);
  BondedParticleSimulation sim(p, lattice.bonds, types, s);
  for (std::size_t n = 0; n < steps; ++n) {
    sim.step(); // throws on a non-finite value
    const double E = sim.kinetic_energy() + sim.bond_strain_energy();
    const double change = std::abs(E - E0) / E0;
    o.max_energy_change = std::max(o.max_energy_change, change);
    if (n < 1000)
      o.early = std::max(o.early, change);
    if (n + 1000 >= steps)
      o.late = std::max(o.late, change);
  }
  return o;
}

void expect_stable(const Case& c, const char* what) {
  Outcome o;
  ASSERT_NO_THROW(o = run(c)) << what;
  std::printf("%-36s dt %.3e s, max |E - E0| / E0 = %.2e (first 1000 steps %.2e, last %.2e)%s\n",
              what, o.dt, o.max_energy_change, o.early, o.late,
              o.scaled ? (", " + std::to_string(o.scaled) + " balls scaled").c_str() : "");
  // Bounded, not growing. Random initial velocities excite every mode, and the leapfrog's energy
  // (with centred velocities) oscillates by up to (omega dt)^2 / 4 in a mode of frequency omega:
  // up to 64 % at omega dt = 1.6 (0.8 x the limit 2), less since the Gershgorin bound
  // overestimates omega_max. An unstable step instead grows without bound within a few hundred
  // steps (see AStepAboveTheBoundIsUnstable).
  EXPECT_LT(o.max_energy_change, 0.64) << what;
  EXPECT_LT(o.late, 1.5 * o.early + 1e-3) << what << ": the energy error grows";
}

} // namespace

TEST(StabilityMatrix, StiffAnisotropy) {
  Case c;
  c.material.E1 = 50e9; // E1 / E2 = 50
  c.material.E2 = c.material.E3 = 1e9;
  c.material.G12 = c.material.G13 = c.material.G23 = 0.5e9;
  c.material.nu12 = 0.3;
  expect_stable(c, "E1/E2 = 50");
}

TEST(StabilityMatrix, ShearSpringsTenThousandTimesSofter) {
  Case c;
  c.shear_scale = 1e-4;
  expect_stable(c, "shear springs 1e4 x softer");
}

TEST(StabilityMatrix, TwoAndTenLayers) {
  Case c;
  c.layers = 2;
  expect_stable(c, "2 layers");
  c.layers = 10;
  expect_stable(c, "10 layers");
}

TEST(StabilityMatrix, BallsOfVeryDifferentMass) {
  Case c;
  c.light_ball_mass = 1e-3;
  expect_stable(c, "every other ball 1000 x lighter");
  const double dt_unscaled = run(c, 1).dt;
  c.density_scaling = true;
  expect_stable(c, "the same with density scaling");
  // scaling buys back the step the heavy balls allow (sqrt(1000) ~ 31 x larger)
  EXPECT_GT(run(c, 1).dt, 10.0 * dt_unscaled);
}

TEST(StabilityMatrix, AStepAboveTheBoundIsUnstable) {
  // The converse, so that the bound is not vacuous: at 2.5 x the bound (beyond 2 / omega_max for
  // any bound within a factor 2.5 of the truth) the energy explodes or a value goes non-finite.
  Case c;
  const double R = 0.5e-3;
  LatticeSpec spec;
  spec.layers = 3;
  spec.laminae = 1;
  auto lattice = build_plate_lattice({16 * 2 * R, 6 * 2 * R, 6 * R, 0.0}, spec, 1800.0);
  const auto k = calibrate_contact_stiffness(c.material, {LatticeKind::paper, R, 1.0});
  BondStrengths never;
  for (auto& s : never.by_class)
    s = {1e30, 1e30, 0.0};
  never.interlaminar = {1e30, 1e30, 0.0};
  const auto types = make_bond_types(k, never);
  const auto stable = compute_stable_time_step(lattice.particles, lattice.bonds, types, 0, 0);
  SimulationSettings s;
  s.time_step = 2.5 * stable.critical;
  s.local_damping = 0.0;
  lattice.particles.v[0] = 1e-3;
  BondedParticleSimulation sim(lattice.particles, lattice.bonds, types, s);
  bool blew_up = false;
  try {
    for (int n = 0; n < 5000 && !blew_up; ++n) {
      sim.step();
      blew_up = sim.kinetic_energy() > 1e6 * 0.5 * lattice.particles.mass[0] * 1e-6;
    }
  } catch (const std::runtime_error&) {
    blew_up = true;
  }
  EXPECT_TRUE(blew_up);
}

TEST(StabilityMatrix, LoadingAHundredTimesFasterStaysFinite) {
  // The paper's strengths, a small plate pulled apart at 50 m/s (100 x the scenes' 0.5 m/s) until
  // it fails: bonds break, fragments fly and touch; nothing may go non-finite, and no ball may move
  // faster than a few times the grip (the energy comes from the grip only).
  const auto material = test_materials::extren500();
  const double R = 0.64e-3;
  LatticeSpec spec;
  spec.layers = 3;
  spec.laminae = 3;
  const PlateGeometry g{0.04, 0.01, 6 * R, 0.0};
  auto lattice = build_plate_lattice(g, spec, 1800.0);
  const auto k = calibrate_contact_stiffness(material, {LatticeKind::paper, R, 1.0});
  BondStrengths s;
  s.by_class[0] = {330e6, 1e10, 0.0};
  s.by_class[1] = {55e6, 1e10, 0.0};
  s.by_class[3] = {50e6, 1e10, 0.0};
  s.by_class[2] = s.by_class[4] = s.by_class[5] = {1e10, 1e10, 0.0};
  s.interlaminar = {60e6, 100e6, 0.0};
  const auto types = make_bond_types(k, s);
  const double kn_c = types[bond_type_index(BondClass::yy, false)].kn_area;
  SimulationSettings ss;
  ss.time_step =
      0.8 *
      compute_stable_time_step(lattice.particles, lattice.bonds, types, kn_c, 0.5 * kn_c).critical;
  ss.contact = LinearContactCoefficients{kn_c, 0.5 * kn_c, 0.5};
  ss.verlet_skin = 0.2 * R;
  BondedParticleSimulation sim(lattice.particles, lattice.bonds, types, ss);
  TensionTestSettings ts;
  ts.grip_length = 0.0;
  ts.grip_velocity = 50.0;
  ts.gauge_length = 0.01;
  ts.max_steps = 10000;
  ts.stop_load_fraction = -1e30; // keep pulling after failure, for the full 10^4 steps
  ts.max_grip_displacement = 1.0;
  ts.hold_after_break = 0.0; // no quasi-static control: the full rate throughout
  PlateTensionTest test(sim, lattice, g, ts);
  TensionTestResult r;
  ASSERT_NO_THROW(r = test.run());
  EXPECT_GT(r.broken.size(), 0u);
  EXPECT_EQ(r.steps, 10000u);
  double vmax = 0.0;
  for (double v : sim.particles().v)
    vmax = std::max(vmax, std::abs(v));
  std::printf("50 m/s: %zu bonds broken, peak %.3g kN, fastest ball %.3g m/s\n", r.broken.size(),
              r.peak_load / 1e3, vmax);
  EXPECT_LT(vmax, 5.0 * ts.grip_velocity);
}

TEST(StabilityMatrix, TheAutomaticStepStaysBelowTheLimitUnderLocalDamping) {
  // The Gershgorin bound leaves out the factor 1 + alpha that local damping needs
  // (spectral_time_step.h): at the default safety 0.8 its step is stable under PFC's alpha = 0.7
  // only where it overestimates lambda_max by at least 0.8^2 x 1.7 = 1.088. In these cases it
  // does by 1.17-1.76, except at E1/E2 = 50 (1.087): there the automatic step
  // (automatic_time_step) falls back to the safety times the damped limit, and everywhere it
  // stays below that limit.
  struct Variant {
    const char* what;
    Case c;
  };
  std::vector<Variant> variants(7);
  variants[0].what = "EXTREN 500, 3 layers";
  variants[1].what = "E1/E2 = 50";
  auto& m = variants[1].c.material;
  m.E1 = 50e9;
  m.E2 = m.E3 = 1e9;
  m.G12 = m.G13 = m.G23 = 0.5e9;
  m.nu12 = 0.3;
  variants[2].what = "shear springs 1e4 x softer";
  variants[2].c.shear_scale = 1e-4;
  variants[3].what = "2 layers";
  variants[3].c.layers = 2;
  variants[4].what = "10 layers";
  variants[4].c.layers = 10;
  variants[5].what = "every other ball 1000 x lighter";
  variants[5].c.light_ball_mass = 1e-3;
  variants[6].what = "the same, density-scaled";
  variants[6].c.light_ball_mass = 1e-3;
  variants[6].c.density_scaling = true;
  const double alpha = 0.7, safety = 0.8;
  for (const Variant& v : variants) {
    Assembly a = build(v.c);
    const auto& p = a.lattice.particles;
    StableTimeStep s = a.stable;
    const double gershgorin_lambda = 4.0 / (s.critical * s.critical);
    MassScaledStiffness A(p);
    A.add_bonds(p, a.lattice.bonds, a.types, 0.0, 0.0);
    const double lambda = largest_eigenvalue(A).upper();
    find_damped_limit(s, A, alpha);
    EXPECT_NEAR(s.damped_limit, 2.0 / std::sqrt((1.0 + alpha) * lambda), 1e-12 * s.damped_limit);
    bool reduced = true;
    const double dt = automatic_time_step(s, safety, &reduced);
    const bool enough = gershgorin_lambda / lambda >= (1.0 + alpha) * safety * safety;
    std::printf("%-34s Gershgorin / lambda_max = %.3f (%s)\n", v.what, gershgorin_lambda / lambda,
                enough ? "the bound's step" : "reduced to 0.8 x the damped limit");
    EXPECT_EQ(reduced, !enough) << v.what;
    EXPECT_EQ(dt, safety * (enough ? s.critical : s.damped_limit)) << v.what;
    EXPECT_LT(dt, s.damped_limit) << v.what;
    if (&v == &variants[1]) {
      EXPECT_TRUE(reduced) << "E1/E2 = 50 is the case the bound does not cover";
    }
  }
}
