// The continuum plates: their meshes, the stiffness of a plain plate against E1 A / L, and the
// stress concentration at a hole against Lekhnitskii's orthotropic value.
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "fem/stress_concentration.h"
#include "tests/test_files.h"
#include "tests/test_materials.h"

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_tools.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

namespace {

using namespace dealii;
using namespace fdem;
using namespace fdem::fem;

ElasticSolid extren() {
  return {test_materials::extren500().stiffness(), 1800.0};
}

// Axial loading: x = 0 held in x, x = L displaced by delta in x, the ends free to contract.
std::vector<BoundaryCondition>
axial(const Triangulation<3>& tria, const PlateMeshSpec& s, double delta) {
  return axial_plate_supports(tria, s.width, s.thickness, [=](const Point<3>&) {
    return Tensor<1, 3>({delta, 0.0, 0.0});
  });
}

TEST(PlateMesh, GeneratedPlatesHaveTheirVolumeAndBoundaries) {
  for (const double D : {0.0, 0.010}) {
    Triangulation<3> tria;
    const PlateMeshSpec s{0.200, 0.025, 0.0064, D, 0.002};
    make_plate_mesh(s, tria);
    const double exact = (s.length * s.width - M_PI * D * D / 4.0) * s.thickness;
    // The hole's wall is polygonal between the nodes (MappingQ1): the volume is close, not exact.
    EXPECT_NEAR(GridTools::volume(tria) / exact, 1.0, D > 0 ? 2e-3 : 1e-12) << "D = " << D;
    const auto ids = tria.get_boundary_ids();
    const std::set<types::boundary_id> got(ids.begin(), ids.end());
    EXPECT_TRUE(got.count(plate_fixed_end) && got.count(plate_loaded_end) &&
                got.count(plate_surface));
    EXPECT_EQ(got.count(plate_hole), D > 0 ? 1u : 0u);
  }
}

TEST(PlateMesh, ImpossibleGeometryIsRefusedByName) {
  Triangulation<3> tria;
  try {
    make_plate_mesh({0.2, 0.025, 0.0064, 0.030, 0.002}, tria);
    FAIL() << "a hole wider than the plate was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hole diameter"), std::string::npos) << e.what();
  }
}

TEST(PlateMesh, BadGmshFileIsRefusedWithItsName) {
  const std::string dir = test_files::fresh_temp_dir("fem_bad_mesh").string();
  const std::string path = dir + "/broken.msh";
  std::ofstream(path) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n";
  Triangulation<3> tria;
  try {
    read_gmsh_mesh(path, tria);
    FAIL() << "a truncated mesh file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("broken.msh"), std::string::npos) << e.what();
  }
  Triangulation<3> none;
  EXPECT_THROW(read_gmsh_mesh(dir + "/absent.msh", none), std::invalid_argument);
}

// A plain plate pulled axially: its stiffness is E1 W t / L (uniform uniaxial stress; the lamina
// axes are the plate's, so E1 is the modulus along x).
TEST(PlateStiffness, PlainPlateGivesE1TimesAreaOverLength) {
  const PlateMeshSpec s{0.200, 0.040, 0.0064, 0.0, 0.004};
  Triangulation<3> tria;
  make_plate_mesh(s, tria);
  ElasticitySolver solver(tria, extren(), {});
  const double delta = 1e-4;
  solver.solve_static(axial(tria, s, delta));
  const double F = solver.internal_force_on(plate_loaded_end)[0];
  const double k_exact = test_materials::extren500().E1 * s.width * s.thickness / s.length;
  EXPECT_NEAR(F / delta / k_exact, 1.0, 1e-8);
}

// Lekhnitskii: an infinite orthotropic plate with a circular hole, loaded along axis 1, has
// K = 1 + sqrt(2 (sqrt(E1/E2) - nu12) + E1/G12) at the hole's edge. The plate here is 10 hole
// diameters wide and 30 long (as plate_hole_wide_fem); its finite width raises the gross-stress
// factor by Tan's correction, 1.011 at D/W = 0.1. The edge stress is the thickness average (the
// plane-stress value the formula is for).
double stress_concentration(unsigned degree, double element_size) {
  const PlateMeshSpec s{0.300, 0.100, 0.0064, 0.010, element_size};
  Triangulation<3> tria;
  make_plate_mesh(s, tria);
  ElasticitySettings settings;
  settings.degree = degree;
  ElasticitySolver solver(tria, extren(), settings);
  solver.solve_static(axial(tria, s, 1e-4));
  const double remote = solver.internal_force_on(plate_loaded_end)[0] / (s.width * s.thickness);
  const double edge = hole_edge_stress_xx(solver, s);
  return edge / remote;
}

