#pragma once

#include "apps/input/scene_parameters.h"

#include <chrono>
#include <filesystem>

namespace fdem::app {

/// Scene/model = dem: the tension test of a plate or of a lap joint in the particle model. Writes
/// the results to `out`; returns the exit code (0, or 1 if the run was aborted).
int run_particle_test(const input::SceneParameters& scene,
                      const std::filesystem::path& out,
                      bool quiet,
                      std::chrono::steady_clock::time_point start);

} // namespace fdem::app
