#include "common/particle_snapshot.h"

#include "common/hdf5_support.h"
#include "common/results_writer.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <hdf5.h>
#include <iomanip>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>
#include <utility>

namespace fdem {

namespace fs = std::filesystem;

namespace {
const char* const mesh_stress_names[6] = {"stress_xx_Pa", "stress_yy_Pa", "stress_zz_Pa",
                                          "stress_yz_Pa", "stress_xz_Pa", "stress_xy_Pa"};
} // namespace

void check_consistent(const ParticleSnapshot& s) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  const std::size_t n = s.radii.size();
  const std::size_t m = s.bond_state.size();
  const auto expect = [&](const char* name, std::size_t got, std::size_t want, const char* rule) {
    if (got != want)
      fail(std::string("particle snapshot: ") + name + " has " + std::to_string(got) +
           " entries, expected " + std::to_string(want) + " (" + rule + ", N = " +
           std::to_string(n) + " from radii, M = " + std::to_string(m) + " from bond_state)");
  };
  expect("positions", s.positions.size(), 3 * n, "3N");
  expect("displacements", s.displacements.size(), 3 * n, "3N");
  expect("bond_particles", s.bond_particles.size(), 2 * m, "2M");
  expect("bond_class", s.bond_class.size(), m, "M");
  expect("bond_interlaminar", s.bond_interlaminar.size(), m, "M");
  if (n > std::size_t(UINT32_MAX))
    fail("particle snapshot: " + std::to_string(n) + " particles do not fit 32-bit bond indices");
  if (!std::isfinite(s.time_s))
    fail("particle snapshot: time_s is not finite");
  const MeshSnapshot& mesh = s.mesh;
  if (!mesh.positions.empty() || !mesh.hexahedra.empty()) {
    const std::size_t P = mesh.n_points(), H = mesh.n_cells();
    const auto expect_mesh = [&](const char* name, std::size_t got, std::size_t want,
                                 const char* rule) {
      if (got != want)
        fail(std::string("particle snapshot: mesh ") + name + " has " + std::to_string(got) +
             " entries, expected " + std::to_string(want) + " (" + rule +
             ", P = " + std::to_string(P) + " points, H = " + std::to_string(H) + " cells)");
    };
    expect_mesh("positions", mesh.positions.size(), 3 * P, "3P");
    expect_mesh("displacements", mesh.displacements.size(), 3 * P, "3P");
    if (!mesh.weight.empty())
      expect_mesh("weight", mesh.weight.size(), P, "P");
    expect_mesh("hexahedra", mesh.hexahedra.size(), 8 * H, "8H");
    if (!mesh.stress.empty())
      expect_mesh("stress", mesh.stress.size(), 6 * H, "6H");
    for (std::size_t k = 0; k < mesh.hexahedra.size(); ++k)
      if (mesh.hexahedra[k] >= P)
        fail("particle snapshot: mesh hexahedra[" + std::to_string(k) + "] = " +
             std::to_string(mesh.hexahedra[k]) + " names no point, P = " + std::to_string(P));
  }

  const auto bad_code = [&](const char* name, std::size_t b, unsigned value, unsigned max) {
    fail(std::string("particle snapshot: ") + name + "[" + std::to_string(b) +
         "] = " + std::to_string(value) + ", expected 0.." + std::to_string(max));
  };
  for (std::size_t b = 0; b < m; ++b) {
    for (int end = 0; end < 2; ++end) {
      const std::uint32_t p = s.bond_particles[2 * b + end];
      if (p >= n)
        fail("particle snapshot: bond_particles[" + std::to_string(2 * b + end) +
             "] = " + std::to_string(p) + " (bond " + std::to_string(b) +
             ") names no particle, N = " + std::to_string(n));
    }
    if (s.bond_state[b] > 2)
      bad_code("bond_state", b, s.bond_state[b], 2);
    if (s.bond_class[b] > 5)
      bad_code("bond_class", b, s.bond_class[b], 5);
    if (s.bond_interlaminar[b] > 1)
      bad_code("bond_interlaminar", b, s.bond_interlaminar[b], 1);
  }
}

