// The continuum plates: their meshes, the stiffness of a plain plate against E1 A / L, and the
// stress concentration at a hole against Lekhnitskii's orthotropic value.
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "tests/test_files.h"
#include "tests/test_materials.h"

#include <deal.II/grid/grid_tools.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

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
// diameters wide and long; its finite width raises the gross-stress factor by about 1 % (Tan's
// correction (2 + (1 - D/W)^3) / (3 (1 - D/W)) = 1.011 at D/W = 0.1). The edge stress is the
// thickness average (the plane-stress value the formula is for).
double stress_concentration(unsigned degree, double element_size) {
  const PlateMeshSpec s{0.100, 0.100, 0.0064, 0.010, element_size};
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
  const auto m = test_materials::extren500();
  const double K_inf = 1.0 + std::sqrt(2.0 * (std::sqrt(m.E1 / m.E2) - m.nu12) + m.E1 / m.G12);
  const double K2 = stress_concentration(2, 0.002);
  std::printf("[ measured ] wide plate, p = 2, 2 mm at the hole: K = %.4f, Lekhnitskii %.4f\n", K2,
              K_inf);
  EXPECT_NEAR(K2 / K_inf, 1.0, 0.03) << "p = 2: K = " << K2 << ", Lekhnitskii " << K_inf;
}

} // namespace
