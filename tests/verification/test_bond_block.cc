// The bond loop's vector path (ParallelBondBlock: a block of bonds in vector lanes) against the
// scalar parallel bond it is written from, which stays the reference: lane by lane the same update,
// and in the engine the same breaks and the same motion (SimulationSettings::vector_bonds).
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/parallel_bond_block.h"
#include "dem/plate_lattice.h"
#include "dem/stable_time_step.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

using namespace fdem;
using namespace fdem::dem;
using simd::DoubleN;
using simd::Vec3xN;

namespace {

constexpr int L = simd::lanes;

// A block of bonds whose pairs move and turn at random: ball centres about 2 R apart with a random
// stretch, random velocities and spins, random shear springs and bending moments (some zero,
// some nearly along the new normal: the rotation into the contact plane's series, its square
// root and its degenerate branch all occur).
struct RandomBlock {
  PairState pair[L];
  double length0[L];
  Vec3 fs[L], mb[L];
  double mt[L];
};

RandomBlock random_block(std::mt19937_64& rng, int case_index) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double R = 0.5e-3;
  RandomBlock b;
  for (int l = 0; l < L; ++l) {
    PairState& p = b.pair[l];
    p.xi = {u(rng) * 1e-3, u(rng) * 1e-3, u(rng) * 1e-3};
    const Vec3 dir{u(rng), u(rng), u(rng)};
    const Vec3 n = dir * (1.0 / dir.norm());
    b.length0[l] = 2.0 * R;
    p.xj = p.xi + n * (2.0 * R * (1.0 + 1e-3 * u(rng)));
    p.Ri = R * (1.0 + 0.1 * u(rng));
    p.Rj = R;
    p.vi = {u(rng), u(rng), u(rng)};
    p.vj = {u(rng), u(rng), u(rng)};
    p.wi = {1e3 * u(rng), 1e3 * u(rng), 1e3 * u(rng)};
    p.wj = {1e3 * u(rng), 1e3 * u(rng), 1e3 * u(rng)};
    const int kind = (case_index + l) % 4;
    const Vec3 t = Vec3{u(rng), u(rng), u(rng)};
    const Vec3 in_plane = t - n * t.dot(n);
    b.fs[l] = kind == 0   ? Vec3{}                                // no shear yet
              : kind == 1 ? in_plane * 10.0 + n * (1e-3 * u(rng)) // small turn: the series
              : kind == 2 ? in_plane * 10.0 + n * (5.0 * u(rng))  // large turn: the square root
                          : n * 3.0;                              // along n: nothing in the plane
    b.mb[l] = kind == 3 ? Vec3{} : in_plane * 1e-3 + n * (1e-4 * u(rng));
    b.mt[l] = 1e-3 * u(rng);
  }
  return b;
}

BondType strong_type() {
  BondStrength s;
  s.tensile_strength = 1e12;
  s.cohesion = 1e12;
  s.friction_angle = 0.5;
  return BondType::make(2e14, 8e13, 0.4e-3, s);
}

// A softening type whose strengths the random blocks' stresses pass (about 1e7-1e9 Pa), with
// fracture energies so large that no bond breaks: the blocks soften.
BondType softening_type() {
  BondStrength s;
  s.tensile_strength = 2e7;
  s.cohesion = 3e7;
  s.friction_angle = 0.5;
  s.fracture_energy = 1e9;
  s.shear_fracture_energy = 1e9;
  return BondType::make(2e14, 8e13, 0.4e-3, s);
}

} // namespace

