#include "apps/commands/joint_report.h"

#include "apps/commands/tension_report.h"
#include "common/results_columns.h"
#include "common/results_writer.h"
#include "dem/bolt_failure.h"
#include "dem/spring_bolt_estimate.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace fdem::app {

namespace fs = std::filesystem;

dem::LapJointGeometry joint_geometry(const input::SceneParameters& scene) {
  dem::LapJointGeometry g;
  g.width = scene.geometry.width;
  g.thickness = scene.geometry.thickness;
  g.hole_diameter = scene.geometry.hole_diameter;
  g.lap_length = scene.joint.lap_length;
  g.free_length = scene.geometry.length - scene.joint.lap_length;
  g.bolt_rows = scene.joint.bolt_rows;
  g.bolt_columns = scene.joint.bolt_columns;
  g.pitch = scene.joint.pitch;
  g.gauge = scene.joint.gauge;
  g.washer_diameter = scene.joint.washer_diameter;
  return g;
}

BoltWatch::BoltWatch(std::vector<const dem::BoltAssembly*> bolts, std::vector<dem::Vec3> axes)
    : bolts_(std::move(bolts))
    , axes_(std::move(axes))
    , tilt_(axes_.size(), 0.0)
    , load_(axes_.size(), 0.0)
    , shift_(axes_.size()) {
  for (std::size_t k = 0; k < bolts_.size(); ++k)
    ids_.push_back(k);
}

void BoltWatch::spread(std::vector<std::size_t> ids, MPI_Comm comm) {
  if (ids.size() != bolts_.size())
    throw std::invalid_argument("BoltWatch::spread: " + std::to_string(ids.size()) + " ids for " +
                                std::to_string(bolts_.size()) + " bolts");
  ids_ = std::move(ids);
  comm_ = comm;
  spread_ = true;
}

const dem::BoltAssembly& BoltWatch::first_bolt() const {
  if (ids_.empty() || ids_.front() != 0)
    throw std::logic_error("BoltWatch::first_bolt: the joint's first bolt is on another process");
  return *bolts_.front();
}

std::vector<double> BoltWatch::values_now() const {
  // per bolt held here: its index, then the five values
  constexpr std::size_t per = 5;
  std::vector<double> mine;
  for (std::size_t k = 0; k < bolts_.size(); ++k) {
    const dem::Vec3 shift = bolts_[k]->bolt().centre - axes_[ids_[k]];
    mine.insert(mine.end(), {static_cast<double>(ids_[k]), bolts_[k]->tilt(),
                             bolts_[k]->force_by_plate()[1].x, shift.x, shift.y, shift.z});
  }
  const std::vector<std::vector<double>> parts =
      spread_ ? dealii::Utilities::MPI::all_gather(comm_, mine)
              : std::vector<std::vector<double>>{mine};
  std::vector<double> all(per * axes_.size(), 0.0);
  for (const auto& part : parts)
    for (std::size_t e = 0; e + per < part.size(); e += per + 1)
      std::copy(part.begin() + static_cast<std::ptrdiff_t>(e + 1),
                part.begin() + static_cast<std::ptrdiff_t>(e + 1 + per),
                all.begin() + static_cast<std::ptrdiff_t>(per * static_cast<std::size_t>(part[e])));
  return all;
}

void BoltWatch::at_peak() {
  const std::vector<double> v = values_now();
  for (std::size_t k = 0; k < size(); ++k) {
    tilt_[k] = v[5 * k];
    load_[k] = v[5 * k + 1];
    shift_[k] = dem::Vec3::load(&v[5 * k + 2]);
  }
}

void BoltWatch::record(const CurvePoint& p) {
  const std::vector<double> v = values_now();
  std::vector<double> loads(size());
  for (std::size_t k = 0; k < size(); ++k)
    loads[k] = v[5 * k + 1];
  history_.emplace_back(p, std::move(loads));
}

void BoltWatch::save_state(StateArchive& a, const std::string& prefix) const {
  std::vector<double> peak;
  for (std::size_t k = 0; k < size(); ++k)
    peak.insert(peak.end(), {tilt_[k], load_[k], shift_[k].x, shift_[k].y, shift_[k].z});
  a.put(prefix + ".at_peak", peak);
  std::vector<std::uint64_t> steps;
  std::vector<double> rows;
  for (const auto& [p, loads] : history_) {
    steps.push_back(p.step);
    rows.insert(rows.end(), {p.grip_displacement, p.load});
    rows.insert(rows.end(), loads.begin(), loads.end());
  }
  a.put(prefix + ".history_steps", steps);
  a.put(prefix + ".history", rows);
}

