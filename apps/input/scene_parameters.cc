#include "apps/input/scene_parameters.h"

#include "common/errors.h"
#include "dem/tension_test.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace fdem::input {

using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

void SceneSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Scene");
  prm.declare_entry("name", "scene", dealii::Patterns::Anything(),
                    "Name of the scene; results go to results/<name>/ unless --output says else.");
  prm.declare_entry("model", "dem", Selection(selection<Model>()),
                    "dem: particles everywhere; fem: continuum everywhere; hybrid: particles near "
                    "the damage, continuum in the far field, joined by a bridging domain.");
  prm.declare_entry(
      "specimen", "plate", Selection(selection<Specimen>()),
      "plate: one plate (Geometry), pulled at its ends. lap joint: two such plates "
      "overlapping over Joint/lap length, joined by one bolt through Geometry/hole "
      "diameter at the middle of the lap (dem or hybrid). wave: a bar (Geometry) whose "
      "middle is particles, a pulse (Wave) sent from its elements through the "
      "overlap into the particles and out again; reports the energy the overlaps "
      "reflect (hybrid only).");
  prm.leave_subsection();
}

namespace {
constexpr std::size_t max_scene_name = 200;

/// A default as the parameter file spells it (the shortest exact decimal form).
std::string text(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  for (int digits = 1; digits <= 17; ++digits) {
    std::ostringstream t;
    t << std::setprecision(digits) << v;
    if (std::stod(t.str()) == v)
      return t.str();
  }
  return s.str();
}

/// An option entry of the current subsection as its enum.
template <typename E>
E get_option(dealii::ParameterHandler& prm, const std::string& section, const std::string& entry) {
  return option_from<E>(section + "/" + entry, prm.get(entry));
}
} // namespace

void SceneSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Scene");
  name = prm.get("name");
  model = get_option<Model>(prm, "Scene", "model");
  specimen = get_option<Specimen>(prm, "Scene", "specimen");
  prm.leave_subsection();
  // The results go to results/<name>/: one directory name, of printable characters.
  const bool printable = std::all_of(name.begin(), name.end(), [](char c) {
    return std::isprint(static_cast<unsigned char>(c)) != 0;
  });
  if (name.empty() || name.size() > max_scene_name || name == "." || name == ".." ||
      name.find('/') != std::string::npos || !printable)
    throw InputError(
        "Scene/name = '" +
        (name.size() > 80
             ? name.substr(0, 80) + "...' (" + std::to_string(name.size()) + " characters)"
             : name + "'") +
        ": the name of the results' directory must be 1 to " + std::to_string(max_scene_name) +
        " printable characters, not '.' or '..', without '/'");
}

void GeometrySection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Geometry");
  prm.declare_entry("length", "0.2", Double(1e-4, 10.0), "Plate length along x (m).");
  prm.declare_entry("width", "0.04", Double(1e-4, 10.0), "Plate width along y (m).");
  prm.declare_entry("thickness", "0.0064", Double(1e-5, 1.0), "Plate thickness along z (m).");
  prm.declare_entry("hole diameter", "0", Double(0.0, 10.0),
                    "Diameter of a central through-hole (m); 0 for none.");
  prm.declare_entry("roving direction", "x", Selection(selection<RovingDirection>()),
                    "Direction of the material's 1-axis (the rovings) in the plate: x along the "
                    "length (a longitudinal coupon), y across it (a transverse coupon). Material "
                    "constants and bond strengths are given in the material's axes (xx = along the "
                    "rovings); for y they are turned by 90 degrees about z.");
  prm.declare_entry(
      "laminae", "5", Integer(1, 100),
      "Number of laminae through the thickness. Bonds between balls of two laminae "
      "are interlaminar and take the interlaminar strength. The paper's plates have 5.");
  prm.leave_subsection();
}

void GeometrySection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Geometry");
  length = prm.get_double("length");
  width = prm.get_double("width");
  thickness = prm.get_double("thickness");
  hole_diameter = prm.get_double("hole diameter");
  laminae = static_cast<unsigned>(prm.get_integer("laminae"));
  roving_direction = get_option<RovingDirection>(prm, "Geometry", "roving direction");
  prm.leave_subsection();
  if (hole_diameter >= width) {
    std::ostringstream msg;
    msg << "Geometry/hole diameter = " << hole_diameter
        << " m must be smaller than Geometry/width = " << width << " m";
    throw InputError(msg.str());
  }
}

void LatticeSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Lattice");
  prm.declare_entry(
      "kind", "paper", Selection(selection<dem::LatticeKind>()),
      "paper: the paper's Fig. 4 lattice (xx, yy, zz and xy bonds; stiffness from its "
      "Eq. 8). full: all 18 neighbours of the 19-ball unit (Eq. 6 with the extra "
      "assumptions in dem/contact_stiffness.h).");
  prm.declare_entry("layers through thickness", "5", Integer(1, 200),
                    "Number of ball layers through the plate thickness; the ball radius is "
                    "R = thickness / (2 layers). The paper uses 5.");
  prm.declare_entry("radius multiplier", "1", Double(1e-3, 1.0),
                    "lambda: the bond radius is Rb = lambda R and the bond area pi Rb^2 (PFC's "
                    "default 1, which Table 2 assumes).");
  prm.leave_subsection();
}

void LatticeSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Lattice");
  kind = get_option<dem::LatticeKind>(prm, "Lattice", "kind");
  layers = static_cast<unsigned int>(prm.get_integer("layers through thickness"));
  radius_multiplier = prm.get_double("radius multiplier");
  prm.leave_subsection();
}

namespace {
const char* const class_names[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
// Table 3 of the paper (xx, yy, xy) and its Section 4.2 (interlaminar); the in-plane shear
// strengths are the paper's "never breaks" 1e4 MPa; zz within a lamina and the xz, yz diagonals
// (full lattice only) are not calibrated by the paper and default to the same 1e4 MPa.
const char* const default_normal[6] = {"330e6", "55e6", "1e10", "50e6", "1e10", "1e10"};
} // namespace

void MeshSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Mesh");
  prm.declare_entry("element size", "0.002", Double(1e-6, 1.0),
                    "Target edge length of the hexahedra (m); at a hole, of the cells along its "
                    "wall (the far field is coarser).");
  prm.declare_entry("degree", "1", Integer(1, 2), "Polynomial degree p of the FE_Q elements.");
  prm.declare_entry("file", "", dealii::Patterns::Anything(),
                    "A gmsh mesh (.msh, format 2.2 or 4.1, hexahedra; physical surfaces 1: x = 0 "
                    "end, 2: x = length end, 3: hole wall, 0: free faces), relative to the scene "
                    "file; empty: generated from Geometry and element size.");
  prm.declare_entry("hole refinements", "0", Integer(0, 8),
                    "Levels of local refinement round the hole of a generated mesh (hanging "
                    "nodes; static fem runs only): level k halves every cell with a vertex within "
                    "refinement radius / 2^(k-1) of the hole's wall.");
  prm.declare_entry("refinement radius", "0", Double(0.0, 1.0),
                    "Reach of the first level of hole refinement from the hole's wall (m); 0: "
                    "the hole's radius.");
  prm.leave_subsection();
}

void MeshSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Mesh");
  element_size = prm.get_double("element size");
  degree = static_cast<unsigned>(prm.get_integer("degree"));
  file = prm.get("file");
  hole_refinements = static_cast<unsigned>(prm.get_integer("hole refinements"));
  refinement_radius = prm.get_double("refinement radius");
  prm.leave_subsection();
}

void BondStrengthSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Bond strength");
  const auto declare = [&](const char* normal, const char* cohesion, const std::string& what) {
    prm.declare_entry("normal strength", normal, Double(0.0, 1e12),
                      "Tensile strength sigma_c of the " + what +
                          " (Pa): the bond breaks in tension when Fn/A + beta |Mb| Rb / I "
                          "reaches it.");
    prm.declare_entry("cohesion", cohesion, Double(0.0, 1e12),
                      "Cohesion c of the " + what +
                          " (Pa): the bond breaks in shear when |Fs|/A + beta |Mt| Rb / J reaches "
                          "c - sigma tan(phi).");
    prm.declare_entry("friction angle", "0", Double(0.0, 89.0),
                      "Friction angle phi of the " + what + "'s shear strength, degrees.");
    prm.declare_entry(
        "fracture energy", "0", Double(0.0, 1e12),
        "Work per unit bond section to break one of the " + what +
            " in tension (J/m^2). 0: brittle, the bond breaks at its strength (PFC's bond, the "
            "paper's). Otherwise the bond softens linearly past its strength and breaks when this "
            "work is done; it must be at least the brittle bond's, strength^2 / (2 kn).");
    prm.declare_entry("shear fracture energy", "0", Double(0.0, 1e12),
                      "The same for the shear criterion of the " + what +
                          " (J/m^2; 0: brittle, else at least cohesion^2 / (2 ks)).");
  };
  for (int c = 0; c < 6; ++c) {
    prm.enter_subsection(class_names[c]);
    declare(default_normal[c], "1e10", std::string(class_names[c]) + " bonds within a lamina");
    prm.leave_subsection();
  }
  prm.enter_subsection("interlaminar");
  declare("60e6", "100e6", "bonds joining two laminae (any class)");
  prm.leave_subsection();
  prm.declare_entry(
      "calibrated ball radius", "0", Double(0.0, 1.0),
      "Ball radius R of the lattice these strengths were calibrated on (m). A bonded lattice's "
      "strengths hold for its ball size only (the stress at a notch or a crack tip, which breaks "
      "the first bonds, depends on it), so a particle scene whose R = Geometry/thickness / "
      "(2 Lattice/layers through thickness) differs from it by more than 0.1 % is refused. 0: "
      "not tied to a resolution (strengths set for a study, or a resolution study itself).");
  prm.leave_subsection();
}

void BondStrengthSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Bond strength");
  const auto read = [&](Strength& s) {
    s.normal = prm.get_double("normal strength");
    s.cohesion = prm.get_double("cohesion");
    s.friction_angle = prm.get_double("friction angle");
    s.fracture_energy = prm.get_double("fracture energy");
    s.shear_fracture_energy = prm.get_double("shear fracture energy");
  };
  for (int c = 0; c < 6; ++c) {
    prm.enter_subsection(class_names[c]);
    read(by_class[c]);
    prm.leave_subsection();
  }
  prm.enter_subsection("interlaminar");
  read(interlaminar);
  prm.leave_subsection();
  calibrated_ball_radius = prm.get_double("calibrated ball radius");
  prm.leave_subsection();
}

void LoadingSection::declare_parameters(dealii::ParameterHandler& prm) {
  // The defaults are the engine's (dem::TensionTestSettings and its LoadingControl).
  const dem::TensionTestSettings engine;
  prm.enter_subsection("Loading");
  prm.declare_entry(
      "grip mode", name(engine.grip_mode), Selection(selection<dem::GripMode>()),
      "axial: the grip balls' x velocity is prescribed, they slide freely across and "
      "rotate (the plate contracts freely). clamped: every degree of freedom of the "
      "grip balls is prescribed (holds back the Poisson contraction under the grips).");
  prm.declare_entry(
      "grip length", text(engine.grip_length), Double(0.0, 10.0),
      "Length of each grip from the plate's end (m); 0: the end layer of balls only.");
  prm.declare_entry("grip velocity", text(engine.grip_velocity), Double(1e-6, 100.0),
                    "Speed of the moving grip (m/s). The test's 1 mm/min is out of reach of an "
                    "explicit model; quasi-static means halving it hardly changes the peak "
                    "(docs/validation/quasi_static.md).");
  prm.declare_entry("ramp time", text(engine.ramp_time), Double(0.0, 1.0),
                    "Time over which the grip speeds up smoothly (s); 0: five wave transits of the "
                    "plate's length.");
  prm.declare_entry("gauge length", text(engine.gauge_length), Double(0.0, 10.0),
                    "Distance between the two target points on the top surface whose change is the "
                    "deformation (the paper's video gauge), centred on the plate (m).");
  prm.declare_entry("stop load fraction", text(engine.stop_load_fraction), Double(0.0, 1.0),
                    "The run stops once bonds have broken and the load has fallen below this "
                    "fraction of its peak.");
  prm.declare_entry("max grip displacement", text(engine.max_grip_displacement), Double(0.0, 10.0),
                    "Stop when the grip has moved this far (m); 0: 5 % of the free length.");
  prm.declare_entry("stop travel after peak", text(engine.stop_travel_after_peak),
                    Double(0.0, 10.0),
                    "Stop once bonds have broken and the grip has moved this far past the peak "
                    "without a new one (m); 0: off. For a joint whose load levels off after its "
                    "peak instead of falling below the stop fraction.");
  prm.declare_entry("max steps", std::to_string(engine.max_steps), Integer(0),
                    "Stop after this many steps; 0: no limit.");
  prm.declare_entry(
      "hold after break", text(engine.hold_after_break), Double(0.0, 1e4),
      "Quasi-static control by damage events: once a bond breaks the grip stops at once and "
      "stays still until no bond has broken for this many wave transits of the specimen, then "
      "speeds up again over the restart ramp. 0: no hold. What halving the grip speed then "
      "changes: docs/validation/quasi_static.md.");
  prm.declare_entry(
      "restart ramp", text(engine.restart_ramp), Double(0.0, 1e4),
      "Wave transits of the specimen over which the grip speeds up again (linearly, from rest to "
      "the grip velocity) after a hold; 0: at the start-up ramp's rate (five transits by "
      "default). Shorter restarts save steps; they raise the moving grip's peak (the grips are "
      "out of balance), hardly the equilibrium peak, the mean of both grips over a transit "
      "(docs/validation/quasi_static.md). The joint scenes use 1.");
  prm.declare_entry(
      "equilibrium ratio", text(engine.equilibrium_ratio), Double(0.0, 1.0),
      "The older quasi-static control, off by default (0): once bonds break, the grip slows, "
      "to a stop if need be, while the kinetic energy (all of it, the specimen's steady motion "
      "with the grip included) exceeds this fraction of the work done on the plate. At 1e-4 "
      "it hardly acts; at 1e-6 it acts as a speed limit, quasi-static at several times the "
      "steps of the hold (CHANGELOG.md).");
  prm.leave_subsection();
}

void LoadingSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Loading");
  grip_mode = get_option<dem::GripMode>(prm, "Loading", "grip mode");
  grip_length = prm.get_double("grip length");
  grip_velocity = prm.get_double("grip velocity");
  ramp_time = prm.get_double("ramp time");
  gauge_length = prm.get_double("gauge length");
  stop_load_fraction = prm.get_double("stop load fraction");
  max_grip_displacement = prm.get_double("max grip displacement");
  stop_travel_after_peak = prm.get_double("stop travel after peak");
  max_steps = static_cast<unsigned long>(prm.get_integer("max steps"));
  equilibrium_ratio = prm.get_double("equilibrium ratio");
  hold_after_break = prm.get_double("hold after break");
  restart_ramp = prm.get_double("restart ramp");
  prm.leave_subsection();
}

void SolverSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Solver");
  prm.declare_entry("time step", "0", Double(0.0, 1.0),
                    "Time step (s); 0: the safety factor times the stable step (or times the "
                    "limit under the local damping, where that is lower). A step above either "
                    "is refused.");
  prm.declare_entry(
      "time step safety", "0.8", Double(0.01, 1.0),
      "Fraction of the stable step (see time step bound) used by the automatic step.");
  prm.declare_entry(
      "time step bound", "gershgorin", Selection(selection<dem::StableStepMethod>()),
      "How the stable step is found. gershgorin: a bound from the row sums of the "
      "mass-scaled stiffness (translation, rotation, bending, twist, and a joint's contacts), "
      "rigorous without damping; "
      "cheap, and too high an eigenvalue, more so in a joint, whose bolt contacts it counts "
      "conservatively. lanczos: the largest eigenvalue itself, by Lanczos iteration on the same "
      "stiffness with every contact the bound counts (a second at setup), and the step "
      "2 / sqrt((1 + local damping) lambda_max) that central differences with local damping "
      "need. Either way that damped limit is found and never exceeded (docs/theory.md, Time "
      "integration and the stable step, with the measured ratios).");
  prm.declare_entry(
      "local damping", "0.7", Double(0.0, 0.99),
      "PFC's local damping alpha: F_d = -alpha |F| sign(v) per degree of freedom; 0.7 "
      "is PFC's default for quasi-static work.");
  prm.declare_entry("moment contribution factor", "1", Double(0.0, 1.0),
                    "beta: how much of the bond's bending and twisting moment enters its edge "
                    "stresses (PFC's pb_mcf).");
  prm.declare_entry("threads", "2", Integer(1, 256),
                    "Threads for the force loops. The result does not depend on it.");
  prm.declare_entry("density scaling", "false", dealii::Patterns::Bool(),
                    "Raise the mass of balls whose stable step would be below the chosen one (for "
                    "quasi-static runs with balls of very different mass).");
  prm.leave_subsection();
}

void SolverSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Solver");
  time_step = prm.get_double("time step");
  safety = prm.get_double("time step safety");
  local_damping = prm.get_double("local damping");
  beta = prm.get_double("moment contribution factor");
  threads = static_cast<unsigned>(prm.get_integer("threads"));
  density_scaling = prm.get_bool("density scaling");
  time_step_bound = get_option<dem::StableStepMethod>(prm, "Solver", "time step bound");
  prm.leave_subsection();
}

void ContactSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Contact");
  prm.declare_entry("enabled", "true", dealii::Patterns::Bool(),
                    "Linear frictional contact between touching unbonded balls (broken bonds, "
                    "fragments).");
  prm.declare_entry("normal stiffness", "0", Double(0.0, 1e15),
                    "Normal stiffness kn (N/m) of a contact between balls that were never bonded; "
                    "0: the softest face bond's kn A. A pair whose bond broke keeps that bond's "
                    "kn A and ks A.");
  prm.declare_entry("stiffness ratio", "0.5", Double(0.0, 10.0),
                    "ks / kn of a contact between balls that were never bonded.");
  prm.declare_entry("friction", "0.5", Double(0.0, 10.0), "Coulomb friction coefficient mu.");
  prm.leave_subsection();
}

void ContactSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Contact");
  enabled = prm.get_bool("enabled");
  normal_stiffness = prm.get_double("normal stiffness");
  stiffness_ratio = prm.get_double("stiffness ratio");
  friction = prm.get_double("friction");
  prm.leave_subsection();
}

void OutputSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Output");
  prm.declare_entry("snapshots", "10", Integer(0, 10000),
                    "HDF5 snapshots (with an XDMF index for ParaView), evenly spaced in grip "
                    "displacement, plus the first and the last state; 0: none.");
  prm.declare_entry("progress interval", "2000", Integer(1),
                    "Steps between progress lines on stderr (unless --quiet).");
  prm.declare_entry("longitudinal sections", "0.01, 0.02, 0.03",
                    dealii::Patterns::List(Double(0.0, 10.0)),
                    "Lap joints: y (m) of the longitudinal cuts (x-z planes) of the damage map and "
                    "of the broken-bond counts by section; the paper's Fig. 22(e) cuts.");
  prm.declare_entry("transverse sections", "-0.006, 0, 0.006",
                    dealii::Patterns::List(Double(-10.0, 10.0)),
                    "Lap joints: x (m) of the transverse cuts (y-z planes) relative to the bolt "
                    "axis; the paper's Fig. 22(f) cuts at x = 100, 106, 112 mm.");
  prm.declare_entry("plots", "true", dealii::Patterns::Bool(),
                    "Write the PNG plots (load-displacement curve, damage map).");
  prm.declare_entry("checkpoint interval", "0", Double(0.0, 1e9),
                    "Tension tests (Scene/model = dem or hybrid): write the whole state of the run to "
                    "DIR/checkpoint/ (atomically, HDF5) every this many `checkpoint unit`s; "
                    "fdem run --resume DIR goes on from the last one, with the same results bit "
                    "for bit. SIGINT and SIGTERM write one whatever this is. 0: none.");
  prm.declare_entry("checkpoint unit", "seconds", Selection(selection<CheckpointUnit>()),
                    "Unit of `checkpoint interval`: wall-clock seconds or time steps.");
  prm.leave_subsection();
}

void OutputSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Output");
  snapshots = static_cast<unsigned>(prm.get_integer("snapshots"));
  progress_interval = static_cast<unsigned long>(prm.get_integer("progress interval"));
  plots = prm.get_bool("plots");
  checkpoint_interval = prm.get_double("checkpoint interval");
  checkpoint_unit = get_option<CheckpointUnit>(prm, "Output", "checkpoint unit");
  const auto doubles = [&](const char* entry) {
    std::vector<double> v;
    for (const auto& item : dealii::Utilities::split_string_list(prm.get(entry)))
      v.push_back(dealii::Utilities::string_to_double(item));
    return v;
  };
  longitudinal_sections = doubles("longitudinal sections");
  transverse_sections = doubles("transverse sections");
  prm.leave_subsection();
}

void JointSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Joint");
  prm.declare_entry("lap length", "0.05", Double(1e-4, 10.0),
                    "Overlap of the two plates (m); the bolt (the bolt pattern) sits at its "
                    "middle, on the centre line. Each plate is Geometry/length long, so the joint "
                    "is 2 length - overlap "
                    "long. The scenes read the paper's E as the end distance (bolt axis to plate "
                    "end): overlap = 2E (docs/validation/joints.md, What E is).");
  prm.declare_entry("washer diameter", "0.02", Double(0.0, 10.0),
                    "Outer diameter of the washers under the head and the nut (m): the balls of "
                    "the outer faces within it are held against opening by the bolt (no "
                    "pre-stress); 0: no washers. The default is an ISO 7089 washer for M10.");
  prm.declare_entry(
      "bolt friction", "0.5", Double(0.0, 10.0),
      "Coulomb coefficient of the bolt's contacts with the balls (shank and washers).");
  prm.declare_entry("bolt mass", "0.03", Double(1e-6, 100.0),
                    "Mass of the bolt with its nut and washers (kg). Under Solver/time step "
                    "bound = gershgorin it is raised automatically (and reported) when the "
                    "bolt's row would limit the stable step; under lanczos it stays as given. "
                    "Not inert: a heavier bolt moves the 40 mm joint's capacity (measured with "
                    "the joint-fitted strengths: CHANGELOG.md).");
  prm.declare_entry("bolt rows", "1", Integer(1, 100),
                    "Bolts across the load (along y), `gauge` apart; the pattern is centred "
                    "across the width. Each bolt is its own rigid body with its washers.");
  prm.declare_entry("bolt columns", "1", Integer(1, 100),
                    "Bolts along the load (along x), `pitch` apart; the pattern is centred in "
                    "the lap.");
  prm.declare_entry("pitch", "0", Double(0.0, 10.0),
                    "Axis to axis along the load (m), with more than one column: it must exceed "
                    "the hole and the washers.");
  prm.declare_entry("gauge", "0", Double(0.0, 10.0),
                    "Axis to axis across the load (m), with more than one row: it must exceed "
                    "the hole and the washers.");
  prm.declare_entry("end distance", "0", Double(0.0, 10.0),
                    "End bolts' axes to each plate's end in the lap (m), (lap length - "
                    "(columns - 1) pitch) / 2; given (not 0), it is checked against that. It must "
                    "exceed the hole's radius.");
  prm.declare_entry("edge distance", "0", Double(0.0, 10.0),
                    "Outer rows' axes to the plates' edges (m), (width - (rows - 1) gauge) / 2; "
                    "given (not 0), it is checked against that. It must exceed the hole's "
                    "radius.");
  prm.leave_subsection();
}

void JointSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Joint");
  lap_length = prm.get_double("lap length");
  washer_diameter = prm.get_double("washer diameter");
  bolt_friction = prm.get_double("bolt friction");
  bolt_mass = prm.get_double("bolt mass");
  bolt_rows = static_cast<unsigned>(prm.get_integer("bolt rows"));
  bolt_columns = static_cast<unsigned>(prm.get_integer("bolt columns"));
  pitch = prm.get_double("pitch");
  gauge = prm.get_double("gauge");
  end_distance = prm.get_double("end distance");
  edge_distance = prm.get_double("edge distance");
  prm.leave_subsection();
}

void CouplingSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Coupling");
  prm.declare_entry(
      "region", "band", Selection(selection<coupling::RegionKind>()),
      "Where the particles are (Scene/model = hybrid). band: across the plate, "
      "centre x -+ size along x; around axis: within `size` (in plan) of the "
      "through-thickness axis at (centre x, centre y), a hole's or a bolt's. "
      "Elements cover the rest of the plate, and both cover the overlap around "
      "the particle region. A lap joint takes a band across both plates (it must hold "
      "the lap: both plates' ends, the bolts and their washers) or, around axis, a "
      "patch of radius `size` round each bolt (holding its washer; each plate's "
      "elements are then the plate less the patches, meshed by gmsh from "
      "meshes/lap_joint_plates.geo, and the two plates' elements do not interact "
      "where they lap outside the patches); the overlaps stay out of the grips.");
  prm.declare_entry("centre x", "-1", Double(-1.0, 10.0),
                    "x of the band's middle or of the axis (m); negative: the plate's centre (the "
                    "hole's), or a lap joint's bolt axis (a joint's patches are always on its "
                    "bolts).");
  prm.declare_entry("centre y", "-1", Double(-1.0, 10.0),
                    "y of the axis (m, around axis only); negative: the plate's centre.");
  prm.declare_entry("size", "0.015", Double(0.0, 10.0),
                    "Half the band's length along x, or the disc's radius (m): the particle-only "
                    "region, without the overlap.");
  prm.declare_entry("overlap width", "4", Double(0.0, 1e4),
                    "Width of the overlap beyond the particle-only region, in `overlap unit`; "
                    "for a band it is rounded to whole elements.");
  prm.declare_entry("overlap unit", "spacings", Selection(selection<OverlapUnit>()),
                    "Unit of the overlap width: ball spacings (2R) or metres.");
  prm.declare_entry("element size", "2", Double(0.0, 1e4),
                    "Size of the elements in the overlap, in ball spacings (rounded to a whole "
                    "number for a band, whose overlap then lies on the lattice's planes: there "
                    "the two models balance exactly under a uniform strain). From 2 spacings on "
                    "the pair's stable step is the lattice's; at 1 the floor-weighted nodes the "
                    "balls do not hold lower it 3-5 times.");
  prm.declare_entry("far element size", "0.008", Double(0.0, 10.0),
                    "Size the elements grow to away from the overlap (m), each at most `growth` "
                    "times the one before; 0: the overlap's size everywhere.");
  prm.declare_entry("growth", "1.3", Double(1.0, 3.0),
                    "Largest ratio of two neighbouring elements' lengths in the graded far field.");
  prm.declare_entry("weight shape", "linear", Selection(selection<coupling::WeightShape>()),
                    "How the continuum's weight alpha rises across the overlap: linear, or "
                    "smooth (t^2 (3 - 2 t), no kink at the overlap's edges).");
  prm.declare_entry("weight floor", "1e-3", Double(0.0, 0.5),
                    "The least weight either model keeps in the overlap, in (0, 0.5]: no mass or "
                    "stiffness vanishes.");
  prm.declare_entry("multipliers", "full", Selection(selection<coupling::MultiplierKind>()),
                    "How the handshake's Lagrange multipliers are found: full (A mu = g exactly, "
                    "A = N M_C^-1 N^T + M_D^-1, solved through the Woodbury identity with the "
                    "sparse Cholesky factor of S = M_C + N^T M_D N: the constraint holds to "
                    "round-off times the weights' ratio and the undamped energy is conserved) or "
                    "lumped (A's absolute row sums: cheaper, the "
                    "constraint holds only approximately and energy is lost; it needs a weight "
                    "floor of 0.25 or more, below which it is unstable).");
  prm.declare_entry("overlap rotations", "free", Selection(selection<coupling::OverlapRotations>()),
                    "What the overlap balls' rotations do: free (the continuum has none), or "
                    "tied to half the curl of the continuum's velocity. Free keeps a uniform shear "
                    "through the overlap; tied bends it (docs/theory.md, The hybrid handshake).");
  prm.declare_entry("continuum constants", "lattice", Selection(selection<ContinuumConstants>()),
                    "The far field's elastic constants: lattice, those the lattice delivers (its "
                    "virtual material test, `fdem calibrate --measure`; the paper lattice's "
                    "out-of-plane shear moduli are well below the input's), and in the plate's "
                    "outer rows of one ball spacing the c11 .. c33 "
                    "their balls lose with their missing outer bonds, so that both models are one "
                    "material up to the faces; input, the Material section's everywhere. "
                    "summary.json lists both sets.");
  prm.leave_subsection();
}

void CouplingSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Coupling");
  region = get_option<coupling::RegionKind>(prm, "Coupling", "region");
  centre_x = prm.get_double("centre x");
  centre_y = prm.get_double("centre y");
  size = prm.get_double("size");
  overlap_width = prm.get_double("overlap width");
  overlap_unit = get_option<OverlapUnit>(prm, "Coupling", "overlap unit");
  element_size = prm.get_double("element size");
  far_element_size = prm.get_double("far element size");
  growth = prm.get_double("growth");
  weight_shape = get_option<coupling::WeightShape>(prm, "Coupling", "weight shape");
  weight_floor = prm.get_double("weight floor");
  multipliers = get_option<coupling::MultiplierKind>(prm, "Coupling", "multipliers");
  overlap_rotations = get_option<coupling::OverlapRotations>(prm, "Coupling", "overlap rotations");
  continuum_constants = get_option<ContinuumConstants>(prm, "Coupling", "continuum constants");
  prm.leave_subsection();
}

void WaveSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Wave");
  prm.declare_entry("polarisation", "longitudinal", Selection(selection<Polarisation>()),
                    "longitudinal: the motion along x (the bar held across, so the pulse is a "
                    "plane wave at sqrt(c11 / rho)); shear: along y (held along x and z: a plane "
                    "shear wave at sqrt(c66 / rho)).");
  prm.declare_entry("half width", "4", Double(0.1, 1e3),
                    "Half the pulse's length, in elements of the overlap's size.");
  prm.declare_entry("amplitude", "0.01", Double(1e-9, 100.0),
                    "Peak velocity of the pulse (m/s), which the x = 0 end is given.");
  prm.leave_subsection();
}

void WaveSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Wave");
  polarisation = get_option<Polarisation>(prm, "Wave", "polarisation");
  half_width = prm.get_double("half width");
  amplitude = prm.get_double("amplitude");
  prm.leave_subsection();
}

void ReferenceSection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Reference");
  prm.declare_entry("test peak load", "0", Double(0.0, 1e9),
                    "Peak load of the experiment (N) the run is compared with; 0: none.");
  prm.declare_entry("paper DEM peak load", "0", Double(0.0, 1e9),
                    "Peak load of the reference paper's DEM model (N); 0: none.");
  prm.declare_entry("source", "", dealii::Patterns::Anything(), "Where the numbers come from.");
  prm.leave_subsection();
}

void ReferenceSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Reference");
  test_peak_load = prm.get_double("test peak load");
  paper_dem_peak_load = prm.get_double("paper DEM peak load");
  source = prm.get("source");
  prm.leave_subsection();
}

void SceneParameters::declare_parameters(dealii::ParameterHandler& prm) {
  SceneSection::declare_parameters(prm);
  GeometrySection::declare_parameters(prm);
  LatticeSection::declare_parameters(prm);
  MeshSection::declare_parameters(prm);
  MaterialParameters::declare_parameters(prm);
  BondStrengthSection::declare_parameters(prm);
  LoadingSection::declare_parameters(prm);
  SolverSection::declare_parameters(prm);
  ContactSection::declare_parameters(prm);
  OutputSection::declare_parameters(prm);
  JointSection::declare_parameters(prm);
  CouplingSection::declare_parameters(prm);
  WaveSection::declare_parameters(prm);
  ReferenceSection::declare_parameters(prm);
}

namespace {

/// The joint's entries against each other and the plate (Scene/specimen = lap joint).
void check_lap_joint(const SceneParameters& p) {
  const SceneSection& scene = p.scene;
  const GeometrySection& geometry = p.geometry;
  const JointSection& joint = p.joint;
  const LoadingSection& loading = p.loading;
  if (scene.model == Model::fem)
    throw InputError("Scene/specimen = lap joint runs in Scene/model = dem or hybrid (got " +
                     std::string(name(scene.model)) + ")");
  if (!(geometry.hole_diameter > 0.0))
    throw InputError("Scene/specimen = lap joint needs the bolt hole: Geometry/hole diameter "
                     "= 0");
  if (joint.lap_length >= geometry.length || geometry.hole_diameter >= joint.lap_length) {
    std::ostringstream msg;
    msg << "Joint/lap length = " << joint.lap_length
        << " m must exceed Geometry/hole diameter = " << geometry.hole_diameter
        << " m and be shorter than Geometry/length = " << geometry.length << " m";
    throw InputError(msg.str());
  }
  if (joint.washer_diameter > 0.0 && joint.washer_diameter <= geometry.hole_diameter) {
    std::ostringstream msg;
    msg << "Joint/washer diameter = " << joint.washer_diameter
        << " m must exceed Geometry/hole diameter = " << geometry.hole_diameter
        << " m (or be 0: no washers)";
    throw InputError(msg.str());
  }
  const double end = 0.5 * (joint.lap_length - (joint.bolt_columns - 1.0) * joint.pitch);
  const double edge = 0.5 * (geometry.width - (joint.bolt_rows - 1.0) * joint.gauge);
  const double tol = 1e-6 * geometry.length;
  if (joint.end_distance > 0.0 && std::abs(joint.end_distance - end) > tol) {
    std::ostringstream msg;
    msg << "Joint/end distance = " << joint.end_distance
        << " m does not fit the plate: " << joint.bolt_columns
        << " columns at Joint/pitch = " << joint.pitch
        << " m in Joint/lap length = " << joint.lap_length << " m leave " << end << " m";
    throw InputError(msg.str());
  }
  if (joint.edge_distance > 0.0 && std::abs(joint.edge_distance - edge) > tol) {
    std::ostringstream msg;
    msg << "Joint/edge distance = " << joint.edge_distance
        << " m does not fit the plate: " << joint.bolt_rows
        << " rows at Joint/gauge = " << joint.gauge
        << " m across Geometry/width = " << geometry.width << " m leave " << edge << " m";
    throw InputError(msg.str());
  }
  if (loading.grip_length >= geometry.length - joint.lap_length) {
    std::ostringstream msg;
    msg << "Loading/grip length = " << loading.grip_length
        << " m reaches into the lap: each plate has Geometry/length - Joint/lap length = "
        << geometry.length - joint.lap_length << " m outside it";
    throw InputError(msg.str());
  }
}

} // namespace

