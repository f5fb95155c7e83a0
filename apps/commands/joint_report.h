#pragma once

// The lap joint's part of a run's results, the same for the particle model and the hybrid.

#include "apps/input/scene_parameters.h"
#include "common/tension_loading.h"
#include "dem/bolt_assembly.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/lap_joint_lattice.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace fdem::app {

/// summary.json's `joint` (the bolt, broken bonds by plate and by section, each plate's cleavage
/// split) from the joint's balls `lap` (the whole joint, or the hybrid's particle region: the
/// breaks all lie in it), and particles_final.csv with each ball's plate. Adds the joint's lengths
/// to `geometry`.
nlohmann::json joint_results(const input::SceneParameters& scene,
                             const dem::LapJointLattice& lap,
                             const dem::BoltAssembly& bolt,
                             double bolt_mass_scale,
                             double tilt_at_peak,
                             const dem::Vec3& shift_at_peak,
                             const dem::BondedParticleSimulation& sim,
                             const TensionTestResult& result,
                             nlohmann::json& geometry,
                             const std::filesystem::path& out);

} // namespace fdem::app
