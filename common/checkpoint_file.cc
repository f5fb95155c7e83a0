#include "common/checkpoint_file.h"

#include "common/hdf5_support.h"

#include <system_error>

namespace fdem {

namespace fs = std::filesystem;
using namespace hdf5;

namespace {

struct Hdf5Types {
  hid_t file, memory;
};
Hdf5Types types_of(const std::vector<double>&) {
  return {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE};
}
Hdf5Types types_of(const std::vector<std::uint64_t>&) {
  return {H5T_STD_U64LE, H5T_NATIVE_UINT64};
}
Hdf5Types types_of(const std::vector<std::uint32_t>&) {
  return {H5T_STD_U32LE, H5T_NATIVE_UINT32};
}
Hdf5Types types_of(const std::vector<std::int32_t>&) {
  return {H5T_STD_I32LE, H5T_NATIVE_INT32};
}
Hdf5Types types_of(const std::vector<std::uint8_t>&) {
  return {H5T_STD_U8LE, H5T_NATIVE_UINT8};
}

hid_t file_access(const Hdf5Writer& w) {
  const hid_t fapl = w.check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate(H5P_FILE_ACCESS)");
#if H5_VERSION_GE(1, 10, 7)
  // One process writes and reads its own file; file systems without flock would make it fail.
  w.check_status(H5Pset_file_locking(fapl, false, true), "H5Pset_file_locking");
#endif
  return fapl;
}

template <class T>
void read_into(
    const Hdf5Writer& r, hid_t set, const std::string& name, std::size_t n, StateArchive& out) {
  std::vector<T> v(n);
  if (n > 0)
    r.check_status(H5Dread(set, types_of(v).memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
                   "H5Dread(" + name + ")");
  out.put(name, v);
}

} // namespace

void write_checkpoint_file(const fs::path& path, const StateArchive& state) {
  fs::path partial = path;
  partial += ".partial";
  const Hdf5Writer w(partial);
  {
    const QuietHdf5Errors quiet;
    Hid fapl(file_access(w), H5Pclose);
    Hid file(
        w.check(H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "H5Fcreate"),
        H5Fclose);
    write_string_attribute(w, file.get(), "format", checkpoint_format);
    for (const auto& [name, array] : state.arrays())
      std::visit(
          [&](const auto& v) {
            const Hdf5Types t = types_of(v);
            write_dataset(w, file.get(), name.c_str(), v, v.size(), 0, t.file, t.memory,
                          "state of the run (fdem run --resume)");
          },
          array);
    file.close(w, "H5Fclose");
  }
  sync_to_disk(partial);
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec)
    throw std::runtime_error("cannot rename '" + partial.string() + "' to '" + path.string() +
                             "': " + ec.message());
}

StateArchive read_checkpoint_file(const fs::path& path) {
  const Hdf5Writer r(path);
  if (!fs::is_regular_file(path))
    throw std::runtime_error("checkpoint '" + path.string() + "' does not exist");
  const QuietHdf5Errors quiet;
  Hid fapl(file_access(r), H5Pclose);
  Hid file(r.check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), "H5Fopen"), H5Fclose);
  // The format attribute.
  {
    if (H5Aexists(file.get(), "format") <= 0)
      throw std::runtime_error("'" + path.string() + "' is not an fdem checkpoint (no format)");
    Hid attr(r.check(H5Aopen(file.get(), "format", H5P_DEFAULT), "H5Aopen(format)"), H5Aclose);
    Hid type(r.check(H5Aget_type(attr.get()), "H5Aget_type(format)"), H5Tclose);
    const std::size_t size = H5Tget_size(type.get());
    std::string text(size, '\0');
    if (size == 0 || size > 256)
      throw std::runtime_error("'" + path.string() + "': unreadable checkpoint format");
    r.check_status(H5Aread(attr.get(), type.get(), text.data()), "H5Aread(format)");
    text.resize(text.find('\0') == std::string::npos ? text.size() : text.find('\0'));
    if (text != checkpoint_format)
      throw std::runtime_error("'" + path.string() + "' is a checkpoint of format '" + text +
                               "'; this fdem reads '" + checkpoint_format + "'");
  }
  H5G_info_t info;
  r.check_status(H5Gget_info(file.get(), &info), "H5Gget_info");
  StateArchive out;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len =
        H5Lget_name_by_idx(file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0)
      r.fail("H5Lget_name_by_idx");
    std::string name(std::size_t(len) + 1, '\0');
    H5Lget_name_by_idx(file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(std::size_t(len));
    Hid set(r.check(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), "H5Dopen2(" + name + ")"),
            H5Dclose);
    Hid space(r.check(H5Dget_space(set.get()), "H5Dget_space(" + name + ")"), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    Hid type(r.check(H5Dget_type(set.get()), "H5Dget_type(" + name + ")"), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type.get());
    const std::size_t size = H5Tget_size(type.get());
    const bool is_signed = cls == H5T_INTEGER && H5Tget_sign(type.get()) == H5T_SGN_2;
    if (n < 0)
      r.fail("H5Sget_simple_extent_npoints(" + name + ")");
    const auto count = static_cast<std::size_t>(n);
    if (cls == H5T_FLOAT && size == 8)
      read_into<double>(r, set.get(), name, count, out);
    else if (cls == H5T_INTEGER && size == 8 && !is_signed)
      read_into<std::uint64_t>(r, set.get(), name, count, out);
    else if (cls == H5T_INTEGER && size == 4 && !is_signed)
      read_into<std::uint32_t>(r, set.get(), name, count, out);
    else if (cls == H5T_INTEGER && size == 4 && is_signed)
      read_into<std::int32_t>(r, set.get(), name, count, out);
    else if (cls == H5T_INTEGER && size == 1 && !is_signed)
      read_into<std::uint8_t>(r, set.get(), name, count, out);
    else
      throw std::runtime_error("'" + path.string() + "': dataset '" + name +
                               "' has a type a checkpoint does not hold");
  }
  return out;
}

} // namespace fdem
