#pragma once

#include "common/state_archive.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fdem {

/// The continuum's mesh at one time, for a hybrid run's snapshots: P vertices, H hexahedra (8
/// vertex indices each, in XDMF's (VTK's) order: the bottom face counter-clockwise, then the top).
/// Empty (no points): no mesh.
struct MeshSnapshot {
  std::vector<double> positions;        ///< 3P, current (reference + displacement)
  std::vector<double> displacements;    ///< 3P
  std::vector<double> weight;           ///< P: the continuum's bridging weight, or empty
  std::vector<std::uint32_t> hexahedra; ///< 8H
  std::vector<double> stress;           ///< 6H (xx, yy, zz, yz, xz, xy) at each cell's centre, Pa

  std::size_t n_points() const { return positions.size() / 3; }
  std::size_t n_cells() const { return hexahedra.size() / 8; }
};

/// One state of the particle model, as plain arrays in SI units (m, s). N particles, M bonds.
/// Vectors are xyz interleaved: particle p's current x is positions[3p].
struct ParticleSnapshot {
  double time_s = 0.0;
  std::uint64_t step = 0;
  std::vector<double> positions;             ///< 3N, current configuration
  std::vector<double> displacements;         ///< 3N, current minus reference position
  std::vector<double> radii;                 ///< N
  std::vector<std::uint32_t> bond_particles; ///< 2M: i, j of each bond (0-based particle indices)
  std::vector<std::uint8_t> bond_state; ///< M: 0 intact, 1 broken in tension, 2 broken in shear
  std::vector<std::uint8_t> bond_class; ///< M: 0 xx, 1 yy, 2 zz, 3 xy, 4 xz, 5 yz
  std::vector<std::uint8_t> bond_interlaminar; ///< M: 1 if the bond crosses a lamina interface
  MeshSnapshot mesh;                           ///< a hybrid run's continuum (empty otherwise)
};

/// Checks that the arrays of `snapshot` fit together (3N, 3N, N, 2M, M, M, M), that every bond
/// names a particle that exists, that the codes are in range and that the time is finite. Throws
/// std::invalid_argument naming the array and the sizes or the value otherwise.
void check_consistent(const ParticleSnapshot& snapshot);