void SceneParameters::parse_parameters(dealii::ParameterHandler& prm) {
  scene.parse_parameters(prm);
  geometry.parse_parameters(prm);
  lattice.parse_parameters(prm);
  mesh.parse_parameters(prm);
  material.parse_parameters(prm);
  strength.parse_parameters(prm);
  loading.parse_parameters(prm);
  solver.parse_parameters(prm);
  contact.parse_parameters(prm);
  output.parse_parameters(prm);
  joint.parse_parameters(prm);
  coupling.parse_parameters(prm);
  wave.parse_parameters(prm);
  reference.parse_parameters(prm);
  std::ostringstream json;
  prm.print_parameters(json, dealii::ParameterHandler::JSON | dealii::ParameterHandler::Short);
  parameters_json = json.str();
  std::ostringstream text;
  prm.print_parameters(text, dealii::ParameterHandler::PRM | dealii::ParameterHandler::Short);
  parameters_prm = text.str();
  const double r_cal = strength.calibrated_ball_radius;
  if (scene.model != Model::fem && r_cal > 0.0 && std::abs(ball_radius() / r_cal - 1.0) > 1e-3) {
    std::ostringstream msg;
    msg << "Bond strength/calibrated ball radius = " << r_cal
        << " m: the strengths belong to that lattice, but this scene's balls have R = "
           "Geometry/thickness / (2 Lattice/layers through thickness) = "
        << geometry.thickness << " / (2 x " << lattice.layers << ") = " << ball_radius()
        << " m. Run at " << geometry.thickness / (2.0 * r_cal)
        << " layers through thickness, or set Bond strength/calibrated ball radius = 0 to use "
           "these strengths at this resolution as a study (its capacities are not the "
           "material's).";
    throw InputError(msg.str());
  }
  if (mesh.hole_refinements > 0) {
    const std::string n = std::to_string(mesh.hole_refinements);
    if (scene.model != Model::fem)
      throw InputError("Mesh/hole refinements = " + n + " applies to Scene/model = fem only (got " +
                       std::string(name(scene.model)) + ")");
    if (!(geometry.hole_diameter > 0.0))
      throw InputError("Mesh/hole refinements = " + n +
                       " needs a hole: Geometry/hole diameter = 0");
    if (!mesh.file.empty())
      throw InputError("Mesh/hole refinements = " + n +
                       " refines a generated mesh, not Mesh/file = " + mesh.file);
  }
  if (scene.specimen == Specimen::lap_joint) {
    check_lap_joint(*this);
  } else if (scene.specimen == Specimen::wave && scene.model != Model::hybrid) {
    throw InputError("Scene/specimen = wave runs in Scene/model = hybrid only (got " +
                     std::string(name(scene.model)) + ")");
  } else if (2.0 * loading.grip_length >= geometry.length) {
    std::ostringstream msg;
    msg << "Loading/grip length = " << loading.grip_length << " m: two grips do not fit on "
        << "Geometry/length = " << geometry.length << " m";
    throw InputError(msg.str());
  }
}

SceneParameters SceneParameters::read(const std::filesystem::path& file,
                                      const std::vector<ParameterOverride>& overrides) {
  dealii::ParameterHandler prm;
  declare_parameters(prm);
  parse_parameter_file(prm, file, overrides);
  SceneParameters p;
  p.parse_parameters(prm);
  return p;
}

MaterialFile MaterialFile::read(const std::filesystem::path& file,
                                const std::vector<ParameterOverride>& overrides) {
  dealii::ParameterHandler prm;
  MaterialParameters::declare_parameters(prm);
  BondStrengthSection::declare_parameters(prm);
  parse_parameter_file(prm, file, overrides);
  MaterialFile m;
  m.material.parse_parameters(prm);
  m.bond_strength.parse_parameters(prm);
  return m;
}

} // namespace fdem::input
