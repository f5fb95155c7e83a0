#include "apps/input/parameter_file.h"

#include "common/errors.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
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

// One line of a parameter file with its includes inlined, and where it came from.
struct SourceLine {
  std::string text;
  fs::path file;
  std::size_t line; ///< 1-based, in `file`
};

// Inlines `include X`, X relative to the file that names it, recursively (deal.II would resolve a
// nested include relative to the working directory). `chain`: the files being inlined, so that a
// file that includes itself is refused instead of recursing without end.
void inline_includes(const fs::path& file,
                     std::vector<SourceLine>& out,
                     std::vector<fs::path>& chain) {
  static const std::regex include_line(R"(^(\s*)include\s+(.+?)\s*$)");
  const std::string text = read_file_checked(file);
  chain.push_back(fs::weakly_canonical(file));
  std::istringstream in(text);
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::smatch m;
    const std::string code = line.substr(0, line.find('#'));
    if (!std::regex_match(code, m, include_line)) {
      out.push_back({line, file, number});
      continue;
    }
    fs::path target = m[2].str();
    if (target.is_relative())
      target = file.parent_path() / target;
    std::error_code ec;
    if (!fs::exists(target, ec))
      throw InputError("file '" + file.string() + "' includes '" + m[2].str() +
                       "', which does not exist (looked for '" + target.string() + "')");
    if (std::find(chain.begin(), chain.end(), fs::weakly_canonical(target)) != chain.end())
      throw InputError("file '" + file.string() + "' includes '" + m[2].str() +
                       "', which includes it again");
    inline_includes(target, out, chain);
  }
  chain.pop_back();
}

// deal.II names a bad line of the merged text by its number there: name its own file and line.
std::string with_origin(std::string message,
                        const std::vector<SourceLine>& lines,
                        const std::string& merged_name) {
  static const std::regex where(R"(Line <(\d+)> of file <([^>]*)>)");
  std::smatch m;
  if (std::regex_search(message, m, where) && m[2].str() == merged_name) {
    const std::size_t n = std::stoul(m[1].str());
    if (n >= 1 && n <= lines.size())
      message = m.prefix().str() + "Line <" + std::to_string(lines[n - 1].line) + "> of file <" +
                lines[n - 1].file.string() + ">" + m.suffix().str();
  }
  return message;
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
  std::vector<SourceLine> lines;
  std::vector<fs::path> chain;
  inline_includes(file, lines, chain);
  std::ostringstream text;
  for (const auto& l : lines)
    text << l.text << "\n";
  try {
    std::istringstream in(text.str());
    prm.parse_input(in, file.string(), "", /*skip_undefined=*/false);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError("in parameter file '" + file.string() +
                     "': " + with_origin(deal_ii_message(e), lines, file.string()));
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