TEST(HoleStressConcentration, WidePlateWithinThreePercentOfLekhnitskii) {
  const double K_inf = lekhnitskii_stress_concentration(test_materials::extren500());
  const double K_ref = K_inf * tan_finite_width_factor(K_inf, 0.1);
  const double K2 = stress_concentration(2, 0.002);
  std::printf("[ measured ] wide plate, p = 2, 2 mm at the hole: K = %.4f, Lekhnitskii %.4f, "
              "with Tan's finite-width factor %.4f\n",
              K2, K_inf, K_ref);
  EXPECT_NEAR(K2 / K_ref, 1.0, 0.03) << "p = 2: K = " << K2 << ", Lekhnitskii x Tan " << K_ref;
}

// The closed forms themselves: an isotropic plate's 3; Tan's factor is Heywood's for it and 1 at
// D/W = 0; D/W outside [0, 1) is refused.
TEST(StressConcentrationFormulas, IsotropicLimitsAreTheClassicalOnes) {
  EXPECT_NEAR(lekhnitskii_stress_concentration(test_materials::isotropic(70e9, 0.3)), 3.0, 1e-12);
  for (const double l : {0.1, 0.25, 0.4, 0.6}) {
    const double heywood = (2.0 + std::pow(1.0 - l, 3)) / (3.0 * (1.0 - l));
    EXPECT_NEAR(tan_finite_width_factor(3.0, l), heywood, 1e-12) << "D/W = " << l;
  }
  EXPECT_EQ(tan_finite_width_factor(6.75, 0.0), 1.0);
  EXPECT_NEAR(tan_finite_width_factor(6.75, 1e-3), 1.0, 1e-5);
  EXPECT_THROW(tan_finite_width_factor(3.0, 1.0), std::invalid_argument);
  EXPECT_THROW(tan_finite_width_factor(3.0, -0.1), std::invalid_argument);
}

ElasticSolid carbon_epoxy() {
  return {test_materials::t300_5208().stiffness(), 1600.0};
}

// Each level of hole refinement halves the cells along the wall and leaves hanging nodes; the
// plate keeps its volume and its boundaries.
TEST(PlateMesh, HoleRefinementHalvesTheCellsAtTheWall) {
  PlateMeshSpec s{0.100, 0.060, 0.002, 0.010, 0.004};
  s.refinement_radius = 0.005;
  double previous = 0.0;
  for (const unsigned levels : {0u, 1u, 2u}) {
    s.hole_refinements = levels;
    Triangulation<3> tria;
    make_plate_mesh(s, tria);
    EXPECT_EQ(tria.has_hanging_nodes(), levels > 0);
    double wall = 1e9;
    for (const auto& cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == plate_hole)
          for (unsigned e = 0; e < 4; ++e) {
            const auto line = cell->face(f)->line(e);
            if (std::abs(line->vertex(0)[2] - line->vertex(1)[2]) < 1e-12) // along the arc
              wall = std::min(wall, line->vertex(0).distance(line->vertex(1)));
          }
    // the chord of an arc cell
    const double R = 0.5 * s.hole_diameter;
    EXPECT_NEAR(wall / (2.0 * R * std::sin(0.5 * hole_wall_cell_size(s) / R)), 1.0, 1e-9)
        << levels << " levels: shortest arc edge " << wall << " m";
    if (levels > 0) {
      EXPECT_NEAR(wall / previous, 0.5, 0.01) << levels << " levels";
    }
    previous = wall;
    const double exact =
        (s.length * s.width - M_PI * 0.25 * s.hole_diameter * s.hole_diameter) * s.thickness;
    EXPECT_NEAR(GridTools::volume(tria) / exact, 1.0, 2e-3) << levels << " levels";
    const auto ids = tria.get_boundary_ids();
    EXPECT_EQ(std::set<types::boundary_id>(ids.begin(), ids.end()),
              (std::set<types::boundary_id>{plate_surface, plate_fixed_end, plate_loaded_end,
                                            plate_hole}));
  }
  s.hole_diameter = 0.0;
  Triangulation<3> none;
  EXPECT_THROW(make_plate_mesh(s, none), std::invalid_argument); // refinement without a hole
}

