#include "apps/input/parameter_file.h"

#include "common/errors.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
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

// Runs of white space as one blank, none at either end. (By hand: std::regex recurses once per
// character matched and overflows the stack on a long line.)
std::string collapse_whitespace(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  bool blank = false;
  for (const char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      blank = !out.empty();
      continue;
    }
    if (blank)
      out += ' ';
    blank = false;
    out += c;
  }
  return out;
}

// Words longer than 120 characters (a runaway value, a name pasted from binary) cut to their first
// 60 and their length, so that a message stays readable.
std::string shorten_long_words(const std::string& s) {
  constexpr std::size_t longest = 120, kept = 60;
  std::string out;
  std::size_t start = 0;
  while (start < s.size()) {
    std::size_t end = s.find(' ', start);
    if (end == std::string::npos)
      end = s.size();
    const std::size_t n = end - start;
    if (n > longest)
      out += s.substr(start, kept) + "...(" + std::to_string(n) + " characters)";
    else
      out += s.substr(start, n);
    if (end < s.size())
      out += ' ';
    start = end + 1;
  }
  return out;
}

// The statement of a .prm line (comment removed, trimmed) if it is `keyword rest`; the rest,
// trimmed, in `rest`. "end" has no rest.
bool statement(const std::string& line, const std::string& keyword, std::string& rest) {
  const std::string code = trim(line.substr(0, line.find('#')));
  if (code.compare(0, keyword.size(), keyword) != 0)
    return false;
  if (code.size() == keyword.size()) {
    rest.clear();
    return true;
  }
  if (!std::isspace(static_cast<unsigned char>(code[keyword.size()])))
    return false;
  rest = trim(code.substr(keyword.size()));
  return true;
}

// deal.II's exception text carries the file and line of deal.II's own source; the user needs only
// the "additional information" part, which print_info() gives.
std::string deal_ii_message(const std::exception& e) {
  if (const auto* d = dynamic_cast<const dealii::ExceptionBase*>(&e)) {
    std::ostringstream s;
    d->print_info(s);
    // collapse deal.II's indented multi-line layout into one line
    return shorten_long_words(collapse_whitespace(s.str()));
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
  const std::string text = read_file_checked(file);
  chain.push_back(fs::weakly_canonical(file));
  std::istringstream in(text);
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::string named;
    if (!statement(line, "include", named) || named.empty()) {
      out.push_back({line, file, number});
      continue;
    }
    fs::path target = named;
    if (target.is_relative())
      target = file.parent_path() / target;
    std::error_code ec;
    if (!fs::exists(target, ec))
      throw InputError("file '" + file.string() + "' includes '" + named +
                       "', which does not exist (looked for '" + target.string() + "')");
    if (std::find(chain.begin(), chain.end(), fs::weakly_canonical(target)) != chain.end())
      throw InputError("file '" + file.string() + "' includes '" + named +
                       "', which includes it again");
    inline_includes(target, out, chain);
  }
  chain.pop_back();
}

// deal.II names a bad line of the merged text by its number there: name its own file and line.
std::string with_origin(std::string message,
                        const std::vector<SourceLine>& lines,
                        const std::string& merged_name) {
  const std::string head = "Line <", mid = "> of file <" + merged_name + ">";
  const std::size_t at = message.find(head);
  if (at == std::string::npos)
    return message;
  const std::size_t digits = at + head.size();
  std::size_t end = digits;
  while (end < message.size() && end - digits < 18 &&
         std::isdigit(static_cast<unsigned char>(message[end])))
    ++end;
  if (end == digits || message.compare(end, mid.size(), mid) != 0)
    return message;
  const std::size_t n = std::stoul(message.substr(digits, end - digits));
  if (n >= 1 && n <= lines.size())
    message = message.substr(0, at) + "Line <" + std::to_string(lines[n - 1].line) + "> of file <" +
              lines[n - 1].file.string() + ">" + message.substr(end + mid.size());
  return message;
}

// An entry set twice in one file is refused (which of the two was meant?), naming both lines; a
// file that sets an entry its include sets too overrides it, as a scene may its material's.
void refuse_entries_set_twice(const std::vector<SourceLine>& lines) {
  std::vector<std::string> path;
  std::map<std::pair<fs::path, std::string>, std::size_t> first; // (file, Section/entry) -> line
  for (const auto& l : lines) {
    std::string rest;
    if (statement(l.text, "subsection", rest)) {
      path.push_back(collapse_whitespace(rest));
    } else if (statement(l.text, "end", rest) && rest.empty()) {
      if (!path.empty())
        path.pop_back();
    } else if (statement(l.text, "set", rest) && rest.find('=') != std::string::npos) {
      std::string key;
      for (const auto& p : path)
        key += p + "/";
      key += collapse_whitespace(rest.substr(0, rest.find('=')));
      const auto [it, inserted] = first.emplace(std::make_pair(l.file, key), l.line);
      if (!inserted)
        throw InputError("in parameter file '" + l.file.string() + "': " + key +
                         " is set twice, on lines " + std::to_string(it->second) + " and " +
                         std::to_string(l.line) + ": keep one");
    }
  }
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
  refuse_entries_set_twice(lines);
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
  for (std::string line; std::getline(in, line);) {
    std::string rest;
    if (statement(line, "subsection", rest)) {
      if (depth == 0)
        names.push_back(rest);
      ++depth;
    } else if (statement(line, "end", rest) && rest.empty()) {
      --depth;
    } else if (depth == 0 && statement(line, "include", rest) && !rest.empty()) {
      fs::path target = rest;
      if (target.is_relative())
        target = file.parent_path() / target;
      for (auto& n : top_level_subsections(target))
        names.push_back(n);
    }
  }
  return names;
}

} // namespace fdem::input
