#include "apps/input/material_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <limits>

namespace fdem::input {

using dealii::Patterns::Double;
using dealii::Patterns::Selection;

void MaterialParameters::declare_parameters(dealii::ParameterHandler& prm) {
  const double big = std::numeric_limits<double>::max();
  prm.enter_subsection("Material");
  {
    prm.declare_entry("name", "unnamed material", dealii::Patterns::Anything(),
                      "Name of the material, copied to the results.");
    prm.declare_entry("density", "1800", Double(1e-3, 1e5),
                      "Mass density in kg/m^3 (sets the particle masses and the wave speed).");
    prm.declare_entry(
        "symmetry", "orthotropic", Selection("orthotropic|transversely isotropic"),
        "orthotropic: all nine constants below are used. transversely isotropic: the common "
        "shorthand for a unidirectional lamina isotropic in the y-z plane, from E1, E2, G12, nu12 "
        "and nu23 only (E3 = E2, G13 = G12, nu13 = nu12, G23 = E2 / (2 (1 + nu23))); E3, G13, G23 "
        "and nu13 are then ignored.");
    // Moduli: the pattern admits 0 so that the admissibility check can say "must be positive"
    // with the constant's name; negative values are refused by the pattern itself.
    const char* moduli[][2] = {
        {"E1", "Young's modulus along x (the rovings, longitudinal), Pa."},
        {"E2", "Young's modulus along y (transverse, in the plate plane), Pa."},
        {"E3", "Young's modulus along z (through the thickness), Pa."},
        {"G12", "Shear modulus in the x-y plane, Pa."},
        {"G13", "Shear modulus in the x-z plane, Pa."},
        {"G23", "Shear modulus in the y-z plane, Pa."}};
    // E1, E2 and G12 are needed in both symmetries and must be given; E3, G13, G23 left at 0 in an
    // orthotropic material are refused by the admissibility check, naming them.
    for (const auto& m : moduli) {
      const std::string entry = m[0];
      const bool mandatory = entry == "E1" || entry == "E2" || entry == "G12";
      prm.declare_entry(entry, "0", Double(0.0, big), m[1], mandatory);
    }
    prm.declare_entry("nu12", "0", Double(-1.0, 1.0),
                      "Major in-plane Poisson ratio nu12 = -eps_y / eps_x under a stress along x: "
                      "the contraction across the plate when it is pulled along the rovings. The "
                      "paper calls it mu21 (0.303 for EXTREN 500). Must satisfy |nu12| < "
                      "sqrt(E1/E2).",
                      /*has_to_be_set=*/true);
    prm.declare_entry("nu13", "0", Double(-1.0, 1.0),
                      "Poisson ratio nu13 = -eps_z / eps_x under a stress along x. The paper "
                      "ignores it (0).");
    prm.declare_entry("nu23", "0", Double(-1.0, 1.0),
                      "Poisson ratio nu23 = -eps_z / eps_y under a stress along y. The paper "
                      "ignores it (0).");
  }
  prm.leave_subsection();
}

void MaterialParameters::parse_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Material");
  name = prm.get("name");
  density = prm.get_double("density");
  symmetry = prm.get("symmetry");
  if (symmetry == "transversely isotropic") {
    TransverselyIsotropicConstants t;
    t.E_axial = prm.get_double("E1");
    t.E_transverse = prm.get_double("E2");
    t.G_axial = prm.get_double("G12");
    t.nu_axial = prm.get_double("nu12");
    t.nu_transverse = prm.get_double("nu23");
    elastic = t.to_orthotropic();
  } else {
    elastic.E1 = prm.get_double("E1");
    elastic.E2 = prm.get_double("E2");
    elastic.E3 = prm.get_double("E3");
    elastic.G12 = prm.get_double("G12");
    elastic.G13 = prm.get_double("G13");
    elastic.G23 = prm.get_double("G23");
    elastic.nu12 = prm.get_double("nu12");
    elastic.nu13 = prm.get_double("nu13");
    elastic.nu23 = prm.get_double("nu23");
  }
  prm.leave_subsection();
  elastic.check_admissible();
}

} // namespace fdem::input
