// Checkpoint and restart in the engine: a lap joint's tension test (bonds breaking, the bolt and
// the plates in contact) saved half way, written to a checkpoint file and read back into a fresh
// model, goes on exactly as the uninterrupted test: the same curve and the same broken bonds, bit
// for bit. And a checkpoint that does not fit the model is refused by name.
#include "common/checkpoint_file.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/lap_joint_model.h"
#include "dem/tension_test.h"
#include "tests/test_materials.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

using namespace fdem;
using namespace fdem::dem;

namespace {

/// A small lap joint (2 layers, one bolt) under a tension test that breaks bonds.
struct JointTest {
  LapJointModel model;
  std::unique_ptr<BondedParticleSimulation> sim;
  std::unique_ptr<TensionTest> test;

  explicit JointTest(unsigned layers = 2) {
    const LapJointGeometry g{0.040, 0.0064, 0.010, 0.050, 0.086};
    LatticeSpec spec;
    spec.layers = layers;
    spec.laminae = 2;
    const double R = g.thickness / (2.0 * spec.layers);
    const auto k =
        calibrate_contact_stiffness(test_materials::extren500(), {LatticeKind::paper, R, 1.0});
    BondStrengths s;
    for (auto& c : s.by_class)
      c = {1e15, 1e15, 0.0};
    s.by_class[0].tensile_strength = 330e6;
    s.by_class[1].tensile_strength = 55e6;
    s.by_class[3].tensile_strength = 50e6;
    s.interlaminar = {60e6, 100e6, 0.0};
    const auto types = make_bond_types(k, s);
    const double kn_c = types[bond_type_index(BondClass::zz, false)].kn_area;
    const LinearContactCoefficients contact{kn_c, 0.5 * kn_c, 0.5};
    model = build_lap_joint_model(g, spec, 1800.0, types, contact, {0.02, 0.03, 0.5});
    SimulationSettings ss;
    ss.time_step = 0.8 * model.stable.critical;
    ss.contact = contact;
    ss.verlet_skin = 0.2 * R;
    ss.threads = 2;
    sim = std::make_unique<BondedParticleSimulation>(model.lattice.particles, model.lattice.bonds,
                                                     types, ss);
    sim->add_body(model.bolts[0].get());
    TensionTestSettings ts;
    ts.grip_mode = GripMode::clamped;
    ts.grip_length = 0.05;
    ts.gauge_length = 0.07;
    ts.grip_velocity = 3.0;
    ts.max_grip_displacement = 3e-3;
    test = std::make_unique<TensionTest>(*sim, lap_joint_specimen(model.lattice, g, ts), ts);
  }

  void save(StateArchive& a) const {
    sim->save_state(a, "sim");
    test->loading().save_state(a, "loading");
  }
};

void expect_same_results(const TensionTestResult& a, const TensionTestResult& b) {
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) {
    ASSERT_EQ(a.curve[k].step, b.curve[k].step) << "curve row " << k;
    ASSERT_EQ(a.curve[k].load, b.curve[k].load) << "curve row " << k;
    ASSERT_EQ(a.curve[k].gauge_displacement, b.curve[k].gauge_displacement) << "row " << k;
    ASSERT_EQ(a.curve[k].broken_bonds, b.curve[k].broken_bonds) << "curve row " << k;
  }
  ASSERT_EQ(a.broken.size(), b.broken.size());
  for (std::size_t k = 0; k < a.broken.size(); ++k) {
    EXPECT_EQ(a.broken[k].bond, b.broken[k].bond);
    EXPECT_EQ(a.broken[k].step, b.broken[k].step);
  }
  EXPECT_EQ(a.peak_load, b.peak_load);
  EXPECT_EQ(a.equilibrium_peak_load, b.equilibrium_peak_load);
  EXPECT_EQ(a.holds, b.holds);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
}

} // namespace

TEST(Checkpoint, JointTestResumedFromAFileEndsBitForBitAsTheUninterruptedOne) {
  // The uninterrupted test, which also saves its state once, half way.
  JointTest a;
  std::optional<StateArchive> saved;
  std::uint64_t polls_since_damage = 0, saved_at = 0;
  // Saved 300 steps after the first break: bonds broken, others softening into the crack.
  a.test->loading().checkpoint_due = [&] {
    return !saved && a.sim->broken_bond_count() > 0 && ++polls_since_damage == 300;
  };
  a.test->loading().on_checkpoint = [&] {
    saved.emplace();
    a.save(*saved);
    saved_at = a.sim->steps_done();
  };
  const TensionTestResult whole = a.test->run();
  ASSERT_TRUE(saved.has_value()) << "no bond broke, or the test ended within 300 steps of it: "
                                 << whole.steps << " steps, " << whole.broken.size() << " broken, "
                                 << whole.stop_reason;
  ASSERT_GT(whole.steps, saved_at);
  EXPECT_GT(whole.broken.size(), saved->get<std::uint64_t>("sim.counts")[1])
      << "no bond broke after the checkpoint";

  const auto file = std::filesystem::temp_directory_path() / "fdem_test_checkpoint.h5";
  write_checkpoint_file(file, *saved);
  const StateArchive read = read_checkpoint_file(file);
  std::filesystem::remove(file);

  JointTest b;
  b.sim->restore_state(read, "sim");
  b.test->loading().restore_state(read, "loading");
  EXPECT_EQ(b.sim->steps_done(), saved_at);
  expect_same_results(whole, b.test->run());
}

TEST(Checkpoint, AnotherModelsStateIsRefusedByName) {
  JointTest a;
  StateArchive saved;
  a.save(saved);
  JointTest other(3); // another lattice: other bonds
  EXPECT_THROW(
      {
        try {
          other.sim->restore_state(saved, "sim");
        } catch (const StateMismatch& e) {
          EXPECT_NE(std::string(e.what()).find("bonds"), std::string::npos) << e.what();
          throw;
        }
      },
      StateMismatch);
  StateArchive empty;
  EXPECT_THROW(a.test->loading().restore_state(empty, "loading"), StateMismatch);
}

TEST(Checkpoint, FileKeepsEveryArrayTypeAndRefusesAForeignFile) {
  StateArchive a;
  a.put("d", std::vector<double>{1.5, -0.0, 1e-300});
  a.put("u64", std::vector<std::uint64_t>{0, ~std::uint64_t(0)});
  a.put("u32", std::vector<std::uint32_t>{7});
  a.put("i32", std::vector<std::int32_t>{-3, 4});
  a.put("u8", std::vector<std::uint8_t>{});
  a.put_string("text", "a b\nc");
  const auto file = std::filesystem::temp_directory_path() / "fdem_test_archive.h5";
  write_checkpoint_file(file, a);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".partial"));
  const StateArchive b = read_checkpoint_file(file);
  EXPECT_EQ(a.arrays(), b.arrays());
  EXPECT_EQ(b.get_string("text"), "a b\nc");
  // Not a checkpoint: a text file under the name.
  { std::ofstream(file) << "not hdf5"; }
  EXPECT_THROW(read_checkpoint_file(file), std::runtime_error);
  std::filesystem::remove(file);
  EXPECT_THROW(read_checkpoint_file(file), std::runtime_error); // missing
}
