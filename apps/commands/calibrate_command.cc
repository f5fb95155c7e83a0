#include "apps/commands/command_line.h"
#include "apps/commands/commands.h"
#include "apps/commands/particle_setup.h"
#include "apps/input/scene_parameters.h"
#include "common/errors.h"
#include "common/results_writer.h"
#include "common/units.h"
#include "dem/contact_stiffness.h"
#include "dem/virtual_material_test.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <tuple>

namespace fdem::app {

const char* const calibrate_help =
    R"(usage: fdem calibrate FILE.prm [--radius R_m] [--lattice paper|full] [--json]
                       [--set "Section/entry=value"]... [--output DIR]

Turns a material's elastic constants into the contact stiffness of the 19-ball lattice: the
paper's Eq. 8 for the `paper` lattice (xx, yy, zz, xy bonds), the solution of Eq. 6 for the `full`
18-neighbour lattice. Prints the per-area stiffness k / (pi (lambda R)^2) per bond class, in MPa/m
as in the paper's Table 2, the residual of the nine equations of Eq. 6 against the material, and
the nine constants the lattice delivers beside the material's: its stiffness with the balls free
to rotate (what a virtual material test on a block of it measures; Eq. 6 is rotation-free, so
the paper lattice's G13 and G23 come out 35 % low). The hybrid model's continuum takes these.

FILE is a material file (`subsection Material` and optionally `Bond strength`, e.g.
apps/scenes/materials/extren500.prm) or a scene file (has `subsection Scene`); for a scene, the
radius, lattice and radius multiplier come from its Lattice and Geometry sections.

options:
  --radius R_m        ball radius in metres (default: the scene's thickness / (2 layers); for a
                      material file 0.64e-3, i.e. 5 layers through the paper's 6.4 mm plate)
  --lattice KIND      paper (default) or full; overrides the scene's Lattice/kind
  --json              print one JSON object instead of the table: normal_stiffness_Pa_per_m and
                      shear_stiffness_Pa_per_m keyed by class (xx yy zz xy xz yz; classes the
                      lattice lacks are left out), spring constants, Eq. 6 rows,
                      lattice_constants (the nine delivered), inputs as read
  --measure           also run the virtual material test on a block of 10 x 10 x 10 balls (and
                      10 x 10 x 30 for the moduli; a few seconds): the nine constants measured,
                      a third column (measured_lattice_constants in the JSON); its G13 and G23
                      sit 0.8 % above the free lattice's, its faces holding the outer balls
  --set S/E=V         override entry E of subsection S (repeatable), e.g. --set "Material/E1=2e10"
  --output DIR        also write DIR/summary.json (atomically)
  -h, --help          this text

Bad input (unknown entry, value out of range, missing file, inadmissible constants, a material the
lattice cannot represent) exits with status 2 and a message naming the entry and the value.
)";

namespace {

constexpr double default_material_radius = 0.64e-3; // 5 layers through 6.4 mm

std::string table2_format(double value_Pa_per_m) {
  // The paper prints MPa/m as "18.318 x 10^6"; keep that scale so columns compare at a glance.
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << value_Pa_per_m / units::MPa_per_m / 1e6 << "e6";
  return s.str();
}

nlohmann::json material_json(const input::MaterialParameters& m) {
  const auto& e = m.elastic;
  return {{"name", m.name},        {"symmetry", m.symmetry}, {"density_kg_per_m3", m.density},
          {"E1_Pa", e.E1},         {"E2_Pa", e.E2},          {"E3_Pa", e.E3},
          {"G12_Pa", e.G12},       {"G13_Pa", e.G13},        {"G23_Pa", e.G23},
          {"nu12", e.nu12},        {"nu13", e.nu13},         {"nu23", e.nu23},
          {"nu21_minor", e.nu21()}};
}

nlohmann::json stiffness_json(const dem::ContactStiffness& k) {
  nlohmann::json normal = nlohmann::json::object(), shear = nlohmann::json::object();
  nlohmann::json spring_n = nlohmann::json::object(), spring_s = nlohmann::json::object();
  for (auto c : dem::all_bond_classes) {
    if (!dem::lattice_has_class(k.input.kind, c))
      continue;
    const int i = static_cast<int>(c);
    normal[dem::name(c)] = k.normal_per_area[i];
    shear[dem::name(c)] = k.shear_per_area[i];
    spring_n[dem::name(c)] = k.springs.kn[i];
    spring_s[dem::name(c)] = k.springs.ks[i];
  }
  nlohmann::json rows = nlohmann::json::array();
  const auto& b = k.balance_against_material;
  for (int r = 0; r < 9; ++r)
    rows.push_back({{"row", r + 1}, {"springs_N_per_m", b.lhs[r]}, {"delta_c_N_per_m", b.rhs[r]}});
  nlohmann::json C = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < 6; ++j)
      row.push_back(k.target_stiffness(i, j));
    C.push_back(row);
  }
  return {{"lattice", dem::name(k.input.kind)},
          {"radius_m", k.input.radius},
          {"radius_multiplier", k.input.radius_multiplier},
          {"delta_m", k.delta},
          {"bond_area_m2", k.bond_area},
          {"normal_stiffness_Pa_per_m", normal},
          {"shear_stiffness_Pa_per_m", shear},
          {"spring_constants_N_per_m", {{"normal", spring_n}, {"shear", spring_s}}},
          {"target_voigt_stiffness_Pa", C},
          {"eq6_rows", rows},
          {"eq6_relative_residual", b.relative_residual()},
          {"lattice_constants", constants_json(dem::delivered_elastic_constants(k))},
          {"notes", k.notes}};
}

void print_table(std::ostream& out,
                 const dem::ContactStiffness& k,
                 const input::MaterialParameters& m,
                 const std::string& radius_source,
                 const std::optional<OrthotropicElasticConstants>& measured) {
  out << "Contact stiffness of the '" << dem::name(k.input.kind) << "' lattice for " << m.name
      << "\n  " << m.elastic.describe() << "\n  R = " << k.input.radius / units::mm << " mm ("
      << radius_source << "), delta = 2R = " << k.delta / units::mm << " mm, bond area = pi ("
      << k.input.radius_multiplier << " R)^2 = " << k.bond_area
      << " m^2, delta/A = " << k.delta / k.bond_area << " 1/m\n\n";
  std::vector<dem::BondClass> classes;
  for (auto c : dem::all_bond_classes)
    if (dem::lattice_has_class(k.input.kind, c))
      classes.push_back(c);
  out << std::left << std::setw(22) << "per unit area, MPa/m";
  for (auto c : classes)
    out << std::right << std::setw(11) << dem::name(c);
  out << "\n" << std::left << std::setw(22) << "normal  k_n";
  for (auto c : classes)
    out << std::right << std::setw(11) << table2_format(k.normal_per_area[static_cast<int>(c)]);
  out << "\n" << std::left << std::setw(22) << "shear   k_s";
  for (auto c : classes)
    out << std::right << std::setw(11) << table2_format(k.shear_per_area[static_cast<int>(c)]);
  out << "\n\nEq. 6 against the material's Voigt stiffness (N/m):\n";
  const char* labels[9] = {"c11", "c22", "c33", "c12", "c23", "c13", "4 c44", "4 c55", "4 c66"};
  const auto& b = k.balance_against_material;
  for (int r = 0; r < 9; ++r)
    out << "  row " << r + 1 << " (" << std::setw(5) << labels[r] << "): springs " << std::setw(12)
        << std::setprecision(6) << b.lhs[r] << "  delta*C " << std::setw(12) << b.rhs[r] << "\n";
  out << "  relative residual: " << std::setprecision(3) << b.relative_residual() << "\n";
  const auto d = dem::delivered_elastic_constants(k);
  const auto& e = m.elastic;
  out << "\nWhat the lattice delivers, its balls free to rotate (material / lattice"
      << (measured ? " / measured on a block" : "") << "):\n";
  // no "-0.0" for what rounds to zero
  const auto shown = [](double v, double half_digit) { return std::abs(v) < half_digit ? 0.0 : v; };
  const auto gpa = [&](const char* name, double input, double lattice, double block) {
    out << "  " << std::left << std::setw(5) << name << std::right << std::fixed
        << std::setprecision(3) << std::setw(8) << input / 1e9 << " / " << std::setw(8)
        << lattice / 1e9;
    if (measured)
      out << " / " << std::setw(8) << block / 1e9;
    out << " GPa" << std::setw(9) << std::setprecision(1)
        << shown(100.0 * (lattice / input - 1.0), 0.05) << " %\n";
  };
  const OrthotropicElasticConstants w = measured ? *measured : d;
  gpa("E1", e.E1, d.E1, w.E1);
  gpa("E2", e.E2, d.E2, w.E2);
  gpa("E3", e.E3, d.E3, w.E3);
  gpa("G12", e.G12, d.G12, w.G12);
  gpa("G13", e.G13, d.G13, w.G13);
  gpa("G23", e.G23, d.G23, w.G23);
  for (auto [name, input, lattice, block] :
       {std::tuple{"nu12", e.nu12, d.nu12, w.nu12}, std::tuple{"nu13", e.nu13, d.nu13, w.nu13},
        std::tuple{"nu23", e.nu23, d.nu23, w.nu23}}) {
    out << "  " << std::left << std::setw(5) << name << std::right << std::fixed
        << std::setprecision(3) << std::setw(8) << input << " / " << std::setw(8)
        << shown(lattice, 5e-4);
    if (measured)
      out << " / " << std::setw(8) << shown(block, 5e-4);
    out << "\n";
  }
  out.unsetf(std::ios::floatfield);
  for (const auto& note : k.notes)
    out << "  note: " << note << "\n";
}

} // namespace

