// fdem run for Scene/model = fem: a static elastic tension test of a plate in the continuum model,
// on one process or (under mpirun) on the mesh distributed in slabs along the plate.
#include "apps/commands/fem_plate_run.h"

#include "apps/commands/tension_report.h"
#include "common/errors.h"
#include "common/results_writer.h"
#include "common/units.h"
#include "fem/distributed_mesh.h"
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "fem/stress_concentration.h"

#include <deal.II/base/mpi.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace fdem::app {

namespace {
namespace fs = std::filesystem;
using dealii::Point;
using dealii::Tensor;
} // namespace

namespace {

fem::PlateMeshSpec plate_mesh_spec(const input::SceneParameters& scene) {
  const auto& g = scene.geometry;
  return {g.length,
          g.width,
          g.thickness,
          g.hole_diameter,
          scene.mesh.element_size,
          scene.mesh.hole_refinements,
          scene.mesh.refinement_radius > 0.0 ? scene.mesh.refinement_radius
                                             : 0.5 * g.hole_diameter};
}

/// The plate's mesh: Mesh/file (relative to the scene file) or generated from `spec`. Returns where
/// it came from ("generated" or the file).
std::string make_mesh(const input::SceneParameters& scene,
                      const fs::path& scene_file,
                      const fem::PlateMeshSpec& spec,
                      dealii::Triangulation<3>& tria) {
  if (scene.mesh.file.empty()) {
    try {
      fem::make_plate_mesh(spec, tria);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("Geometry/Mesh: ") + e.what());
    }
    return "generated";
  }
  const fs::path file = fs::path(scene.mesh.file).is_absolute()
                            ? fs::path(scene.mesh.file)
                            : scene_file.parent_path() / scene.mesh.file;
  std::vector<dealii::types::boundary_id> required{fem::plate_fixed_end, fem::plate_loaded_end};
  try {
    fem::read_gmsh_mesh(file.string(), tria, required);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("Mesh/file: ") + e.what());
  }
  return file.string();
}

/// The x = length end displaced along x by delta, the x = 0 end held (Loading/grip mode).
std::vector<fem::BoundaryCondition> pull_conditions(const input::SceneParameters& scene,
                                                    const dealii::Triangulation<3>& tria,
                                                    double delta) {
  const auto pulled = [=](const Point<3>&) { return Tensor<1, 3>({delta, 0.0, 0.0}); };
  if (scene.loading.grip_mode == dem::GripMode::clamped)
    return {{fem::plate_fixed_end, {{true, true, true}}, {}, {}},
            {fem::plate_loaded_end, {{true, true, true}}, pulled, {}}};
  // axial: the ends slide freely across; two point supports remove the rigid motions
  return fem::axial_plate_supports(tria, scene.geometry.width, scene.geometry.thickness, pulled);
}

/// What the static solution gives: the load, the gauge's deformation and, with a hole, its stress
/// concentration beside Lekhnitskii's.
struct PlateReading {
  double F = 0.0, gauge = 0.0;
  nlohmann::json scf = nullptr, lekhnitskii = nullptr, finite_width = nullptr;
};

PlateReading read_plate(fem::ElasticitySolver& solver,
                        const input::SceneParameters& scene,
                        const fem::PlateMeshSpec& spec,
                        const OrthotropicElasticConstants& material) {
  const auto& g = scene.geometry;
  PlateReading r;
  r.F = solver.internal_force_on(fem::plate_loaded_end)[0];
  const auto ux_at = [&](double x, double y, double z) {
    return solver.displacement_at(Point<3>(x, y, z))[0];
  };
  const double xg0 = 0.5 * (g.length - scene.loading.gauge_length),
               xg1 = 0.5 * (g.length + scene.loading.gauge_length);
  r.gauge = ux_at(xg1, 0.5 * g.width, g.thickness) - ux_at(xg0, 0.5 * g.width, g.thickness);
  if (g.hole_diameter > 0.0) {
    // over the remote gross stress
    r.scf = fem::hole_edge_stress_xx(solver, spec) / (r.F / (g.width * g.thickness));
    const double K_inf = fem::lekhnitskii_stress_concentration(material);
    r.lekhnitskii = K_inf;
    r.finite_width = K_inf * fem::tan_finite_width_factor(K_inf, g.hole_diameter / g.width);
  }
  return r;
}

