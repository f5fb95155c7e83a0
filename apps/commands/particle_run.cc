// fdem run for Scene/model = dem: the tension test of a plate or a lap joint in the particle
// model.
#include "apps/commands/particle_run.h"

#include "apps/commands/joint_report.h"
#include "apps/commands/particle_setup.h"
#include "apps/commands/run_checkpoints.h"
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

namespace {

/// The specimen the scene names, built alone (a plate, or a lap joint with its bolts), with its
/// stable step.
struct ParticleModel {
  std::optional<dem::PlateLattice> plate;
  std::optional<dem::LapJointModel> joint;
  std::vector<std::unique_ptr<dem::BoltAssembly>> bolts;
  double bolt_mass_scale = 1.0;
  dem::StableTimeStep stable;
  std::size_t n_scaled = 0; ///< density-scaled balls

  dem::Particles& particles() { return joint ? joint->lattice.particles : plate->particles; }
  const dem::Bonds& bonds() const { return joint ? joint->lattice.bonds : plate->bonds; }
  const dem::LapJointLattice* lap() const { return joint ? &joint->lattice : nullptr; }
};

void check_joint_options(const input::SceneParameters& scene) {
  if (!scene.contact.enabled)
    throw InputError("Contact/enabled = false: a lap joint's plates and bolt meet through "
                     "contact, so a joint needs it");
  if (scene.solver.density_scaling)
    throw InputError("Solver/density scaling = true is not available for lap joints (the "
                     "bolt's contacts are not in its bound): use false");
}

/// Balls that need a smaller step than the median ball's (or the requested one) get heavier; the
/// plate's stable step then follows.
void scale_densities(const input::SceneParameters& scene,
                     const ParticleSetup& setup,
                     ParticleModel& m) {
  std::vector<double> bounds = m.stable.bound;
  std::nth_element(bounds.begin(), bounds.begin() + bounds.size() / 2, bounds.end());
  const double target = scene.solver.time_step > 0.0
                            ? scene.solver.time_step
                            : scene.solver.safety * 2.0 / std::sqrt(bounds[bounds.size() / 2]);
  m.n_scaled =
      dem::apply_density_scaling(m.particles(), m.plate->bonds, setup.types, setup.contact_kn,
                                 setup.contact_ks, target, scene.solver.safety);
  m.stable = dem::compute_stable_time_step(m.particles(), m.plate->bonds, setup.types,
                                           setup.contact_kn, setup.contact_ks);
}

ParticleModel build_particle_model(const input::SceneParameters& scene, ParticleSetup& setup) {
  ParticleModel m;
  if (scene.scene.specimen == input::Specimen::lap_joint) {
    check_joint_options(scene);
    m.joint = dem::build_lap_joint_model(
        app::joint_geometry(scene), setup.lattice, scene.material.density, setup.types,
        *setup.settings.contact,
        {scene.joint.washer_diameter, scene.joint.bolt_mass, scene.joint.bolt_friction},
        setup.step_method, scene.solver.local_damping);
    m.bolts = std::move(m.joint->bolts);
    m.bolt_mass_scale = m.joint->bolt_mass_scale;
    m.stable = m.joint->stable; // with the joint's own contacts and its damped limit
    return m;
  }
  m.plate = dem::build_plate_lattice(plate_geometry(scene), setup.lattice, scene.material.density);
  m.stable = dem::compute_stable_time_step(m.plate->particles, m.plate->bonds, setup.types,
                                           setup.contact_kn, setup.contact_ks);
  if (scene.solver.density_scaling)
    scale_densities(scene, setup, m);
  // The damped limit, whichever method.
  dem::MassScaledStiffness A(m.particles());
  A.add_bonds(m.particles(), m.plate->bonds, setup.types, setup.contact_kn, setup.contact_ks);
  if (setup.step_method == dem::StableStepMethod::lanczos)
    dem::refine_with_lanczos(m.stable, A, scene.solver.local_damping);
  else
    dem::find_damped_limit(m.stable, A, scene.solver.local_damping);
  return m;
}

void print_header(const input::SceneParameters& scene,
                  const ParticleSetup& setup,
                  const ParticleModel& m,
                  bool step_reduced) {
  const dem::StableTimeStep& stable = m.stable;
  std::cerr << "fdem run " << scene.scene.name << ": "
            << (m.joint ? m.joint->lattice.particles.size() : m.plate->particles.size())
            << " particles, " << m.bonds().size() << " bonds (" << dem::name(setup.kind)
            << " lattice, R = " << setup.radius / units::mm << " mm), time step "
            << setup.settings.time_step << " s (stable " << stable.critical << " s, "
            << (stable.lanczos ? "Lanczos, " + std::to_string(stable.lanczos_iterations) +
                                     " iterations; Gershgorin bound "
                               : std::string("Gershgorin bound"));
  if (stable.lanczos)
    std::cerr << stable.gershgorin_critical << " s";
  std::cerr << "), " << setup.settings.threads << " thread(s)"
            << (m.n_scaled ? ", " + std::to_string(m.n_scaled) + " balls density-scaled" : "")
            << "\n";
  if (step_reduced)
    std::cerr << "  time step reduced to the safety times " << stable.damped_limit
              << " s, the stable step under local damping " << scene.solver.local_damping
              << ": the Gershgorin bound's would have exceeded it\n";
}

/// What summary.json adds for the particle model to the tension test's common part.
nlohmann::json particle_fields(const ParticleSetup& setup,
                               const ParticleModel& m,
                               const dem::BondedParticleSimulation& sim,
                               bool step_reduced,
                               double wall,
                               double loop_wall) {
  const dem::StableTimeStep& stable = m.stable;
  const double R = setup.radius;
  const std::uint64_t contact_updates =
      sim.contact_updates() +
      std::accumulate(m.bolts.begin(), m.bolts.end(), std::uint64_t{0},
                      [](std::uint64_t n, const auto& b) { return n + b->contact_updates(); });
  const auto& plate = m.plate;
  return {
      {"n_particles", sim.particles().size()},
      {"n_bonds", m.bonds().size()},
      {"n_fe_dofs", 0},
      {"time_step_s", setup.settings.time_step},
      {"stable_time_step_s", stable.critical},
      {"stable_time_step_bound", stable.lanczos ? "lanczos" : "gershgorin"},
      {"gershgorin_time_step_s", stable.gershgorin_critical},
      {"damped_limit_time_step_s", stable.damped_limit},
      {"time_step_reduced_to_damped_limit", step_reduced},
      {"density_scaled_particles", m.n_scaled},
      {"threads", setup.settings.threads},
      {"wall_time_s", wall},
      {"performance",
       {{"time_loop_s", loop_wall},
        {"peak_memory_bytes", peak_memory_bytes()},
        {"bond_updates", sim.bond_updates()},
        {"contact_updates", contact_updates},
        {"bond_updates_per_s", sim.bond_updates() / std::max(loop_wall, 1e-9)},
        {"contact_updates_per_s", contact_updates / std::max(loop_wall, 1e-9)}}},
      {"lattice",
       {{"kind", dem::name(setup.kind)},
        {"radius_m", R},
        {"balls", plate ? nlohmann::json{plate->cells[0], plate->cells[1], plate->cells[2]}
                        : nlohmann::json()},
        {"lattice_size_m", plate ? nlohmann::json{plate->cells[0] * 2 * R, plate->cells[1] * 2 * R,
                                                  plate->cells[2] * 2 * R}
                                 : nlohmann::json()}}},
  };
}

/// The state of every part of a particle run that changes from step to step (the checkpoint).
struct ParticleRunState {
  dem::BondedParticleSimulation& sim;
  dem::TensionTest& test;
  std::optional<BoltWatch>& watch;
  std::unique_ptr<ParticleSnapshotSeries>& series;