int calibrate_command(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"--radius", "--lattice", "--output"}, {"--json", "--measure"});
  if (cl.help()) {
    std::cout << calibrate_help;
    return 0;
  }
  if (cl.positional().size() != 1)
    throw InputError("calibrate needs exactly one FILE.prm (got " +
                     std::to_string(cl.positional().size()) + "); see fdem calibrate --help");
  const std::filesystem::path file = cl.positional().front();
  const auto start = std::chrono::steady_clock::now();

  // Everything is read and checked before anything is computed or written.
  const auto sections = input::top_level_subsections(file);
  const bool is_scene = std::find(sections.begin(), sections.end(), "Scene") != sections.end();

  input::MaterialParameters material;
  dem::CalibrationInput ci;
  std::string radius_source;
  nlohmann::json scene_json = nullptr;
  if (is_scene) {
    const auto scene = input::SceneParameters::read(file, cl.overrides());
    material = scene.material;
    ci.kind = scene.lattice.kind;
    ci.radius = scene.ball_radius();
    ci.radius_multiplier = scene.lattice.radius_multiplier;
    std::ostringstream s;
    s << "scene: thickness " << scene.geometry.thickness / units::mm << " mm / (2 x "
      << scene.lattice.layers << " layers)";
    radius_source = s.str();
    scene_json = {{"name", scene.scene.name},
                  {"model", input::name(scene.scene.model)},
                  {"thickness_m", scene.geometry.thickness},
                  {"layers_through_thickness", scene.lattice.layers}};
  } else {
    material = input::MaterialFile::read(file, cl.overrides()).material;
    ci.radius = default_material_radius;
    radius_source = "default: 5 layers through 6.4 mm";
  }
  if (const auto r = cl.number("--radius")) {
    if (!(*r > 0.0)) {
      std::ostringstream msg;
      msg << "option --radius = " << *r << " m must be positive";
      throw InputError(msg.str());
    }
    ci.radius = *r;
    radius_source = "--radius";
  }
  if (const auto k = cl.value("--lattice"))
    ci.kind = input::option_from<dem::LatticeKind>("--lattice", *k);

  const dem::ContactStiffness k = dem::calibrate_contact_stiffness(material.elastic, ci);
  std::optional<OrthotropicElasticConstants> measured;
  if (cl.flag("--measure")) {
    dem::VirtualTestSettings vs;
    vs.density = material.density;
    vs.threads = 2;
    measured = dem::measure_elastic_constants(k, vs).as_orthotropic();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json overrides = nlohmann::json::array();
  for (const auto& o : cl.overrides())
    overrides.push_back(o.text);
  nlohmann::json doc = stiffness_json(k);
  doc["inputs"] = {{"file", file.string()},
                   {"kind", is_scene ? "scene" : "material"},
                   {"radius_source", radius_source},
                   {"overrides", overrides},
                   {"material", material_json(material)},
                   {"scene", scene_json}};
  if (measured)
    doc["measured_lattice_constants"] = constants_json(*measured);
  doc["wall_time_s"] = wall;

  if (cl.flag("--json"))
    std::cout << doc.dump(2) << "\n";
  else
    print_table(std::cout, k, material, radius_source, measured);

  if (const auto dir = cl.value("--output")) {
    nlohmann::json summary = doc;
    summary["command"] = "calibrate";
    const auto path = std::filesystem::path(*dir) / "summary.json";
    write_json_atomically(path, summary);
    (cl.flag("--json") ? std::cerr : std::cout) << "\nresults: " << path.string() << "\n";
  }
  return 0;
}

} // namespace fdem::app
