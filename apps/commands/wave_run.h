#pragma once

#include "apps/input/scene_parameters.h"

#include <chrono>
#include <filesystem>

namespace fdem::app {

/// Scene/specimen = wave (Scene/model = hybrid): a bar whose middle is particles; a pulse sent from
/// the x = 0 end through the elements, the overlap, the particles, the second overlap and out.
/// Writes summary.json with the energy each overlap reflects (`reflected_energy_fraction`: the
/// first, from the elements into the particles) and the energies over time (energy.csv).
/// Returns the exit code. MPI must be initialised (run_hybrid does).
int run_wave(const input::SceneParameters& scene,
             const std::filesystem::path& out,
             bool quiet,
             std::chrono::steady_clock::time_point start);

} // namespace fdem::app
