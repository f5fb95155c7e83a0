#pragma once

#include "apps/input/material_parameters.h"
#include "apps/input/parameter_file.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace fdem::input {

/// subsection Scene: what is run.
struct SceneSection {
  std::string name;     ///< results go to results/<name>/ by default
  std::string model;    ///< dem | fem | hybrid
  std::string specimen; ///< plate | lap joint | wave

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Geometry: the plate (x along the length, y across, z through the thickness).
struct GeometrySection {
  double length = 0.0;          ///< m
  double width = 0.0;           ///< m
  double thickness = 0.0;       ///< m
  double hole_diameter = 0.0;   ///< m, 0 = no hole
  unsigned laminae = 5;         ///< laminae through the thickness
  std::string roving_direction; ///< x: along the length; y: across (a transverse coupon)

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Lattice: the particle discretisation.
struct LatticeSection {
  std::string kind;               ///< paper | full
  unsigned int layers = 0;        ///< ball layers through the thickness; R = thickness / (2 layers)
  double radius_multiplier = 1.0; ///< lambda, bond radius Rb = lambda R

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Mesh: the continuum discretisation (Scene/model = fem).
struct MeshSection {
  double element_size = 0.002;    ///< m; at a hole, the size of the cells along its wall
  unsigned degree = 1;            ///< FE_Q degree
  std::string file;               ///< gmsh .msh (relative to the scene file); empty: generated
  unsigned hole_refinements = 0;  ///< local refinement levels round the hole (fem, generated)
  double refinement_radius = 0.0; ///< m from the hole's wall; 0: the hole's radius

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Bond strength: one subsection per bond class (xx yy zz xy xz yz) and one for the
/// interlaminar bonds (those joining two laminae, whatever their class).
struct BondStrengthSection {
  struct Strength {
    double normal = 0.0;                ///< Pa
    double cohesion = 0.0;              ///< Pa
    double friction_angle = 0.0;        ///< degrees as read
    double fracture_energy = 0.0;       ///< J/m^2 per unit bond section, 0 = brittle
    double shear_fracture_energy = 0.0; ///< J/m^2, 0 = brittle
  };
  std::array<Strength, 6> by_class{}; ///< xx yy zz xy xz yz
  Strength interlaminar{};
  /// Ball radius of the lattice the strengths were calibrated on (m); 0: not tied to one.
  double calibrated_ball_radius = 0.0;

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Loading: grips, rate, gauge, when to stop.
struct LoadingSection {
  std::string grip_mode;
  double grip_length = 0.0;
  double grip_velocity = 0.0;
  double ramp_time = 0.0;
  double gauge_length = 0.0;
  double stop_load_fraction = 0.0;
  double max_grip_displacement = 0.0;
  unsigned long max_steps = 0;
  double equilibrium_ratio = 0.0;
  double hold_after_break = 0.0;
  double restart_ramp = 0.0;
  double stop_travel_after_peak = 0.0;

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Solver: time integration.
struct SolverSection {
  double time_step = 0.0; ///< 0: automatic
  double safety = 0.8;
  double local_damping = 0.7;
  double beta = 1.0;
  unsigned threads = 2;
  bool density_scaling = false;
  std::string time_step_bound = "gershgorin"; ///< gershgorin or lanczos

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Contact: the linear frictional contact of touching unbonded balls.
struct ContactSection {
  bool enabled = true;
  double normal_stiffness = 0.0; ///< N/m, 0: the xx bond's kn A
  double stiffness_ratio = 0.5;  ///< ks / kn
  double friction = 0.5;

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Joint: the single-bolt lap joint (Scene/specimen = lap joint).
struct JointSection {
  double lap_length = 0.0;      ///< m
  double washer_diameter = 0.0; ///< m, 0: no washers
  double bolt_friction = 0.5;
  double bolt_mass = 0.0; ///< kg
  unsigned bolt_rows = 1, bolt_columns = 1;
  double pitch = 0.0, gauge = 0.0;                ///< m
  double end_distance = 0.0, edge_distance = 0.0; ///< m, 0: as the pattern leaves them

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Output.
struct OutputSection {
  unsigned snapshots = 0;
  unsigned long progress_interval = 0;
  bool plots = true;
  std::vector<double> longitudinal_sections; ///< m, y of the joint's x-z cuts
  std::vector<double> transverse_sections;   ///< m, x - bolt x of the joint's y-z cuts

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Coupling: the hybrid model's particle region, overlap and handshake
/// (Scene/model = hybrid).
struct CouplingSection {
  std::string region;          ///< band | around axis
  double centre_x = -1.0;      ///< m; negative: the plate's centre (the hole's)
  double centre_y = -1.0;      ///< m; negative: the plate's centre (around axis)
  double size = 0.0;           ///< m: the band's half length along x, or the disc's radius
  double overlap_width = 0.0;  ///< in overlap_unit
  std::string overlap_unit;    ///< spacings | m
  double element_size = 0.0;   ///< ball spacings, of the overlap's cells
  double far_element_size = 0; ///< m, of the far field's (0: the overlap's)
  double growth = 1.3;         ///< of the cell lengths away from the overlap
  std::string weight_shape;    ///< linear | smooth
  double weight_floor = 0.0;
  std::string multipliers;         ///< full | lumped
  std::string overlap_rotations;   ///< free | tied
  std::string continuum_constants; ///< lattice | input

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Wave: the pulse of Scene/specimen = wave.
struct WaveSection {
  std::string polarisation; ///< longitudinal | shear
  double half_width = 0.0;  ///< in elements of the overlap's size
  double amplitude = 0.0;   ///< m/s, peak particle velocity of the pulse

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Reference: the numbers a run is compared with (0: none).
struct ReferenceSection {
  double test_peak_load = 0.0;      ///< N
  double paper_dem_peak_load = 0.0; ///< N
  std::string source;

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// A whole scene file. Each subsection is one struct; a scene names its parts and only those are
/// built.
struct SceneParameters {
  SceneSection scene;
  GeometrySection geometry;
  LatticeSection lattice;
  MeshSection mesh;
  MaterialParameters material;
  BondStrengthSection strength;
  LoadingSection loading;
  SolverSection solver;
  ContactSection contact;
  OutputSection output;
  JointSection joint;
  CouplingSection coupling;
  WaveSection wave;
  ReferenceSection reference;
  /// Every entry as read (after overrides), for summary.json.
  std::string parameters_json;

  /// Ball radius R = thickness / (2 layers), m.
  double ball_radius() const { return geometry.thickness / (2.0 * lattice.layers); }

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);

  /// Declares, reads `file` with the overrides, parses. Throws InputError on any bad input.
  static SceneParameters read(const std::filesystem::path& file,
                              const std::vector<ParameterOverride>& overrides);
};

/// A material file: subsection Material and, for the particle model, subsection Bond strength.
struct MaterialFile {
  MaterialParameters material;
  BondStrengthSection bond_strength;
  static MaterialFile read(const std::filesystem::path& file,
                           const std::vector<ParameterOverride>& overrides);
};

} // namespace fdem::input