  void save(StateArchive& a) const {
    sim.save_state(a, "sim");
    test.loading().save_state(a, "loading");
    if (watch)
      watch->save_state(a, "bolts");
    if (series)
      series->save_state(a, "snapshots");
  }
  void restore(const StateArchive& a) const {
    sim.restore_state(a, "sim");
    test.loading().restore_state(a, "loading");
    if (watch)
      watch->restore_state(a, "bolts");
    if (series)
      series->restore_state(a, "snapshots");
  }
};

/// The results of a particle run: the CSV files, the joint's part, summary.json, the plots and
/// the console report.
struct ParticleRunReport {
  const input::SceneParameters& scene;
  const ParticleSetup& setup;
  const ParticleModel& m;
  const dem::BondedParticleSimulation& sim;
  const fs::path& out;
  bool step_reduced;

  void write(const TensionRun& run,
             const std::optional<BoltWatch>& watch,
             double wall,
             const RunCheckpoints& checkpoints) const {
    const TensionTestResult& result = run.result;
    const dem::LapJointLattice* lap = m.lap();
    write_load_displacement(out, result, scene.geometry.width * scene.geometry.thickness);
    const BrokenBondTally tally = write_broken_bonds(out, result, sim.bonds(), [&](std::size_t k) {
      return lap ? int(lap->plate[sim.bonds().i[k]]) : 0;
    });
    const dem::PlateGeometry geometry = plate_geometry(scene);
    nlohmann::json geometry_json = {{"length_m", geometry.length},
                                    {"width_m", geometry.width},
                                    {"thickness_m", geometry.thickness},
                                    {"hole_diameter_m", geometry.hole_diameter}};
    nlohmann::json joint_json = nullptr;
    if (lap)
      joint_json =
          joint_results(scene, *lap, *watch, m.bolt_mass_scale, sim.bonds(), sim.particles(), result,
                        geometry_json, out);
    const std::size_t n_softening = sim.softening_bond_count(); // past their strength, unbroken
    nlohmann::json summary = tension_summary(scene, "dem", run.status, run.error, result, tally,
                                             first_break_json(result, sim.bonds()), n_softening);
    summary.update(particle_fields(setup, m, sim, step_reduced, wall, run.loop_s));
    summary["geometry"] = geometry_json;
    summary["joint"] = joint_json;
    summary["checkpoints"] = checkpoints.summary();
    write_json_atomically(out / "summary.json", summary);

    const bool plotted = scene.output.plots && run.status != "interrupted" && write_plots(out);
    const std::vector<std::string> extra =
        lap ? joint_report_lines(summary) : std::vector<std::string>{};
    print_tension_report(
        scene, summary, extra,
        std::to_string(sim.particles().size()) + " particles, " + std::to_string(m.bonds().size()) +
            " bonds",
        out,
        plotted ? lap ? " (plots: load_displacement.png, damage_map.png, "
                        "damage_top.png, damage_side.png, damage_sections.png, bolt_loads.png)"
                      : " (plots: load_displacement.png, damage_map.png)"
                : "");
  }
};

} // namespace

