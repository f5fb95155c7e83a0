// The continuum model on stiff and extreme cases, and its explicit path against its static one:
//  - a quasi-static explicit pull gives the static stiffness within 0.5 %;
//  - a material with E1/E3 = 100, elements of aspect ratio 20 (thin plies) and a weight field that
//    falls to its floor: under the rigorous stable step, 10^4 undamped steps keep the energy
//    bounded, and the static solver converges.
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "tests/test_materials.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace dealii;
using namespace fdem;
using namespace fdem::fem;

std::vector<BoundaryCondition> axial_supports(const Triangulation<3>& tria,
                                              double width,
                                              std::function<Tensor<1, 3>(const Point<3>&)> value) {
  return axial_plate_supports(tria, width, 0.0064, value);
}

TEST(ExplicitElasticity, QuasiStaticPullGivesTheStaticStiffnessWithinHalfAPercent) {
  const PlateMeshSpec s{0.200, 0.040, 0.0064, 0.0, 0.008};
  Triangulation<3> tria;
  make_plate_mesh(s, tria);
  const ElasticSolid solid{test_materials::extren500().stiffness(), 1800.0};
  const double delta = 1e-4;

  ElasticitySolver statics(tria, solid, {});
  statics.solve_static(axial_supports(tria, s.width, [=](const Point<3>&) {
    return Tensor<1, 3>({delta, 0.0, 0.0});
  }));
  const double k_static = statics.internal_force_on(plate_loaded_end)[0] / delta;

  // The loaded end moves at V sin^2-ramped over 20 wave transits of the length, until it has moved
  // delta; then it stands, and mass-proportional damping (about critical for the first mode)
  // settles the plate over 20 more transits.
  ElasticitySolver dynamics(tria, solid, {});
  const double c = std::sqrt(test_materials::extren500().E1 / solid.density);
  const double transit = s.length / c, ramp = 20.0 * transit;
  const double omega1 = M_PI * c / (2.0 * s.length);
  dynamics.set_explicit_conditions(axial_supports(tria, s.width,
                                                  [=](const Point<3>&) {
                                                    return Tensor<1, 3>({1.0, 0.0, 0.0});
                                                  }),
                                   2.0 * omega1);
  const double dt = 0.9 * dynamics.stable_time_step().rigorous;
  // Velocity profile V (1 - cos(2 pi t / ramp)) / 2 over [0, ramp]: it moves V ramp / 2 = delta.
  const double V = 2.0 * delta / ramp;
  const unsigned ramp_steps = static_cast<unsigned>(std::ceil(ramp / dt));
  double moved = 0.0;
  for (unsigned n = 0; n < ramp_steps; ++n) {
    const double t = (n + 0.5) * dt;
    const double v = t < ramp ? V * 0.5 * (1.0 - std::cos(2.0 * M_PI * t / ramp)) : 0.0;
    const double step = std::min(v * dt, delta - moved);
    moved += step;
    dynamics.explicit_step(dt, step / dt);
  }
  for (unsigned n = 0; n * dt < 20.0 * transit; ++n)
    dynamics.explicit_step(dt, 0.0);
  const double k_explicit = dynamics.internal_force_on(plate_loaded_end)[0] / moved;
  EXPECT_NEAR(moved / delta, 1.0, 1e-12);
  std::printf("[ measured ] explicit / static stiffness = %.5f\n", k_explicit / k_static);
  EXPECT_NEAR(k_explicit / k_static, 1.0, 5e-3)
      << "explicit " << k_explicit << " N/m, static " << k_static << " N/m";
}

// A smooth stretch of the body, u_i = 1e-6 sin(2 x_i / l) with l its largest extent.
class SmoothStretch : public Function<3> {
public:
  explicit SmoothStretch(double l)
      : Function<3>(3)
      , l_(l) {}
  double value(const Point<3>& p, unsigned c) const override {
    return 1e-6 * std::sin(2.0 * p[c] / l_);
  }

private:
  double l_;
};

