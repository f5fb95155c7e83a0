// fdem run for Scene/specimen = wave (Scene/model = hybrid): the energy a pulse leaves behind at
// each overlap as it runs from the elements into the particles and out again.
#include "apps/commands/wave_run.h"

#include "apps/commands/hybrid_run.h"
#include "apps/commands/particle_setup.h"
#include "apps/commands/tension_report.h"
#include "common/errors.h"
#include "common/results_writer.h"
#include "coupling/handshake.h"
#include "coupling/hybrid_model.h"
#include "coupling/hybrid_plate.h"
#include "dem/spectral_time_step.h"
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace fdem::app {

namespace fs = std::filesystem;
using dealii::Point;

namespace {

void check_wave_options(const input::SceneParameters& scene) {
  if (scene.solver.local_damping != 0.0) {
    std::ostringstream msg;
    msg << "Solver/local damping = " << scene.solver.local_damping
        << ": Scene/specimen = wave measures energies on an undamped bar; set it to 0";
    throw InputError(msg.str());
  }
  if (scene.geometry.hole_diameter > 0.0)
    throw InputError("Geometry/hole diameter = " + std::to_string(scene.geometry.hole_diameter) +
                     " m: the wave bar has no hole; set it to 0");
  if (scene.coupling.region != coupling::RegionKind::band)
    throw InputError("Coupling/region = " + std::string(coupling::name(scene.coupling.region)) +
                     ": the wave bar's particles are a band across it; use band");
}

/// The bar's layout along x, from the pulse: left elements, overlap, particles, overlap, right
/// elements, each long enough that the incident pulse, what the first overlap reflects and what
/// the second leaves behind can each be measured before any of them meets an end
/// (docs/theory.md, the wave test).
struct WaveBar {
  double H = 0.0;   ///< element size
  double w = 0.0;   ///< overlap width, whole elements
  double ell = 0.0; ///< the pulse's length
  double LF = 0.0;  ///< each element-only end
  double B = 0.0;   ///< the particle-only band
  double L = 0.0;   ///< the bar
};

WaveBar wave_bar(const input::SceneParameters& scene, const ParticleSetup& setup, HybridSetup& hs) {
  WaveBar b;
  const double spacing = 2.0 * setup.radius;
  b.H = std::max(1.0, std::round(scene.coupling.element_size)) * spacing;
  b.w = std::max(1.0, std::round(hs.plate.domain.overlap_width / b.H)) * b.H;
  b.ell = 2.0 * scene.wave.half_width * b.H;
  b.LF = b.ell + 2.0 * b.w + 4.0 * b.H;
  b.B = b.ell + b.w + 4.0 * b.H;
  b.L = 2.0 * b.LF + 2.0 * b.w + b.B;
  hs.plate.geometry.length = b.L;
  hs.plate.geometry.hole_diameter = 0.0;
  hs.plate.domain.x0 = b.LF + b.w;
  hs.plate.domain.x1 = b.LF + b.w + b.B;
  hs.plate.domain.overlap_width = b.w;
  hs.plate.element_size = b.H;
  hs.plate.far_element_size = 0.0; // one size: the pulse runs through a uniform mesh
  return b;
}

/// The x = 0 end drives the pulse's component; the other two are held everywhere (a plane wave).
void drive_plane_wave(fem::ElasticitySolver& fe, bool shear) {
  const unsigned comp = shear ? 1 : 0;
  const std::array<bool, 3> held{{shear, !shear, true}};
  std::array<bool, 3> driven{{false, false, false}};
  driven[comp] = true;
  const auto unit = [comp](const Point<3>&) {
    dealii::Tensor<1, 3> v;
    v[comp] = 1.0;
    return v;
  };
  fe.set_explicit_conditions({{fem::plate_fixed_end, driven, unit, {}}}, 0.0, held);
}

/// The energies measured as the pulse runs: launched (input), reflected at the first overlap, left
/// behind at the second; the coupled leapfrog's invariant at launch and at the end.
struct WaveMeasurement {
  std::uint64_t n_in = 0, n1 = 0, n2 = 0; ///< the steps they are measured at
  double E_in = 0.0, E_R1 = 0.0, E_R2 = 0.0, E_end = 0.0;
  double invariant_in = 0.0, invariant_end = 0.0;
  std::string status = "completed", error;
  double loop_s = 0.0;

  double R1() const { return E_in > 0.0 ? E_R1 / E_in : 0.0; }
  double R2() const { return E_in - E_R1 > 0.0 ? E_R2 / (E_in - E_R1) : 0.0; }
  double drift() const { return invariant_in > 0.0 ? invariant_end / invariant_in - 1.0 : 0.0; }
};

/// Sends the pulse (a raised cosine of velocity at x = 0 over Tp) and measures; energy.csv's rows
/// go to `csv`. `energies` gives the left elements', the middle's (particles and overlaps) and the
/// right elements' energy.
WaveMeasurement send_pulse(coupling::HybridModel& model,
                           double amplitude,
                           double Tp,
                           double t_in,
                           double t1,
                           double t2,
                           double dt,
                           const std::function<std::array<double, 3>()>& energies,
                           std::ostringstream& csv) {
  WaveMeasurement m;
  const auto steps_to = [&](double t) { return static_cast<std::uint64_t>(std::ceil(t / dt)); };
  m.n_in = steps_to(t_in);
  m.n1 = steps_to(t1);
  m.n2 = steps_to(t2);
  const std::uint64_t every = std::max<std::uint64_t>(1, m.n2 / 400);
  const auto loop_start = std::chrono::steady_clock::now();
  try {
    for (std::uint64_t n = 0; n < m.n2; ++n) {
      const double t = (static_cast<double>(n) + 0.5) * dt;
      const double v = t < Tp ? amplitude * 0.5 * (1.0 - std::cos(2.0 * M_PI * t / Tp)) : 0.0;
      model.step(v);
      const std::uint64_t done = n + 1;
      if (done % every == 0 || done == m.n_in || done == m.n1 || done == m.n2) {
        const auto e = energies();
        csv << done << ',' << done * dt << ',' << e[0] << ',' << e[1] << ',' << e[2] << '\n';
        if (done == m.n_in) {
          m.E_in = e[0] + e[1] + e[2];
          m.invariant_in = model.leapfrog_energy();
        }
        if (done == m.n1)
          m.E_R1 = e[0];
        if (done == m.n2) {
          m.E_R2 = e[1];
          m.E_end = e[0] + e[1] + e[2];
          m.invariant_end = model.leapfrog_energy();
        }
      }
    }
  } catch (const std::runtime_error& e) {
    m.status = "aborted";
    m.error = e.what();
  }
  m.loop_s = seconds_since(loop_start);
  return m;
}

/// The wave run's parts, for its summary.
struct WaveRun {
  const ParticleSetup& setup;
  const HybridSetup& hs;
  const WaveBar& bar;
  const coupling::HybridPlate& plate;
  const dem::BondedParticleSimulation& sim;
  const fem::ElasticitySolver& fe;
  const coupling::HybridModel& model;
  const coupling::CoupledStepBound& bound;
};

nlohmann::json wave_summary(const input::SceneParameters& scene,
                            const WaveRun& w,
                            const WaveMeasurement& m,
                            double dt,
                            double wall) {
  const double rho = scene.material.density;
  const Voigt6 C = w.hs.continuum_constants.stiffness();
  const bool shear = scene.wave.polarisation == input::Polarisation::shear;
  const double c = std::sqrt((shear ? C(5, 5) : C(0, 0)) / rho);
  const double Tp = w.bar.ell / c;
  const auto& [setup, hs, bar, plate, sim, fe, model, bound] = w;
  const coupling::BridgingDomainSpec& built = plate.domain.spec();
  const double ell = bar.ell;
  return {
      {"scene", scene.scene.name},
      {"model", "hybrid"},
      {"specimen", "wave"},
      {"status", m.status},
      {"stop_reason", m.status == "completed" ? "the pulse has left the particles" : m.error},
      {"reflected_energy_fraction", m.R1()},
      {"second_overlap_reflected_fraction", m.R2()},
      {"energy_J",
       {{"input", m.E_in},
        {"reflected_at_first_overlap", m.E_R1},
        {"left_behind_at_second_overlap", m.E_R2},
        {"total_at_end", m.E_end}}},
      // The coupled leapfrog's invariant from the launched pulse to the end (conserved by full
      // multipliers; lumped ones take energy out).
      {"energy_drift", m.drift()},
      {"pulse",
       {{"polarisation", input::name(scene.wave.polarisation)},
        {"half_width_elements", scene.wave.half_width},
        {"length_m", ell},
        {"duration_s", Tp},
        {"amplitude_m_per_s", scene.wave.amplitude},
        {"wave_speed_m_per_s", c}}},
      {"measured_at_s",
       {{"input", m.n_in * dt}, {"first_overlap", m.n1 * dt}, {"second_overlap", m.n2 * dt}}},
      {"bar",
       {{"length_m", bar.L},
        {"width_m", scene.geometry.width},
        {"thickness_m", scene.geometry.thickness},
        {"band_x_m", {built.x0, built.x1}},
        {"overlap_width_m", built.overlap_width},
        {"element_size_m", plate.element_size},
        {"element_size_spacings", plate.element_size / (2.0 * setup.radius)}}},
      {"coupling",
       {{"multipliers", coupling::name(hs.kind)},
        {"overlap_rotations", coupling::name(hs.rotations)},
        {"weight_shape", coupling::name(built.shape)},
        {"weight_floor", built.floor},
        {"continuum_constants", input::name(scene.coupling.continuum_constants)},
        {"lattice_constants", constants_json(hs.lattice_constants)},
        {"input_constants", constants_json(hs.input_constants)},
        {"max_velocity_residual_m_per_s", model.max_velocity_residual()}}},
      {"n_particles", sim.particles().size()},
      {"n_bonds", sim.bonds().size()},
      {"n_fe_dofs", fe.n_dofs()},
      {"n_overlap_particles", plate.constrained.size()},
      {"steps", m.n2},
      {"time_step_s", dt},
      {"stable_time_step_s", bound.undamped},
      {"wall_time_s", wall},
      {"performance", {{"time_loop_s", m.loop_s}, {"coupling_s", model.coupling_seconds()}}},
      {"parameters", nlohmann::json::parse(scene.parameters_json)},
  };
}

/// The wave test's step: the requested one, refused above the coupled pair's stable step, or the
/// safety times that step.
double wave_time_step(const input::SceneParameters& scene,
                      const coupling::CoupledStepBound& bound) {
  if (scene.solver.time_step > bound.undamped) {
    std::ostringstream msg;
    msg << "Solver/time step = " << scene.solver.time_step << " s is above " << bound.undamped
        << " s, the stable step of the coupled pair: refused";
    throw InputError(msg.str());
  }
  return scene.solver.time_step > 0.0 ? scene.solver.time_step
                                      : scene.solver.safety * bound.undamped;
}

/// The console report: the reflections, the energy drift, the steps, where the results are.
void print_wave_report(const std::string& name,
                       const WaveMeasurement& m,
                       double dt,
                       double wall,
                       const fs::path& out) {
  std::cout << name << ": " << m.status << "\n  reflected at the first overlap "
            << std::setprecision(3) << 100.0 * m.R1()
            << " % of the pulse's energy, left behind at the second " << 100.0 * m.R2()
            << " %; energy drift " << 100.0 * m.drift() << " %\n  " << m.n2 << " steps of " << dt
            << " s, wall time " << format_duration(wall)
            << "\n  results: " << (out / "summary.json").string() << ", "
            << (out / "energy.csv").string() << "\n";
}

} // namespace

int run_wave(const input::SceneParameters& scene,
             const fs::path& out,
             bool quiet,
             std::chrono::steady_clock::time_point start) {
  check_wave_options(scene);
  ParticleSetup setup = particle_setup(scene);
  setup.settings.track_energy = true;
  HybridSetup hs = hybrid_setup(scene, setup);
  const bool shear = scene.wave.polarisation == input::Polarisation::shear;
  const WaveBar bar = wave_bar(scene, setup, hs);
  const double H = bar.H, w = bar.w, ell = bar.ell;
  coupling::HybridPlate plate = coupling::build_hybrid_plate(hs.plate);
  const coupling::BridgingDomainSpec& built = plate.domain.spec();
  choose_continuum_constants(hs, scene, setup);

  const fem::ElasticitySettings fs_settings =
      continuum_settings(hs, scene, setup, plate.domain, {&plate.lattice});
  const double rho = scene.material.density;
  const Voigt6 C = hs.continuum_constants.stiffness();
  fem::ElasticitySolver fe(*plate.mesh, fem::ElasticSolid{C, rho}, fs_settings);
  drive_plane_wave(fe, shear);
  const double c = std::sqrt((shear ? C(5, 5) : C(0, 0)) / rho);

  // The balls are held the same way.
  std::vector<std::uint32_t> all(plate.lattice.particles.size());
  for (std::size_t q = 0; q < all.size(); ++q)
    all[q] = static_cast<std::uint32_t>(q);
  const std::uint8_t held_dofs = static_cast<std::uint8_t>(
      (shear ? dem::prescribe_vx : dem::prescribe_vy) | dem::prescribe_vz);
  const std::vector<std::uint8_t> masks(all.size(), held_dofs);
  coupling::Handshake handshake(fe, plate.lattice.particles, plate.constrained, masks, hs.kind,
                                hs.rotations);
  handshake.set_threads(static_cast<int>(scene.solver.threads));
  fe.set_threads(static_cast<int>(scene.solver.threads));
  dem::MassScaledStiffness A(plate.lattice.particles);
  A.add_bonds(plate.lattice.particles, plate.lattice.bonds, setup.types, 0.0, 0.0);
  const coupling::CoupledStepBound bound =
      coupling::coupled_stable_step(A, masks, fe, handshake, 0.0);
  dem::SimulationSettings settings = setup.settings;
  settings.local_damping = 0.0;
  settings.contact.reset(); // nothing breaks, nothing touches
  settings.time_step = wave_time_step(scene, bound);
  dem::BondedParticleSimulation sim(plate.lattice.particles, plate.lattice.bonds, setup.types,
                                    settings);
  sim.add_boundary_group({all, held_dofs, {}, {}});
  coupling::HybridModel model(sim, fe, handshake, bound);

  // Times: the pulse launched; its tail 2 elements past the first overlap; past the second.
  const double dt = settings.time_step;
  const double Tp = ell / c;
  const double x_left = built.x0 - w, x_right = built.x1 + w;
  const auto energies = [&] {
    const double left = fe.energy_in([&](const Point<3>& p) { return p[0] < x_left; });
    const double right = fe.energy_in([&](const Point<3>& p) { return p[0] > x_right; });
    const double between =
        fe.energy_in([&](const Point<3>& p) { return p[0] >= x_left && p[0] <= x_right; }) +
        sim.kinetic_energy() + sim.bond_strain_energy();
    return std::array<double, 3>{left, between, right};
  };
  if (!quiet)
    std::cerr << "fdem run " << scene.scene.name << ": wave ("
              << input::name(scene.wave.polarisation) << ", half width " << scene.wave.half_width
              << " elements of " << H * 1e3 << " mm), bar " << bar.L * 1e3 << " mm, "
              << sim.particles().size() << " particles (" << plate.constrained.size()
              << " in the overlaps), " << fe.n_dofs() << " FE unknowns, wave speed " << c
              << " m/s, time step " << dt << " s\n";

  fs::create_directories(out);
  std::ostringstream csv;
  csv << "step,time_s,energy_left_elements_J,energy_particles_and_overlaps_J,"
         "energy_right_elements_J\n"
      << std::setprecision(10);
  const WaveMeasurement m = send_pulse(model, scene.wave.amplitude, Tp, Tp + H / c,
                                       (bar.LF + 2.0 * w + ell + 2.0 * H) / c,
                                       (built.x1 + w + ell + 2.0 * H) / c, dt, energies, csv);
  write_file_atomically(out / "energy.csv", csv.str());
  const nlohmann::json summary = wave_summary(scene, {setup, hs, bar, plate, sim, fe, model, bound},
                                              m, dt, seconds_since(start));
  write_json_atomically(out / "summary.json", summary);
  print_wave_report(scene.scene.name, m, dt, seconds_since(start), out);
  return m.status == "completed" ? 0 : 1;
}

} // namespace fdem::app