int run_particle_test(const input::SceneParameters& scene,
                      const fs::path& out,
                      bool quiet,
                      std::chrono::steady_clock::time_point start,
                      bool resume) {
  ParticleSetup setup = particle_setup(scene);
  ParticleModel m = build_particle_model(scene, setup);
  bool step_reduced = false;
  setup.settings.time_step = choose_time_step(scene.solver, m.stable, step_reduced);
  const dem::LapJointLattice* lap = m.lap();

  // Grips and gauge are checked here, before any work.
  const dem::TensionTestSettings test_settings = tension_settings(scene.loading);
  const dem::TensionSpecimen specimen =
      lap ? dem::lap_joint_specimen(*lap, app::joint_geometry(scene), test_settings)
          : dem::plate_specimen(*m.plate, plate_geometry(scene), test_settings);
  dem::BondedParticleSimulation sim(m.particles(), m.bonds(), setup.types, setup.settings);
  for (const auto& b : m.bolts)
    sim.add_body(b.get());
  dem::TensionTest test(sim, specimen, test_settings);
  // The bolts' state at the peak load and their loads over the run.
  std::optional<BoltWatch> watch;
  if (lap) {
    std::vector<const dem::BoltAssembly*> watched;
    for (const auto& b : m.bolts)
      watched.push_back(b.get());
    watch.emplace(watched, lap->bolt_axes);
    test.on_new_peak = [&] { watch->at_peak(); };
    test.on_record = [&](const CurvePoint& p) { watch->record(p); };
  }

  // --- work ------------------------------------------------------------------------------------
  const std::unique_ptr<RunCheckpoints> checkpoints = RunCheckpoints::open(scene, out, resume);
  if (!quiet)
    print_header(scene, setup, m, step_reduced);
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
  const ParticleRunState state{sim, test, watch, series};
  const TensionRun run = checkpoints->run(
      test.loading(),
      {[&](StateArchive& a) { state.save(a); }, [&](const StateArchive& a) { state.restore(a); },
       [&] { return sim.steps_done(); }},
      quiet, start);
  const ParticleRunReport report{scene, setup, m, sim, out, step_reduced};
  report.write(run, watch, checkpoints->wall(start), *checkpoints);
  return exit_status(run);
}

} // namespace fdem::app
