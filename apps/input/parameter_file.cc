#include "apps/input/parameter_file.h"

#include "common/errors.h"

#include <deal.II/base/parameter_handler.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace fdem::input {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);)
    parts.push_back(trim(part));
  return parts;
}

// deal.II's exception text carries the file and line of deal.II's own source; the user needs only
// the "additional information" part, which print_info() gives.
std::string deal_ii_message(const std::exception& e) {
  if (const auto* d = dynamic_cast<const dealii::ExceptionBase*>(&e)) {
    std::ostringstream s;
    d->print_info(s);
    std::string text = s.str();
    // collapse deal.II's indented multi-line layout into one line
    text = std::regex_replace(text, std::regex("\\s+"), " ");
    return trim(text);
  }
  return e.what();
}

std::string read_file_checked(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError("parameter file '" + file.string() + "' does not exist");
  if (fs::is_directory(file, ec))
    throw InputError("parameter file '" + file.string() + "' is a directory, not a file");
  std::ifstream in(file);
  if (!in)
    throw InputError("cannot open parameter file '" + file.string() + "' for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Rewrites `include X` so that a relative X is taken relative to the including file.
std::string resolve_includes(const std::string& text, const fs::path& file) {
  static const std::regex include_line(R"(^(\s*)include\s+(.+?)\s*$)");
  std::istringstream in(text);
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    std::string code = line.substr(0, line.find('#'));
    if (std::regex_match(code, m, include_line)) {
      fs::path target = m[2].str();
      if (target.is_relative())
        target = file.parent_path() / target;
      std::error_code ec;
      if (!fs::exists(target, ec))
        throw InputError("file '" + file.string() + "' includes '" + m[2].str() +
                         "', which does not exist (looked for '" + target.string() + "')");
      out << m[1].str() << "include " << target.string() << "\n";
    } else {
      out << line << "\n";
    }
  }
  return out.str();
}

} // namespace

ParameterOverride ParameterOverride::parse(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--set '" + text + "': expected \"Section/entry=value\"");
  ParameterOverride o;
  o.text = text;
  o.value = trim(text.substr(eq + 1));
  auto path = split(text.substr(0, eq), '/');
  if (path.size() < 2 || path.back().empty())
    throw InputError("--set '" + text +
                     "': expected \"Section/entry=value\" (the entry must be inside a section)");
  o.entry = path.back();
  path.pop_back();
  o.subsections = path;
  return o;
}

void parse_parameter_file(dealii::ParameterHandler& prm,
                          const fs::path& file,
                          const std::vector<ParameterOverride>& overrides) {
  const std::string text = resolve_includes(read_file_checked(file), file);
  try {
    std::istringstream in(text);
    prm.parse_input(in, file.string(), "", /*skip_undefined=*/false);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError("in parameter file '" + file.string() + "': " + deal_ii_message(e));
  }

  for (const auto& o : overrides) {
    std::size_t entered = 0;
    try {
      for (const auto& s : o.subsections) {
        prm.enter_subsection(s);
        ++entered;
      }
      // enter_subsection() creates unknown subsections; an unknown entry is caught by set().
      prm.set(o.entry, o.value);
    } catch (const std::exception& e) {
      for (; entered > 0; --entered)
        prm.leave_subsection();
      throw InputError("--set '" + o.text + "': " + deal_ii_message(e));
    }
    for (; entered > 0; --entered)
      prm.leave_subsection();
  }

  try {
    prm.assert_that_entries_have_been_set();
  } catch (const std::exception& e) {
    throw InputError("in parameter file '" + file.string() + "': " + deal_ii_message(e));
  }
}

std::vector<std::string> top_level_subsections(const fs::path& file) {
  const std::string text = read_file_checked(file);
  std::vector<std::string> names;
  int depth = 0;
  std::istringstream in(text);
  static const std::regex subsection_line(R"(^\s*subsection\s+(.+?)\s*$)");
  static const std::regex end_line(R"(^\s*end\s*$)");
  static const std::regex include_line(R"(^\s*include\s+(.+?)\s*$)");
  for (std::string line; std::getline(in, line);) {
    const std::string code = line.substr(0, line.find('#'));
    std::smatch m;
    if (std::regex_match(code, m, subsection_line)) {
      if (depth == 0)
        names.push_back(m[1].str());
      ++depth;
    } else if (std::regex_match(code, end_line)) {
      --depth;
    } else if (depth == 0 && std::regex_match(code, m, include_line)) {
      fs::path target = m[1].str();
      if (target.is_relative())
        target = file.parent_path() / target;
      for (auto& n : top_level_subsections(target))
        names.push_back(n);
    }
  }
  return names;
}

} // namespace fdem::input