void BoltWatch::restore_state(const StateArchive& a, const std::string& prefix) {
  const std::size_t B = size();
  std::vector<double> peak;
  a.get(prefix + ".at_peak", peak, 5 * B);
  for (std::size_t k = 0; k < B; ++k) {
    tilt_[k] = peak[5 * k];
    load_[k] = peak[5 * k + 1];
    shift_[k] = dem::Vec3::load(&peak[5 * k + 2]);
  }
  const auto& steps = a.get<std::uint64_t>(prefix + ".history_steps");
  std::vector<double> rows;
  a.get(prefix + ".history", rows, (2 + B) * steps.size());
  history_.clear();
  for (std::size_t r = 0; r < steps.size(); ++r) {
    CurvePoint p;
    p.step = steps[r];
    p.grip_displacement = rows[(2 + B) * r];
    p.load = rows[(2 + B) * r + 1];
    history_.emplace_back(
        p, std::vector<double>(rows.begin() + (2 + B) * r + 2, rows.begin() + (2 + B) * (r + 1)));
  }
}

void BoltWatch::write_csv(const fs::path& file) const {
  std::ostringstream csv;
  csv << columns::bolt_loads_columns;
  for (std::size_t k = 0; k < size(); ++k)
    csv << ",bolt_" << k << "_N";
  csv << "\n" << std::setprecision(10);
  for (const auto& [p, loads] : history_) {
    csv << p.step << "," << p.grip_displacement << "," << p.load;
    for (const double f : loads)
      csv << "," << f;
    csv << "\n";
  }
  write_file_atomically(file, csv.str());
}

