#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace fdem::input {

/// One `--set "Section/entry=value"` from the command line.
struct ParameterOverride {
  std::vector<std::string> subsections; ///< "Material/Elastic constants/E1" -> {"Material", ...}
  std::string entry;
  std::string value;
  std::string text; ///< as typed, for messages

  /// Parses "Section/entry=value"; throws InputError quoting the text when it has no '=' or no
  /// section.
  static ParameterOverride parse(const std::string& text);
};

/// Reads a .prm file into a ParameterHandler whose entries are already declared, then applies the
/// overrides. Everything a user can get wrong is refused here, before any work, with an InputError
/// that names the file, the entry and the value: a missing file, an unknown entry or subsection, a
/// value outside its pattern, a mandatory entry left unset.
///
/// `include FILE` lines are resolved relative to the directory of the including file (deal.II
/// alone would resolve them against the working directory), so scenes can include
/// `materials/extren500.prm` wherever they are run from.
void parse_parameter_file(dealii::ParameterHandler& prm,
                          const std::filesystem::path& file,
                          const std::vector<ParameterOverride>& overrides = {});

/// Names of the subsections opened at the top level of a .prm file (after includes), used to tell
/// a material file (only `Material`) from a scene file (has `Scene`).
std::vector<std::string> top_level_subsections(const std::filesystem::path& file);

} // namespace fdem::input
