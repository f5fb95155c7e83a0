#pragma once

// What a run of the particle model (alone or in the hybrid) takes from its scene: the lattice's
// contact stiffness and bond types, the engine's settings, the contact law, and the time step.

#include "apps/input/scene_parameters.h"
#include "common/elastic_constants.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/parallel_bond.h"
#include "dem/plate_lattice.h"
#include "dem/stable_time_step.h"
#include "dem/tension_test.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace fdem::app {

struct ParticleSetup {
  dem::LatticeKind kind = dem::LatticeKind::paper;
  dem::LatticeSpec lattice;
  double radius = 0.0;
  /// The material in the plate's axes (turned about z for a coupon cut across the rovings).
  OrthotropicElasticConstants material;
  dem::ContactStiffness stiffness;
  std::vector<dem::BondType> types;
  /// Everything but the time step.
  dem::SimulationSettings settings;
  double contact_kn = 0.0, contact_ks = 0.0; ///< of a never-bonded pair (0 without contact)
  dem::StableStepMethod step_method = dem::StableStepMethod::gershgorin;
};

/// Reads the particle model's part of a scene. Throws InputError for a material the lattice cannot
/// represent or a strength below the brittle bond's work.
ParticleSetup particle_setup(const input::SceneParameters& scene);

/// The nine elastic constants, SI, for summary.json.
nlohmann::json constants_json(const OrthotropicElasticConstants& c);

/// The scene's plate as the particle model sees it (Geometry).
dem::PlateGeometry plate_geometry(const input::SceneParameters& scene);

/// The time step: Solver/time step if given (refused with both numbers above the stable step or
/// above the damped limit), else the safety factor times the stable step, or times the damped
/// limit where that is lower (`reduced` says so).
double choose_time_step(const input::SolverSection& solver,
                        const dem::StableTimeStep& stable,
                        bool& reduced);

/// The loading of a tension test (Loading): grips, gauge and the control.
dem::TensionTestSettings tension_settings(const input::LoadingSection& loading);

/// The strength of every bond class in the plate's axes (xx <-> yy, xz <-> yz turned for a
/// transverse coupon).
dem::BondStrengths strengths_from(const input::BondStrengthSection& s, bool turned);

} // namespace fdem::app
