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
#include "coupling/particle_patches.h"
#include "dem/bolt_assembly.h"
#include "dem/lap_joint_model.h"
#include "dem/spectral_time_step.h"
#include "fem/distributed_mesh.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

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

/// This process's share of the joint's particles under mpirun: its patches' balls, bonds, overlap
/// balls and bolts, and what the process that writes needs to gather the others' onto the whole.
struct JointPart {
  coupling::ParticlePatches patches;
  bool spread = false;                 ///< the particles on more than one process
  std::vector<std::uint32_t> balls;    ///< this process's, as the whole region's indices
  std::vector<std::uint32_t> bond_ids; ///< spread: per bond of this process's simulation, the
                                       ///< whole run's index (the one-process run's bond order)
  std::vector<std::size_t> bolts;      ///< the joint's bolts this process holds
  std::vector<dem::Vec3> axes;         ///< every bolt's axis
  /// Spread, on process 0: the whole region, its bonds in the whole run's order, the balls'
  /// final positions gathered into it at the end.
  dem::LapJointLattice whole;
};

/// The patches of the joint's region (find_particle_patches): discs within two ball spacings of
/// each other (a bond's or a contact's reach, with room) are one patch, and so are those whose
/// overlaps lie in cells that share a vertex (patches_meeting_in_cells: their multipliers would
/// be coupled through the continuum's dofs there). The same on every process. `cells` gets the
/// overlap balls' cells where they were needed (two patches or more), for the partition.
coupling::ParticlePatches joint_patches(const coupling::HybridLapJoint& joint,
                                        MPI_Comm world,
                                        std::optional<OverlapCells>& cells) {
  const unsigned n = dealii::Utilities::MPI::n_mpi_processes(world);
  const double reach = 4.0 * joint.lattice.radius;
  const auto& d = joint.domain.spec();
  const dem::Particles& balls = joint.lattice.particles;
  const coupling::ParticlePatches apart = coupling::find_particle_patches(d, reach, balls, n);
  if (apart.size() < 2)
    return apart;
  cells = overlap_cells(*joint.mesh, balls, joint.constrained);
  return coupling::find_particle_patches(
      d, reach, balls, n, patches_meeting_in_cells(*joint.mesh, *cells, joint.constrained, apart));
}

/// This process's patches of the joint: `joint` keeps their balls, bonds, overlap balls and bolt
/// axes.
JointPart
take_patches(coupling::HybridLapJoint& joint, coupling::ParticlePatches patches, MPI_Comm world) {
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(world);
  dem::LapJointLattice& lap = joint.lattice;
  JointPart part;
  part.axes = lap.bolt_axes;
  part.patches = std::move(patches);
  for (const unsigned r : part.patches.process)
    part.spread = part.spread || r != 0;
  for (std::size_t k = 0; k < part.axes.size(); ++k)
    if (part.patches.process[part.patches.patch_of_axis(k)] == rank)
      part.bolts.push_back(k);
  part.balls = coupling::balls_of_process(part.patches, rank);
  if (!part.spread && rank == 0)
    return part; // process 0 holds every particle, as on one process
  // This process's balls, their bonds in the simulation's order named by the whole run's.
  const std::vector<std::size_t> whole_order =
      dem::BondedParticleSimulation::bond_order(lap.particles.size(), lap.bonds);
  std::vector<std::uint32_t> whole_index(whole_order.size());
  for (std::size_t k = 0; k < whole_order.size(); ++k)
    whole_index[whole_order[k]] = static_cast<std::uint32_t>(k);
  std::vector<std::size_t> kept_bonds;
  dem::LapJointLattice mine = dem::select_balls(lap, part.balls, &kept_bonds);
  for (const std::size_t k :
       dem::BondedParticleSimulation::bond_order(mine.particles.size(), mine.bonds))
    part.bond_ids.push_back(whole_index[kept_bonds[k]]);
  mine.bolt_axes.clear();
  for (const std::size_t k : part.bolts)
    mine.bolt_axes.push_back(part.axes[k]);
  std::vector<std::uint32_t> constrained;
  for (const std::uint32_t q : joint.constrained) {
    const auto at = std::lower_bound(part.balls.begin(), part.balls.end(), q);
    if (at != part.balls.end() && *at == q)
      constrained.push_back(static_cast<std::uint32_t>(at - part.balls.begin()));
  }
  joint.constrained = std::move(constrained);
  if (rank == 0) {
    part.whole = std::move(lap);
    part.whole.bonds.reorder(whole_order);
  }
  lap = std::move(mine);
  return part;
}