/// What a static run gives, for its summary.
struct StaticOutcome {
  const std::string& status;
  const std::string& error;
  const std::string& mesh_source;
  double delta;
  const PlateReading& r;
  const fem::StaticSolveReport& report;
};
struct RunTimes {
  double wall, mesh, output;
};

nlohmann::json fem_plate_summary(const input::SceneParameters& scene,
                                 const fem::PlateMeshSpec& spec,
                                 const fem::ElasticitySolver& solver,
                                 const StaticOutcome& o,
                                 const RunTimes& t) {
  const auto& g = scene.geometry;
  const auto& [status, error, mesh_source, delta, r, report] = o;
  const double area = g.width * g.thickness;
  return {
      {"scene", scene.scene.name},
      {"model", "fem"},
      {"analysis", "static, linear elastic"},
      {"status", status},
      {"stop_reason", status == "completed" ? "static solution" : error},
      {"peak_load_N", nullptr}, // an elastic model has no peak: see stiffness and stresses
      {"applied_displacement_m", delta},
      {"load_at_applied_displacement_N", r.F},
      {"stress_at_applied_displacement_Pa", r.F / area},
      {"gauge_displacement_m", r.gauge},
      {"initial_stiffness_N_per_m", r.F / delta},
      {"gauge_modulus_Pa",
       r.gauge != 0.0 ? r.F / area * scene.loading.gauge_length / r.gauge : 0.0},
      {"stress_concentration_factor", r.scf},
      {"lekhnitskii_infinite_plate", r.lekhnitskii},
      {"lekhnitskii_tan_finite_width", r.finite_width},
      {"n_fe_dofs", solver.n_dofs()},
      {"n_processes", solver.n_processes()},
      {"n_cells", solver.dof_handler().get_triangulation().n_active_cells()},
      {"degree", solver.dof_handler().get_fe().degree},
      {"element_size_m", scene.mesh.element_size},
      {"hole_refinements", spec.hole_refinements},
      {"hole_wall_cell_size_m", scene.mesh.file.empty() && g.hole_diameter > 0.0
                                    ? nlohmann::json(fem::hole_wall_cell_size(spec))
                                    : nlohmann::json(nullptr)},
      {"mesh", mesh_source},
      {"solver", {{"cg_iterations", report.iterations}, {"residual", report.residual}}},
      {"grip_mode", dem::name(scene.loading.grip_mode)},
      {"n_particles", 0},
      {"n_bonds", 0},
      {"wall_time_s", t.wall},
      {"time_s", {{"mesh", t.mesh}, {"solve", report.wall_time_s}, {"output", t.output}}},
      {"geometry",
       {{"length_m", g.length},
        {"width_m", g.width},
        {"thickness_m", g.thickness},
        {"hole_diameter_m", g.hole_diameter}}},
      {"parameters", nlohmann::json::parse(scene.parameters_json)},
  };
}

void print_report(const input::SceneParameters& scene,
                  const std::string& status,
                  const std::string& error,
                  const fem::ElasticitySolver& solver,
                  std::size_t n_cells,
                  unsigned degree,
                  const fem::StaticSolveReport& report,
                  const PlateReading& r,
                  double delta,
                  double wall,
                  const fs::path& out) {
  const auto& g = scene.geometry;
  const double area = g.width * g.thickness;
  std::cout << scene.scene.name << ": " << status << ", "
            << (status == "completed" ? "static solution" : error) << "\n  " << solver.n_dofs()
            << " unknowns (" << n_cells << " hexahedra, FE_Q(" << degree << ")"
            << (solver.n_processes() > 1
                    ? ", on " + std::to_string(solver.n_processes()) + " processes"
                    : std::string())
            << "), CG " << report.iterations << " iterations\n  stiffness " << std::setprecision(5)
            << r.F / delta / 1e6 << " kN/mm, gauge modulus "
            << (r.gauge != 0.0 ? r.F / area * scene.loading.gauge_length / r.gauge / units::GPa
                               : 0.0)
            << " GPa";
  if (g.hole_diameter > 0.0)
    std::cout << "\n  stress concentration " << r.scf.get<double>()
              << " (Lekhnitskii, infinite plate: " << r.lekhnitskii.get<double>()
              << "; with Tan's finite-width factor: " << r.finite_width.get<double>() << ")";
  std::cout << "\n  wall time " << std::setprecision(3) << wall
            << " s\n  results: " << (out / "summary.json").string() << ", "
            << (out / "fem.xdmf").string() << "\n";
}

} // namespace

