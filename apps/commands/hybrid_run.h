#pragma once

#include "apps/commands/particle_setup.h"
#include "apps/input/scene_parameters.h"
#include "coupling/handshake.h"
#include "coupling/hybrid_plate.h"
#include "fem/elasticity_solver.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>

namespace fdem::app {

/// What the hybrid model takes from a scene beyond the particle model's: the continuum's
/// constants (both sets), the plate's particle region, overlap and mesh, the handshake's kind.
struct HybridSetup {
  OrthotropicElasticConstants lattice_constants;   ///< what the lattice delivers (virtual test)
  OrthotropicElasticConstants input_constants;     ///< the Material section's, in the plate's axes
  OrthotropicElasticConstants continuum_constants; ///< the far field's (Coupling/continuum ...)
  coupling::HybridPlateSpec plate;
  coupling::MultiplierKind kind = coupling::MultiplierKind::full;
  coupling::OverlapRotations rotations = coupling::OverlapRotations::free;
};

/// Reads the Coupling section (all but the constants).
HybridSetup hybrid_setup(const input::SceneParameters& scene, const ParticleSetup& particles);
/// The constants the lattice delivers (dem::delivered_elastic_constants) and the
/// continuum's (Coupling/continuum constants). Throws InputError naming the entry for constants
/// that are not admissible.
void choose_continuum_constants(HybridSetup& h,
                                const input::SceneParameters& scene,
                                const ParticleSetup& particles);

/// The continuum's settings on a hybrid plate: FE_Q(Mesh/degree), the domain's weight and, with
/// Coupling/continuum constants = lattice, the lattice's surface rows
/// (coupling::lattice_continuum).
fem::ElasticitySettings continuum_settings(const HybridSetup& h,
                                           const input::SceneParameters& scene,
                                           const ParticleSetup& particles,
                                           const coupling::HybridPlate& plate);

/// Scene/model = hybrid: a plate's tension test (Scene/specimen = plate) or the wave test
/// (Scene/specimen = wave) with particles in the Coupling region and elements elsewhere. Writes
/// the results to `out`; returns the exit code (0, or 1 if the run was aborted).
int run_hybrid(const input::SceneParameters& scene,
               const std::filesystem::path& out,
               bool quiet,
               std::chrono::steady_clock::time_point start);

} // namespace fdem::app