/// A time series of particle snapshots that ParaView opens as one animated data set.
///
/// Files, for `DIR` and `basename` (default "particles"):
///   DIR/snapshots/<basename>_00000.h5, _00001.h5, ...   one HDF5 file per write()
///   DIR/<basename>.xdmf                                  the index: open this one in ParaView
///
/// Each .h5 holds
///   /positions          N x 3 float64, m (current)
///   /displacements      N x 3 float64, m
///   /radius             N     float64, m
///   /particle_id        N     uint32, 0..N-1 (the Polyvertex connectivity; the index /bonds uses)
///   /bonds              M x 2 uint32, particle indices i, j
///   /bond_state         M     uint8, 0 intact, 1 broken in tension, 2 broken in shear
///   /bond_class         M     uint8, 0 xx, 1 yy, 2 zz, 3 xy, 4 xz, 5 yz
///   /bond_interlaminar  M     uint8, 0 or 1
/// and, with a mesh, /mesh_positions, /mesh_displacements (P x 3 float64, m), /mesh_weight (P),
/// /mesh_hexahedra (H x 8 uint32), /mesh_stress_xx_Pa ... /mesh_stress_xy_Pa (H float64),
/// and the root attributes time_s (float64) and step (uint64). Every dataset carries a text
/// attribute "description" with its unit or the meaning of its codes, for h5dump readers.
///
/// The index is XDMF 3 with two temporal collections over the same points (both grids reference
/// the one /positions dataset of a snapshot; nothing is copied), one member per snapshot:
///   "particles"  Polyvertex topology, one vertex cell per particle (connectivity /particle_id:
///                ParaView's Xdmf3 readers make no cells without it, and a grid without cells
///                shows nothing); point attributes displacement (Vector, m), radius (Scalar, m)
///                and particle_id
///   "bonds"      Polyline topology with NodesPerElement 2, one line cell per bond; cell attributes
///                bond_state, bond_class, bond_interlaminar (Scalar, uint8)
/// and, for a hybrid run, a third over the continuum's own points:
///   "mesh"       Hexahedron topology in the current shape; point attributes displacement (Vector,
///                m) and weight (the bridging alpha), cell attributes stress_xx_Pa ...
///                stress_xy_Pa
/// Why separate temporal collections rather than a spatial collection per time step (both tried
/// with ParaView 5.11): with a collection per step, the "XDMF Reader" names the blocks
/// "particles[k]" at step k, so an Extract Block selection is lost when the time changes; with two
/// series the blocks are "particles" and "bonds" at every time. Open the index with the "XDMF
/// Reader" (recommended) or Xdmf3ReaderT: both give a two-block data set with one time step per
/// snapshot. Xdmf3ReaderS (what `OpenDataFile` picks) reads the same times but merges both grids
/// into one partitioned data set. A snapshot with no bonds has no member in "bonds" (an empty
/// grid upsets the readers), and a series without any bonds has no "bonds" collection.
/// Typical use: Extract Block "/Root/particles", Glyph (Sphere, scale array radius, scale factor
/// 2); Extract Block "/Root/bonds", Threshold bond_state in [1, 2] to see the cracks.
///
/// write() is safe against a run killed half way: the .h5 goes to a temporary name and is renamed
/// into place once closed, and the index is then rewritten whole and atomically
/// (write_file_atomically), so ParaView never sees an index that names a missing or partial file.
/// Rewriting the index costs about 2 kB per snapshot so far, which is negligible for the hundreds
/// of snapshots a run writes.
///
/// A new series always starts at k = 0 and overwrites what is there; the index lists only the
/// snapshots of this series (stale .h5 files of an earlier, longer run in the same directory stay
/// on disk but are not referenced).
///
/// Times must be finite and strictly increasing (ParaView keys its time steps on them). HDF5 is
/// used serially through its C API; this is the OpenMPI build that deal.II links, and it needs no
/// MPI_Init for one process writing its own files.
class ParticleSnapshotSeries {
public:
  /// `basename` may hold only letters, digits, '_', '-' and '.', since it becomes part of file
  /// names and XML. Throws std::invalid_argument otherwise. Creates nothing until the first write.
  explicit ParticleSnapshotSeries(std::filesystem::path directory,
                                  std::string basename = "particles");

  /// Writes snapshot number size() and rewrites the index. Throws std::invalid_argument for
  /// inconsistent arrays or a time not after the previous one (nothing is written then), and
  /// std::runtime_error naming the file and the HDF5 call if writing fails.
  void write(const ParticleSnapshot& snapshot);

  /// Number of snapshots written so far.
  std::size_t size() const { return entries_.size(); }

  /// The series so far, for a checkpoint (its files stay on disk), under `prefix`.
  void save_state(StateArchive& a, const std::string& prefix) const;
  /// A resumed run's series: the snapshots of the checkpoint's series, its index rewritten to
  /// list just those (a snapshot the interrupted run wrote after its checkpoint is dropped and
  /// written again). Throws StateMismatch if a listed file is missing.
  void restore_state(const StateArchive& a, const std::string& prefix);

  /// DIR/<basename>.xdmf
  std::filesystem::path index_path() const;
  /// DIR/snapshots/<basename>_<k>.h5, k zero-padded to 5 digits.
  std::filesystem::path snapshot_path(std::size_t k) const;

private:
  struct Entry {
    std::string relative_file; ///< relative to the index's directory, as the index names it
    double time_s;
    std::uint64_t step;
    std::size_t n_particles;
    std::size_t n_bonds;
    std::size_t n_mesh_points = 0, n_mesh_cells = 0;
    bool mesh_weight = false, mesh_stress = false;
  };

  std::string snapshot_filename(std::size_t k) const;
  void write_index() const;

  std::filesystem::path directory_;
  std::string basename_;
  std::vector<Entry> entries_;
};

} // namespace fdem