namespace {

using namespace hdf5;

void write_snapshot_file(const fs::path& path, const ParticleSnapshot& s) {
  const std::size_t n = s.radii.size();
  const std::size_t m = s.bond_state.size();
  const Hdf5Writer w(path);
  const QuietHdf5Errors quiet;

  Hid fapl(w.check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate(H5P_FILE_ACCESS)"), H5Pclose);
#if H5_VERSION_GE(1, 10, 7)
  // Each file is written once by this process and never opened twice: a lock is of no use, and
  // file systems without flock (some network mounts) would make H5Fcreate fail.
  w.check_status(H5Pset_file_locking(fapl.get(), false, true), "H5Pset_file_locking");
#endif
  Hid file(w.check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "H5Fcreate"),
           H5Fclose);

  write_scalar_attribute(w, file.get(), "time_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, s.time_s);
  write_scalar_attribute(w, file.get(), "step", H5T_STD_U64LE, H5T_NATIVE_UINT64, s.step);

  write_dataset(w, file.get(), "positions", s.positions, n, 3, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                "current particle centres, N x 3, m");
  write_dataset(w, file.get(), "displacements", s.displacements, n, 3, H5T_IEEE_F64LE,
                H5T_NATIVE_DOUBLE, "current minus reference particle centres, N x 3, m");
  write_dataset(w, file.get(), "radius", s.radii, n, 0, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                "particle radius, N, m");
  // 0..N-1: the connectivity of the Polyvertex topology (ParaView's Xdmf3 readers make no vertex
  // cells without it, and a grid without cells shows nothing) and a point attribute for picking.
  std::vector<std::uint32_t> ids(n);
  for (std::size_t p = 0; p < n; ++p)
    ids[p] = static_cast<std::uint32_t>(p);
  write_dataset(w, file.get(), "particle_id", ids, n, 0, H5T_STD_U32LE, H5T_NATIVE_UINT32,
                "particle index 0..N-1, N (the index that /bonds refers to)");
  write_dataset(w, file.get(), "bonds", s.bond_particles, m, 2, H5T_STD_U32LE, H5T_NATIVE_UINT32,
                "particle indices i, j of each bond (0-based rows of /positions), M x 2");
  write_dataset(w, file.get(), "bond_state", s.bond_state, m, 0, H5T_STD_U8LE, H5T_NATIVE_UINT8,
                "0 intact, 1 broken in tension, 2 broken in shear");
  write_dataset(w, file.get(), "bond_class", s.bond_class, m, 0, H5T_STD_U8LE, H5T_NATIVE_UINT8,
                "0 xx, 1 yy, 2 zz, 3 xy, 4 xz, 5 yz");
  write_dataset(w, file.get(), "bond_interlaminar", s.bond_interlaminar, m, 0, H5T_STD_U8LE,
                H5T_NATIVE_UINT8, "1 if the bond crosses a lamina interface, else 0");
  const MeshSnapshot& mesh = s.mesh;
  if (mesh.n_points() > 0) {
    const std::size_t P = mesh.n_points(), H = mesh.n_cells();
    write_dataset(w, file.get(), "mesh_positions", mesh.positions, P, 3, H5T_IEEE_F64LE,
                  H5T_NATIVE_DOUBLE, "continuum mesh vertices, current, P x 3, m");
    write_dataset(w, file.get(), "mesh_displacements", mesh.displacements, P, 3, H5T_IEEE_F64LE,
                  H5T_NATIVE_DOUBLE, "continuum displacement at the vertices, P x 3, m");
    if (!mesh.weight.empty())
      write_dataset(w, file.get(), "mesh_weight", mesh.weight, P, 0, H5T_IEEE_F64LE,
                    H5T_NATIVE_DOUBLE, "the continuum's bridging weight alpha at the vertices");
    write_dataset(w, file.get(), "mesh_hexahedra", mesh.hexahedra, H, 8, H5T_STD_U32LE,
                  H5T_NATIVE_UINT32, "vertex indices of each hexahedron (XDMF/VTK order), H x 8");
    if (!mesh.stress.empty())
      for (int c = 0; c < 6; ++c) {
        std::vector<double> component(H);
        for (std::size_t h = 0; h < H; ++h)
          component[h] = mesh.stress[6 * h + c];
        write_dataset(w, file.get(), (std::string("mesh_") + mesh_stress_names[c]).c_str(),
                      component, H, 0, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      std::string("stress component ") + mesh_stress_names[c] +
                          " at each cell's centre, H");
      }
  }

  file.close(w, "H5Fclose");
}

// --- XDMF -------------------------------------------------------------------------------------

std::string format_double(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(17) << v;
  return s.str();
}

// <DataItem> for one dataset of a snapshot file. `dims` as XDMF writes them ("N 3" or "N").
std::string data_item(const std::string& file,
                      const char* dataset,
                      const std::string& dims,
                      const char* number_type,
                      int precision) {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + number_type + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + file + ":/" + dataset + "</DataItem>";
}

bool valid_basename(const std::string& name) {
  if (name.empty() || name == "." || name == "..")
    return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok)
      return false;
  }
  return true;
}

} // namespace

ParticleSnapshotSeries::ParticleSnapshotSeries(std::filesystem::path directory,
                                               std::string basename)
    : directory_(std::move(directory))
    , basename_(std::move(basename)) {
  if (!valid_basename(basename_))
    throw std::invalid_argument("particle snapshot basename '" + basename_ +
                                "' must be letters, digits, '_', '-' or '.' only");
}

