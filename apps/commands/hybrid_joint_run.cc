// fdem run for Scene/model = hybrid, Scene/specimen = lap joint: the joint's lap in particles
// (bolt, washers, plate-on-plate contact and interlaminar bonds as in the pure particle model),
// each plate's far field and grip in elements, the bridging-domain handshake between them.
#include "apps/commands/hybrid_run.h"
#include "apps/commands/joint_report.h"
#include "apps/commands/particle_setup.h"
#include "apps/commands/tension_report.h"
#include "common/errors.h"
#include "common/results_writer.h"
#include "coupling/hybrid_lap_joint.h"
#include "dem/bolt_assembly.h"
#include "dem/lap_joint_model.h"
#include "dem/spectral_time_step.h"
#include "fem/distributed_mesh.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace fdem::app {

namespace fs = std::filesystem;
using dealii::Point;

namespace {

// The grid of one plate of the joint, its bottom at z0 (no balls): what the continuum's surface
// rows are found from (coupling::lattice_continuum).
dem::PlateLattice
plate_grid(const dem::LapJointGeometry& g, const dem::LatticeSpec& spec, double z0) {
  dem::PlateLattice L =
      dem::plate_lattice_grid({g.free_length + g.lap_length, g.width, g.thickness, 0.0}, spec);
  L.origin[2] += z0;
  return L;
}

/// The hybrid joint's layout from the scene (the options a joint refuses checked here; the region
/// by coupling::build_hybrid_lap_joint).
coupling::HybridLapJointSpec joint_spec(const input::SceneParameters& scene,
                                        const ParticleSetup& setup,
                                        const HybridSetup& hs,
                                        const dem::LapJointGeometry& jg) {
  if (!scene.contact.enabled)
    throw InputError("Contact/enabled = false: a lap joint's plates and bolt meet through "
                     "contact, so a joint needs it");
  if (scene.solver.density_scaling)
    throw InputError("Solver/density scaling = true is not available in the hybrid model (the "
                     "coupled pair's step is found for the masses as weighted): use false");
  // The band's middle: Coupling/centre x, or the bolt's axis; a patch per bolt on its axis.
  const double bolt_x = jg.free_length + 0.5 * jg.lap_length;
  coupling::HybridLapJointSpec spec;
  spec.geometry = jg;
  spec.lattice = setup.lattice;
  spec.density = scene.material.density;
  spec.domain = hs.plate.domain;
  if (spec.domain.region == coupling::RegionKind::around_axis &&
      (scene.coupling.centre_x >= 0.0 || scene.coupling.centre_y >= 0.0))
    throw InputError("Coupling/centre x, centre y: a lap joint's particle patches (region = around "
                     "axis) are centred on its bolts; leave them unset (-1)");
  if (spec.domain.region == coupling::RegionKind::band && scene.coupling.centre_x < 0.0) {
    spec.domain.x0 = bolt_x - scene.coupling.size;
    spec.domain.x1 = bolt_x + scene.coupling.size;
  }
  spec.element_size = hs.plate.element_size;
  spec.far_element_size = hs.plate.far_element_size;
  spec.growth = hs.plate.growth;
  spec.grip_length = scene.loading.grip_length;
  spec.washer_diameter = scene.joint.washer_diameter;
  return spec;
}

/// The joint's gauge where the particle model's joint puts it (its target balls, found on the
/// whole joint's lattice near them and in its grips, which is all the pure joint's specimen reads;
/// where the particle region does not reach them, the continuum there).
std::array<coupling::GaugePoint, 2> joint_gauge(const coupling::HybridLapJointSpec& spec,
                                                const dem::TensionTestSettings& loading,
                                                const coupling::HybridLapJoint& joint,
                                                const fem::ElasticitySolver& fe,
                                                double radius) {
  const dem::LapJointGeometry& jg = spec.geometry;
  const double Lj = joint.joint_length;
  const double near = 4.0 * radius, bolt_centre = jg.free_length + 0.5 * jg.lap_length;
  const double gauge_lo = bolt_centre - 0.5 * loading.gauge_length,
               gauge_hi = bolt_centre + 0.5 * loading.gauge_length;
  const dem::LapJointLattice whole =
      dem::build_lap_joint_lattice(jg, spec.lattice, spec.density, [&](double x, double, double) {
        return std::abs(x - gauge_lo) < near || std::abs(x - gauge_hi) < near ||
               x < loading.grip_length + near || x > Lj - loading.grip_length - near;
      });
  const dem::TensionSpecimen pure = dem::lap_joint_specimen(whole, jg, loading); // checks the gauge
  std::array<coupling::GaugePoint, 2> gauge;
  for (int side = 0; side < 2; ++side) {
    const auto q = pure.gauge[side];
    gauge[side] = coupling::make_gauge_point(joint.lattice.particles, fe,
                                             Point<3>(whole.particles.x0[3 * q],
                                                      whole.particles.x0[3 * q + 1],
                                                      whole.particles.x0[3 * q + 2]));
  }
  return gauge;
}

std::uint64_t contact_updates_of(const dem::BondedParticleSimulation& sim,
                                 const std::vector<std::unique_ptr<dem::BoltAssembly>>& bolts) {
  std::uint64_t n = sim.contact_updates();
  for (const auto& bolt : bolts)
    n += bolt->contact_updates();
  return n;
}

/// The hybrid joint's parts, for its results.
struct JointParts {
  const ParticleSetup& setup;
  const HybridSetup& hs;
  const coupling::HybridLapJoint& joint;
  coupling::HybridModel& model;
  const coupling::Handshake& handshake;
  const coupling::HybridGrippedSpecimen& specimen;
  const coupling::CoupledStepBound& bound;
  const std::vector<std::unique_ptr<dem::BoltAssembly>>& bolts;
  const BoltWatch& watch;
};

/// load_displacement.csv, broken_bonds.csv, the joint's files and summary.json; returns the
/// summary.
nlohmann::json write_joint_results(const input::SceneParameters& scene,
                                   const JointParts& p,
                                   const TensionRun& run,
                                   const RunCheckpoints& checkpoints,
                                   double wall,
                                   const fs::path& out) {
  const auto& g = scene.geometry;
  const auto& [setup, hs, joint, model, handshake, specimen, bound, bolts, watch] = p;
  const auto& [result, status, error, loop_wall] = run;
  const dem::BondedParticleSimulation& sim = model.particles();
  const dem::LapJointLattice& lap = joint.lattice;
  // Every process takes part in the whole model's numbers; process 0, which holds the
  // particles, writes.
  const nlohmann::json hybrid =
      hybrid_summary(scene, hs, joint.domain.spec(), joint.element_size, model, handshake, specimen,
                     bound, result, joint.mesh->n_active_cells(), wall, loop_wall, checkpoints);
  if (!writes_results(model))
    return {};
  write_load_displacement(out, result, g.width * g.thickness);
  const BrokenBondTally tally = write_broken_bonds(
      out, result, sim.bonds(), [&](std::size_t k) { return int(lap.plate[sim.bonds().i[k]]); });
  nlohmann::json geometry = {{"length_m", g.length},
                             {"width_m", g.width},
                             {"thickness_m", g.thickness},
                             {"hole_diameter_m", g.hole_diameter}};
  const nlohmann::json joint_json =
      joint_results(scene, lap, watch, 1.0, sim, result, geometry, out);
  nlohmann::json summary =
      tension_summary(scene, "hybrid", status, error, result, tally,
                      first_break_json(result, sim.bonds()), sim.softening_bond_count());
  summary.update(hybrid);
  const std::uint64_t contact_updates = contact_updates_of(sim, bolts);
  summary["performance"]["contact_updates"] = contact_updates;
  summary["performance"]["contact_updates_per_s"] = contact_updates / std::max(loop_wall, 1e-9);
  summary.update({
      {"geometry", geometry},
      {"lattice", {{"kind", dem::name(setup.kind)}, {"radius_m", setup.radius}}},
      {"joint", joint_json},
  });
  write_json_atomically(out / "summary.json", summary);
  return summary;
}

/// The plots and the console report.
void print_joint_report(const input::SceneParameters& scene,
                        const nlohmann::json& summary,
                        const coupling::HybridModel& model,
                        const coupling::HybridGrippedSpecimen& specimen,
                        double loop_wall,
                        const fs::path& out) {
  const dem::BondedParticleSimulation& sim = model.particles();
  const fem::ElasticitySolver& fe = model.continuum();
  const bool plotted =
      scene.output.plots && summary.value("status", "") != "interrupted" && write_plots(out);
  std::vector<std::string> lines = {hybrid_report_line(model, specimen, loop_wall)};
  for (const auto& l : joint_report_lines(summary))
    lines.push_back(l);
  print_tension_report(
      scene, summary, lines,
      std::to_string(sim.particles().size()) + " particles, " + std::to_string(sim.bonds().size()) +
          " bonds, " + std::to_string(fe.n_dofs()) + " FE unknowns",
      out,
      plotted ? " (plots: load_displacement.png, damage_map.png, "
                "damage_top.png, damage_side.png, damage_sections.png, bolt_loads.png)"
              : "");
}

} // namespace

