#include "apps/commands/command_line.h"

#include "common/errors.h"

#include <algorithm>
#include <cmath>

namespace fdem::app {

CommandLine::CommandLine(const std::vector<std::string>& args,
                         const std::vector<std::string>& value_options,
                         const std::vector<std::string>& flags) {
  const auto is = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
    } else if (a == "--set" || is(value_options, a)) {
      if (i + 1 >= args.size())
        throw InputError("option " + a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--set")
        overrides_.push_back(input::ParameterOverride::parse(v));
      else
        values_.emplace_back(a, v);
    } else if (a.rfind("--set=", 0) == 0) {
      overrides_.push_back(input::ParameterOverride::parse(a.substr(6)));
    } else if (is(flags, a)) {
      flags_set_.push_back(a);
    } else if (a.size() > 1 && a[0] == '-') {
      throw InputError("unknown option '" + a + "' (see --help)");
    } else {
      positional_.push_back(a);
    }
  }
}

bool CommandLine::flag(const std::string& name) const {
  return std::find(flags_set_.begin(), flags_set_.end(), name) != flags_set_.end();
}

std::optional<std::string> CommandLine::value(const std::string& name) const {
  std::optional<std::string> result;
  for (const auto& [k, v] : values_)
    if (k == name)
      result = v; // the last one wins
  return result;
}

std::optional<double> CommandLine::number(const std::string& name) const {
  const auto text = value(name);
  if (!text)
    return std::nullopt;
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text->size() || !std::isfinite(x))
    throw InputError("option " + name + " = '" + *text + "' is not a number");
  return x;
}

} // namespace fdem::app
