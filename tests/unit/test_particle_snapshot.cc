#include "common/particle_snapshot.h"
#include "tests/test_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <hdf5.h>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  return fdem::test_files::fresh_temp_dir("snapshot_" + name);
}

using fdem::test_files::slurp;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++n;
  return n;
}

// Three balls in a row along x, R = 0.5 mm, bonded 0-1 (xx) and 1-2 (xx, interlaminar for the
// test's sake). `stretch` moves ball 2 by that much along x.
fdem::ParticleSnapshot tiny_system(double time_s, std::uint64_t step, double stretch) {
  const double r = 0.5e-3;
  fdem::ParticleSnapshot s;
  s.time_s = time_s;
  s.step = step;
  s.positions = {0.0, 0.0, 0.0, 2 * r, 0.0, 0.0, 4 * r + stretch, 0.0, 0.0};
  s.displacements = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, stretch, 0.0, 0.0};
  s.radii = {r, r, r};
  s.bond_particles = {0, 1, 1, 2};
  s.bond_state = {0, 0};
  s.bond_class = {0, 0};
  s.bond_interlaminar = {0, 1};
  return s;
}

// Reading back with the plain HDF5 C API, independent of the writer's code.
struct H5File {
  explicit H5File(const fs::path& p)
      : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~H5File() {
    if (id >= 0)
      H5Fclose(id);
  }
  hid_t id;
};

std::vector<hsize_t> dataset_dims(hid_t file, const char* name) {
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  EXPECT_GE(set, 0) << name;
  const hid_t space = H5Dget_space(set);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(set);
  return dims;
}

template <typename T>
std::vector<T> read_dataset(hid_t file, const char* name, hid_t mem_type) {
  std::size_t n = 1;
  for (const hsize_t d : dataset_dims(file, name))
    n *= d;
  std::vector<T> values(n);
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  EXPECT_GE(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0) << name;
  H5Dclose(set);
  return values;
}

template <typename T>
T read_attribute(hid_t file, const char* name, hid_t mem_type) {
  T value{};
  const hid_t attr = H5Aopen(file, name, H5P_DEFAULT);
  EXPECT_GE(attr, 0) << name;
  EXPECT_GE(H5Aread(attr, mem_type, &value), 0) << name;
  H5Aclose(attr);
  return value;
}

void expect_file_holds(const fs::path& path, const fdem::ParticleSnapshot& s) {
  ASSERT_TRUE(fs::exists(path)) << path;
  const H5File f(path);
  ASSERT_GE(f.id, 0) << path;
  const hsize_t n = s.radii.size();
  const hsize_t m = s.bond_state.size();
  EXPECT_EQ(dataset_dims(f.id, "/positions"), (std::vector<hsize_t>{n, 3}));
  EXPECT_EQ(dataset_dims(f.id, "/displacements"), (std::vector<hsize_t>{n, 3}));
  EXPECT_EQ(dataset_dims(f.id, "/radius"), (std::vector<hsize_t>{n}));
  EXPECT_EQ(dataset_dims(f.id, "/bonds"), (std::vector<hsize_t>{m, 2}));
  for (const char* name : {"/bond_state", "/bond_class", "/bond_interlaminar"})
    EXPECT_EQ(dataset_dims(f.id, name), (std::vector<hsize_t>{m})) << name;

  // Values are copied, not computed: they must come back bit for bit.
  EXPECT_EQ(read_dataset<double>(f.id, "/positions", H5T_NATIVE_DOUBLE), s.positions);
  EXPECT_EQ(read_dataset<double>(f.id, "/displacements", H5T_NATIVE_DOUBLE), s.displacements);
  EXPECT_EQ(read_dataset<double>(f.id, "/radius", H5T_NATIVE_DOUBLE), s.radii);
  EXPECT_EQ(read_dataset<std::uint32_t>(f.id, "/bonds", H5T_NATIVE_UINT32), s.bond_particles);
  EXPECT_EQ(read_dataset<std::uint8_t>(f.id, "/bond_state", H5T_NATIVE_UINT8), s.bond_state);
  EXPECT_EQ(read_dataset<std::uint8_t>(f.id, "/bond_class", H5T_NATIVE_UINT8), s.bond_class);
  EXPECT_EQ(read_dataset<std::uint8_t>(f.id, "/bond_interlaminar", H5T_NATIVE_UINT8),
            s.bond_interlaminar);
  std::vector<std::uint32_t> ids(n);
  for (std::uint32_t p = 0; p < n; ++p)
    ids[p] = p;
  EXPECT_EQ(read_dataset<std::uint32_t>(f.id, "/particle_id", H5T_NATIVE_UINT32), ids);
  EXPECT_EQ(read_attribute<double>(f.id, "time_s", H5T_NATIVE_DOUBLE), s.time_s);
  EXPECT_EQ(read_attribute<std::uint64_t>(f.id, "step", H5T_NATIVE_UINT64), s.step);
}

