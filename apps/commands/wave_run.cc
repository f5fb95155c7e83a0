#include "apps/commands/wave_run.h"

#include "common/errors.h"

namespace fdem::app {

int run_wave(const input::SceneParameters&,
             const std::filesystem::path&,
             bool,
             std::chrono::steady_clock::time_point) {
  throw InputError("Scene/specimen = wave: under construction");
}

} // namespace fdem::app
