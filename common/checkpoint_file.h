#pragma once

// A checkpoint on disk: a StateArchive as one HDF5 file, one 1-D dataset per array (its name the
// array's), and the root attribute "format" = checkpoint_format.

#include "common/state_archive.h"

#include <filesystem>

namespace fdem {

inline constexpr const char* checkpoint_format = "fdem checkpoint 1";

/// Writes `state` to `path` atomically: into `path`.partial, flushed to the disk, then renamed
/// over `path`, so a run killed while writing leaves the previous checkpoint whole. Throws
/// std::runtime_error naming the file and the HDF5 call if writing fails.
void write_checkpoint_file(const std::filesystem::path& path, const StateArchive& state);

/// Reads a checkpoint written by write_checkpoint_file. Throws std::runtime_error naming the file
/// if it is missing, not HDF5, not a checkpoint of this format, or holds an array of a type the
/// archive has no place for.
StateArchive read_checkpoint_file(const std::filesystem::path& path);

} // namespace fdem