bool has_temporary_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      return true;
  return false;
}

} // namespace

TEST(ParticleSnapshotSeries, WritesTwoSnapshotsThatReadBack) {
  const fs::path dir = fresh_dir("two");
  fdem::ParticleSnapshotSeries series(dir);
  EXPECT_EQ(series.size(), 0u);

  const fdem::ParticleSnapshot first = tiny_system(0.0, 0, 0.0);
  fdem::ParticleSnapshot second = tiny_system(2.5e-4, 1200, 0.01e-3);
  second.bond_state = {0, 1}; // the stretched bond broke in tension
  series.write(first);
  series.write(second);
  EXPECT_EQ(series.size(), 2u);

  EXPECT_EQ(series.snapshot_path(0), dir / "snapshots" / "particles_00000.h5");
  EXPECT_EQ(series.snapshot_path(1), dir / "snapshots" / "particles_00001.h5");
  expect_file_holds(series.snapshot_path(0), first);
  expect_file_holds(series.snapshot_path(1), second);

  ASSERT_EQ(series.index_path(), dir / "particles.xdmf");
  ASSERT_TRUE(fs::exists(series.index_path()));
  const std::string xdmf = slurp(series.index_path());
  EXPECT_EQ(xdmf.rfind("<?xml", 0), 0u);
  EXPECT_NE(xdmf.find("</Xdmf>"), std::string::npos);
  EXPECT_EQ(count(xdmf, "<Grid"), count(xdmf, "</Grid>"));
  EXPECT_EQ(count(xdmf, "<DataItem"), count(xdmf, "</DataItem>"));
  // Two time series (particles, bonds), each with one member per snapshot at the times given.
  EXPECT_EQ(count(xdmf, "CollectionType=\"Temporal\""), 2u);
  EXPECT_EQ(count(xdmf, "<Grid Name=\"particles\" GridType=\"Uniform\">"), 2u);
  EXPECT_EQ(count(xdmf, "<Grid Name=\"bonds\" GridType=\"Uniform\">"), 2u);
  EXPECT_EQ(count(xdmf, "<Time Value=\"0\"/>"), 2u);
  EXPECT_EQ(count(xdmf, "<Time Value=\"0.00025000000000000001\"/>"), 2u);
  // Both files are referenced (relative to the index), with the array sizes they hold.
  for (const char* file : {"snapshots/particles_00000.h5", "snapshots/particles_00001.h5"}) {
    for (const char* set : {"positions", "displacements", "radius", "particle_id", "bonds",
                            "bond_state", "bond_class", "bond_interlaminar"})
      EXPECT_NE(xdmf.find(std::string(file) + ":/" + set + "<"), std::string::npos)
          << file << ":/" << set;
  }
  EXPECT_NE(xdmf.find("TopologyType=\"Polyvertex\" NumberOfElements=\"3\""), std::string::npos);
  EXPECT_NE(xdmf.find("TopologyType=\"Polyline\" NumberOfElements=\"2\" NodesPerElement=\"2\""),
            std::string::npos);
  EXPECT_FALSE(has_temporary_files(dir));
  fs::remove_all(dir);
}

