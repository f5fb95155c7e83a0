#pragma once

#include "apps/input/material_parameters.h"
#include "apps/input/parameter_file.h"

#include <filesystem>
#include <string>
#include <vector>

namespace dealii {
class ParameterHandler;
}

namespace fdem::input {

/// subsection Scene: what is run.
struct SceneSection {
  std::string name;  ///< results go to results/<name>/ by default
  std::string model; ///< dem | fem | hybrid

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// subsection Geometry: the plate (x along the length, y across, z through the thickness).
struct GeometrySection {
  double length = 0.0;        ///< m
  double width = 0.0;         ///< m
  double thickness = 0.0;     ///< m
  double hole_diameter = 0.0; ///< m, 0 = no hole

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

/// A whole scene file. Each subsection is one struct; a scene names its parts and only those are
/// built.
struct SceneParameters {
  SceneSection scene;
  GeometrySection geometry;
  LatticeSection lattice;
  MaterialParameters material;

  /// Ball radius R = thickness / (2 layers), m.
  double ball_radius() const { return geometry.thickness / (2.0 * lattice.layers); }

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);

  /// Declares, reads `file` with the overrides, parses. Throws InputError on any bad input.
  static SceneParameters read(const std::filesystem::path& file,
                              const std::vector<ParameterOverride>& overrides);
};

/// A material file: only subsection Material.
struct MaterialFile {
  MaterialParameters material;
  static MaterialFile read(const std::filesystem::path& file,
                           const std::vector<ParameterOverride>& overrides);
};

} // namespace fdem::input
