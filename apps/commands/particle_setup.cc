#include "apps/commands/particle_setup.h"

#include "common/errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace fdem::app {

dem::BondStrengths strengths_from(const input::BondStrengthSection& s, bool turned) {
  dem::BondStrengths b;
  const auto convert = [](const input::BondStrengthSection::Strength& in) {
    return dem::BondStrength{in.normal, in.cohesion, in.friction_angle * M_PI / 180.0,
                             in.fracture_energy, in.shear_fracture_energy};
  };
  static constexpr int swap[6] = {1, 0, 2, 3, 5, 4};
  for (int c = 0; c < 6; ++c)
    b.by_class[c] = convert(s.by_class[turned ? swap[c] : c]);
  b.interlaminar = convert(s.interlaminar);
  return b;
}

nlohmann::json constants_json(const OrthotropicElasticConstants& c) {
  return {{"E1_Pa", c.E1},   {"E2_Pa", c.E2},   {"E3_Pa", c.E3},
          {"G12_Pa", c.G12}, {"G13_Pa", c.G13}, {"G23_Pa", c.G23},
          {"nu12", c.nu12},  {"nu13", c.nu13},  {"nu23", c.nu23}};
}

dem::PlateGeometry plate_geometry(const input::SceneParameters& scene) {
  return {scene.geometry.length, scene.geometry.width, scene.geometry.thickness,
          scene.geometry.hole_diameter};
}

ParticleSetup particle_setup(const input::SceneParameters& scene) {
  ParticleSetup s;
  s.kind = scene.lattice.kind;
  s.lattice = {s.kind, scene.lattice.layers, scene.lattice.radius_multiplier,
               scene.geometry.laminae};
  s.radius = scene.ball_radius();
  const bool turned = scene.geometry.roving_direction == input::RovingDirection::y;
  s.material = turned ? scene.material.elastic.turned_about_z() : scene.material.elastic;
  s.stiffness = dem::calibrate_contact_stiffness(
      s.material, {s.kind, s.radius, scene.lattice.radius_multiplier});
  s.types = dem::make_bond_types(s.stiffness, strengths_from(scene.strength, turned));
  s.settings.local_damping = scene.solver.local_damping;
  s.settings.beta = scene.solver.beta;
  s.settings.threads = static_cast<int>(scene.solver.threads);
  if (scene.contact.enabled) {
    // Default: the softest face bond's kn A, so that a new contact never stiffens a ball beyond
    // what its bonds gave it (a broken bond's pair keeps its own bond's stiffness anyway).
    s.contact_kn = scene.contact.normal_stiffness;
    if (!(s.contact_kn > 0.0)) {
      s.contact_kn = std::numeric_limits<double>::max();
      for (auto c : {dem::BondClass::xx, dem::BondClass::yy, dem::BondClass::zz})
        s.contact_kn = std::min(s.contact_kn, s.types[dem::bond_type_index(c, false)].kn_area);
    }
    s.contact_ks = scene.contact.stiffness_ratio * s.contact_kn;
    s.settings.contact =
        dem::LinearContactCoefficients{s.contact_kn, s.contact_ks, scene.contact.friction};
    s.settings.verlet_skin = 0.2 * s.radius;
  }
  s.step_method = scene.solver.time_step_bound;
  return s;
}

double choose_time_step(const input::SolverSection& solver,
                        const dem::StableTimeStep& stable,
                        bool& reduced) {
  reduced = false;
  if (!(solver.time_step > 0.0))
    return dem::automatic_time_step(stable, solver.safety, &reduced);
  if (solver.time_step > stable.critical) {
    std::ostringstream msg;
    msg << "Solver/time step = " << solver.time_step << " s is above the stable step "
        << stable.critical << " s ("
        << (stable.lanczos ? std::string("Lanczos: the assembly's largest eigenfrequency")
                           : std::string("Gershgorin bound, limited by the ") +
                                 (stable.limited_by_rotation ? "rotation" : "translation") +
                                 " of particle " + std::to_string(stable.limiting_particle))
        << "): refused. Use at most " << stable.critical << " s, or 0 for the automatic step";
    throw InputError(msg.str());
  }
  if (solver.time_step > stable.damped_limit) {
    std::ostringstream msg;
    msg << "Solver/time step = " << solver.time_step << " s is above " << stable.damped_limit
        << " s, the stable step under Solver/local damping = " << solver.local_damping
        << " (2 / sqrt((1 + alpha) lambda_max), lambda_max by Lanczos): refused. Use at most "
        << stable.damped_limit << " s, or 0 for the automatic step";
    throw InputError(msg.str());
  }
  return solver.time_step;
}

dem::TensionTestSettings tension_settings(const input::LoadingSection& l) {
  dem::TensionTestSettings t;
  t.grip_mode = l.grip_mode;
  t.grip_length = l.grip_length;
  t.grip_velocity = l.grip_velocity;
  t.ramp_time = l.ramp_time;
  t.gauge_length = l.gauge_length;
  t.stop_load_fraction = l.stop_load_fraction;
  t.max_grip_displacement = l.max_grip_displacement;
  t.max_steps = l.max_steps;
  t.equilibrium_ratio = l.equilibrium_ratio;
  t.hold_after_break = l.hold_after_break;
  t.restart_ramp = l.restart_ramp;
  t.stop_travel_after_peak = l.stop_travel_after_peak;
  return t;
}

} // namespace fdem::app
