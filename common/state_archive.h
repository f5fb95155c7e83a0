#pragma once

// The state of a run, for a checkpoint: named flat arrays (double, 64- and 32-bit integers,
// bytes), filled by each part of a model (save_state) and read back by the same part
// (restore_state). Plain memory here; common/checkpoint_file.h puts it into an HDF5 file.

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace fdem {

/// A checkpoint that does not fit the run resuming from it (an array missing, of another type or
/// size): the message names the array and both sizes.
class StateMismatch : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

class StateArchive {
public:
  using Array = std::variant<std::vector<double>,
                             std::vector<std::uint64_t>,
                             std::vector<std::uint32_t>,
                             std::vector<std::int32_t>,
                             std::vector<std::uint8_t>>;

  /// Stores a copy of `values` under `name` (replacing an earlier array of that name).
  template <class T>
  void put(const std::string& name, const std::vector<T>& values) {
    arrays_[name] = values;
  }
  void put(const std::string& name, double value) { put(name, std::vector<double>{value}); }
  void put(const std::string& name, std::uint64_t value) {
    put(name, std::vector<std::uint64_t>{value});
  }
  void put_string(const std::string& name, const std::string& text) {
    put(name, std::vector<std::uint8_t>(text.begin(), text.end()));
  }

  bool has(const std::string& name) const { return arrays_.count(name) > 0; }

  /// The array `name`, which must exist with element type T. Throws StateMismatch otherwise.
  template <class T>
  const std::vector<T>& get(const std::string& name) const {
    const auto it = arrays_.find(name);
    if (it == arrays_.end())
      throw StateMismatch("checkpoint: no array '" + name + "'");
    const auto* v = std::get_if<std::vector<T>>(&it->second);
    if (v == nullptr)
      throw StateMismatch("checkpoint: array '" + name + "' has another element type");
    return *v;
  }
  /// Copies the array `name` into `out`; with `expected_size` given, its size must be that.
  template <class T>
  void get(const std::string& name,
           std::vector<T>& out,
           std::size_t expected_size = std::size_t(-1)) const {
    const std::vector<T>& v = get<T>(name);
    if (expected_size != std::size_t(-1) && v.size() != expected_size)
      throw StateMismatch("checkpoint: array '" + name + "' has " + std::to_string(v.size()) +
                          " entries, this run has " + std::to_string(expected_size));
    out = v;
  }
  double get_double(const std::string& name) const { return scalar<double>(name); }
  std::uint64_t get_uint64(const std::string& name) const { return scalar<std::uint64_t>(name); }
  std::string get_string(const std::string& name) const {
    const auto& v = get<std::uint8_t>(name);
    return std::string(v.begin(), v.end());
  }

  const std::map<std::string, Array>& arrays() const { return arrays_; }
  void put_array(const std::string& name, Array a) { arrays_[name] = std::move(a); }

private:
  template <class T>
  T scalar(const std::string& name) const {
    const auto& v = get<T>(name);
    if (v.size() != 1)
      throw StateMismatch("checkpoint: '" + name + "' has " + std::to_string(v.size()) +
                          " entries, expected one");
    return v.front();
  }

  std::map<std::string, Array> arrays_;
};

} // namespace fdem
