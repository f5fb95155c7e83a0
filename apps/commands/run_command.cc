#include "apps/commands/command_line.h"
#include "apps/commands/commands.h"
#include "apps/commands/fem_plate_run.h"
#include "apps/input/scene_parameters.h"
#include "common/errors.h"
#include "common/particle_snapshot.h"
#include "common/results_writer.h"
#include "common/units.h"
#include "dem/bolt_assembly.h"
#include "dem/contact_stiffness.h"
#include "dem/lap_joint_model.h"
#include "dem/plate_lattice.h"
#include "dem/plate_tension_test.h"
#include "dem/spectral_time_step.h"
#include "dem/stable_time_step.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

namespace fdem::app {

const char* const run_help =
    R"(usage: fdem run SCENE.prm [--output DIR] [--set "Section/entry=value"]... [--quiet]

Runs a scene: a tension test of a plate or of a single-bolt lap joint (Scene/specimen) in the
bonded-particle model (Scene/model = dem), or a static elastic test of a plate in the continuum
model (Scene/model = fem). A joint's bolt is a free rigid body (shank and washers) meeting the
balls through frictional contact, its plates meet through contact in the lap, and its
deformation is measured across the lap (Loading/gauge length, centred on the bolt).
dem: the lattice, its contact stiffness (the paper's Eq. 8 / Eq. 6), the bond strengths, the grips
and the time step come from the scene file. fem: the mesh (Mesh: generated, or a gmsh file), the
element degree, the grip mode and the end displacement (Loading/max grip displacement; 0: 0.1 %
of the length). `fdem template scene` prints every entry with its help.

Writes to DIR (default results/<Scene/name>/):
  summary.json            peak load and stress (the moving grip's reaction), displacement at the
                          peak, the equilibrium peak (the mean of both grips' reactions over one
                          wave transit: the load carried in equilibrium) and the grips' imbalance
                          at the peak, initial stiffness, the first
                          bond to break (where, class, mode, load), broken bonds by class and mode
                          (and those still softening at the end, with a fracture energy), time
                          step, steps, wall time, the comparison with the scene's Reference, and
                          every input entry as read; performance (bond and contact updates per
                          second); lap joints add joint (the bolt's tilt, displacement and
                          contacts, broken bonds by plate and by section)
  load_displacement.csv   step,time_s,grip_displacement_m,gauge_displacement_m,load_N,stress_Pa,
                          load_fixed_grip_N,broken_bonds
  broken_bonds.csv        every broken bond: step, midpoint, class, mode, interlaminar, load, plate
                          (0 lower, 1 upper; plates: 0)
  particles_final.csv     lap joints: every ball's reference position, final displacement, plate
  particles.xdmf          HDF5 snapshots (snapshots/*.h5) for ParaView: positions, displacements,
                          bond state; open particles.xdmf with the "XDMF Reader"
  load_displacement.png, damage_map.png   (Output/plots; needs Debian's python3-matplotlib);
                          lap joints also damage_top.png (each plate from above),
                          damage_side.png (the deformed joint from the side: its rotation) and
                          damage_sections.png (Output/longitudinal and transverse sections,
                          broken interlaminar bonds marked: delamination)
fem writes summary.json (stiffness, gauge modulus, the stress concentration factor at a hole and
Lekhnitskii's value, unknowns, CG iterations, wall time) and fem.xdmf / fem.h5 (displacement_m,
stress_*_Pa) for ParaView.

options:
  --output DIR   results directory
  --set S/E=V    override an entry (repeatable)
  --quiet        no progress lines on stderr
  -h, --help     this text

A requested time step above the stable one, or above the limit under the local damping (found by
Lanczos iteration in every run), is refused with both numbers; an automatic Gershgorin step above
that limit falls back to the safety times it (said on stderr). A non-finite value stops the run
naming the step and the particle (exit status 1, summary.json says "status": "aborted").
)";

namespace {

namespace fs = std::filesystem;

// Strengths are given in the material's axes; `turned` maps them to the plate's (xx <-> yy,
// xz <-> yz), for a coupon cut across the rovings.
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

const char* mode_name(dem::BondState s) {
  return s == dem::BondState::broken_tension ? "tension"
         : s == dem::BondState::broken_shear ? "shear"
                                             : "intact";
}

ParticleSnapshot snapshot_of(const dem::BondedParticleSimulation& sim) {
  const auto& p = sim.particles();
  const auto& b = sim.bonds();
  ParticleSnapshot s;
  s.time_s = sim.time();
  s.step = sim.steps_done();
  s.positions = p.x;
  s.displacements.resize(p.x.size());
  for (std::size_t k = 0; k < p.x.size(); ++k)
    s.displacements[k] = p.x[k] - p.x0[k];
  s.radii = p.radius;
  s.bond_particles.resize(2 * b.size());
  s.bond_state.resize(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    s.bond_particles[2 * k] = b.i[k];
    s.bond_particles[2 * k + 1] = b.j[k];
    s.bond_state[k] = static_cast<std::uint8_t>(b.state[k]);
  }
  s.bond_class = b.cls;
  s.bond_interlaminar = b.interlaminar;
  return s;
}

std::string format_duration(double seconds) {
  std::ostringstream s;
  if (seconds < 60)
    s << std::fixed << std::setprecision(0) << seconds << " s";
  else
    s << int(seconds / 60) << " min " << int(std::fmod(seconds, 60)) << " s";
  return s.str();
}

} // namespace

int run_command(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"--output"}, {"--quiet"});
  if (cl.help()) {
    std::cout << run_help;
    return 0;
  }
  if (cl.positional().size() != 1)
    throw InputError("run needs exactly one SCENE.prm (got " +
                     std::to_string(cl.positional().size()) + "); see fdem run --help");
  const fs::path scene_file = cl.positional().front();
  const bool quiet = cl.flag("--quiet");
  const auto start = std::chrono::steady_clock::now();

  // --- everything the user gave is read and checked before any work ---------------------------
  const auto scene = input::SceneParameters::read(scene_file, cl.overrides());
  if (scene.scene.model == "hybrid")
    throw InputError("Scene/model = hybrid is not available yet: this build runs the particle "
                     "model (dem) and the continuum model (fem); the handshake comes with its "
                     "issue");
  const fs::path out = cl.value("--output") ? fs::path(*cl.value("--output"))
                                            : fs::path("results") / scene.scene.name;
  if (scene.scene.model == "fem")
    return run_fem_plate(scene, scene_file, out, quiet);

  const auto kind = dem::lattice_kind_from_string(scene.lattice.kind);
  const bool joint = scene.scene.specimen == "lap joint";
  dem::PlateGeometry geometry{scene.geometry.length, scene.geometry.width, scene.geometry.thickness,
                              scene.geometry.hole_diameter};
  dem::LapJointGeometry joint_geometry{scene.geometry.width, scene.geometry.thickness,
                                       scene.geometry.hole_diameter, scene.joint.lap_length,
                                       scene.geometry.length - scene.joint.lap_length};
  dem::LatticeSpec spec{kind, scene.lattice.layers, scene.lattice.radius_multiplier,
                        scene.geometry.laminae};
  const double R = scene.ball_radius();
  const bool turned = scene.geometry.roving_direction == "y";
  const auto material = turned ? scene.material.elastic.turned_about_z() : scene.material.elastic;
  const auto stiffness =
      dem::calibrate_contact_stiffness(material, {kind, R, scene.lattice.radius_multiplier});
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
    plate = dem::build_plate_lattice(geometry, spec, scene.material.density);
  }
  const auto types = dem::make_bond_types(stiffness, strengths_from(scene.strength, turned));

  dem::SimulationSettings settings;
  settings.local_damping = scene.solver.local_damping;
  settings.beta = scene.solver.beta;
  settings.threads = static_cast<int>(scene.solver.threads);
  double contact_kn = 0.0, contact_ks = 0.0;
  if (scene.contact.enabled) {
    // Default: the softest face bond's kn A, so that a new contact never stiffens a ball beyond
    // what its bonds gave it (a broken bond's pair keeps its own bond's stiffness anyway).
    contact_kn = scene.contact.normal_stiffness;
    if (!(contact_kn > 0.0)) {
      contact_kn = std::numeric_limits<double>::max();
      for (auto c : {dem::BondClass::xx, dem::BondClass::yy, dem::BondClass::zz})
        contact_kn = std::min(contact_kn, types[dem::bond_type_index(c, false)].kn_area);
    }
    contact_ks = scene.contact.stiffness_ratio * contact_kn;
    settings.contact =
        dem::LinearContactCoefficients{contact_kn, contact_ks, scene.contact.friction};
    settings.verlet_skin = 0.2 * R;
  }
  // The joint: its lattice, its bolt and its stable step (with the joint's own contacts).
  std::unique_ptr<dem::BoltAssembly> bolt;
  double bolt_mass_scale = 1.0;
  dem::StableTimeStep stable;
  const auto step_method = dem::stable_step_method_from_string(scene.solver.time_step_bound);
  if (joint) {
    joint_model = dem::build_lap_joint_model(
        joint_geometry, spec, scene.material.density, types, *settings.contact,
        {scene.joint.washer_diameter, scene.joint.bolt_mass, scene.joint.bolt_friction},
        step_method, scene.solver.local_damping);
    lap = &joint_model->lattice;
    bolt = std::move(joint_model->bolt);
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
    if (step_method == dem::StableStepMethod::lanczos)
      dem::refine_with_lanczos(stable, A, scene.solver.local_damping);
    else
      dem::find_damped_limit(stable, A, scene.solver.local_damping);
  }
  bool step_reduced = false;
  if (scene.solver.time_step > 0.0) {
    if (scene.solver.time_step > stable.critical) {
      std::ostringstream msg;
      msg << "Solver/time step = " << scene.solver.time_step << " s is above the stable step "
          << stable.critical << " s ("
          << (stable.lanczos ? std::string("Lanczos: the assembly's largest eigenfrequency")
                             : std::string("Gershgorin bound, limited by the ") +
                                   (stable.limited_by_rotation ? "rotation" : "translation") +
                                   " of particle " + std::to_string(stable.limiting_particle))
          << "): refused. Use at most " << stable.critical << " s, or 0 for the automatic step";
      throw InputError(msg.str());
    }
    if (scene.solver.time_step > stable.damped_limit) {
      std::ostringstream msg;
      msg << "Solver/time step = " << scene.solver.time_step << " s is above "
          << stable.damped_limit
          << " s, the stable step under Solver/local damping = " << scene.solver.local_damping
          << " (2 / sqrt((1 + alpha) lambda_max), lambda_max by Lanczos): refused. Use at most "
          << stable.damped_limit << " s, or 0 for the automatic step";
      throw InputError(msg.str());
    }
    settings.time_step = scene.solver.time_step;
  } else {
    settings.time_step = dem::automatic_time_step(stable, scene.solver.safety, &step_reduced);
  }

  dem::TensionTestSettings test_settings;
  test_settings.grip_mode = dem::grip_mode_from_string(scene.loading.grip_mode);
  test_settings.grip_length = scene.loading.grip_length;
  test_settings.grip_velocity = scene.loading.grip_velocity;
  test_settings.ramp_time = scene.loading.ramp_time;
  test_settings.gauge_length = scene.loading.gauge_length;
  test_settings.stop_load_fraction = scene.loading.stop_load_fraction;
  test_settings.max_grip_displacement = scene.loading.max_grip_displacement;
  test_settings.max_steps = scene.loading.max_steps;
  test_settings.equilibrium_ratio = scene.loading.equilibrium_ratio;
  test_settings.hold_after_break = scene.loading.hold_after_break;
  test_settings.restart_ramp = scene.loading.restart_ramp;
  test_settings.stop_travel_after_peak = scene.loading.stop_travel_after_peak;

  const std::size_t n_particles = particles.size(), n_bonds = bonds.size();
  // Grips and gauge are checked here, before any work.
  const dem::TensionSpecimen specimen =
      joint ? dem::lap_joint_specimen(*lap, joint_geometry, test_settings)
            : dem::plate_specimen(*plate, geometry, test_settings);
  dem::BondedParticleSimulation sim(particles, bonds, types, settings);
  if (bolt)
    sim.add_body(bolt.get());
  dem::TensionTest test(sim, specimen, test_settings);
  // The bolt's state at the peak load.
  double bolt_tilt_at_peak = 0.0;
  dem::Vec3 bolt_shift_at_peak;
  if (bolt)
    test.on_new_peak = [&] {
      bolt_tilt_at_peak = bolt->tilt();
      bolt_shift_at_peak = bolt->bolt().centre - lap->bolt_axis;
    };

  // --- work ------------------------------------------------------------------------------------
  fs::create_directories(out);
  fs::remove_all(out / "snapshots");
  if (!quiet) {
    std::cerr << "fdem run " << scene.scene.name << ": " << n_particles << " particles, " << n_bonds
              << " bonds (" << dem::name(kind) << " lattice, R = " << R / units::mm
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
    test.on_progress = [&](const dem::TensionTestProgress& pr) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double done = pr.grip_displacement / pr.max_grip_displacement;
      std::cerr << "  step " << std::setw(8) << pr.step << "  load " << std::setw(9)
                << std::setprecision(4) << pr.load / units::kN << " kN  peak " << std::setw(9)
                << pr.peak_load / units::kN << " kN  broken " << std::setw(7) << pr.broken_bonds
                << "  grip " << std::setw(7) << pr.grip_displacement / units::mm << " mm";
      if (done > 0.01) // the limit is the grip displacement; failure usually comes earlier
        std::cerr << "  at most " << format_duration(elapsed * (1.0 / done - 1.0)) << " left";
      std::cerr << "\n";
    };

  std::string status = "completed", error;
  dem::TensionTestResult result;
  const auto loop_start = std::chrono::steady_clock::now();
  try {
    result = test.run();
  } catch (const std::runtime_error& e) {
    status = "aborted";
    error = e.what();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double loop_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();

  // --- results ---------------------------------------------------------------------------------
  const double area = scene.geometry.width * scene.geometry.thickness;
  {
    std::ostringstream csv;
    csv << "step,time_s,grip_displacement_m,gauge_displacement_m,load_N,stress_Pa,"
           "load_fixed_grip_N,broken_bonds\n";
    csv << std::setprecision(10);
    for (const auto& c : result.curve)
      csv << c.step << ',' << c.time << ',' << c.grip_displacement << ',' << c.gauge_displacement
          << ',' << c.load << ',' << c.load / area << ',' << c.load_fixed_grip << ','
          << c.broken_bonds << '\n';
    write_file_atomically(out / "load_displacement.csv", csv.str());
  }
  nlohmann::json by_class = nlohmann::json::object(), by_mode = {{"tension", 0}, {"shear", 0}};
  std::size_t interlaminar_broken = 0;
  {
    std::ostringstream csv;
    csv << "step,x_m,y_m,z_m,class,mode,interlaminar,load_N,plate\n" << std::setprecision(10);
    for (const auto& r : result.broken) {
      const auto cls = static_cast<dem::BondClass>(sim.bonds().cls[r.bond]);
      const bool inter = sim.bonds().interlaminar[r.bond] != 0;
      csv << r.step << ',' << r.x << ',' << r.y << ',' << r.z << ',' << dem::name(cls) << ','
          << mode_name(r.mode) << ',' << int(inter) << ',' << r.load << ','
          << (lap ? int(lap->plate[sim.bonds().i[r.bond]]) : 0) << '\n';
      by_class[dem::name(cls)] = by_class.value(dem::name(cls), 0) + 1;
      by_mode[mode_name(r.mode)] = by_mode[mode_name(r.mode)].get<int>() + 1;
      interlaminar_broken += inter;
    }
    write_file_atomically(out / "broken_bonds.csv", csv.str());
  }
  nlohmann::json first_break = nullptr;
  if (!result.broken.empty()) {
    const auto& r = result.broken.front();
    first_break = {{"x_m", r.x},
                   {"y_m", r.y},
                   {"z_m", r.z},
                   {"class", dem::name(static_cast<dem::BondClass>(sim.bonds().cls[r.bond]))},
                   {"mode", mode_name(r.mode)},
                   {"interlaminar", sim.bonds().interlaminar[r.bond] != 0},
                   {"load_N", r.load},
                   {"step", r.step}};
  }
  nlohmann::json geometry_json = {{"length_m", geometry.length},
                                  {"width_m", geometry.width},
                                  {"thickness_m", geometry.thickness},
                                  {"hole_diameter_m", geometry.hole_diameter}};
  nlohmann::json joint_json = nullptr;
  if (joint) {
    const dem::RigidBolt& b = bolt->bolt();
    geometry_json["lap_length_m"] = joint_geometry.lap_length;
    geometry_json["free_length_m"] = joint_geometry.free_length;
    geometry_json["joint_length_m"] = lap->upper_shift + lap->plate_length;
    geometry_json["lower_plate_x_m"] = {0.0, lap->plate_length};
    geometry_json["upper_plate_x_m"] = {lap->upper_shift, lap->upper_shift + lap->plate_length};
    geometry_json["hole_center_m"] = {lap->bolt_axis.x, lap->bolt_axis.y};
    geometry_json["washer_diameter_m"] = scene.joint.washer_diameter;
    // Broken bonds in the section cuts, all and interlaminar, as the paper's Fig. 22(e-f) shows
    // them: bond midpoints in the slab [at - R, at + R) (half open, so that the diagonal bonds
    // between two ball rows, whose midpoints lie half way, count in one slab only).
    const auto cut = [&](bool longitudinal, double at) {
      std::size_t all = 0, inter = 0;
      for (const auto& r : result.broken)
        if (const double d = (longitudinal ? r.y : r.x) - at;
            d >= -R * (1.0 + 1e-6) && d < R * (1.0 - 1e-6)) {
          ++all;
          inter += sim.bonds().interlaminar[r.bond] != 0;
        }
      return nlohmann::json{
          {longitudinal ? "y_m" : "x_m", at}, {"broken", all}, {"interlaminar", inter}};
    };
    nlohmann::json longitudinal = nlohmann::json::array(), transverse = nlohmann::json::array();
    for (double y : scene.output.longitudinal_sections)
      longitudinal.push_back(cut(true, y));
    for (double dx : scene.output.transverse_sections)
      transverse.push_back(cut(false, lap->bolt_axis.x + dx));
    std::size_t upper = 0, upper_inter = 0, lower_inter = 0;
    for (const auto& r : result.broken) {
      const bool up = lap->plate[sim.bonds().i[r.bond]] == 1;
      const bool inter = sim.bonds().interlaminar[r.bond] != 0;
      upper += up;
      (up ? upper_inter : lower_inter) += inter;
    }
    // The cleavage split of each plate (the 25 mm test's mode): from the hole's edge to the
    // free end on the side the bolt bears on, across the yy bonds.
    nlohmann::json cleavage_json;
    for (int side = 0; side < 2; ++side) {
      const dem::CleavageSplit c =
          dem::cleavage_split(*lap, geometry.hole_diameter, side, sim.bonds(), result.broken);
      cleavage_json[side == 0 ? "lower" : "upper"] = {{"columns", c.columns},
                                                      {"split_columns", c.split},
                                                      {"split_fraction", c.fraction()},
                                                      {"yy_broken", c.yy_broken}};
    }
    joint_json = {
        {"bolt",
         {{"radius_m", b.radius},
          {"washer_radius_m", b.washer_radius},
          {"mass_kg", bolt->inertia().mass},
          {"mass_scale", bolt_mass_scale},
          {"tilt_at_peak_deg", bolt_tilt_at_peak * 180.0 / M_PI},
          {"tilt_final_deg", bolt->tilt() * 180.0 / M_PI},
          {"displacement_at_peak_m",
           {bolt_shift_at_peak.x, bolt_shift_at_peak.y, bolt_shift_at_peak.z}},
          {"contacts_shank_final", bolt->touching_shank()},
          {"contacts_washers_final", bolt->touching_washers()}}},
        {"broken_bonds_by_plate",
         {{"lower", {{"total", result.broken.size() - upper}, {"interlaminar", lower_inter}}},
          {"upper", {{"total", upper}, {"interlaminar", upper_inter}}}}},
        {"sections", {{"longitudinal", longitudinal}, {"transverse", transverse}}},
        {"cleavage", cleavage_json},
    };
    // The final state, for the side view and the section pictures.
    std::ostringstream csv;
    csv << "x0_m,y0_m,z0_m,ux_m,uy_m,uz_m,plate\n" << std::setprecision(8);
    const auto& pp = sim.particles();
    for (std::size_t q = 0; q < pp.size(); ++q)
      csv << pp.x0[3 * q] << ',' << pp.x0[3 * q + 1] << ',' << pp.x0[3 * q + 2] << ','
          << pp.x[3 * q] - pp.x0[3 * q] << ',' << pp.x[3 * q + 1] - pp.x0[3 * q + 1] << ','
          << pp.x[3 * q + 2] - pp.x0[3 * q + 2] << ',' << int(lap->plate[q]) << '\n';
    write_file_atomically(out / "particles_final.csv", csv.str());
  }
  const auto ref_or_null = [](double v) { return v > 0.0 ? nlohmann::json(v) : nlohmann::json(); };
  const auto error_vs = [](double load, double ref) {
    return ref > 0.0 ? nlohmann::json(load / ref - 1.0) : nlohmann::json();
  };
  // The equilibrium reading's entries, null for a run shorter than its window (no reading).
  const double eq_peak = result.equilibrium_peak_load;
  const auto if_read = [&](const nlohmann::json& v) {
    return eq_peak > 0.0 ? v : nlohmann::json();
  };
  const std::size_t n_softening = sim.softening_bond_count(); // bonds past their strength, unbroken
  nlohmann::json summary = {
      {"scene", scene.scene.name},
      {"model", "dem"},
      {"status", status},
      {"stop_reason", status == "completed" ? result.stop_reason : error},
      {"peak_load_N", result.peak_load},
      {"peak_stress_Pa", result.peak_load / area},
      {"displacement_at_peak_m", result.gauge_displacement_at_peak},
      {"grip_displacement_at_peak_m", result.grip_displacement_at_peak},
      {"equilibrium_peak_load_N", if_read(eq_peak)},
      {"grip_displacement_at_equilibrium_peak_m",
       if_read(result.grip_displacement_at_equilibrium_peak)},
      {"displacement_at_equilibrium_peak_m",
       if_read(result.gauge_displacement_at_equilibrium_peak)},
      {"equilibrium_window_steps", result.equilibrium_window_steps},
      {"grip_imbalance_at_peak", result.grip_imbalance_at_peak},
      {"initial_stiffness_N_per_m", result.initial_stiffness},
      {"gauge_modulus_Pa", result.initial_stiffness * scene.loading.gauge_length / area},
      {"n_particles", n_particles},
      {"n_bonds", n_bonds},
      {"n_fe_dofs", 0},
      {"steps", result.steps},
      {"held_steps", result.held_steps},
      {"holds", result.holds},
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
        {"bond_updates", sim.bond_updates()},
        {"contact_updates", sim.contact_updates() + (bolt ? bolt->contact_updates() : 0)},
        {"bond_updates_per_s", sim.bond_updates() / std::max(loop_wall, 1e-9)},
        {"contact_updates_per_s", (sim.contact_updates() + (bolt ? bolt->contact_updates() : 0)) /
                                      std::max(loop_wall, 1e-9)}}},
      {"broken_bonds",
       {{"total", result.broken.size()},
        {"by_class", by_class},
        {"by_mode", by_mode},
        {"interlaminar", interlaminar_broken},
        {"softening_at_end", n_softening}}},
      {"first_break", first_break},
      {"reference",
       {{"test_peak_load_N", ref_or_null(scene.reference.test_peak_load)},
        {"paper_dem_peak_load_N", ref_or_null(scene.reference.paper_dem_peak_load)},
        {"error_vs_test", error_vs(result.peak_load, scene.reference.test_peak_load)},
        {"error_vs_paper_dem", error_vs(result.peak_load, scene.reference.paper_dem_peak_load)},
        {"equilibrium_error_vs_test", if_read(error_vs(eq_peak, scene.reference.test_peak_load))},
        {"equilibrium_error_vs_paper_dem",
         if_read(error_vs(eq_peak, scene.reference.paper_dem_peak_load))},
        {"source", scene.reference.source}}},
      {"geometry", geometry_json},
      {"lattice",
       {{"kind", dem::name(kind)},
        {"radius_m", R},
        {"balls", plate ? nlohmann::json{plate->cells[0], plate->cells[1], plate->cells[2]}
                        : nlohmann::json()},
        {"lattice_size_m", plate ? nlohmann::json{plate->cells[0] * 2 * R, plate->cells[1] * 2 * R,
                                                  plate->cells[2] * 2 * R}
                                 : nlohmann::json()}}},
      {"grip_mode", scene.loading.grip_mode},
      {"specimen", scene.scene.specimen},
      {"joint", joint_json},
      {"parameters", nlohmann::json::parse(scene.parameters_json)},
  };
  write_json_atomically(out / "summary.json", summary);

  bool plotted = false;
  if (scene.output.plots) {
    const char* py = std::getenv("FDEM_PYTHON");
    const std::string cmd = std::string(py ? py : "/usr/bin/python3") +
                            " '" FDEM_SOURCE_DIR "/apps/scripts/plot_run.py' '" + out.string() +
                            "' > /dev/null";
    plotted = std::system(cmd.c_str()) == 0;
    if (!plotted)
      std::cerr << "fdem run: warning: the plots were not written (" << cmd << " failed)\n";
  }

  std::cout << scene.scene.name << ": " << status << ", "
            << (status == "completed" ? result.stop_reason : error) << "\n  peak load "
            << std::setprecision(4) << result.peak_load / units::kN << " kN, peak stress "
            << result.peak_load / area / units::MPa << " MPa";
  if (scene.reference.test_peak_load > 0.0)
    std::cout << " (test " << scene.reference.test_peak_load / units::kN << " kN: " << std::showpos
              << 100 * (result.peak_load / scene.reference.test_peak_load - 1) << std::noshowpos
              << " %)";
  if (eq_peak > 0.0) {
    std::cout << "\n  equilibrium peak " << eq_peak / units::kN << " kN";
    if (scene.reference.test_peak_load > 0.0)
      std::cout << " (" << std::showpos << 100 * (eq_peak / scene.reference.test_peak_load - 1)
                << std::noshowpos << " %)";
    std::cout << ", grips differ by " << std::setprecision(2) << 100 * result.grip_imbalance_at_peak
              << " % at the peak" << std::setprecision(4);
  }
  std::cout << "\n  gauge modulus "
            << result.initial_stiffness * scene.loading.gauge_length / area / units::GPa << " GPa, "
            << result.broken.size() << " broken bonds";
  if (n_softening > 0)
    std::cout << " (" << n_softening << " more softening)";
  if (!result.broken.empty()) {
    const auto& f = first_break;
    std::cout << "; first: " << f["class"].get<std::string>() << " in "
              << f["mode"].get<std::string>() << " at (" << f["x_m"].get<double>() / units::mm
              << ", " << f["y_m"].get<double>() / units::mm << ", "
              << f["z_m"].get<double>() / units::mm << ") mm, load "
              << f["load_N"].get<double>() / units::kN << " kN";
  }
  if (joint) {
    const auto& b = summary["joint"]["bolt"];
    std::cout << "\n  joint: " << interlaminar_broken
              << " broken interlaminar bonds (delamination), "
              << "bolt tilt " << std::setprecision(3) << b["tilt_at_peak_deg"].get<double>()
              << " deg at the peak, " << b["tilt_final_deg"].get<double>() << " deg at the end"
              << std::setprecision(4);
  }
  std::cout << "\n  " << result.steps << " steps of " << settings.time_step << " s, " << n_particles
            << " particles, " << n_bonds << " bonds, wall time " << format_duration(wall)
            << "\n  results: " << (out / "summary.json").string()
            << (plotted ? joint ? " (plots: load_displacement.png, damage_map.png, damage_top.png, "
                                  "damage_side.png, damage_sections.png)"
                                : " (plots: load_displacement.png, damage_map.png)"
                        : "")
            << "\n";
  return status == "completed" ? 0 : 1;
}

} // namespace fdem::app