// Lane by lane the block update is the scalar update, sound and softening bonds mixed in one
// block: the same springs, damage and forces to the last bit (this file is compiled for the
// baseline instruction set, without fused multiply-adds; the engine's bond loop is compiled without
// contractions for the same reason).
TEST(BondBlock, EachLaneGivesTheScalarUpdate) {
  std::mt19937_64 rng(7);
  const BondType strong = strong_type(), soft = softening_type();
  const double dt = 1e-7, beta = 0.8;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::size_t softened = 0;
  const ParallelBondModel scalar(beta);
  const ParallelBondBlock block(beta);
  std::size_t compared = 0;
  for (int c = 0; c < 200; ++c) {
    const RandomBlock b = random_block(rng, c);
    // strong, sound bonds in lanes 0 and 1 of even cases; softening ones, some already damaged,
    // elsewhere
    const BondType* types[L];
    double damage0[L];
    for (int l = 0; l < L; ++l) {
      types[l] = (c % 2 == 0 && l < 2) ? &strong : &soft;
      damage0[l] = (types[l] == &soft && (c + l) % 3 == 0) ? 0.3 * u01(rng) : 0.0;
    }
    ParallelBondBlock::Pairs pairs{};
    for (int l = 0; l < L; ++l) {
      const PairState& p = b.pair[l];
      pairs.xi.x[l] = p.xi.x, pairs.xi.y[l] = p.xi.y, pairs.xi.z[l] = p.xi.z;
      pairs.xj.x[l] = p.xj.x, pairs.xj.y[l] = p.xj.y, pairs.xj.z[l] = p.xj.z;
      pairs.vi.x[l] = p.vi.x, pairs.vi.y[l] = p.vi.y, pairs.vi.z[l] = p.vi.z;
      pairs.vj.x[l] = p.vj.x, pairs.vj.y[l] = p.vj.y, pairs.vj.z[l] = p.vj.z;
      pairs.wi.x[l] = p.wi.x, pairs.wi.y[l] = p.wi.y, pairs.wi.z[l] = p.wi.z;
      pairs.wj.x[l] = p.wj.x, pairs.wj.y[l] = p.wj.y, pairs.wj.z[l] = p.wj.z;
      pairs.Ri[l] = p.Ri, pairs.Rj[l] = p.Rj;
    }
    Vec3xN fs, mb;
    DoubleN mt, length0, damage;
    for (int l = 0; l < L; ++l) {
      damage[l] = damage0[l];
      fs.x[l] = b.fs[l].x, fs.y[l] = b.fs[l].y, fs.z[l] = b.fs[l].z;
      mb.x[l] = b.mb[l].x, mb.y[l] = b.mb[l].y, mb.z[l] = b.mb[l].z;
      mt[l] = b.mt[l];
      length0[l] = b.length0[l];
    }
    ParallelBondBlock::Result r;
    ASSERT_TRUE(block.update(ParallelBondBlock::Types::gather(types), length0, pairs, dt, fs, mt,
                             mb, damage, r));
    for (int l = 0; l < L; ++l) {
      Vec3 fs1 = b.fs[l], mb1 = b.mb[l];
      double mt1 = b.mt[l], damage1 = damage0[l];
      const BondUpdate u =
          scalar.update(*types[l], b.length0[l], b.pair[l], dt, fs1, mt1, mb1, damage1);
      ASSERT_EQ(u.state, BondState::intact);
      EXPECT_EQ(damage1, damage[l]) << "damage, case " << c << " lane " << l;
      softened += damage1 > damage0[l];
      const auto same = [&](const Vec3& a, const Vec3xN& v, const char* what) {
        EXPECT_EQ(a.x, v.x[l]) << what << ", case " << c << " lane " << l;
        EXPECT_EQ(a.y, v.y[l]) << what << ", case " << c << " lane " << l;
        EXPECT_EQ(a.z, v.z[l]) << what << ", case " << c << " lane " << l;
      };
      same(fs1, fs, "shear spring");
      same(mb1, mb, "bending spring");
      EXPECT_EQ(mt1, mt[l]) << "twist spring, case " << c << " lane " << l;
      same(u.force_i, r.force_i, "force on i");
      same(u.torque_i, r.torque_i, "torque on i");
      same(u.torque_j, r.torque_j, "torque on j");
      ++compared;
    }
  }
  EXPECT_EQ(compared, 200u * L);
  EXPECT_GT(softened, 100u) << "too few lanes softened for the test to cover soften()";
}

// A block with one bond past its strength is handed back untouched, so that the scalar update
// breaks that bond.
TEST(BondBlock, ABondAtItsStrengthHandsTheBlockBack) {
  std::mt19937_64 rng(11);
  BondType weak = strong_type();
  RandomBlock b = random_block(rng, 0);
  // the normal force of lane 2 alone reaches the tensile strength
  const Vec3 d2 = b.pair[2].xj - b.pair[2].xi;
  b.pair[2].xj = b.pair[2].xi + d2 * (b.length0[2] * 1.001 / d2.norm());
  const double L2 = (b.pair[2].xj - b.pair[2].xi).norm();
  weak.tensile_strength = 0.99 * weak.kn_area * (L2 - b.length0[2]) * weak.inv_area;
  ASSERT_GT(weak.tensile_strength, 0.0) << "lane 2 must be stretched";
  const BondType strong = strong_type();
  const BondType* types[L];
  for (int l = 0; l < L; ++l)
    types[l] = l == 2 ? &weak : &strong;
  ParallelBondBlock::Pairs pairs{};
  Vec3xN fs{}, mb{};
  DoubleN mt{}, length0, damage{};
  for (int l = 0; l < L; ++l) {
    const PairState& p = b.pair[l];
    pairs.xi.x[l] = p.xi.x, pairs.xi.y[l] = p.xi.y, pairs.xi.z[l] = p.xi.z;
    pairs.xj.x[l] = p.xj.x, pairs.xj.y[l] = p.xj.y, pairs.xj.z[l] = p.xj.z;
    pairs.vi.x[l] = pairs.vi.y[l] = pairs.vi.z[l] = 0.0;
    pairs.vj.x[l] = pairs.vj.y[l] = pairs.vj.z[l] = 0.0;
    pairs.wi.x[l] = pairs.wi.y[l] = pairs.wi.z[l] = 0.0;
    pairs.wj.x[l] = pairs.wj.y[l] = pairs.wj.z[l] = 0.0;
    pairs.Ri[l] = p.Ri, pairs.Rj[l] = p.Rj;
    length0[l] = b.length0[l];
  }
  const DoubleN mt_before = mt;
  ParallelBondBlock::Result r;
  const ParallelBondBlock block(1.0);
  EXPECT_FALSE(block.update(ParallelBondBlock::Types::gather(types), length0, pairs, 1e-7, fs, mt,
                            mb, damage, r));
  for (int l = 0; l < L; ++l)
    EXPECT_EQ(mt[l], mt_before[l]) << "the block changed a spring although it handed back";
}