// 10^4 undamped steps at 0.95 of the rigorous stable step from a smooth initial stretch of the
// free body, which excites every mode up to the highest: no non-finite value, and the leapfrog's
// energy invariant stays constant to round-off (it would grow geometrically were the step above
// the stable one). The plain centred energy is only reported: for modes near the stability limit
// it misreads the energy by up to (omega dt / 2)^2, whatever the step's safety.
void expect_bounded_energy(const Triangulation<3>& tria,
                           const ElasticSolid& solid,
                           const ElasticitySettings& settings,
                           const std::string& what) {
  ElasticitySolver s(tria, solid, settings);
  const BoundingBox<3> box = GridTools::compute_bounding_box(tria);
  const auto [lo, hi] = box.get_boundary_points();
  VectorTools::interpolate(s.mapping(), s.dof_handler(),
                           SmoothStretch(std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]})),
                           s.displacement());
  const ExplicitStepBound bound = s.stable_time_step();
  ASSERT_GT(bound.rigorous, 0.0) << what;
  EXPECT_LE(bound.rigorous, bound.estimate * (1.0 + 1e-9)) << what;
  s.set_explicit_conditions({}, 0.0);
  const double dt = 0.95 * bound.rigorous;
  s.explicit_step(dt);
  const double e0 = s.leapfrog_energy();
  ASSERT_GT(e0, 0.0) << what;
  double worst = 0.0;
  for (unsigned n = 0; n < 10000; ++n) {
    ASSERT_NO_THROW(s.explicit_step(dt)) << what << ", step " << n;
    worst = std::max(worst, std::abs(s.leapfrog_energy() - e0));
  }
  std::printf("[ measured ] %s: leapfrog energy change %.2e, rigorous step / estimate %.4f\n",
              what.c_str(), worst / e0, bound.rigorous / bound.estimate);
  EXPECT_LT(worst / e0, 1e-8) << what << ": the leapfrog energy changed by " << worst / e0
                              << " (rigorous step " << bound.rigorous << " s, estimate "
                              << bound.estimate << " s)";
}

TEST(FemStability, StiffAnisotropyE1OverE3Of100) {
  OrthotropicElasticConstants m;
  m.E1 = 100e9;
  m.E2 = 10e9;
  m.E3 = 1e9;
  m.G12 = 5e9;
  m.G13 = m.G23 = 0.8e9;
  m.nu12 = 0.3;
  m.nu13 = m.nu23 = 0.02;
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle(tria, {8, 4, 2}, Point<3>(),
                                            Point<3>(0.04, 0.02, 0.004), true);
  expect_bounded_energy(tria, {m.stiffness(), 1500.0}, {}, "E1/E3 = 100");
}

TEST(FemStability, ThinPlyElementsOfAspectRatio20) {
  // 8 mm x 8 mm x 0.4 mm hexahedra: a ply-by-ply mesh of the paper's plate.
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle(tria, {6, 3, 4}, Point<3>(),
                                            Point<3>(0.048, 0.024, 0.0016), true);
  const ElasticSolid solid{test_materials::extren500().stiffness(), 1800.0};
  for (const unsigned p : {1u, 2u}) {
    ElasticitySettings settings;
    settings.degree = p;
    expect_bounded_energy(tria, solid, settings, "aspect ratio 20, p = " + std::to_string(p));
  }
  // The static solver converges on the full plate meshed this way.
  Triangulation<3> plate;
  GridGenerator::subdivided_hyper_rectangle(plate, {25, 5, 16}, Point<3>(),
                                            Point<3>(0.200, 0.040, 0.0064), true);
  for (const auto& cell : plate.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        cell->face(f)->set_boundary_id(cell->face(f)->boundary_id() == 0   ? plate_fixed_end
                                       : cell->face(f)->boundary_id() == 1 ? plate_loaded_end
                                                                           : plate_surface);
  ElasticitySolver statics(plate, solid, {});
  StaticSolveReport r;
  ASSERT_NO_THROW(r = statics.solve_static(axial_supports(plate, 0.040, [](const Point<3>&) {
    return Tensor<1, 3>({1e-4, 0.0, 0.0});
  })));
  const double k = statics.internal_force_on(plate_loaded_end)[0] / 1e-4;
  EXPECT_NEAR(k / (17.46e9 * 0.040 * 0.0064 / 0.200), 1.0, 1e-6) << r.iterations << " iterations";
}

TEST(FemStability, WeightFieldFallingToItsFloor) {
  // alpha = 1 on the left half, falling linearly to 1e-3 at the right end (a handshake region
  // whose continuum weight reaches its floor).
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle(tria, {16, 2, 2}, Point<3>(),
                                            Point<3>(0.08, 0.01, 0.01), true);
  ElasticitySettings settings;
  settings.weight = [](const Point<3>& p) {
    return p[0] < 0.04 ? 1.0 : std::max(1e-3, 1.0 - (1.0 - 1e-3) * (p[0] - 0.04) / 0.04);
  };
  expect_bounded_energy(tria, {test_materials::extren500().stiffness(), 1800.0}, settings,
                        "weight field down to 1e-3");
}

TEST(FemStability, WeightOutsideItsRangeIsRefused) {
  Triangulation<3> tria;
  GridGenerator::hyper_cube(tria, 0.0, 0.01, true);
  ElasticitySettings settings;
  settings.weight = [](const Point<3>&) { return 0.0; };
  ElasticitySolver s(tria, {test_materials::extren500().stiffness(), 1800.0}, settings);
  EXPECT_THROW(s.stable_time_step(), std::invalid_argument);
}

} // namespace
