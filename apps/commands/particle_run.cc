// fdem run for Scene/model = dem: the tension test of a plate or a lap joint in the particle
// model.
#include "apps/commands/particle_run.h"

#include "apps/commands/joint_report.h"
#include "apps/commands/particle_setup.h"
#include "apps/commands/tension_report.h"
#include "common/errors.h"
#include "common/particle_snapshot.h"
#include "common/results_writer.h"
#include "common/units.h"
#include "dem/bolt_assembly.h"
#include "dem/lap_joint_model.h"
#include "dem/plate_tension_test.h"
#include "dem/spectral_time_step.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

namespace fdem::app {

namespace fs = std::filesystem;

int run_particle_test(const input::SceneParameters& scene,
                      const fs::path& out,
                      bool quiet,
                      std::chrono::steady_clock::time_point start) {
  const bool joint = scene.scene.specimen == "lap joint";
  ParticleSetup setup = particle_setup(scene);
  const dem::PlateGeometry geometry = plate_geometry(scene);
  const dem::LapJointGeometry joint_geometry = app::joint_geometry(scene);
  const double R = setup.radius;
  // Only the specimen the scene names is built.
  std::optional<dem::PlateLattice> plate;
  std::optional<dem::LapJointModel> joint_model;
  const dem::LapJointLattice* lap = nullptr;
  if (joint) {
    if (!scene.contact.enabled)
      throw InputError("Contact/enabled = false: a lap joint's plates and bolt meet through "
                       "contact, so a joint needs it");
    if (scene.solver.density_scaling)
      throw InputError("Solver/density scaling = true is not available for lap joints (the "
                       "bolt's contacts are not in its bound): use false");
  } else {
    plate = dem::build_plate_lattice(geometry, setup.lattice, scene.material.density);
  }
  const auto& types = setup.types;
  dem::SimulationSettings& settings = setup.settings;
  const double contact_kn = setup.contact_kn, contact_ks = setup.contact_ks;
  // The joint: its lattice, its bolt and its stable step (with the joint's own contacts).
  std::vector<std::unique_ptr<dem::BoltAssembly>> bolts;
  double bolt_mass_scale = 1.0;
  dem::StableTimeStep stable;
  if (joint) {
    joint_model = dem::build_lap_joint_model(
        joint_geometry, setup.lattice, scene.material.density, types, *settings.contact,
        {scene.joint.washer_diameter, scene.joint.bolt_mass, scene.joint.bolt_friction},
        setup.step_method, scene.solver.local_damping);
    lap = &joint_model->lattice;
    bolts = std::move(joint_model->bolts);
    bolt_mass_scale = joint_model->bolt_mass_scale;
    stable = joint_model->stable;
  } else {
    stable = dem::compute_stable_time_step(plate->particles, plate->bonds, types, contact_kn,
                                           contact_ks);
  }
  dem::Particles& particles = joint ? joint_model->lattice.particles : plate->particles;
  const dem::Bonds& bonds = joint ? lap->bonds : plate->bonds;
  std::size_t n_scaled = 0;
  if (scene.solver.density_scaling) {
    // Target: the step the median ball allows (or the requested one); balls that need less get
    // heavier.
    std::vector<double> bounds = stable.bound;
    std::nth_element(bounds.begin(), bounds.begin() + bounds.size() / 2, bounds.end());
    const double target = scene.solver.time_step > 0.0
                              ? scene.solver.time_step
                              : scene.solver.safety * 2.0 / std::sqrt(bounds[bounds.size() / 2]);
    n_scaled = dem::apply_density_scaling(particles, plate->bonds, types, contact_kn, contact_ks,
                                          target, scene.solver.safety);
    stable = dem::compute_stable_time_step(particles, plate->bonds, types, contact_kn, contact_ks);
  }
  if (!joint) {
    // The damped limit, whichever method (a joint's model has found it already).
    dem::MassScaledStiffness A(particles);
    A.add_bonds(particles, plate->bonds, types, contact_kn, contact_ks);
    if (setup.step_method == dem::StableStepMethod::lanczos)
      dem::refine_with_lanczos(stable, A, scene.solver.local_damping);
    else
      dem::find_damped_limit(stable, A, scene.solver.local_damping);
  }
  bool step_reduced = false;
  settings.time_step = choose_time_step(scene.solver, stable, step_reduced);

  const dem::TensionTestSettings test_settings = tension_settings(scene.loading);
  const std::size_t n_particles = particles.size(), n_bonds = bonds.size();
  // Grips and gauge are checked here, before any work.
  const dem::TensionSpecimen specimen =
      joint ? dem::lap_joint_specimen(*lap, joint_geometry, test_settings)
            : dem::plate_specimen(*plate, geometry, test_settings);
  dem::BondedParticleSimulation sim(particles, bonds, types, settings);
  for (const auto& b : bolts)
    sim.add_body(b.get());
  dem::TensionTest test(sim, specimen, test_settings);
  // The bolts' state at the peak load and their loads over the run.
  std::optional<BoltWatch> watch;
  if (joint) {
    std::vector<const dem::BoltAssembly*> watched;
    for (const auto& b : bolts)
      watched.push_back(b.get());
    watch.emplace(watched, lap->bolt_axes);
    test.on_new_peak = [&] { watch->at_peak(); };
    test.on_record = [&](const CurvePoint& p) { watch->record(p); };
  }

  // --- work ------------------------------------------------------------------------------------
  fs::create_directories(out);
  fs::remove_all(out / "snapshots");
  if (!quiet) {
    std::cerr << "fdem run " << scene.scene.name << ": " << n_particles << " particles, " << n_bonds
              << " bonds (" << dem::name(setup.kind) << " lattice, R = " << R / units::mm
              << " mm), time step " << settings.time_step << " s (stable " << stable.critical
              << " s, "
              << (stable.lanczos ? "Lanczos, " + std::to_string(stable.lanczos_iterations) +
                                       " iterations; Gershgorin bound "
                                 : std::string("Gershgorin bound"));
    if (stable.lanczos)
      std::cerr << stable.gershgorin_critical << " s";
    std::cerr << "), " << settings.threads << " thread(s)"
              << (n_scaled ? ", " + std::to_string(n_scaled) + " balls density-scaled" : "")
              << "\n";
    if (step_reduced)
      std::cerr << "  time step reduced to the safety times " << stable.damped_limit
                << " s, the stable step under local damping " << scene.solver.local_damping
                << ": the Gershgorin bound's would have exceeded it\n";
  }
  std::unique_ptr<ParticleSnapshotSeries> series;
  if (scene.output.snapshots > 0) {
    series = std::make_unique<ParticleSnapshotSeries>(out);
    test.snapshot_count = scene.output.snapshots;
    test.on_snapshot = [&](const dem::BondedParticleSimulation& s) {
      series->write(snapshot_of(s));
    };
  }
  test.progress_every = scene.output.progress_interval;
  if (!quiet)
    test.on_progress = progress_printer(start);

  const auto [result, status, error, loop_wall] = run_tension_test([&] { return test.run(); });
  const double wall = seconds_since(start);

  // --- results ---------------------------------------------------------------------------------
  const double area = scene.geometry.width * scene.geometry.thickness;
  write_load_displacement(out, result, area);
  const BrokenBondTally tally = write_broken_bonds(out, result, sim.bonds(), [&](std::size_t k) {
    return lap ? int(lap->plate[sim.bonds().i[k]]) : 0;
  });
  nlohmann::json geometry_json = {{"length_m", geometry.length},
                                  {"width_m", geometry.width},
                                  {"thickness_m", geometry.thickness},
                                  {"hole_diameter_m", geometry.hole_diameter}};
  nlohmann::json joint_json = nullptr;
  if (joint)
    joint_json =
        joint_results(scene, *lap, *watch, bolt_mass_scale, sim, result, geometry_json, out);
  const std::size_t n_softening = sim.softening_bond_count(); // past their strength, unbroken
  nlohmann::json summary = tension_summary(scene, "dem", status, error, result, tally,
                                           first_break_json(result, sim.bonds()), n_softening);
  const std::uint64_t contact_updates =
      sim.contact_updates() +
      std::accumulate(bolts.begin(), bolts.end(), std::uint64_t{0},
                      [](std::uint64_t n, const auto& b) { return n + b->contact_updates(); });
  summary.update({
      {"n_particles", n_particles},
      {"n_bonds", n_bonds},
      {"n_fe_dofs", 0},
      {"time_step_s", settings.time_step},
      {"stable_time_step_s", stable.critical},
      {"stable_time_step_bound", stable.lanczos ? "lanczos" : "gershgorin"},
      {"gershgorin_time_step_s", stable.gershgorin_critical},
      {"damped_limit_time_step_s", stable.damped_limit},
      {"time_step_reduced_to_damped_limit", step_reduced},
      {"density_scaled_particles", n_scaled},
      {"threads", settings.threads},
      {"wall_time_s", wall},
      {"performance",
       {{"time_loop_s", loop_wall},
        {"peak_memory_bytes", peak_memory_bytes()},
        {"bond_updates", sim.bond_updates()},
        {"contact_updates", contact_updates},
        {"bond_updates_per_s", sim.bond_updates() / std::max(loop_wall, 1e-9)},
        {"contact_updates_per_s", contact_updates / std::max(loop_wall, 1e-9)}}},
      {"geometry", geometry_json},
      {"lattice",
       {{"kind", dem::name(setup.kind)},
        {"radius_m", R},
        {"balls", plate ? nlohmann::json{plate->cells[0], plate->cells[1], plate->cells[2]}
                        : nlohmann::json()},
        {"lattice_size_m", plate ? nlohmann::json{plate->cells[0] * 2 * R, plate->cells[1] * 2 * R,
                                                  plate->cells[2] * 2 * R}
                                 : nlohmann::json()}}},
      {"joint", joint_json},
  });
  write_json_atomically(out / "summary.json", summary);

  const bool plotted = scene.output.plots && write_plots(out);
  const std::vector<std::string> extra =
      joint ? joint_report_lines(summary) : std::vector<std::string>{};
  print_tension_report(
      scene, summary, extra,
      std::to_string(n_particles) + " particles, " + std::to_string(n_bonds) + " bonds", out,
      plotted ? joint ? " (plots: load_displacement.png, damage_map.png, "
                        "damage_top.png, damage_side.png, damage_sections.png, bolt_loads.png)"
                      : " (plots: load_displacement.png, damage_map.png)"
              : "");
  return status == "completed" ? 0 : 1;
}

} // namespace fdem::app
