#pragma once

#include "apps/input/material_parameters.h"
#include "apps/input/options.h"
#include "apps/input/parameter_file.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace fdem::input {

// One struct per subsection, each field one entry. Every field is set by parse_parameters(); an
// entry's default is stated once, where declare_parameters() declares it (fdem template scene
// prints them), so the fields here are only value-initialised.

/// subsection Scene: what is run.
struct SceneSection {
  std::string name; ///< results go to results/<name>/ by default
  Model model{};
  Specimen specimen{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Geometry: the plate (x along the length, y across, z through the thickness).
struct GeometrySection {
  double length{};        ///< m
  double width{};         ///< m
  double thickness{};     ///< m
  double hole_diameter{}; ///< m, 0 = no hole
  unsigned laminae{};     ///< laminae through the thickness
  RovingDirection roving_direction{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Lattice: the particle discretisation.
struct LatticeSection {
  dem::LatticeKind kind{};
  unsigned int layers{};      ///< ball layers through the thickness; R = thickness / (2 layers)
  double radius_multiplier{}; ///< lambda, bond radius Rb = lambda R

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Mesh: the continuum discretisation (Scene/model = fem).
struct MeshSection {
  double element_size{};       ///< m; at a hole, the size of the cells along its wall
  unsigned degree{};           ///< FE_Q degree
  std::string file;            ///< gmsh .msh (relative to the scene file); empty: generated
  unsigned hole_refinements{}; ///< local refinement levels round the hole (fem, generated)
  double refinement_radius{};  ///< m from the hole's wall; 0: the hole's radius

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Bond strength: one subsection per bond class (xx yy zz xy xz yz) and one for the
/// interlaminar bonds (those joining two laminae, whatever their class).
struct BondStrengthSection {
  struct Strength {
    double normal{};                ///< Pa
    double cohesion{};              ///< Pa
    double friction_angle{};        ///< degrees as read
    double fracture_energy{};       ///< J/m^2 per unit bond section, 0 = brittle
    double shear_fracture_energy{}; ///< J/m^2, 0 = brittle
  };
  std::array<Strength, 6> by_class{}; ///< xx yy zz xy xz yz
  Strength interlaminar{};
  /// Ball radius of the lattice the strengths were calibrated on (m); 0: not tied to one.
  double calibrated_ball_radius{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Loading: grips, rate, gauge, when to stop.
struct LoadingSection {
  dem::GripMode grip_mode{};
  double grip_length{};
  double grip_velocity{};
  double ramp_time{};
  double gauge_length{};
  double stop_load_fraction{};
  double max_grip_displacement{};
  unsigned long max_steps{};
  double equilibrium_ratio{};
  double hold_after_break{};
  double restart_ramp{};
  double stop_travel_after_peak{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Solver: time integration.
struct SolverSection {
  double time_step{}; ///< 0: automatic
  double safety{};
  double local_damping{};
  double beta{};
  unsigned threads{};
  bool density_scaling{};
  dem::StableStepMethod time_step_bound{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Contact: the linear frictional contact of touching unbonded balls.
struct ContactSection {
  bool enabled{};
  double normal_stiffness{}; ///< N/m, 0: the xx bond's kn A
  double stiffness_ratio{};  ///< ks / kn
  double friction{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Joint: the single-bolt lap joint (Scene/specimen = lap joint).
struct JointSection {
  double lap_length{};      ///< m
  double washer_diameter{}; ///< m, 0: no washers
  double bolt_friction{};
  double bolt_mass{}; ///< kg
  unsigned bolt_rows{}, bolt_columns{};
  double pitch{}, gauge{};                ///< m
  double end_distance{}, edge_distance{}; ///< m, 0: as the pattern leaves them

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Output.
struct OutputSection {
  unsigned snapshots{};
  unsigned long progress_interval{};
  bool plots{};
  double checkpoint_interval{}; ///< in checkpoint_unit; 0: no checkpoints
  CheckpointUnit checkpoint_unit{};
  std::vector<double> longitudinal_sections; ///< m, y of the joint's x-z cuts
  std::vector<double> transverse_sections;   ///< m, x - bolt x of the joint's y-z cuts

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Coupling: the hybrid model's particle region, overlap and handshake
/// (Scene/model = hybrid).
struct CouplingSection {
  coupling::RegionKind region{};
  double centre_x{};      ///< m; negative: the plate's centre (the hole's)
  double centre_y{};      ///< m; negative: the plate's centre (around axis)
  double size{};          ///< m: the band's half length along x, or the disc's radius
  double overlap_width{}; ///< in overlap_unit
  OverlapUnit overlap_unit{};
  double element_size{};     ///< ball spacings, of the overlap's cells
  double far_element_size{}; ///< m, of the far field's (0: the overlap's)
  double growth{};           ///< of the cell lengths away from the overlap
  coupling::WeightShape weight_shape{};
  double weight_floor{};
  coupling::MultiplierKind multipliers{};
  coupling::OverlapRotations overlap_rotations{};
  ContinuumConstants continuum_constants{};

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Wave: the pulse of Scene/specimen = wave.
struct WaveSection {
  Polarisation polarisation{};
  double half_width{}; ///< in elements of the overlap's size
  double amplitude{};  ///< m/s, peak particle velocity of the pulse

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Reference: the numbers a run is compared with (0: none).
struct ReferenceSection {
  double test_peak_load{};      ///< N
  double paper_dem_peak_load{}; ///< N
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
  /// The same as a parameter file (every entry set), for a checkpoint: `fdem run --resume` reads
  /// the scene from it.
  std::string parameters_prm;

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
