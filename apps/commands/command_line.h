#pragma once

#include "apps/input/parameter_file.h"

#include <optional>
#include <string>
#include <vector>

namespace fdem::app {

/// The arguments of one command, after the command name: options are taken in any order, and
/// the first non-option is the file. Unknown options are refused by name.
class CommandLine {
public:
  /// `value_options`: options that take a value ("--radius"); `flags`: options that do not
  /// ("--json"). "--set" is always accepted and may repeat; "--help"/"-h" is always a flag.
  CommandLine(const std::vector<std::string>& args,
              const std::vector<std::string>& value_options,
              const std::vector<std::string>& flags);

  bool help() const { return help_; }
  bool flag(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  /// Parses the value of `name` as a double; InputError names the option and the text if not.
  std::optional<double> number(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }
  const std::vector<input::ParameterOverride>& overrides() const { return overrides_; }

private:
  bool help_ = false;
  std::vector<std::string> flags_set_;
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> positional_;
  std::vector<input::ParameterOverride> overrides_;
};

} // namespace fdem::app
