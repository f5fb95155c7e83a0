#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace fdem {

/// Thrown for anything the user supplied that cannot be used: an entry out of range, a file that
/// cannot be read, elastic constants that are not admissible, a material a lattice cannot
/// represent. The message names the entry and the value; the command line turns it into a
/// non-zero exit before any result is written.
///
/// The engine (dem/, coupling/) does not know how its user spelled a quantity: it names one by a
/// key in braces, "{joint.pitch} = 0.009 m: ...". what() reads the key's plain name there
/// ("pitch = 0.009 m: ..."), and a front end spells the keys its own way with named_as() (fdem
/// run: the scene's entries, "Joint/pitch = 0.009 m: ...", apps/input/engine_names.h). A key is
/// lower case letters, digits, '_' and '.'; other braces stay as they are.
class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& message)
      : std::runtime_error(named(message, {}))
      , raw_(message) {}

  /// The message as thrown, keys and all.
  const std::string& raw() const { return raw_; }
  /// The message with each {key} spelled name(key); where that is empty, the key's plain name.
  std::string named_as(const std::function<std::string(const std::string&)>& name) const {
    return named(raw_, name);
  }

  /// The key's last part, '_' read as a space: "joint.bolt_rows" -> "bolt rows".
  static std::string plain_name(const std::string& key) {
    std::string s = key.substr(key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1);
    for (char& c : s)
      if (c == '_')
        c = ' ';
    return s;
  }

private:
  static bool key_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
  }
  static std::string named(const std::string& raw,
                           const std::function<std::string(const std::string&)>& name) {
    std::string out;
    std::size_t pos = 0;
    while (pos < raw.size()) {
      const std::size_t open = raw.find('{', pos);
      const std::size_t close = open == std::string::npos ? open : raw.find('}', open);
      if (close == std::string::npos) {
        out += raw.substr(pos);
        break;
      }
      const std::string key = raw.substr(open + 1, close - open - 1);
      bool is_key = !key.empty();
      for (const char c : key)
        is_key = is_key && key_char(c);
      out += raw.substr(pos, open - pos);
      if (is_key) {
        const std::string spelled = name ? name(key) : std::string();
        out += spelled.empty() ? plain_name(key) : spelled;
      } else {
        out += raw.substr(open, close - open + 1);
      }
      pos = close + 1;
    }
    return out;
  }

  std::string raw_;
};

} // namespace fdem
