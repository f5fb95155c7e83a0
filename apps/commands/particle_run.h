#pragma once

#include "apps/input/scene_parameters.h"

#include <chrono>
#include <filesystem>

namespace fdem::app {

/// Scene/model = dem: the tension test of a plate or of a lap joint in the particle model. Writes
/// the results to `out`; with `resume`, goes on from out/checkpoint/ (run_checkpoints.h). Returns
/// the exit code: 0, 1 if the run was aborted, 128 + the signal if a signal interrupted it (after
/// a checkpoint).
int run_particle_test(const input::SceneParameters& scene,
                      const std::filesystem::path& out,
                      bool quiet,
                      std::chrono::steady_clock::time_point start,
                      bool resume = false);

} // namespace fdem::app
