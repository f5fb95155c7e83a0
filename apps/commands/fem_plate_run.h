#pragma once

#include "apps/input/scene_parameters.h"

#include <filesystem>

namespace fdem::app {

/// Scene/model = fem: a static elastic tension test of a plate in the continuum model; writes
/// summary.json and fem.h5 / fem.xdmf (displacement, stress) to `out`. Returns the exit code.
int run_fem_plate(const input::SceneParameters& scene,
                  const std::filesystem::path& scene_file,
                  const std::filesystem::path& out,
                  bool quiet);

} // namespace fdem::app