std::string ParticleSnapshotSeries::snapshot_filename(std::size_t k) const {
  std::ostringstream s;
  s << basename_ << '_' << std::setw(5) << std::setfill('0') << k << ".h5";
  return s.str();
}

std::filesystem::path ParticleSnapshotSeries::index_path() const {
  return directory_ / (basename_ + ".xdmf");
}

std::filesystem::path ParticleSnapshotSeries::snapshot_path(std::size_t k) const {
  return directory_ / "snapshots" / snapshot_filename(k);
}

void ParticleSnapshotSeries::write(const ParticleSnapshot& snapshot) {
  check_consistent(snapshot);
  if (!entries_.empty() && !(snapshot.time_s > entries_.back().time_s))
    throw std::invalid_argument(
        "particle snapshot " + std::to_string(entries_.size()) +
        ": time_s = " + format_double(snapshot.time_s) + " is not after the previous snapshot's " +
        format_double(entries_.back().time_s) + " (step " + std::to_string(snapshot.step) + ")");

  const std::size_t k = entries_.size();
  const fs::path final_path = snapshot_path(k);
  std::error_code ec;
  fs::create_directories(final_path.parent_path(), ec);
  if (ec)
    throw std::runtime_error("cannot create the snapshot directory '" +
                             final_path.parent_path().string() + "': " + ec.message());

  // Written under a temporary name and renamed when complete: the index never names a partial
  // file, and a killed run leaves at worst a stray *.tmp.<pid>.
  const fs::path tmp = final_path.string() + ".tmp." + std::to_string(::getpid());
  try {
    write_snapshot_file(tmp, snapshot);
    sync_to_disk(tmp);
    fs::rename(tmp, final_path, ec);
    if (ec)
      throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + final_path.string() +
                               "': " + ec.message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }

  entries_.push_back({"snapshots/" + snapshot_filename(k), snapshot.time_s, snapshot.step,
                      snapshot.radii.size(), snapshot.bond_state.size(), snapshot.mesh.n_points(),
                      snapshot.mesh.n_cells(), !snapshot.mesh.weight.empty(),
                      !snapshot.mesh.stress.empty()});
  try {
    write_index();
  } catch (...) {
    entries_.pop_back(); // the index on disk still lists the snapshots before this one
    throw;
  }
}

void ParticleSnapshotSeries::save_state(StateArchive& a, const std::string& prefix) const {
  std::string files;
  std::vector<double> times;
  std::vector<std::uint64_t> counts;
  for (const Entry& e : entries_) {
    files += e.relative_file + "\n";
    times.push_back(e.time_s);
    counts.insert(counts.end(), {e.step, e.n_particles, e.n_bonds, e.n_mesh_points, e.n_mesh_cells,
                                 e.mesh_weight ? 1u : 0u, e.mesh_stress ? 1u : 0u});
  }
  a.put_string(prefix + ".files", files);
  a.put(prefix + ".times", times);
  a.put(prefix + ".counts", counts);
}

void ParticleSnapshotSeries::restore_state(const StateArchive& a, const std::string& prefix) {
  const std::string files = a.get_string(prefix + ".files");
  const auto& times = a.get<double>(prefix + ".times");
  std::vector<std::uint64_t> counts;
  a.get(prefix + ".counts", counts, 7 * times.size());
  std::vector<Entry> entries;
  std::size_t start = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::size_t end = files.find('\n', start);
    if (end == std::string::npos)
      throw StateMismatch("checkpoint: " + prefix + " lists fewer files than times");
    Entry e{files.substr(start, end - start),
            times[k],
            counts[7 * k],
            counts[7 * k + 1],
            counts[7 * k + 2],
            counts[7 * k + 3],
            counts[7 * k + 4],
            counts[7 * k + 5] != 0,
            counts[7 * k + 6] != 0};
    start = end + 1;
    if (e.relative_file != "snapshots/" + snapshot_filename(k) ||
        !fs::is_regular_file(directory_ / e.relative_file))
      throw StateMismatch("checkpoint: snapshot " + std::to_string(k) + " ('" +
                          (directory_ / e.relative_file).string() +
                          "') is not in the results directory");
    entries.push_back(std::move(e));
  }
  entries_ = std::move(entries);
  if (!entries_.empty())
    write_index();
}