int run_hybrid_lap_joint(const input::SceneParameters& scene,
                         const fs::path& out,
                         bool quiet,
                         std::chrono::steady_clock::time_point start,
                         bool resume) {
  const auto& g = scene.geometry;
  ParticleSetup setup = particle_setup(scene);
  HybridSetup hs = hybrid_setup(scene, setup);
  const dem::LapJointGeometry jg = joint_geometry(scene);
  // On several processes (mpirun): process 0 holds every particle and the cells round the
  // overlap, the continuum's other cells go to the rest (distribute_hybrid_mesh); the others build
  // the joint without its balls.
  const MPI_Comm world = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(world) == 0;
  coupling::HybridLapJointSpec spec = joint_spec(scene, setup, hs, jg);
  spec.particles = root;
  coupling::HybridLapJoint joint = coupling::build_hybrid_lap_joint(spec); // checks the region
  choose_continuum_constants(hs, scene, setup);
  const coupling::BridgingDomain& domain = joint.domain;
  dem::LapJointLattice& lap = joint.lattice;
  dem::Particles& balls = lap.particles;
  const double Lj = joint.joint_length, T = g.thickness, grip = scene.loading.grip_length;

  const auto distributed = distribute_hybrid_mesh(*joint.mesh, balls, joint.constrained, world);
  if (!root)
    lap.bolt_axes.clear(); // the bolts are process 0's

  // The continuum on both plates' far fields; the grips on each plate's jaws.
  const dem::PlateLattice lower_grid = plate_grid(jg, setup.lattice, 0.0);
  const dem::PlateLattice upper_grid = plate_grid(jg, setup.lattice, T);
  fem::ElasticitySolver fe(
      distributed ? static_cast<const dealii::Triangulation<3>&>(*distributed) : *joint.mesh,
      fem::ElasticSolid{hs.continuum_constants.stiffness(), scene.material.density},
      continuum_settings(hs, scene, setup, domain, {&lower_grid, &upper_grid}),
      distributed ? joint.mesh.get() : nullptr);
  const FeGripDofs grips = set_fe_grips(fe, scene, Lj, {0.0, T, 2.0 * T}, FeGripHold::every_node);

  // The bolts, as in the particle model's joint (dem::make_bolts): each fitted to its hole as
  // drilled, their contacts with the plates' balls all in the particle-only band.
  const auto& contact = *setup.settings.contact;
  const std::vector<std::unique_ptr<dem::BoltAssembly>> bolts = dem::make_bolts(
      lap, jg, {scene.joint.washer_diameter, scene.joint.bolt_mass, scene.joint.bolt_friction},
      contact);

  // The handshake, then the pair's stable step with the joint's own contacts (plate on plate,
  // the bolt and its contacts) in the particle model's operator.
  const std::vector<std::uint8_t> no_grips(balls.size(), 0);
  coupling::Handshake handshake(fe, balls, joint.constrained, no_grips, hs.kind, hs.rotations);
  handshake.set_threads(static_cast<int>(scene.solver.threads));
  fe.set_threads(static_cast<int>(scene.solver.threads));
  const dem::MassScaledStiffness A =
      dem::joint_mass_scaled_stiffness(lap, bolts, setup.types, contact);
  const coupling::CoupledStepBound bound =
      coupling::coupled_stable_step(A, no_grips, fe, handshake, scene.solver.local_damping);
  dem::SimulationSettings settings = setup.settings;
  settings.time_step = hybrid_time_step(scene, bound);
  dem::BondedParticleSimulation sim(balls, lap.bonds, setup.types, settings);
  std::vector<const dem::BoltAssembly*> watched;
  for (const auto& bolt : bolts) {
    sim.add_body(bolt.get());
    watched.push_back(bolt.get());
  }
  coupling::HybridModel model(sim, fe, handshake, bound);

  // The loading: the particle model's control with the continuum's grips.
  const dem::TensionTestSettings loading = tension_settings(scene.loading);
  const std::array<coupling::GaugePoint, 2> gauge =
      joint_gauge(spec, loading, joint, fe, setup.radius);
  const double spacing = 2.0 * lap.radius;
  coupling::HybridGrippedSpecimen specimen(model, domain, grips.moving, grips.fixed, gauge,
                                           wave_transit(setup, Lj, spacing, joint.ball_mass),
                                           Lj - 2.0 * grip);
  TensionLoading test(specimen, loading);
  BoltWatch watch(watched, lap.bolt_axes);
  test.on_new_peak = [&] { watch.at_peak(); };
  test.on_record = [&](const CurvePoint& p) { watch.record(p); };

  // --- work ------------------------------------------------------------------------------------
  const std::unique_ptr<RunCheckpoints> checkpoints =
      RunCheckpoints::open(scene, out, resume, world);
  if (!quiet && root)
    print_hybrid_start(scene, model, joint.constrained.size(), joint.mesh->n_active_cells(), bound);
  std::unique_ptr<ParticleSnapshotSeries> series =
      wire_hybrid_test(test, specimen, scene, out, quiet || !root, start);
  const TensionRun run =
      run_hybrid_test(*checkpoints, test, specimen, &watch, series.get(), quiet, start);

  // --- results ---------------------------------------------------------------------------------
  const nlohmann::json summary = write_joint_results(
      scene, {setup, hs, joint, model, handshake, specimen, bound, bolts, watch}, run, *checkpoints,
      checkpoints->wall(start), out);
  if (root)
    print_joint_report(scene, summary, model, specimen, run.loop_s, out);
  return exit_status(run);
}

} // namespace fdem::app
