#include "apps/commands/joint_report.h"

#include "apps/commands/tension_report.h"

namespace fdem::app {

namespace fs = std::filesystem;

nlohmann::json joint_results(const input::SceneParameters& scene,
                             const dem::LapJointLattice& lap,
                             const dem::BoltAssembly& bolt,
                             double bolt_mass_scale,
                             double tilt_at_peak,
                             const dem::Vec3& shift_at_peak,
                             const dem::BondedParticleSimulation& sim,
                             const TensionTestResult& result,
                             nlohmann::json& geometry,
                             const fs::path& out) {
  const double R = scene.ball_radius();
  const dem::RigidBolt& b = bolt.bolt();
  const dem::LapJointGeometry jg{scene.geometry.width, scene.geometry.thickness,
                                 scene.geometry.hole_diameter, scene.joint.lap_length,
                                 scene.geometry.length - scene.joint.lap_length};
  geometry["lap_length_m"] = jg.lap_length;
  geometry["free_length_m"] = jg.free_length;
  geometry["joint_length_m"] = lap.upper_shift + lap.plate_length;
  geometry["lower_plate_x_m"] = {0.0, lap.plate_length};
  geometry["upper_plate_x_m"] = {lap.upper_shift, lap.upper_shift + lap.plate_length};
  geometry["hole_center_m"] = {lap.bolt_axis.x, lap.bolt_axis.y};
  geometry["washer_diameter_m"] = scene.joint.washer_diameter;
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
    transverse.push_back(cut(false, lap.bolt_axis.x + dx));
  std::size_t upper = 0, upper_inter = 0, lower_inter = 0;
  for (const auto& r : result.broken) {
    const bool up = lap.plate[sim.bonds().i[r.bond]] == 1;
    const bool inter = sim.bonds().interlaminar[r.bond] != 0;
    upper += up;
    (up ? upper_inter : lower_inter) += inter;
  }
  // The cleavage split of each plate (the 25 mm test's mode): from the hole's edge to the
  // free end on the side the bolt bears on, across the yy bonds.
  nlohmann::json cleavage_json;
  for (int side = 0; side < 2; ++side) {
    const dem::CleavageSplit c =
        dem::cleavage_split(lap, scene.geometry.hole_diameter, side, sim.bonds(), result.broken);
    cleavage_json[side == 0 ? "lower" : "upper"] = {{"columns", c.columns},
                                                    {"split_columns", c.split},
                                                    {"split_fraction", c.fraction()},
                                                    {"yy_broken", c.yy_broken}};
  }
  // The final state, for the side view and the section pictures.
  write_particles_final(out, sim.particles(), [&](std::size_t q) { return int(lap.plate[q]); });
  return {
      {"bolt",
       {{"radius_m", b.radius},
        {"washer_radius_m", b.washer_radius},
        {"mass_kg", bolt.inertia().mass},
        {"mass_scale", bolt_mass_scale},
        {"tilt_at_peak_deg", tilt_at_peak * 180.0 / M_PI},
        {"tilt_final_deg", bolt.tilt() * 180.0 / M_PI},
        {"displacement_at_peak_m", {shift_at_peak.x, shift_at_peak.y, shift_at_peak.z}},
        {"contacts_shank_final", bolt.touching_shank()},
        {"contacts_washers_final", bolt.touching_washers()}}},
      {"broken_bonds_by_plate",
       {{"lower", {{"total", result.broken.size() - upper}, {"interlaminar", lower_inter}}},
        {"upper", {{"total", upper}, {"interlaminar", upper_inter}}}}},
      {"sections", {{"longitudinal", longitudinal}, {"transverse", transverse}}},
      {"cleavage", cleavage_json},
  };
}

} // namespace fdem::app