TEST(ParticleSnapshotSeries, RejectsInconsistentSizesAndWritesNothing) {
  const fs::path dir = fresh_dir("sizes");
  fdem::ParticleSnapshotSeries series(dir);

  const auto expect_invalid = [&](const fdem::ParticleSnapshot& s, const std::string& needle) {
    try {
      series.write(s);
      ADD_FAILURE() << "no exception, expected one naming '" << needle << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fdem::ParticleSnapshot s = tiny_system(0.0, 0, 0.0);
  s.positions.pop_back();
  expect_invalid(s, "positions has 8 entries, expected 9");
  s = tiny_system(0.0, 0, 0.0);
  s.displacements.push_back(0.0);
  expect_invalid(s, "displacements has 10 entries, expected 9");
  s = tiny_system(0.0, 0, 0.0);
  s.bond_particles.pop_back();
  expect_invalid(s, "bond_particles has 3 entries, expected 4");
  s = tiny_system(0.0, 0, 0.0);
  s.bond_class.push_back(0);
  expect_invalid(s, "bond_class has 3 entries, expected 2");
  s = tiny_system(0.0, 0, 0.0);
  s.bond_interlaminar.clear();
  expect_invalid(s, "bond_interlaminar has 0 entries, expected 2");
  s = tiny_system(0.0, 0, 0.0);
  s.bond_particles[3] = 3;
  expect_invalid(s, "bond_particles[3] = 3");
  s = tiny_system(0.0, 0, 0.0);
  s.bond_state[1] = 7;
  expect_invalid(s, "bond_state[1] = 7");

  EXPECT_EQ(series.size(), 0u);
  EXPECT_FALSE(fs::exists(dir));
}

TEST(ParticleSnapshotSeries, RejectsTimeThatDoesNotAdvance) {
  const fs::path dir = fresh_dir("time");
  fdem::ParticleSnapshotSeries series(dir);
  series.write(tiny_system(1.0e-3, 10, 0.0));
  EXPECT_THROW(series.write(tiny_system(1.0e-3, 11, 0.0)), std::invalid_argument);
  EXPECT_THROW(series.write(tiny_system(0.5e-3, 12, 0.0)), std::invalid_argument);
  EXPECT_EQ(series.size(), 1u);
  EXPECT_FALSE(fs::exists(series.snapshot_path(1)));
  fs::remove_all(dir);
}

TEST(ParticleSnapshotSeries, SnapshotWithoutBondsHasNoBondGrid) {
  const fs::path dir = fresh_dir("nobonds");
  fdem::ParticleSnapshotSeries series(dir, "balls");
  fdem::ParticleSnapshot s = tiny_system(0.0, 0, 0.0);
  s.bond_particles.clear();
  s.bond_state.clear();
  s.bond_class.clear();
  s.bond_interlaminar.clear();
  series.write(s);
  expect_file_holds(dir / "snapshots" / "balls_00000.h5", s);
  const std::string xdmf = slurp(dir / "balls.xdmf");
  EXPECT_NE(xdmf.find("Polyvertex"), std::string::npos);
  EXPECT_EQ(xdmf.find("TopologyType=\"Polyline\""), std::string::npos);
  EXPECT_EQ(count(xdmf, "CollectionType=\"Temporal\""), 1u);
  fs::remove_all(dir);
}

TEST(ParticleSnapshotSeries, RejectsABasenameThatIsNoFileName) {
  EXPECT_THROW(fdem::ParticleSnapshotSeries("out", "a/b"), std::invalid_argument);
  EXPECT_THROW(fdem::ParticleSnapshotSeries("out", "a\"b"), std::invalid_argument);
  EXPECT_THROW(fdem::ParticleSnapshotSeries("out", ""), std::invalid_argument);
}

TEST(ParticleSnapshotSeries, NamesTheFileAndTheHdf5CallWhenCreateFails) {
  const fs::path dir = fresh_dir("unwritable");
  fdem::ParticleSnapshotSeries series(dir);
  // A directory where the temporary .h5 would go makes H5Fcreate fail.
  const fs::path blocker = series.snapshot_path(0).string() + ".tmp." + std::to_string(::getpid());
  fs::create_directories(blocker);
  try {
    series.write(tiny_system(0.0, 0, 0.0));
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("H5Fcreate"), std::string::npos) << what;
    EXPECT_NE(what.find(blocker.string()), std::string::npos) << what;
  }
  EXPECT_EQ(series.size(), 0u);
  EXPECT_FALSE(fs::exists(series.index_path()));
  fs::remove_all(dir);
}
