// fdem: the command line of the hybrid FEM-DEM framework. A thin executable: it reads the input
// and hands it to a command; every model lives in the libraries.
#include "apps/commands/commands.h"
#include "apps/input/engine_names.h"
#include "common/errors.h"

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace {

const char* const main_help =
    R"(usage: fdem COMMAND [options]       fdem COMMAND --help for a command's options

Hybrid finite-element / discrete-element framework for the strength and damage of FRP plates and
bolted lap joints (the 19-ball bonded-particle lattice of the reference paper, a deal.II continuum
far field, a bridging-domain handshake).

commands:
  run SCENE.prm        run a scene and write its results (summary.json, curves, snapshots,
                       plots): a plate's or a lap joint's tension test in the particle model, a
                       plate's elastic test in the continuum, a plate's or a lap joint's tension
                       test or the wave test in the hybrid model (particles where it breaks,
                       elements elsewhere)
  calibrate FILE.prm   contact stiffness of the lattice from a material's elastic constants
                       (the paper's Eq. 6 and 8), as a Table 2-like table or --json, and the
                       nine constants the lattice delivers beside the material's
  template scene|material
                       print a documented parameter file

exit status: 0 on success, 2 on bad input (the message names the entry and the value), 1 on any
other failure.
)";

} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << main_help;
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "run")
      return fdem::app::run_command(args);
    if (command == "calibrate")
      return fdem::app::calibrate_command(args);
    if (command == "template")
      return fdem::app::template_command(args);
    std::cerr << "fdem: unknown command '" << command << "' (see fdem --help)\n";
    return 2;
  } catch (const fdem::InputError& e) {
    std::cerr << "fdem " << command << ": error: " << e.named_as(fdem::input::entry_of_engine_key)
              << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fdem " << command << ": failed: " << e.what() << "\n";
    return 1;
  }
}
