#pragma once

// HDF5 plumbing of common/ (the particle snapshots, the checkpoints): errors that name the file,
// the call and HDF5's reason; identifiers closed on scope exit; datasets and attributes written
// whole. Include only from .cc files of common/: it includes hdf5.h (Debian's OpenMPI build, the
// one deal.II links).

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <hdf5.h>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

namespace fdem::hdf5 {

// HDF5 prints its whole error stack to stderr by default. We report the failure ourselves, in an
// exception that names the file, the call and HDF5's innermost reason, so the printing is off while
// we work and the caller's setting (deal.II shares the library) is restored afterwards.
class QuietHdf5Errors {
public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The deepest entry of the current error stack: where the failure started, usually the one that
// says "No such file or directory" or "disk full".
inline std::string innermost_hdf5_error() {
  std::string message;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc != nullptr)
          *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &message);
  H5Eclear2(H5E_DEFAULT);
  return message.empty() ? "no detail from HDF5" : message;
}

// One HDF5 file being written: names it in every error.
class Hdf5Writer {
public:
  explicit Hdf5Writer(std::filesystem::path path)
      : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& call) const {
    throw std::runtime_error("HDF5 " + call + " failed for '" + path_.string() +
                             "': " + innermost_hdf5_error());
  }
  hid_t check(hid_t id, const std::string& call) const {
    if (id < 0)
      fail(call);
    return id;
  }
  void check_status(herr_t status, const std::string& call) const {
    if (status < 0)
      fail(call);
  }
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

// An HDF5 identifier that is closed when it goes out of scope.
class Hid {
public:
  Hid(hid_t id, herr_t (*closer)(hid_t))
      : id_(id)
      , close_(closer) {}
  ~Hid() {
    if (id_ >= 0)
      close_(id_);
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  hid_t get() const { return id_; }
  /// Closes now, so that a failure (a file that cannot be flushed) is reported, not swallowed.
  void close(const Hdf5Writer& w, const char* call) {
    const hid_t id = std::exchange(id_, -1);
    w.check_status(close_(id), call);
  }

private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline void write_string_attribute(const Hdf5Writer& w,
                                   hid_t object,
                                   const char* name,
                                   const std::string& value) {
  Hid type(w.check(H5Tcopy(H5T_C_S1), "H5Tcopy"), H5Tclose);
  w.check_status(H5Tset_size(type.get(), value.size() + 1), "H5Tset_size");
  w.check_status(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "H5Tset_strpad");
  Hid space(w.check(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
  const std::string call = std::string("H5Acreate2(") + name + ")";
  Hid attr(
      w.check(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), call),
      H5Aclose);
  w.check_status(H5Awrite(attr.get(), type.get(), value.c_str()), call);
}

template <typename T>
void write_scalar_attribute(
    const Hdf5Writer& w, hid_t object, const char* name, hid_t file_type, hid_t mem_type, T value) {
  Hid space(w.check(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
  const std::string call = std::string("H5Acreate2(") + name + ")";
  Hid attr(
      w.check(H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), call),
      H5Aclose);
  w.check_status(H5Awrite(attr.get(), mem_type, &value), std::string("H5Awrite(") + name + ")");
}

// A contiguous dataset of `rows` x `columns` (columns == 0: one dimension), written whole.
template <typename T>
void write_dataset(const Hdf5Writer& w,
                   hid_t file,
                   const char* name,
                   const std::vector<T>& data,
                   std::size_t rows,
                   std::size_t columns,
                   hid_t file_type,
                   hid_t mem_type,
                   const std::string& description) {
  const hsize_t dims[2] = {hsize_t(rows), hsize_t(columns)};
  Hid space(w.check(H5Screate_simple(columns == 0 ? 1 : 2, dims, nullptr), "H5Screate_simple"),
            H5Sclose);
  const std::string where = std::string("(") + name + ")";
  Hid set(
      w.check(H5Dcreate2(file, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              "H5Dcreate2" + where),
      H5Dclose);
  if (!data.empty()) // an empty vector may have no buffer; there is nothing to write then
    w.check_status(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                   "H5Dwrite" + where);
  write_string_attribute(w, set.get(), "description", description);
}

// Flushes a closed file's data to the disk, so that the rename that follows publishes a complete
// file even across a power cut (the same guarantee write_file_atomically gives the index).
inline void sync_to_disk(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string reason = std::strerror(errno);
    if (fd >= 0)
      ::close(fd);
    throw std::runtime_error("cannot flush '" + path.string() + "' to disk: " + reason);
  }
  ::close(fd);
}

} // namespace fdem::hdf5