namespace {

// A paper-lattice bar pulled at one end to failure (brittle bonds): the engine's run with the
// vector path and without it.
struct PulledBar {
  std::vector<double> x0, x;
  std::vector<std::pair<std::size_t, std::uint64_t>> breaks; // bond, step
  std::size_t most_softening = 0;                            // bonds softening at once
};

PulledBar pull_bar(bool vector_bonds, int threads, double damping) {
  const double R = 0.64e-3, spacing = 2.0 * R;
  LatticeSpec spec;
  spec.kind = LatticeKind::paper;
  spec.layers = 3;
  spec.laminae = 1;
  const PlateLattice lat =
      build_plate_lattice({40 * spacing, 8 * spacing, 3 * spacing, 0.0}, spec, 1800.0);
  const ContactStiffness k =
      calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
  BondStrengths s;
  for (auto& c : s.by_class)
    c = {60e6, 80e6, 0.5};
  // the xx bonds soften (as in the scenes' material) before they break
  s.by_class[static_cast<int>(BondClass::xx)] = {60e6, 80e6, 0.5, 2e3, 0.0};
  s.interlaminar = {60e6, 80e6, 0.5};
  const std::vector<BondType> types = make_bond_types(k, s);
  SimulationSettings settings;
  settings.time_step =
      0.8 * compute_stable_time_step(lat.particles, lat.bonds, types, 0, 0).critical;
  settings.local_damping = damping;
  settings.threads = threads;
  settings.vector_bonds = vector_bonds;
  BondedParticleSimulation sim(lat.particles, lat.bonds, types, settings);
  BoundaryGroup held{{}, prescribe_all, {}, {}};
  BoundaryGroup pulled{{}, prescribe_all, {2.0, 0.0, 0.0}, {}};
  const auto& x = lat.particles.x;
  const double length = 40 * spacing;
  for (std::size_t q = 0; q < lat.particles.size(); ++q) {
    if (x[3 * q] < 3 * spacing)
      held.particles.push_back(static_cast<std::uint32_t>(q));
    else if (x[3 * q] > length - 3 * spacing)
      pulled.particles.push_back(static_cast<std::uint32_t>(q));
  }
  sim.add_boundary_group(held);
  sim.add_boundary_group(pulled);
  PulledBar r;
  for (int n = 0; n < 6000; ++n) {
    sim.step();
    for (const BondBreak& b : sim.new_breaks())
      r.breaks.emplace_back(b.bond, b.step);
    if (n % 100 == 0)
      r.most_softening = std::max(r.most_softening, sim.softening_bond_count());
  }
  r.x0 = sim.particles().x0;
  r.x = sim.particles().x;
  return r;
}

} // namespace

// The engine with the vector path breaks the same bonds at the same steps as bond by bond and
// moves the balls the same way, to the last bit, under the scenes' local damping (which turns
// any last-bit difference into a different run: a velocity of 0 against 1e-24 is damped by 1
// against 1 -/+ alpha); and with it 1 and 2 threads stay bit-identical. The bond loop is compiled
// without contractions into fused multiply-adds, in the AVX2 clone as in the baseline
// (dem/CMakeLists.txt).
TEST(BondBlock, EngineBreaksTheSameBondsWithAndWithoutTheVectorPath) {
  const PulledBar vec = pull_bar(true, 1, 0.7);
  const PulledBar ref = pull_bar(false, 1, 0.7);
  const PulledBar two = pull_bar(true, 2, 0.7);
  ASSERT_GT(ref.breaks.size(), 20u) << "the bar must break for the test to cover breakage";
  ASSERT_GT(ref.most_softening, 20u) << "the bar's bonds must soften for the test to cover it";
  std::printf("pulled bar: %zu bonds broken bond by bond, %zu with the vector path; up to %zu "
              "softening at once\n",
              ref.breaks.size(), vec.breaks.size(), ref.most_softening);
  EXPECT_EQ(vec.breaks, ref.breaks);
  std::size_t differing = 0, differing_threads = 0;
  for (std::size_t k = 0; k < ref.x.size(); ++k) {
    differing += std::memcmp(&vec.x[k], &ref.x[k], sizeof(double)) != 0;
    differing_threads += std::memcmp(&vec.x[k], &two.x[k], sizeof(double)) != 0;
  }
  EXPECT_EQ(differing, 0u) << "positions differ with and without the vector path in " << differing
                           << " of " << ref.x.size() << " coordinates";
  EXPECT_EQ(differing_threads, 0u) << "the vector path gives 1 and 2 threads different results";
}
