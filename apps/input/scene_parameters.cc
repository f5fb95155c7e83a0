#include "apps/input/scene_parameters.h"

#include "common/errors.h"

#include <deal.II/base/parameter_handler.h>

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
  prm.declare_entry("model", "dem", Selection("dem|fem|hybrid"),
                    "dem: particles everywhere; fem: continuum everywhere; hybrid: particles near "
                    "the damage, continuum in the far field, joined by a bridging domain.");
  prm.leave_subsection();
}

void SceneSection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Scene");
  name = prm.get("name");
  model = prm.get("model");
  prm.leave_subsection();
  if (name.empty() || name.find('/') != std::string::npos)
    throw InputError("Scene/name = '" + name + "' must be non-empty and contain no '/'");
}

void GeometrySection::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Geometry");
  prm.declare_entry("length", "0.2", Double(1e-4, 10.0), "Plate length along x (m).");
  prm.declare_entry("width", "0.04", Double(1e-4, 10.0), "Plate width along y (m).");
  prm.declare_entry("thickness", "0.0064", Double(1e-5, 1.0), "Plate thickness along z (m).");
  prm.declare_entry("hole diameter", "0", Double(0.0, 10.0),
                    "Diameter of a central through-hole (m); 0 for none.");
  prm.leave_subsection();
}

void GeometrySection::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Geometry");
  length = prm.get_double("length");
  width = prm.get_double("width");
  thickness = prm.get_double("thickness");
  hole_diameter = prm.get_double("hole diameter");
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
      "kind", "paper", Selection("paper|full"),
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
  kind = prm.get("kind");
  layers = static_cast<unsigned int>(prm.get_integer("layers through thickness"));
  radius_multiplier = prm.get_double("radius multiplier");
  prm.leave_subsection();
}

void SceneParameters::declare_parameters(dealii::ParameterHandler& prm) {
  SceneSection::declare_parameters(prm);
  GeometrySection::declare_parameters(prm);
  LatticeSection::declare_parameters(prm);
  MaterialParameters::declare_parameters(prm);
}

void SceneParameters::parse_parameters(dealii::ParameterHandler& prm) {
  scene.parse_parameters(prm);
  geometry.parse_parameters(prm);
  lattice.parse_parameters(prm);
  material.parse_parameters(prm);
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
  parse_parameter_file(prm, file, overrides);
  MaterialFile m;
  m.material.parse_parameters(prm);
  return m;
}

} // namespace fdem::input