void ParticleSnapshotSeries::write_index() const {
  // Two temporal collections, "particles" and "bonds", rather than one spatial collection per
  // step: ParaView's XDMF Reader then names the blocks "particles" and "bonds" at every time
  // (with a spatial collection per step it appends "[k]" at step k, which breaks Extract Block
  // selections as the time changes), and Xdmf3ReaderT keeps them as two blocks as well.
  std::ostringstream particles;
  std::ostringstream bonds;
  std::ostringstream meshes;
  bool any_bonds = false, any_mesh = false;
  for (const Entry& e : entries_) {
    const std::string n = std::to_string(e.n_particles);
    const std::string m = std::to_string(e.n_bonds);
    const auto item = [&](const char* dataset, const std::string& dims, const char* number_type,
                          int precision) {
      return data_item(e.relative_file, dataset, dims, number_type, precision);
    };
    const auto attribute = [&](const char* name, const char* type, const char* center,
                               const std::string& data) {
      return std::string("        <Attribute Name=\"") + name + "\" AttributeType=\"" + type +
             "\" Center=\"" + center + "\">\n          " + data + "\n        </Attribute>\n";
    };
    const std::string time = "        <Time Value=\"" + format_double(e.time_s) + "\"/>\n";
    const std::string geometry = "        <Geometry GeometryType=\"XYZ\">\n          " +
                                 item("positions", n + " 3", "Float", 8) +
                                 "\n        </Geometry>\n";

    particles << "      <Grid Name=\"particles\" GridType=\"Uniform\">\n"
              << "        <!-- snapshot step " << e.step << " -->\n"
              << time << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
              << "\" NodesPerElement=\"1\">\n          " << item("particle_id", n, "UInt", 4)
              << "\n        </Topology>\n"
              << geometry
              << attribute("displacement", "Vector", "Node",
                           item("displacements", n + " 3", "Float", 8))
              << attribute("radius", "Scalar", "Node", item("radius", n, "Float", 8))
              << attribute("particle_id", "Scalar", "Node", item("particle_id", n, "UInt", 4))
              << "      </Grid>\n";

    if (e.n_mesh_cells > 0) {
      any_mesh = true;
      const std::string P = std::to_string(e.n_mesh_points), H = std::to_string(e.n_mesh_cells);
      meshes << "      <Grid Name=\"mesh\" GridType=\"Uniform\">\n"
             << "        <!-- snapshot step " << e.step << " -->\n"
             << time << "        <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"" << H
             << "\">\n          " << item("mesh_hexahedra", H + " 8", "UInt", 4)
             << "\n        </Topology>\n"
             << "        <Geometry GeometryType=\"XYZ\">\n          "
             << item("mesh_positions", P + " 3", "Float", 8) << "\n        </Geometry>\n"
             << attribute("displacement", "Vector", "Node",
                          item("mesh_displacements", P + " 3", "Float", 8));
      if (e.mesh_weight)
        meshes << attribute("weight", "Scalar", "Node", item("mesh_weight", P, "Float", 8));
      if (e.mesh_stress)
        for (const char* name : mesh_stress_names)
          meshes << attribute(name, "Scalar", "Cell",
                              item((std::string("mesh_") + name).c_str(), H, "Float", 8));
      meshes << "      </Grid>\n";
    }
    // A grid without cells upsets the readers: a snapshot without bonds has none in the index.
    if (e.n_bonds == 0)
      continue;
    any_bonds = true;
    bonds << "      <Grid Name=\"bonds\" GridType=\"Uniform\">\n"
          << "        <!-- snapshot step " << e.step << " -->\n"
          << time << "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << m
          << "\" NodesPerElement=\"2\">\n          " << item("bonds", m + " 2", "UInt", 4)
          << "\n        </Topology>\n"
          << geometry;
    for (const char* name : {"bond_state", "bond_class", "bond_interlaminar"})
      bonds << attribute(name, "Scalar", "Cell", item(name, m, "UChar", 1));
    bonds << "      </Grid>\n";
  }

  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<!-- Particle snapshots written by fdem (common/particle_snapshot.h). Two time series "
       "over\n"
    << "     the same points: 'particles' (Polyvertex) and 'bonds' (Polyline, 2 nodes a cell).\n"
    << "     SI units. bond_state: 0 intact, 1 broken in tension, 2 broken in shear.\n"
    << "     bond_class: 0 xx, 1 yy, 2 zz, 3 xy, 4 xz, 5 yz. Open in ParaView with the\n"
    << "     \"XDMF Reader\" (or Xdmf3ReaderT); Xdmf3ReaderS merges the two series into one. -->\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
    << particles.str() << "    </Grid>\n";
  if (any_bonds)
    x << "    <Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
      << bonds.str() << "    </Grid>\n";
  if (any_mesh)
    x << "    <Grid Name=\"mesh\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
      << meshes.str() << "    </Grid>\n";
  x << "  </Domain>\n"
    << "</Xdmf>\n";
  write_file_atomically(index_path(), x.str());
}

} // namespace fdem
