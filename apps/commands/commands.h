#pragma once

#include <string>
#include <vector>

namespace fdem::app {

/// Each command takes the arguments after its name and returns the process exit code. Bad input
/// throws fdem::InputError, which main() reports and turns into exit code 2.
int calibrate_command(const std::vector<std::string>& args);
int template_command(const std::vector<std::string>& args);
int run_command(const std::vector<std::string>& args);

extern const char* const calibrate_help;
extern const char* const template_help;
extern const char* const run_help;

} // namespace fdem::app