// The patch test on a locally refined mesh: a linear displacement prescribed on every boundary
// (hole wall included) is the exact solution, so the hanging nodes must carry it too: every dof
// reproduces it to the solver's tolerance, p = 1 and 2. The explicit path refuses the mesh.
TEST(HangingNodes, LocallyRefinedMeshPassesThePatchTest) {
  PlateMeshSpec s{0.060, 0.040, 0.002, 0.010, 0.004};
  s.hole_refinements = 2;
  s.refinement_radius = 0.004;
  Triangulation<3> tria;
  make_plate_mesh(s, tria);
  ASSERT_TRUE(tria.has_hanging_nodes());
  const auto linear = [](const Point<3>& p) {
    return Tensor<1, 3>({1e-3 * p[0] + 2e-4 * p[1] - 1e-4 * p[2], -3e-4 * p[0] + 5e-4 * p[1],
                         2e-4 * p[0] + 1e-4 * p[2]});
  };
  std::vector<BoundaryCondition> all;
  for (const auto id : {plate_surface, plate_fixed_end, plate_loaded_end, plate_hole})
    all.push_back({id, {{true, true, true}}, linear, {}});
  for (const unsigned degree : {1u, 2u}) {
    ElasticitySettings settings;
    settings.degree = degree;
    settings.static_tolerance = 1e-12;
    ElasticitySolver solver(tria, carbon_epoxy(), settings);
    solver.solve_static(all);
    std::map<types::global_dof_index, Point<3>> x;
    DoFTools::map_dofs_to_support_points(solver.mapping(), solver.dof_handler(), x);
    double worst = 0.0, scale = 0.0;
    for (const auto& cell : solver.dof_handler().active_cell_iterators()) {
      std::vector<types::global_dof_index> dofs(cell->get_fe().n_dofs_per_cell());
      cell->get_dof_indices(dofs);
      for (unsigned i = 0; i < dofs.size(); ++i) {
        const unsigned c = cell->get_fe().system_to_component_index(i).first;
        const double exact = linear(x.at(dofs[i]))[c];
        worst = std::max(worst, std::abs(solver.displacement()[dofs[i]] - exact));
        scale = std::max(scale, std::abs(exact));
      }
    }
    std::printf(
        "[ measured ] hanging-node patch test, p = %u: max |u - u_exact| / max |u| = %.2e\n",
        degree, worst / scale);
    EXPECT_LT(worst / scale, 1e-9) << "p = " << degree;
    EXPECT_THROW(solver.set_explicit_conditions({}, 0.0), std::invalid_argument);
  }
}

// Lekhnitskii's concentration for a strongly orthotropic plate (E1/E2 = 17.6, K = 6.75) converges
// under local refinement round the hole: each level halves the wall cells and brings the edge
// stress closer to the limit, Lekhnitskii's value with Tan's finite-width factor (D/W = 1/6).
TEST(HoleStressConcentration, LocalRefinementConvergesForStronglyOrthotropicPlate) {
  const auto m = test_materials::t300_5208();
  PlateMeshSpec s{0.120, 0.060, 0.002, 0.010, 0.004};
  s.refinement_radius = 0.005;
  const double K_ref = lekhnitskii_stress_concentration(m) *
                       tan_finite_width_factor(lekhnitskii_stress_concentration(m), 1.0 / 6.0);
  double previous_error = 1e9;
  for (const unsigned levels : {0u, 1u, 2u}) {
    s.hole_refinements = levels;
    Triangulation<3> tria;
    make_plate_mesh(s, tria);
    ElasticitySettings settings;
    settings.degree = 2;
    ElasticitySolver solver(tria, carbon_epoxy(), settings);
    solver.solve_static(axial(tria, s, 1e-4));
    const double remote = solver.internal_force_on(plate_loaded_end)[0] / (s.width * s.thickness);
    const double K = hole_edge_stress_xx(solver, s) / remote;
    const double error = std::abs(K / K_ref - 1.0);
    std::printf("[ measured ] T300/5208, %u levels (wall cells %.2f mm, %u unknowns): K = %.4f, "
                "Lekhnitskii x Tan %.4f (%+.2f %%)\n",
                levels, 1e3 * hole_wall_cell_size(s), solver.n_dofs(), K, K_ref,
                100.0 * (K / K_ref - 1.0));
    EXPECT_LT(K, K_ref * 1.01) << levels << " levels: the FE edge stress approaches from below";
    EXPECT_LT(error, 0.8 * previous_error) << levels << " levels";
    previous_error = error;
  }
}

} // namespace
