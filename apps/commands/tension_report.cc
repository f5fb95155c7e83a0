#include "apps/commands/tension_report.h"

#include "common/results_columns.h"
#include "common/results_writer.h"
#include "common/units.h"
#include "dem/lattice.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <sys/resource.h>

namespace fdem::app {

namespace fs = std::filesystem;

std::string format_duration(double seconds) {
  std::ostringstream s;
  if (seconds < 60)
    s << std::fixed << std::setprecision(0) << seconds << " s";
  else
    s << int(seconds / 60) << " min " << int(std::fmod(seconds, 60)) << " s";
  return s.str();
}

double peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1024.0 * static_cast<double>(u.ru_maxrss); // kB on Linux
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TensionRun run_tension_test(const std::function<TensionTestResult()>& run) {
  TensionRun r;
  const auto start = std::chrono::steady_clock::now();
  try {
    r.result = run();
  } catch (const std::runtime_error& e) {
    r.status = "aborted";
    r.error = e.what();
  }
  r.loop_s = seconds_since(start);
  return r;
}

const char* break_mode_name(std::uint8_t mode) {
  const auto s = static_cast<dem::BondState>(mode);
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
  s.bond_class.resize(b.size());
  s.bond_interlaminar.resize(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    s.bond_particles[2 * k] = b.i[k];
    s.bond_particles[2 * k + 1] = b.j[k];
    s.bond_state[k] = static_cast<std::uint8_t>(b.state[k]);
    s.bond_class[k] = static_cast<std::uint8_t>(b.bond_class(k));
    s.bond_interlaminar[k] = b.is_interlaminar(k) ? 1 : 0;
  }
  return s;
}

std::function<void(const TensionTestProgress&)>
progress_printer(std::chrono::steady_clock::time_point start) {
  return [start](const TensionTestProgress& pr) {
    const double elapsed = seconds_since(start);
    const double done = pr.grip_displacement / pr.max_grip_displacement;
    std::cerr << "  step " << std::setw(8) << pr.step << "  load " << std::setw(9)
              << std::setprecision(4) << pr.load / units::kN << " kN  peak " << std::setw(9)
              << pr.peak_load / units::kN << " kN  broken " << std::setw(7) << pr.broken_bonds
              << "  grip " << std::setw(7) << pr.grip_displacement / units::mm << " mm";
    if (done > 0.01) // the limit is the grip displacement; failure usually comes earlier
      std::cerr << "  at most " << format_duration(elapsed * (1.0 / done - 1.0)) << " left";
    std::cerr << "\n";
  };
}

void write_load_displacement(const fs::path& out, const TensionTestResult& result, double area) {
  std::ostringstream csv;
  csv << columns::load_displacement_columns << '\n';
  csv << std::setprecision(10);
  for (const auto& c : result.curve)
    csv << c.step << ',' << c.time << ',' << c.grip_displacement << ',' << c.gauge_displacement
        << ',' << c.load << ',' << c.load / area << ',' << c.load_fixed_grip << ','
        << c.broken_bonds << '\n';
  write_file_atomically(out / "load_displacement.csv", csv.str());
}

BrokenBondTally write_broken_bonds(const fs::path& out,
                                   const TensionTestResult& result,
                                   const dem::Bonds& bonds,
                                   const std::function<int(std::size_t)>& plate) {
  BrokenBondTally t;
  std::ostringstream csv;
  csv << columns::broken_bonds_columns << '\n' << std::setprecision(10);
  for (const auto& r : result.broken) {
    const auto cls = bonds.bond_class(r.bond);
    const bool inter = bonds.is_interlaminar(r.bond);
    csv << r.step << ',' << r.x << ',' << r.y << ',' << r.z << ',' << dem::name(cls) << ','
        << break_mode_name(r.mode) << ',' << int(inter) << ',' << r.load << ','
        << (plate ? plate(r.bond) : 0) << '\n';
    t.by_class[dem::name(cls)] = t.by_class.value(dem::name(cls), 0) + 1;
    t.by_mode[break_mode_name(r.mode)] = t.by_mode[break_mode_name(r.mode)].get<int>() + 1;
    t.interlaminar += inter;
  }
  write_file_atomically(out / "broken_bonds.csv", csv.str());
  return t;
}

void write_particles_final(const fs::path& out,
                           const dem::Particles& p,
                           const std::function<int(std::size_t)>& plate) {
  std::ostringstream csv;
  csv << columns::particles_final_columns << '\n' << std::setprecision(8);
  for (std::size_t q = 0; q < p.size(); ++q)
    csv << p.x0[3 * q] << ',' << p.x0[3 * q + 1] << ',' << p.x0[3 * q + 2] << ','
        << p.x[3 * q] - p.x0[3 * q] << ',' << p.x[3 * q + 1] - p.x0[3 * q + 1] << ','
        << p.x[3 * q + 2] - p.x0[3 * q + 2] << ',' << (plate ? plate(q) : 0) << '\n';
  write_file_atomically(out / "particles_final.csv", csv.str());
}

nlohmann::json first_break_json(const TensionTestResult& result, const dem::Bonds& bonds) {
  if (result.broken.empty())
    return nullptr;
  const auto& r = result.broken.front();
  return {{"x_m", r.x},
          {"y_m", r.y},
          {"z_m", r.z},
          {"class", dem::name(bonds.bond_class(r.bond))},
          {"mode", break_mode_name(r.mode)},
          {"interlaminar", bonds.is_interlaminar(r.bond)},
          {"load_N", r.load},
          {"step", r.step}};
}

nlohmann::json tension_summary(const input::SceneParameters& scene,
                               const std::string& model,
                               const std::string& status,
                               const std::string& error,
                               const TensionTestResult& result,
                               const BrokenBondTally& tally,
                               const nlohmann::json& first_break,
                               std::size_t softening_at_end) {
  const double area = scene.geometry.width * scene.geometry.thickness;
  const auto ref_or_null = [](double v) { return v > 0.0 ? nlohmann::json(v) : nlohmann::json(); };
  const auto error_vs = [](double load, double ref) {
    return ref > 0.0 ? nlohmann::json(load / ref - 1.0) : nlohmann::json();
  };
  // The equilibrium reading's entries, null for a run shorter than its window (no reading).
  const double eq_peak = result.equilibrium_peak_load;
  const auto if_read = [&](const nlohmann::json& v) {
    return eq_peak > 0.0 ? v : nlohmann::json();
  };
  return {
      {"scene", scene.scene.name},
      {"model", model},
      {"status", status},
      {"stop_reason", status == "completed" ? result.stop_reason : error},
      {"peak_load_N", result.peak_load},
      {"peak_stress_Pa", result.peak_load / area},
      {"displacement_at_peak_m", result.gauge_displacement_at_peak},
      {"grip_displacement_at_peak_m", result.grip_displacement_at_peak},
      {"equilibrium_peak_load_N", if_read(eq_peak)},
      {"equilibrium_peak_stress_Pa", if_read(eq_peak / area)},
      {"grip_displacement_at_equilibrium_peak_m",
       if_read(result.grip_displacement_at_equilibrium_peak)},
      {"displacement_at_equilibrium_peak_m",
       if_read(result.gauge_displacement_at_equilibrium_peak)},
      {"equilibrium_window_steps", result.equilibrium_window_steps},
      {"grip_imbalance_at_peak", result.grip_imbalance_at_peak},
      {"initial_stiffness_N_per_m", result.initial_stiffness},
      {"gauge_modulus_Pa", result.initial_stiffness * scene.loading.gauge_length / area},
      {"steps", result.steps},
      {"held_steps", result.held_steps},
      {"holds", result.holds},
      {"broken_bonds",
       {{"total", result.broken.size()},
        {"by_class", tally.by_class},
        {"by_mode", tally.by_mode},
        {"interlaminar", tally.interlaminar},
        {"softening_at_end", softening_at_end}}},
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
      {"grip_mode", dem::name(scene.loading.grip_mode)},
      {"specimen", input::name(scene.scene.specimen)},
      {"parameters", nlohmann::json::parse(scene.parameters_json)},
  };
}

void print_tension_report(const input::SceneParameters& scene,
                          const nlohmann::json& s,
                          const std::vector<std::string>& extra,
                          const std::string& size,
                          const fs::path& out,
                          const std::string& plots) {
  const double area = scene.geometry.width * scene.geometry.thickness;
  const double peak = s["peak_load_N"].get<double>();
  const double test = scene.reference.test_peak_load;
  std::cout << scene.scene.name << ": " << s["status"].get<std::string>() << ", "
            << s["stop_reason"].get<std::string>() << std::setprecision(4);
  // The capacity of every specimen is the equilibrium reading; the moving grip's peak beside it.
  if (!s["equilibrium_peak_load_N"].is_null()) {
    const double eq = s["equilibrium_peak_load_N"].get<double>();
    std::cout << "\n  capacity (equilibrium reading) " << eq / units::kN << " kN, "
              << eq / area / units::MPa << " MPa";
    if (test > 0.0)
      std::cout << " (test " << test / units::kN << " kN: " << std::showpos << 100 * (eq / test - 1)
                << std::noshowpos << " %)";
  } else {
    std::cout << "\n  capacity: no equilibrium reading (the run is shorter than its window)";
  }
  std::cout << "\n  moving grip's peak " << peak / units::kN << " kN, " << peak / area / units::MPa
            << " MPa, grips differ by " << std::setprecision(2)
            << 100 * s["grip_imbalance_at_peak"].get<double>() << " % there"
            << std::setprecision(4);
  const auto& broken = s["broken_bonds"];
  std::cout << "\n  gauge modulus " << s["gauge_modulus_Pa"].get<double>() / units::GPa << " GPa, "
            << broken["total"].get<std::size_t>() << " broken bonds";
  if (broken["softening_at_end"].get<std::size_t>() > 0)
    std::cout << " (" << broken["softening_at_end"].get<std::size_t>() << " more softening)";
  if (!s["first_break"].is_null()) {
    const auto& f = s["first_break"];
    std::cout << "; first: " << f["class"].get<std::string>() << " in "
              << f["mode"].get<std::string>() << " at (" << f["x_m"].get<double>() / units::mm
              << ", " << f["y_m"].get<double>() / units::mm << ", "
              << f["z_m"].get<double>() / units::mm << ") mm, load "
              << f["load_N"].get<double>() / units::kN << " kN";
  }
  for (const auto& line : extra)
    std::cout << "\n  " << line;
  std::cout << "\n  " << s["steps"].get<std::uint64_t>() << " steps of "
            << s["time_step_s"].get<double>() << " s, " << size << ", wall time "
            << format_duration(s["wall_time_s"].get<double>())
            << "\n  results: " << (out / "summary.json").string() << plots << "\n";
}

bool write_plots(const fs::path& out) {
  const char* py = std::getenv("FDEM_PYTHON");
  const std::string cmd = std::string(py ? py : "/usr/bin/python3") +
                          " '" FDEM_SOURCE_DIR "/apps/scripts/plot_run.py' '" + out.string() +
                          "' > /dev/null";
  const bool ok = std::system(cmd.c_str()) == 0;
  if (!ok)
    std::cerr << "fdem run: warning: the plots were not written (" << cmd << " failed)\n";
  return ok;
}

} // namespace fdem::app