int run_fem_plate(const input::SceneParameters& scene,
                  const fs::path& scene_file,
                  const fs::path& out,
                  bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  // Trilinos needs MPI (one process, or those mpirun starts). A local, so that MPI is finalised
  // when the run returns, after every solver object and before deal.II's static memory pools go
  // (once per process).
  int argc = 1;
  char name[] = "fdem";
  char* argv_storage[] = {name, nullptr};
  char** argv = argv_storage;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const auto& g = scene.geometry;
  if (scene.loading.grip_length > 0.0)
    throw InputError("Loading/grip length = " + std::to_string(scene.loading.grip_length) +
                     " m: the continuum plate is loaded at its end faces; set it to 0");
  const bool turned = g.roving_direction == input::RovingDirection::y;
  const auto material = turned ? scene.material.elastic.turned_about_z() : scene.material.elastic;
  const fem::ElasticSolid solid{material.stiffness(), scene.material.density};

  const auto t_mesh = std::chrono::steady_clock::now();
  dealii::Triangulation<3> tria;
  const fem::PlateMeshSpec spec = plate_mesh_spec(scene);
  const std::string mesh_source = make_mesh(scene, scene_file, spec, tria);
  const double mesh_time = seconds_since(t_mesh);

  // On several processes: slabs along x of equal cell counts (fem/distributed_mesh.h).
  const MPI_Comm world = MPI_COMM_WORLD;
  const unsigned n_processes = dealii::Utilities::MPI::n_mpi_processes(world);
  const bool root = dealii::Utilities::MPI::this_mpi_process(world) == 0;
  std::unique_ptr<dealii::Triangulation<3>> distributed;
  if (n_processes > 1)
    distributed = fem::distribute_mesh(tria, fem::partition_along_x(tria, n_processes), world);

  fem::ElasticitySettings settings;
  settings.degree = scene.mesh.degree;
  fem::ElasticitySolver solver(distributed ? *distributed : tria, solid, settings,
                               distributed ? &tria : nullptr);
  if (!quiet && root)
    std::cerr << "fdem run " << scene.scene.name << ": " << tria.n_active_cells()
              << " hexahedra, FE_Q(" << settings.degree << "), " << solver.n_dofs() << " unknowns"
              << (n_processes > 1 ? ", " + std::to_string(n_processes) + " processes"
                                  : std::string())
              << "\n";

  const double delta = scene.loading.max_grip_displacement > 0.0
                           ? scene.loading.max_grip_displacement
                           : 1e-3 * g.length; // 0.1 % strain: the result is linear anyway
  fem::StaticSolveReport report;
  std::string status = "completed", error;
  try {
    report = solver.solve_static(pull_conditions(scene, tria, delta));
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("Mesh/Loading: ") + e.what());
  } catch (const std::runtime_error& e) {
    status = "aborted";
    error = e.what();
  }

  const PlateReading r = read_plate(solver, scene, spec, material);
  const auto t_out = std::chrono::steady_clock::now();
  fs::create_directories(out);
  solver.write_output(out.string(), "fem");
  const double output_time = seconds_since(t_out);
  const double wall = seconds_since(start);

  const nlohmann::json summary =
      fem_plate_summary(scene, spec, solver, {status, error, mesh_source, delta, r, report},
                        {wall, mesh_time, output_time});
  if (root) {
    write_json_atomically(out / "summary.json", summary);
    print_report(scene, status, error, solver, tria.n_active_cells(), settings.degree, report, r,
                 delta, wall, out);
  }
  return status == "completed" ? 0 : 1;
}

} // namespace fdem::app