/// Per node of the joint's mass-scaled stiffness (this process's balls, then its bolts' bodies),
/// its patch.
std::vector<std::uint32_t> node_patches(const JointPart& part, std::size_t n_nodes) {
  std::vector<std::uint32_t> of_node;
  for (const std::uint32_t q : part.balls)
    of_node.push_back(part.patches.of_ball[q]);
  const std::size_t bodies = n_nodes - of_node.size();
  if (part.bolts.empty() ? bodies != 0 : bodies % part.bolts.size() != 0)
    throw std::logic_error("node_patches: " + std::to_string(bodies) + " body nodes for " +
                           std::to_string(part.bolts.size()) + " bolts");
  for (const std::size_t k : part.bolts)
    for (std::size_t b = 0; b < bodies / part.bolts.size(); ++b)
      of_node.push_back(part.patches.patch_of_axis(k));
  return of_node;
}

/// Spread: every process's balls' positions into `whole` on process 0 (collective).
void gather_positions(const JointPart& part,
                      const dem::Particles& mine,
                      dem::LapJointLattice& whole,
                      MPI_Comm world) {
  const unsigned n = dealii::Utilities::MPI::n_mpi_processes(world),
                 rank = dealii::Utilities::MPI::this_mpi_process(world);
  const std::vector<std::vector<double>> all = dealii::Utilities::MPI::gather(world, mine.x, 0);
  if (rank != 0)
    return;
  for (unsigned r = 0; r < n; ++r) {
    const std::vector<std::uint32_t> balls = coupling::balls_of_process(part.patches, r);
    for (std::size_t k = 0; k < balls.size(); ++k)
      for (int d = 0; d < 3; ++d)
        whole.particles.x[3 * balls[k] + d] = all[r][3 * k + d];
  }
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
  JointPart& part;
  const ParticleTotals& totals;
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
  const auto& [setup, hs, joint, model, handshake, specimen, bound, bolts, watch, part, totals] = p;
  const auto& [result, status, error, loop_wall] = run;
  const dem::BondedParticleSimulation& sim = model.particles();
  // Every process takes part in the whole model's numbers; process 0 writes, from the whole
  // joint's balls (with the particles spread, gathered onto it).
  const nlohmann::json hybrid =
      hybrid_summary(scene, hs, joint.domain.spec(), joint.element_size, model, handshake, specimen,
                     bound, result, joint.mesh->n_active_cells(), wall, loop_wall, checkpoints);
  const MPI_Comm comm = model.continuum().communicator();
  const bool several = model.continuum().n_processes() > 1;
  const std::size_t softening = several
                                    ? dealii::Utilities::MPI::sum(sim.softening_bond_count(), comm)
                                    : sim.softening_bond_count();
  const std::uint64_t contact_updates =
      several ? dealii::Utilities::MPI::sum(contact_updates_of(sim, bolts), comm)
              : contact_updates_of(sim, bolts);
  if (part.spread)
    gather_positions(part, sim.particles(), part.whole, comm);
  if (!writes_results(model))
    return {};
  const dem::LapJointLattice& lap = part.spread ? part.whole : joint.lattice;
  const dem::Bonds& bonds = part.spread ? part.whole.bonds : sim.bonds();
  const dem::Particles& balls = part.spread ? part.whole.particles : sim.particles();
  write_load_displacement(out, result, g.width * g.thickness);
  const BrokenBondTally tally = write_broken_bonds(
      out, result, bonds, [&](std::size_t k) { return int(lap.plate[bonds.i[k]]); });
  nlohmann::json geometry = {{"length_m", g.length},
                             {"width_m", g.width},
                             {"thickness_m", g.thickness},
                             {"hole_diameter_m", g.hole_diameter}};
  const nlohmann::json joint_json =
      joint_results(scene, lap, watch, 1.0, bonds, balls, result, geometry, out);
  nlohmann::json summary = tension_summary(scene, "hybrid", status, error, result, tally,
                                           first_break_json(result, bonds), softening);
  summary.update(hybrid);
  summary["performance"]["contact_updates"] = contact_updates;
  summary["performance"]["contact_updates_per_s"] = contact_updates / std::max(loop_wall, 1e-9);
  summary["particle_patches"] = {{"count", part.patches.size()},
                                 {"balls", part.patches.balls},
                                 {"process", part.patches.process}};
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
                        const ParticleTotals& totals,
                        double loop_wall,
                        const fs::path& out) {
  const fem::ElasticitySolver& fe = model.continuum();
  const bool plotted =
      scene.output.plots && summary.value("status", "") != "interrupted" && write_plots(out);
  std::vector<std::string> lines = {hybrid_report_line(model, specimen, totals, loop_wall)};
  for (const auto& l : joint_report_lines(summary))
    lines.push_back(l);
  print_tension_report(
      scene, summary, lines,
      std::to_string(totals.particles) + " particles, " + std::to_string(totals.bonds) +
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
  // On several processes (mpirun): each particle patch (coupling::find_particle_patches) with the
  // cells round its overlap on one process, the patches spread over the processes, the
  // continuum's other cells shared out round them (distribute_hybrid_mesh). Every process builds
  // the whole region, then keeps its patches (take_patches).
  const MPI_Comm world = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(world) == 0;
  coupling::HybridLapJointSpec spec = joint_spec(scene, setup, hs, jg);
  coupling::HybridLapJoint joint = coupling::build_hybrid_lap_joint(spec); // checks the region
  choose_continuum_constants(hs, scene, setup);
  const coupling::BridgingDomain& domain = joint.domain;
  const double Lj = joint.joint_length, T = g.thickness, grip = scene.loading.grip_length;

  std::optional<OverlapCells> cells;
  coupling::ParticlePatches patches = joint_patches(joint, world, cells);
  const auto distributed =
      distribute_hybrid_mesh(*joint.mesh, joint.lattice.particles, joint.constrained, world,
                             &patches, cells ? &*cells : nullptr);
  cells.reset();
  JointPart part = take_patches(joint, std::move(patches), world);
  dem::LapJointLattice& lap = joint.lattice;
  dem::Particles& balls = lap.particles;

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
      coupling::coupled_stable_step(A, no_grips, fe, handshake, scene.solver.local_damping,
                                    node_patches(part, A.n_nodes()), part.patches.size());
  dem::SimulationSettings settings = setup.settings;
  settings.time_step = hybrid_time_step(scene, bound);
  if (part.spread) // the contacts' rebuilds as the whole model's (collective)
    settings.max_over_partners = [world](double* v, std::size_t n) {
      MPI_Allreduce(MPI_IN_PLACE, v, static_cast<int>(n), MPI_DOUBLE, MPI_MAX, world);
    };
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
  if (part.spread)
    specimen.set_bond_ids(std::move(part.bond_ids));
  TensionLoading test(specimen, loading);
  BoltWatch watch(watched, part.axes);
  if (fe.n_processes() > 1)
    watch.spread(part.bolts, world);
  test.on_new_peak = [&] { watch.at_peak(); };
  test.on_record = [&](const CurvePoint& p) { watch.record(p); };

  // --- work ------------------------------------------------------------------------------------
  const std::unique_ptr<RunCheckpoints> checkpoints =
      RunCheckpoints::open(scene, out, resume, world);
  const ParticleTotals totals = particle_totals(model);
  if (!quiet && root)
    print_hybrid_start(scene, model, totals, joint.mesh->n_active_cells(), bound);
  std::unique_ptr<ParticleSnapshotSeries> series =
      wire_hybrid_test(test, specimen, scene, out, quiet || !root, start);
  const TensionRun run =
      run_hybrid_test(*checkpoints, test, specimen, &watch, series.get(), quiet, start);

  // --- results ---------------------------------------------------------------------------------
  const nlohmann::json summary = write_joint_results(
      scene, {setup, hs, joint, model, handshake, specimen, bound, bolts, watch, part, totals}, run,
      *checkpoints, checkpoints->wall(start), out);
  if (root)
    print_joint_report(scene, summary, model, specimen, totals, run.loop_s, out);
  return exit_status(run);
}

} // namespace fdem::app