namespace {

/// Broken bonds in the section cuts, all and interlaminar, as the paper's Fig. 22(e-f) shows them:
/// bond midpoints in the slab [at - R, at + R) (half open, so that the diagonal bonds between two
/// ball rows, whose midpoints lie half way, count in one slab only), and which they are (their
/// rows in broken_bonds.csv, from 0: the plots draw these).
nlohmann::json section_cuts(const input::SceneParameters& scene,
                            const dem::LapJointLattice& lap,
                            const dem::Bonds& bonds,
                            const TensionTestResult& result) {
  const double R = scene.ball_radius();
  const auto cut = [&](bool longitudinal, double at) {
    std::size_t inter = 0;
    std::vector<std::size_t> rows;
    for (std::size_t k = 0; k < result.broken.size(); ++k)
      if (const double d =
              (result.broken[k].*(longitudinal ? &BrokenBondRecord::y : &BrokenBondRecord::x)) - at;
          d >= -R * (1.0 + 1e-6) && d < R * (1.0 - 1e-6)) {
        rows.push_back(k);
        inter += bonds.is_interlaminar(result.broken[k].bond);
      }
    return nlohmann::json{{longitudinal ? "y_m" : "x_m", at},
                          {"broken", rows.size()},
                          {"interlaminar", inter},
                          {"rows", rows}};
  };
  nlohmann::json longitudinal = nlohmann::json::array(), transverse = nlohmann::json::array();
  for (double y : scene.output.longitudinal_sections)
    longitudinal.push_back(cut(true, y));
  for (double dx : scene.output.transverse_sections)
    transverse.push_back(cut(false, lap.bolt_axis.x + dx));
  return {{"longitudinal", longitudinal}, {"transverse", transverse}};
}

/// Broken bonds by plate, all and interlaminar.
nlohmann::json broken_by_plate(const dem::LapJointLattice& lap,
                               const dem::Bonds& bonds,
                               const TensionTestResult& result) {
  std::size_t upper = 0, upper_inter = 0, lower_inter = 0;
  for (const auto& r : result.broken) {
    const bool up = lap.plate[bonds.i[r.bond]] == 1;
    const bool inter = bonds.is_interlaminar(r.bond);
    upper += up;
    (up ? upper_inter : lower_inter) += inter;
  }
  return {{"lower", {{"total", result.broken.size() - upper}, {"interlaminar", lower_inter}}},
          {"upper", {{"total", upper}, {"interlaminar", upper_inter}}}};
}

/// The cleavage split of each plate (the 25 mm test's mode) at the bolt on `axis`: from the
/// hole's edge to the free end on the side the bolt bears on, across the yy bonds.
nlohmann::json cleavage_at(const input::SceneParameters& scene,
                           const dem::LapJointLattice& lap,
                           const dem::Bonds& bonds,
                           const TensionTestResult& result,
                           const dem::Vec3& axis) {
  nlohmann::json c;
  for (int side = 0; side < 2; ++side) {
    const dem::CleavageSplit s =
        dem::cleavage_split(lap, scene.geometry.hole_diameter, side, bonds, result.broken, axis);
    c[side == 0 ? "lower" : "upper"] = {{"columns", s.columns},
                                        {"split_columns", s.split},
                                        {"split_fraction", s.fraction()},
                                        {"yy_broken", s.yy_broken}};
  }
  return c;
}

/// Bolt k's failure mode in each plate, from the bonds broken by the end of the run
/// (dem/bolt_failure.h: the part of each mode's crack path the broken bonds cross).
nlohmann::json failure_at(const input::SceneParameters& scene,
                          const dem::LapJointLattice& lap,
                          const dem::Bonds& bonds,
                          const TensionTestResult& result,
                          std::size_t k) {
  nlohmann::json f;
  for (int side = 0; side < 2; ++side) {
    const dem::BoltFailure m =
        dem::bolt_failure(lap, scene.geometry.hole_diameter, side, k, bonds, result.broken);
    f[side == 0 ? "lower" : "upper"] = {{"mode", dem::name(m.mode)},
                                        {"cleavage", m.cleavage},
                                        {"shear_out", m.shear_out},
                                        {"net_tension", m.net_tension},
                                        {"bearing_broken", m.bearing_broken}};
  }
  return f;
}

/// The classical estimate of the bolts' shares: plates as bars between the columns (E1 over the
/// plates' section), Huth's fastener flexibility for the bolts (dem/spring_bolt_estimate.h); its
/// shares per bolt and what it took.
std::pair<nlohmann::json, nlohmann::json> spring_estimate(const input::SceneParameters& scene,
                                                          const dem::LapJointGeometry& jg,
                                                          std::size_t n_bolts) {
  const double E1 = scene.geometry.roving_direction == input::RovingDirection::y
                        ? scene.material.elastic.E2
                        : scene.material.elastic.E1;
  const double T = scene.geometry.thickness;
  const dem::HuthFlexibility huth{T, T, scene.geometry.hole_diameter, E1, E1};
  dem::SpringBoltJoint spring;
  spring.columns = jg.bolt_columns;
  spring.rows = jg.bolt_rows;
  spring.pitch = jg.pitch;
  spring.EA_upper = spring.EA_lower = E1 * jg.width * T;
  spring.bolt_flexibility = huth.flexibility();
  const std::vector<double> column_shares = dem::spring_bolt_shares(spring);
  nlohmann::json estimate = nlohmann::json::array();
  for (std::size_t k = 0; k < n_bolts; ++k)
    estimate.push_back(column_shares[k % jg.bolt_columns] / jg.bolt_rows);
  return {estimate,
          {{"method", "plates as bars between the bolt columns, bolts as shear springs of Huth's "
                      "(1986) fastener flexibility, single shear, a = 2/3, b = 4.2"},
           {"plate_EA_N", spring.EA_upper},
           {"E1_Pa", E1},
           {"bolt_modulus_Pa", huth.Eb},
           {"bolt_flexibility_m_per_N", spring.bolt_flexibility}}};
}

/// Each bolt's load and share at the peak (the moving grip's), beside the spring estimate, and
/// its cleavage and failure mode.
nlohmann::json bolt_loads(const input::SceneParameters& scene,
                          const dem::LapJointLattice& lap,
                          const BoltWatch& bolts,
                          const dem::Bonds& bonds,
                          const TensionTestResult& result,
                          const dem::LapJointGeometry& jg,
                          nlohmann::json& per_bolt) {
  nlohmann::json at_peak = nlohmann::json::array(), shares = nlohmann::json::array();
  per_bolt = nlohmann::json::array();
  double carried = 0.0;
  for (std::size_t k = 0; k < bolts.size(); ++k)
    carried += bolts.load_at_peak(k);
  for (std::size_t k = 0; k < bolts.size(); ++k) {
    const dem::Vec3& d = bolts.shift_at_peak(k);
    at_peak.push_back(bolts.load_at_peak(k));
    shares.push_back(carried != 0.0 ? bolts.load_at_peak(k) / carried : 0.0);
    per_bolt.push_back({{"axis_m", {lap.bolt_axes[k].x, lap.bolt_axes[k].y}},
                        {"load_at_peak_N", bolts.load_at_peak(k)},
                        {"tilt_at_peak_deg", bolts.tilt_at_peak(k) * 180.0 / M_PI},
                        {"displacement_at_peak_m", {d.x, d.y, d.z}},
                        {"cleavage", cleavage_at(scene, lap, bonds, result, lap.bolt_axes[k])},
                        {"failure", failure_at(scene, lap, bonds, result, k)}});
  }
  const auto [estimate, method] = spring_estimate(scene, jg, bolts.size());
  return {{"at_peak_N", at_peak},
          {"shares_at_peak", shares},
          {"spring_estimate_shares", estimate},
          {"spring_estimate", method}};
}

} // namespace

