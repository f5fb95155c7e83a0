#include "apps/commands/command_line.h"
#include "apps/commands/commands.h"
#include "apps/input/scene_parameters.h"
#include "common/errors.h"

#include <deal.II/base/parameter_handler.h>

#include <iostream>

namespace fdem::app {

const char* const template_help =
    R"(usage: fdem template scene|material [--describe]

Prints a documented parameter file: every entry with its default and its help text, in the order
they are declared. Save it, edit it, and pass it to `fdem run` (a scene) or `fdem calibrate`.

options:
  --describe   every entry with its help text and its allowed values (deal.II's Description
               style: not a parameter file)
  -h, --help   this text
)";

int template_command(const std::vector<std::string>& args) {
  const CommandLine cl(args, {}, {"--describe"});
  if (cl.help()) {
    std::cout << template_help;
    return 0;
  }
  if (cl.positional().size() != 1)
    throw InputError("template needs one of: scene, material (see fdem template --help)");
  const std::string what = cl.positional().front();
  dealii::ParameterHandler prm;
  if (what == "scene")
    input::SceneParameters::declare_parameters(prm);
  else if (what == "material")
    input::MaterialParameters::declare_parameters(prm);
  else
    throw InputError("template '" + what + "' is not known: use scene or material");
  prm.print_parameters(std::cout, (cl.flag("--describe") ? dealii::ParameterHandler::Description
                                                         : dealii::ParameterHandler::PRM) |
                                      dealii::ParameterHandler::KeepDeclarationOrder);
  return 0;
}

} // namespace fdem::app
