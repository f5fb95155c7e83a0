#include "apps/input/engine_names.h"
#include "apps/input/parameter_file.h"
#include "apps/input/scene_parameters.h"
#include "common/errors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <system_error>
#include <unistd.h>

using namespace fdem;
using namespace fdem::input;
namespace fs = std::filesystem;

namespace {
const fs::path source_dir = FDEM_SOURCE_DIR;
const fs::path extren = source_dir / "apps/scenes/materials/extren500.prm";

// The tests' scratch files, removed when the test program exits.
struct ScratchDirectory {
  fs::path path = fs::temp_directory_path() / ("fdem_prm_" + std::to_string(::getpid()));
  ~ScratchDirectory() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

fs::path write_temp(const std::string& name, const std::string& text) {
  static const ScratchDirectory scratch;
  fs::create_directories(scratch.path);
  const fs::path p = scratch.path / name;
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<ParameterOverride> sets(std::initializer_list<const char*> texts) {
  std::vector<ParameterOverride> v;
  for (auto t : texts)
    v.push_back(ParameterOverride::parse(t));
  return v;
}
} // namespace

TEST(ParameterFiles, ReadsThePapersMaterial) {
  const auto m = MaterialFile::read(extren, {}).material;
  EXPECT_DOUBLE_EQ(m.elastic.E1, 17.46e9);
  EXPECT_DOUBLE_EQ(m.elastic.E3, 5.52e9);
  EXPECT_DOUBLE_EQ(m.elastic.G23, 2.93e9);
  EXPECT_DOUBLE_EQ(m.elastic.nu12, 0.303);
  EXPECT_DOUBLE_EQ(m.elastic.nu13, 0.0);
}

TEST(ParameterFiles, OverridesApplyAfterTheFile) {
  const auto m =
      MaterialFile::read(extren, sets({"Material/E1=23.13e9", "Material/name=x"})).material;
  EXPECT_DOUBLE_EQ(m.elastic.E1, 23.13e9);
  EXPECT_EQ(m.name, "x");
}

TEST(ParameterFiles, RefusesBadInputNamingEntryAndValue) {
  const auto unknown =
      write_temp("unknown.prm", "subsection Material\n  set Youngs modulus = 1\nend\n");
  EXPECT_NE(error_of([&] { MaterialFile::read(unknown, {}); }).find("Youngs modulus"),
            std::string::npos);

  auto msg = error_of([&] { MaterialFile::read(extren, sets({"Material/nu12=1.5"})); });
  EXPECT_NE(msg.find("nu12"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1.5"), std::string::npos) << msg;

  msg = error_of([&] { MaterialFile::read(extren, sets({"Material/E1=-3"})); });
  EXPECT_NE(msg.find("E1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-3"), std::string::npos) << msg;

  msg = error_of([&] { MaterialFile::read(extren, sets({"Material/E9=3"})); });
  EXPECT_NE(msg.find("E9"), std::string::npos) << msg;

  msg = error_of([&] { MaterialFile::read(source_dir / "nowhere.prm", {}); });
  EXPECT_NE(msg.find("nowhere.prm' does not exist"), std::string::npos) << msg;

  const auto bad_value = write_temp("bad_value.prm", "subsection Material\n  set E1 = soft\nend\n");
  msg = error_of([&] { MaterialFile::read(bad_value, {}); });
  EXPECT_NE(msg.find("soft"), std::string::npos) << msg;
  EXPECT_NE(msg.find("E1"), std::string::npos) << msg;

  EXPECT_NE(error_of([] { ParameterOverride::parse("Material/E1"); }).find("expected"),
            std::string::npos);
  EXPECT_NE(error_of([] { ParameterOverride::parse("E1=3"); }).find("inside a section"),
            std::string::npos);
}

TEST(ParameterFiles, MandatoryEntriesMustBeSet) {
  const auto partial = write_temp("partial.prm", "subsection Material\n  set E2 = 5e9\n"
                                                 "  set G12 = 2e9\n  set nu12 = 0.3\nend\n");
  const auto msg = error_of([&] { MaterialFile::read(partial, {}); });
  EXPECT_NE(msg.find("E1"), std::string::npos) << msg;
}

TEST(ParameterFiles, SceneIncludesMaterialRelativeToItself) {
  const fs::path scene = source_dir / "tests/data/scene_minimal.prm";
  const auto p = SceneParameters::read(scene, {});
  EXPECT_EQ(p.scene.name, "minimal");
  EXPECT_DOUBLE_EQ(p.material.elastic.E1, 17.46e9);
  EXPECT_DOUBLE_EQ(p.ball_radius(), 0.0064 / 20.0);
  const auto sections = top_level_subsections(scene);
  EXPECT_NE(std::find(sections.begin(), sections.end(), "Scene"), sections.end());
  EXPECT_NE(std::find(sections.begin(), sections.end(), "Material"), sections.end());
  EXPECT_EQ(top_level_subsections(extren), (std::vector<std::string>{"Material", "Bond strength"}));
}

// One material for the five specimens: each of the paper's particle scenes takes every bond
// class's strengths and fracture energies from the material file and overrides none of them.
TEST(ParameterFiles, ThePapersFiveScenesTakeTheirStrengthsFromTheMaterialFile) {
  const auto material = MaterialFile::read(extren, {}).bond_strength;
  const auto same = [](const BondStrengthSection::Strength& a,
                       const BondStrengthSection::Strength& b) {
    return a.normal == b.normal && a.cohesion == b.cohesion &&
           a.friction_angle == b.friction_angle && a.fracture_energy == b.fracture_energy &&
           a.shear_fracture_energy == b.shear_fracture_energy;
  };
  for (const char* name : {"plate_longitudinal", "plate_transverse", "plate_hole", "joint_e25",
                           "joint_e40", "plate_hole_hybrid", "plate_longitudinal_hybrid",
                           "plate_transverse_hybrid", "joint_e25_hybrid", "joint_e40_hybrid"}) {
    SCOPED_TRACE(name);
    const auto scene =
        SceneParameters::read(source_dir / "apps/scenes" / (std::string(name) + ".prm"), {});
    for (std::size_t c = 0; c < material.by_class.size(); ++c)
      EXPECT_TRUE(same(scene.strength.by_class[c], material.by_class[c])) << "class " << c;
    EXPECT_TRUE(same(scene.strength.interlaminar, material.interlaminar));
  }
  // and the material file is not the declarations' defaults (the paper's Table 3, brittle)
  EXPECT_GT(material.by_class[0].fracture_energy, 0.0);
}

// The material's strengths belong to the lattice they were calibrated on (5 layers of the 6.4 mm
// plates, R = 0.64 mm): the five scenes are on it, another resolution is refused by name unless
// the run says it is a study.
TEST(ParameterFiles, TheMaterialsStrengthsAreRefusedOnAnotherLattice) {
  const double r_cal = MaterialFile::read(extren, {}).bond_strength.calibrated_ball_radius;
  EXPECT_DOUBLE_EQ(r_cal, 0.64e-3);
  const fs::path scenes = source_dir / "apps/scenes";
  for (const char* name :
       {"plate_longitudinal", "plate_transverse", "plate_hole", "joint_e25", "joint_e40",
        "plate_hole_hybrid", "joint_e25_hybrid", "joint_e40_hybrid"}) {
    SCOPED_TRACE(name);
    const auto p = SceneParameters::read(scenes / (std::string(name) + ".prm"), {});
    EXPECT_NEAR(p.ball_radius(), r_cal, 1e-3 * r_cal);
  }
  const fs::path joint = scenes / "joint_e25.prm";
  const auto msg =
      error_of([&] { SceneParameters::read(joint, sets({"Lattice/layers through thickness=3"})); });
  EXPECT_NE(msg.find("Bond strength/calibrated ball radius = 0.00064 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.0064 / (2 x 3) = 0.00106667 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Run at 5 layers through thickness"), std::string::npos) << msg;
  const auto study = SceneParameters::read(joint, sets({"Lattice/layers through thickness=3",
                                                        "Bond strength/calibrated ball radius=0"}));
  EXPECT_EQ(study.lattice.layers, 3u);
  // the continuum has no bonds: its scenes are not tied to a lattice
  EXPECT_NO_THROW(SceneParameters::read(scenes / "plate_hole_fem.prm",
                                        sets({"Lattice/layers through thickness=3"})));
}

TEST(ParameterFiles, TransverselyIsotropicShorthandDerivesTheRest) {
  const auto m =
      MaterialFile::read(extren,
                         sets({"Material/symmetry=transversely isotropic", "Material/nu23=0.4"}))
          .material.elastic;
  EXPECT_DOUBLE_EQ(m.E3, m.E2);
  EXPECT_DOUBLE_EQ(m.G13, m.G12);
  EXPECT_DOUBLE_EQ(m.nu13, m.nu12);
  EXPECT_DOUBLE_EQ(m.G23, 5.52e9 / 2.8);
}

// The engine names quantities by key; the input layer spells them as the scene's entries.
TEST(EngineNames, EngineKeysReadAsTheScenesEntries) {
  const fdem::InputError e("{joint.pitch} = 0.009 m: the holes meet (the pitch must exceed "
                           "{joint.hole_diameter} = 0.01 m); {test.unknown_key}, {Not a key}");
  EXPECT_EQ(std::string(e.what()), "pitch = 0.009 m: the holes meet (the pitch must exceed "
                                   "hole diameter = 0.01 m); unknown key, {Not a key}");
  EXPECT_EQ(e.named_as(fdem::input::entry_of_engine_key),
            "Joint/pitch = 0.009 m: the holes meet (the pitch must exceed Geometry/hole "
            "diameter = 0.01 m); unknown key, {Not a key}");
}