nlohmann::json joint_results(const input::SceneParameters& scene,
                             const dem::LapJointLattice& lap,
                             const BoltWatch& bolts,
                             double bolt_mass_scale,
                             const dem::Bonds& bonds,
                             const dem::Particles& particles,
                             const TensionTestResult& result,
                             nlohmann::json& geometry,
                             const fs::path& out) {
  const dem::BoltAssembly& bolt = bolts.first_bolt();
  const dem::RigidBolt& b = bolt.bolt();
  const dem::LapJointGeometry jg = joint_geometry(scene);
  geometry["lap_length_m"] = jg.lap_length;
  geometry["free_length_m"] = jg.free_length;
  geometry["joint_length_m"] = lap.upper_shift + lap.plate_length;
  geometry["lower_plate_x_m"] = {0.0, lap.plate_length};
  geometry["upper_plate_x_m"] = {lap.upper_shift, lap.upper_shift + lap.plate_length};
  geometry["hole_center_m"] = {lap.bolt_axis.x, lap.bolt_axis.y};
  geometry["washer_diameter_m"] = scene.joint.washer_diameter;
  nlohmann::json per_bolt;
  const nlohmann::json loads = bolt_loads(scene, lap, bolts, bonds, result, jg, per_bolt);
  // Where the joint broke first: the first broken bond's bolt (the nearest) and plate.
  nlohmann::json first = nlohmann::json();
  if (!result.broken.empty()) {
    const auto& r = result.broken.front();
    first = {{"bolt", dem::nearest_bolt(lap, r.x, r.y)},
             {"plate", lap.plate[bonds.i[r.bond]] == 0 ? "lower" : "upper"}};
  }
  bolts.write_csv(out / "bolt_loads.csv");
  // The final state, for the side view and the section pictures.
  write_particles_final(out, particles, [&](std::size_t q) { return int(lap.plate[q]); });
  const dem::Vec3& shift = bolts.shift_at_peak(0);
  return {
      {"bolt",
       {{"radius_m", b.radius},
        {"washer_radius_m", b.washer_radius},
        {"mass_kg", bolt.inertia().mass},
        {"mass_scale", bolt_mass_scale},
        {"tilt_at_peak_deg", bolts.tilt_at_peak(0) * 180.0 / M_PI},
        {"tilt_final_deg", bolt.tilt() * 180.0 / M_PI},
        {"displacement_at_peak_m", {shift.x, shift.y, shift.z}},
        {"contacts_shank_final", bolt.touching_shank()},
        {"contacts_washers_final", bolt.touching_washers()}}},
      {"bolts", per_bolt},
      {"breaks_first", first},
      {"bolt_loads", loads},
      {"broken_bonds_by_plate", broken_by_plate(lap, bonds, result)},
      {"sections", section_cuts(scene, lap, bonds, result)},
      // one bolt's (with several, each bolt's is in `bolts`)
      {"cleavage", bolts.size() == 1 ? cleavage_at(scene, lap, bonds, result, lap.bolt_axis)
                                     : nlohmann::json()},
  };
}

std::vector<std::string> joint_report_lines(const nlohmann::json& summary) {
  const auto& j = summary["joint"];
  const auto& b = j["bolt"];
  std::ostringstream line;
  line << "joint: " << summary["broken_bonds"]["interlaminar"].get<std::size_t>()
       << " broken interlaminar bonds (delamination), bolt tilt " << std::setprecision(3)
       << b["tilt_at_peak_deg"].get<double>() << " deg at the peak, "
       << b["tilt_final_deg"].get<double>() << " deg at the end";
  std::vector<std::string> lines = {line.str()};
  const auto& loads = j["bolt_loads"]["at_peak_N"];
  if (loads.size() > 1) {
    std::ostringstream l;
    l << "bolts at the peak:" << std::setprecision(3);
    for (std::size_t k = 0; k < loads.size(); ++k)
      l << (k ? "," : "") << " " << loads[k].get<double>() / 1e3 << " kN ("
        << 100.0 * j["bolt_loads"]["shares_at_peak"][k].get<double>() << " %)";
    lines.push_back(l.str());
  }
  std::ostringstream modes;
  modes << "failure by bolt (lower / upper plate):";
  const auto& bolts = j["bolts"];
  for (std::size_t k = 0; k < bolts.size(); ++k)
    modes << (k ? "," : "") << " " << k << ": "
          << bolts[k]["failure"]["lower"]["mode"].get<std::string>() << " / "
          << bolts[k]["failure"]["upper"]["mode"].get<std::string>();
  if (!j["breaks_first"].is_null())
    modes << "; first break at bolt " << j["breaks_first"]["bolt"].get<std::size_t>() << ", "
          << j["breaks_first"]["plate"].get<std::string>() << " plate";
  lines.push_back(modes.str());
  return lines;
}

} // namespace fdem::app
