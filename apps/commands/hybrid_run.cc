// fdem run for Scene/model = hybrid: a plate's tension test with particles in the Coupling region,
// elements elsewhere, and the bridging-domain handshake between them; or the wave test.
#include "apps/commands/hybrid_run.h"

#include "apps/commands/joint_report.h"
#include "apps/commands/particle_setup.h"
#include "apps/commands/tension_report.h"
#include "apps/commands/wave_run.h"
#include "common/errors.h"
#include "common/particle_snapshot.h"
#include "common/results_writer.h"
#include "common/units.h"
#include "coupling/handshake.h"
#include "coupling/hybrid_model.h"
#include "coupling/hybrid_plate.h"
#include "coupling/hybrid_tension.h"
#include "coupling/lattice_continuum.h"
#include "dem/spectral_time_step.h"
#include "fem/distributed_mesh.h"
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fdem::app {

namespace fs = std::filesystem;
using dealii::Point;
using dealii::types::global_dof_index;

namespace {
// The least weight floor lumped multipliers are stable with (HybridBar.StabilityMatrix: bounded
// at the automatic step from 0.25 on; floors of 1e-3 and 1e-2 grow even at 0.3 x the bound).
constexpr double lumped_weight_floor = 0.25;

/// n[0..count) summed over the continuum's processes, in place (collective; nothing on one).
void sum_over_processes(const fem::ElasticitySolver& fe, std::size_t* n, std::size_t count) {
  if (fe.n_processes() > 1)
    dealii::Utilities::MPI::sum(dealii::ArrayView<const std::size_t>(n, count), fe.communicator(),
                                dealii::ArrayView<std::size_t>(n, count));
}
} // namespace

HybridSetup hybrid_setup(const input::SceneParameters& scene, const ParticleSetup& particles) {
  HybridSetup h;
  const auto& c = scene.coupling;
  const double spacing = 2.0 * particles.radius;
  coupling::BridgingDomainSpec& d = h.plate.domain;
  d.region = c.region;
  const auto& g = scene.geometry;
  const double cx = c.centre_x >= 0.0 ? c.centre_x : 0.5 * g.length;
  const double cy = c.centre_y >= 0.0 ? c.centre_y : 0.5 * g.width;
  if (d.region == coupling::RegionKind::band) {
    d.x0 = cx - c.size;
    d.x1 = cx + c.size;
  } else {
    d.cx = cx;
    d.cy = cy;
    d.radius = c.size;
  }
  d.overlap_width =
      c.overlap_unit == input::OverlapUnit::spacings ? c.overlap_width * spacing : c.overlap_width;
  d.shape = c.weight_shape;
  d.floor = c.weight_floor;
  h.plate.geometry = plate_geometry(scene);
  h.plate.lattice = particles.lattice;
  h.plate.density = scene.material.density;
  h.plate.element_size = c.element_size * spacing;
  h.plate.far_element_size = c.far_element_size;
  h.plate.growth = c.growth;
  h.kind = c.multipliers;
  if (h.kind == coupling::MultiplierKind::lumped && c.weight_floor < lumped_weight_floor) {
    std::ostringstream msg;
    msg << "Coupling/multipliers = lumped needs Coupling/weight floor >= " << lumped_weight_floor
        << " (got " << c.weight_floor
        << "): with lighter overlap balls the lumped correction grows at any usable time step "
           "(the coupled stability matrix); use multipliers = full";
    throw InputError(msg.str());
  }
  h.rotations = c.overlap_rotations;
  return h;
}

void choose_continuum_constants(HybridSetup& h,
                                const input::SceneParameters& scene,
                                const ParticleSetup& particles) {
  // The constants the lattice delivers: its stiffness with the balls free to rotate (what the
  // virtual material test measures, exactly and at once).
  h.lattice_constants = dem::delivered_elastic_constants(particles.stiffness);
  h.input_constants = particles.material;
  const input::ContinuumConstants which = scene.coupling.continuum_constants;
  h.continuum_constants =
      which == input::ContinuumConstants::lattice ? h.lattice_constants : h.input_constants;
  try {
    h.continuum_constants.check_admissible();
  } catch (const InputError& e) {
    throw InputError("Coupling/continuum constants = " + std::string(input::name(which)) + ": " +
                     e.raw());
  }
}

fem::ElasticitySettings continuum_settings(const HybridSetup& h,
                                           const input::SceneParameters& scene,
                                           const ParticleSetup& particles,
                                           const coupling::BridgingDomain& domain,
                                           const std::vector<const dem::PlateLattice*>& plates) {
  fem::ElasticitySettings s;
  s.degree = scene.mesh.degree;
  const coupling::BridgingDomain* d = &domain;
  s.weight = [d](const Point<3>& p) { return d->continuum_weight(p[0], p[1]); };
  if (scene.coupling.continuum_constants == input::ContinuumConstants::lattice) {
    // Each plate's surface rows, the plate a point lies in told by its height.
    std::vector<std::pair<double, coupling::LatticeContinuum>> by_plate;
    for (const dem::PlateLattice* L : plates)
      by_plate.emplace_back(L->origin[2] + (L->cells[2] - 0.5) * 2.0 * L->radius,
                            coupling::lattice_continuum(h.continuum_constants.stiffness(),
                                                        particles.kind, particles.stiffness.springs,
                                                        *L));
    const auto of = [by_plate](const Point<3>& p) -> const coupling::LatticeContinuum& {
      for (const auto& [top, lc] : by_plate)
        if (p[2] <= top)
          return lc;
      return by_plate.back().second;
    };
    s.stiffness = [of](const Point<3>& p) { return of(p).stiffness(p); };
    s.subdivisions = [of](const Point<3>& lo, const Point<3>& hi) {
      return of(0.5 * (lo + hi)).subdivisions(lo, hi);
    };
  }
  return s;
}

double hybrid_time_step(const input::SceneParameters& scene,
                        const coupling::CoupledStepBound& bound) {
  const double alpha = scene.solver.local_damping;
  const double limit = alpha > 0.0 ? bound.damped : bound.undamped;
  if (scene.solver.time_step > limit) {
    std::ostringstream msg;
    msg << "Solver/time step = " << scene.solver.time_step << " s is above " << limit
        << " s, the stable step of the coupled pair (Lanczos on the projected mass-scaled "
        << "stiffness of both models" << (alpha > 0.0 ? ", under local damping" : "")
        << "): refused. Use at most " << limit << " s, or 0 for the automatic step";
    throw InputError(msg.str());
  }
  return scene.solver.time_step > 0.0 ? scene.solver.time_step : scene.solver.safety * limit;
}

FeGripDofs set_fe_grips(fem::ElasticitySolver& fe,
                        const input::SceneParameters& scene,
                        double length,
                        const std::vector<double>& jaw_heights,
                        FeGripHold hold) {
  // The grips: the end faces (and, with a grip length, the jaws' faces' nodes within it), along x
  // (axial) or in every direction (clamped); the moving one at 1 m/s times the grip speed.
  const bool clamped = scene.loading.grip_mode == dem::GripMode::clamped;
  const std::array<bool, 3> held{{true, clamped, clamped}};
  const double grip = scene.loading.grip_length, L = length;
  const auto unit_x = [](const Point<3>&) { return dealii::Tensor<1, 3>({1.0, 0.0, 0.0}); };
  std::vector<fem::BoundaryCondition> grips = {{fem::plate_fixed_end, held, {}, {}},
                                               {fem::plate_loaded_end, held, unit_x, {}}};
  if (grip > 0.0) {
    const double tol = 1e-9 * scene.geometry.thickness;
    const auto in_grip = [=](bool moving) {
      return [=](const Point<3>& p) {
        bool on_jaw = false;
        for (const double z : jaw_heights)
          on_jaw = on_jaw || std::abs(p[2] - z) < tol;
        return on_jaw && (moving ? p[0] > L - grip - tol : p[0] < grip + tol);
      };
    };
    if (hold == FeGripHold::every_node) {
      // as the particle model's grip, which holds every ball within the grip length
      const auto within = [=](bool moving) {
        return
            [=](const Point<3>& p) { return moving ? p[0] > L - grip - tol : p[0] < grip + tol; };
      };
      grips.push_back({fem::every_node, held, {}, within(false)});
      grips.push_back({fem::every_node, held, unit_x, within(true)});
    } else {
      grips.push_back({fem::plate_surface, held, {}, in_grip(false)});
      grips.push_back({fem::plate_surface, held, unit_x, in_grip(true)});
    }
  }
  fe.set_explicit_conditions(grips, 0.0);
  FeGripDofs dofs;
  std::map<global_dof_index, Point<3>> support;
  dealii::DoFTools::map_dofs_to_support_points(fe.mapping(), fe.dof_handler(), support);
  std::vector<bool> is_x(fe.n_dofs(), false);
  for (const auto i : dealii::DoFTools::extract_dofs(
           fe.dof_handler(), dealii::ComponentMask(std::vector<bool>{true, false, false})))
    is_x[i] = true;
  for (const auto i : fe.prescribed_dofs())
    if (is_x[i])
      (support.at(i)[0] > 0.5 * L ? dofs.moving : dofs.fixed).push_back(i);
  return dofs;
}

bool writes_results(const coupling::HybridModel& model) {
  return dealii::Utilities::MPI::this_mpi_process(model.continuum().communicator()) == 0;
}

OverlapCells overlap_cells(const dealii::Triangulation<3>& serial,
                           const dem::Particles& balls,
                           const std::vector<std::uint32_t>& overlap) {
  OverlapCells o;
  o.holding.resize(overlap.size());
  o.cell.resize(serial.n_active_cells());
  for (const auto& cell : serial.active_cell_iterators())
    o.cell[cell->active_cell_index()] = cell;
  const dealii::MappingQ1<3> q1;
  dealii::GridTools::Cache<3> cache(serial, q1);
  auto hint = serial.begin_active();
  for (std::size_t k = 0; k < overlap.size(); ++k) {
    const std::uint32_t q = overlap[k];
    const Point<3> x(balls.x0[3 * q], balls.x0[3 * q + 1], balls.x0[3 * q + 2]);
    const auto found = dealii::GridTools::find_active_cell_around_point(cache, x, hint);
    if (found.first == serial.end())
      continue;
    hint = found.first;
    for (const auto& [cell, ref] :
         dealii::GridTools::find_all_active_cells_around_point(q1, serial, x, 1e-6, found))
      o.holding[k].push_back(cell->active_cell_index());
  }
  return o;
}

namespace {
/// distribute_hybrid_mesh()'s partition: each cell's process.
std::vector<unsigned> overlap_partition(const dealii::Triangulation<3>& serial,
                                        const dem::Particles& balls,
                                        const std::vector<std::uint32_t>& overlap,
                                        const coupling::ParticlePatches* patches,
                                        const OverlapCells& cells,
                                        unsigned n_processes) {
  const auto process_of = [&](std::uint32_t q) {
    return static_cast<int>(patches ? patches->process[patches->of_ball[q]] : 0u);
  };
  // The cells that hold an overlap ball on its process (two processes' there would be one
  // patch: patches_meeting_in_cells), then the cells that share a vertex with one, where free.
  std::vector<int> pinned(serial.n_active_cells(), -1);
  for (std::size_t k = 0; k < overlap.size(); ++k)
    for (const unsigned c : cells.holding[k]) {
      const int owner = process_of(overlap[k]);
      if (pinned[c] >= 0 && pinned[c] != owner)
        throw std::logic_error("distribute_hybrid_mesh: a cell holds overlap balls of processes " +
                               std::to_string(pinned[c]) + " and " + std::to_string(owner));
      pinned[c] = owner;
    }
  const auto vertex_cells = dealii::GridTools::vertex_to_cell_map(serial);
  std::vector<int> next_to = pinned;
  for (std::size_t k = 0; k < overlap.size(); ++k)
    for (const unsigned c : cells.holding[k])
      for (const unsigned v : cells.cell[c]->vertex_indices())
        for (const auto& next : vertex_cells[cells.cell[c]->vertex_index(v)])
          if (next_to[next->active_cell_index()] < 0)
            next_to[next->active_cell_index()] = pinned[c];
  std::vector<double> load(n_processes, 0.0);
  if (patches)
    for (unsigned r = 0; r < n_processes; ++r)
      load[r] = static_cast<double>(patches->balls_on(r));
  else
    load[0] = static_cast<double>(balls.size());
  return fem::partition_along_x(serial, n_processes, {}, next_to, load);
}
} // namespace

std::vector<std::pair<std::uint32_t, std::uint32_t>>
patches_meeting_in_cells(const dealii::Triangulation<3>& serial,
                         const OverlapCells& cells,
                         const std::vector<std::uint32_t>& overlap,
                         const coupling::ParticlePatches& patches) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> joined;
  if (patches.size() < 2)
    return joined;
  std::vector<std::uint32_t> first_axis(patches.size(), 0);
  for (std::size_t a = patches.of_axis.size(); a-- > 0;)
    first_axis[patches.of_axis[a]] = static_cast<std::uint32_t>(a);
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> vertex_patch(serial.n_vertices(), none);
  for (std::size_t k = 0; k < overlap.size(); ++k) {
    const std::uint32_t patch = patches.of_ball[overlap[k]];
    for (const unsigned c : cells.holding[k])
      for (const unsigned v : cells.cell[c]->vertex_indices()) {
        std::uint32_t& at = vertex_patch[cells.cell[c]->vertex_index(v)];
        if (at != none && at != patch)
          joined.emplace_back(first_axis[at], first_axis[patch]);
        at = patch;
      }
  }
  std::sort(joined.begin(), joined.end());
  joined.erase(std::unique(joined.begin(), joined.end()), joined.end());
  return joined;
}

std::unique_ptr<dealii::parallel::fullydistributed::Triangulation<3>>
distribute_hybrid_mesh(const dealii::Triangulation<3>& serial,
                       const dem::Particles& balls,
                       const std::vector<std::uint32_t>& overlap,
                       MPI_Comm world,
                       const coupling::ParticlePatches* patches,
                       const OverlapCells* cells) {
  const unsigned n_processes = dealii::Utilities::MPI::n_mpi_processes(world);
  if (n_processes == 1)
    return nullptr;
  std::vector<unsigned> owner;
  if (dealii::Utilities::MPI::this_mpi_process(world) == 0)
    owner = overlap_partition(serial, balls, overlap, patches,
                              cells ? *cells : overlap_cells(serial, balls, overlap), n_processes);
  return fem::distribute_mesh(serial, dealii::Utilities::MPI::broadcast(world, owner), world);
}

nlohmann::json coupling_json(const HybridSetup& hs,
                             const input::SceneParameters& scene,
                             const coupling::BridgingDomainSpec& built,
                             double spacing,
                             double element_size,
                             coupling::HybridModel& model,
                             const coupling::Handshake& handshake) {
  const auto& sim = model.particles();
  // The handshake's sizes over every process (each holds its patches' rows).
  std::size_t n[5] = {handshake.n_rows(), handshake.n_nonzeros_N(), handshake.n_nonzeros_factor(),
                      handshake.n_blocks(), handshake.n_factors()};
  sum_over_processes(model.continuum(), n, 5);
  return {
      {"region", coupling::name(built.region)},
      {"band_x_m", built.region == coupling::RegionKind::band ? nlohmann::json{built.x0, built.x1}
                                                              : nlohmann::json()},
      {"axis_m", built.region == coupling::RegionKind::around_axis
                     ? nlohmann::json{built.cx, built.cy}
                     : nlohmann::json()},
      {"axes_m", built.region == coupling::RegionKind::around_axis ? nlohmann::json(built.axes())
                                                                   : nlohmann::json::array()},
      {"particle_radius_m", built.region == coupling::RegionKind::around_axis
                                ? nlohmann::json(built.radius)
                                : nlohmann::json()},
      {"overlap_width_m", built.overlap_width},
      {"overlap_width_spacings", built.overlap_width / spacing},
      {"element_size_m", element_size},
      {"far_element_size_m", scene.coupling.far_element_size},
      {"weight_shape", coupling::name(built.shape)},
      {"weight_floor", built.floor},
      {"multipliers", coupling::name(hs.kind)},
      {"overlap_rotations", coupling::name(hs.rotations)},
      {"continuum_constants", input::name(scene.coupling.continuum_constants)},
      {"lattice_constants", constants_json(hs.lattice_constants)},
      {"input_constants", constants_json(hs.input_constants)},
      {"max_velocity_residual_m_per_s", model.max_velocity_residual()},
      {"final_displacement_residual_m",
       handshake.displacement_residual(sim.particles(), model.continuum().displacement())},
      {"multiplier_rows", n[0]},
      {"nonzeros_N", n[1]},
      {"nonzeros_factor", n[2]},
      {"multiplier_blocks", n[3]},
      {"multiplier_factors", n[4]}};
}

namespace {

// The gauge's target points where the particle model's plate_specimen puts them: the top-layer
// ball nearest in plan to (x, W/2), among the whole plate's lattice (the first of equals in the
// lattice's order).
Point<3> gauge_ball(const dem::PlateLattice& lattice, const dem::PlateGeometry& g, double x) {
  const double h = 2.0 * lattice.radius;
  const int top = lattice.cells[2] - 1;
  const double hx = 0.5 * g.length, hy = 0.5 * g.width,
               r2 = 0.25 * g.hole_diameter * g.hole_diameter;
  double best = std::numeric_limits<double>::max();
  Point<3> at;
  for (int iy = 0; iy < lattice.cells[1]; ++iy)
    for (int ix = 0; ix < lattice.cells[0]; ++ix) {
      const double bx = lattice.origin[0] + ix * h, by = lattice.origin[1] + iy * h;
      if (r2 > 0.0 && (bx - hx) * (bx - hx) + (by - hy) * (by - hy) < r2)
        continue;
      const double d2 = std::pow(bx - x, 2) + std::pow(by - 0.5 * g.width, 2);
      if (d2 < best) {
        best = d2;
        at = Point<3>(bx, by, lattice.origin[2] + top * h);
      }
    }
  return at;
}

} // namespace

double wave_transit(const ParticleSetup& setup, double length, double spacing, double ball_mass) {
  double kn_max = 0.0;
  for (const auto& t : setup.types)
    kn_max = std::max(kn_max, t.kn_area);
  return length / (spacing * std::sqrt(kn_max / ball_mass));
}

ParticleTotals particle_totals(const coupling::HybridModel& model) {
  const auto& sim = model.particles();
  std::size_t n[3] = {sim.particles().size(), sim.bonds().size(),
                      model.handshake().n_constrained()};
  sum_over_processes(model.continuum(), n, 3);
  return {n[0], n[1], n[2]};
}

void print_hybrid_start(const input::SceneParameters& scene,
                        const coupling::HybridModel& model,
                        const ParticleTotals& totals,
                        std::size_t n_cells,
                        const coupling::CoupledStepBound& bound) {
  const auto& sim = model.particles();
  const double alpha = scene.solver.local_damping;
  std::cerr << "fdem run " << scene.scene.name << ": hybrid, " << totals.particles << " particles ("
            << totals.overlap << " in the overlap), " << totals.bonds << " bonds, "
            << model.continuum().n_dofs() << " FE unknowns (" << n_cells << " hexahedra, FE_Q("
            << scene.mesh.degree << ")), time step " << model.time_step()
            << " s (coupled pair's stable step " << (alpha > 0.0 ? bound.damped : bound.undamped)
            << " s, Lanczos, " << bound.iterations << " iterations), " << sim.settings().threads
            << " thread(s)\n";
}

namespace {
/// Every process's particles in one snapshot on process 0, each process's balls and bonds after
/// the previous one's (collective; where process 0 holds every particle, its own snapshot).
ParticleSnapshot gathered_particle_snapshot(const coupling::HybridModel& model) {
  ParticleSnapshot mine = snapshot_of(model.particles());
  const fem::ElasticitySolver& fe = model.continuum();
  if (fe.n_processes() == 1)
    return mine;
  const MPI_Comm comm = fe.communicator();
  const auto gather = [&](auto& v) {
    const auto parts = dealii::Utilities::MPI::gather(comm, v, 0);
    v.clear();
    for (const auto& part : parts)
      v.insert(v.end(), part.begin(), part.end());
  };
  // each process's bonds name its own balls: offset by the balls before it
  const auto counts = dealii::Utilities::MPI::gather(comm, mine.radii.size(), 0);
  std::vector<std::size_t> first(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r)
    first[r] = first[r - 1] + counts[r - 1];
  const auto bond_counts = dealii::Utilities::MPI::gather(comm, mine.bond_state.size(), 0);
  gather(mine.positions);
  gather(mine.displacements);
  gather(mine.radii);
  gather(mine.bond_particles);
  gather(mine.bond_state);
  gather(mine.bond_class);
  gather(mine.bond_interlaminar);
  std::size_t b = 0;
  for (std::size_t r = 0; r < bond_counts.size(); ++r)
    for (std::size_t k = 0; k < 2 * bond_counts[r]; ++k, ++b)
      mine.bond_particles[b] += static_cast<std::uint32_t>(first[r]);
  return mine;
}
} // namespace

std::unique_ptr<ParticleSnapshotSeries>
wire_hybrid_test(TensionLoading& test,
                 coupling::HybridGrippedSpecimen& specimen,
                 const input::SceneParameters& scene,
                 const fs::path& out,
                 bool quiet,
                 std::chrono::steady_clock::time_point start) {
  if (!writes_results(specimen.model())) {
    // quiet and without warnings; a snapshot's particles and mesh are gathered from every
    // process, and process 0 writes them
    if (scene.output.snapshots > 0) {
      test.snapshot_count = scene.output.snapshots;
      coupling::HybridModel* model = &specimen.model();
      test.on_snapshot = [model] {
        gathered_particle_snapshot(*model);
        model->continuum().gathered_mesh_snapshot();
      };
    }
    return nullptr;
  }
  specimen.on_first_overlap_break = [](const DamageEvent& e) {
    std::cerr << "fdem run: warning: the damage has reached the overlap: a bond broke at ("
              << e.x / units::mm << ", " << e.y / units::mm << ", " << e.z / units::mm
              << ") mm, where the particles are constrained to the continuum (widen the particle "
                 "region: Coupling/size)\n";
  };
  std::unique_ptr<ParticleSnapshotSeries> series;
  if (scene.output.snapshots > 0) {
    series = std::make_unique<ParticleSnapshotSeries>(out);
    test.snapshot_count = scene.output.snapshots;
    coupling::HybridModel* model = &specimen.model();
    ParticleSnapshotSeries* to = series.get();
    test.on_snapshot = [model, to] {
      ParticleSnapshot s = gathered_particle_snapshot(*model);
      s.mesh = model->continuum().gathered_mesh_snapshot();
      to->write(s);
    };
  }
  test.progress_every = scene.output.progress_interval;
  if (!quiet)
    test.on_progress = progress_printer(start);
  return series;
}

TensionRun run_hybrid_test(RunCheckpoints& checkpoints,
                           TensionLoading& test,
                           coupling::HybridGrippedSpecimen& specimen,
                           BoltWatch* watch,
                           ParticleSnapshotSeries* series,
                           bool quiet,
                           std::chrono::steady_clock::time_point start) {
  const auto save = [&, watch, series](StateArchive& a) {
    specimen.save_state(a, "hybrid");
    test.save_state(a, "loading");
    if (watch)
      watch->save_state(a, "bolts");
    if (series)
      series->save_state(a, "snapshots");
  };
  const auto restore = [&, watch, series](const StateArchive& a) {
    specimen.restore_state(a, "hybrid");
    test.restore_state(a, "loading");
    if (watch)
      watch->restore_state(a, "bolts");
    if (series)
      series->restore_state(a, "snapshots");
  };
  return checkpoints.run(test, {save, restore, [&] { return specimen.steps_done(); }}, quiet,
                         start);
}

nlohmann::json hybrid_summary(const input::SceneParameters& scene,
                              const HybridSetup& hs,
                              const coupling::BridgingDomainSpec& built,
                              double element_size,
                              coupling::HybridModel& model,
                              const coupling::Handshake& handshake,
                              const coupling::HybridGrippedSpecimen& specimen,
                              const coupling::CoupledStepBound& bound,
                              const TensionTestResult& result,
                              std::size_t n_cells,
                              double wall,
                              double loop_wall,
                              const RunCheckpoints& checkpoints) {
  auto& sim = model.particles();
  auto& fe = model.continuum();
  const double alpha = scene.solver.local_damping;
  // The particles' sums over the processes (where a process holds none, it adds nothing).
  const MPI_Comm comm = fe.communicator();
  const auto over_processes = [&](auto x) {
    return fe.n_processes() > 1 ? dealii::Utilities::MPI::sum(x, comm) : x;
  };
  const ParticleTotals totals = particle_totals(model);
  const std::uint64_t bond_updates = over_processes(sim.bond_updates());
  const double kinetic = over_processes(sim.kinetic_energy()) + fe.kinetic_energy();
  const double strain = over_processes(sim.bond_strain_energy()) + fe.strain_energy();
  const std::vector<double> memory =
      fe.n_processes() > 1 ? dealii::Utilities::MPI::all_gather(comm, peak_memory_bytes())
                           : std::vector<double>{peak_memory_bytes()};
  const double steps = std::max<double>(1.0, static_cast<double>(result.steps));
  const double spacing = 2.0 * scene.ball_radius();
  return {
      {"n_particles", totals.particles},
      {"n_bonds", totals.bonds},
      {"n_fe_dofs", fe.n_dofs()},
      {"n_fe_cells", n_cells},
      {"n_overlap_particles", totals.overlap},
      {"overlap_breaks", specimen.overlap_breaks()},
      {"time_step_s", model.time_step()},
      {"stable_time_step_s", alpha > 0.0 ? bound.damped : bound.undamped},
      {"stable_time_step_bound", "coupled lanczos"},
      {"coupled_stable_step",
       {{"lambda_max_per_s2", bound.lambda_max},
        {"undamped_s", bound.undamped},
        {"damped_s", bound.damped},
        {"lanczos_iterations", bound.iterations},
        {"continuum_alone_rigorous_s", fe.stable_time_step().rigorous}}},
      {"threads", sim.settings().threads},
      {"n_processes", fe.n_processes()},
      {"wall_time_s", wall},
      {"performance",
       {{"time_loop_s", loop_wall},
        {"setup_s", wall - loop_wall},
        {"peak_memory_bytes", memory.front()},
        {"peak_memory_bytes_per_process", memory},
        {"bond_updates", bond_updates},
        {"bond_updates_per_s", bond_updates / std::max(loop_wall, 1e-9)},
        {"coupling_s", model.coupling_seconds()},
        {"continuum_s", model.continuum_seconds()},
        {"coupling_time_per_step_s", model.coupling_seconds() / steps},
        {"time_per_step_s", loop_wall / steps}}},
      {"coupling", coupling_json(hs, scene, built, spacing, element_size, model, handshake)},
      {"checkpoints", checkpoints.summary()},
      {"energy",
       {{"external_work_J", specimen.external_work()},
        {"kinetic_J", kinetic},
        {"strain_J", strain},
        {"dissipated_J", specimen.external_work() - kinetic - strain}}},
  };
}

std::string hybrid_report_line(const coupling::HybridModel& model,
                               const coupling::HybridGrippedSpecimen& specimen,
                               const ParticleTotals& totals,
                               double loop_wall) {
  std::ostringstream line;
  line << "hybrid: " << totals.overlap << " balls in the overlap, " << model.continuum().n_dofs()
       << " FE unknowns, coupling " << std::setprecision(3)
       << 100.0 * model.coupling_seconds() / std::max(loop_wall, 1e-9) << " % of the time loop, "
       << specimen.overlap_breaks() << " bonds broken in the overlap";
  return line.str();
}

namespace {

/// The plate's gauge: the particle model's gauge balls (checked between the grips), or the
/// continuum where they lie in elements.
std::array<Point<3>, 2> plate_gauge_positions(const input::SceneParameters& scene,
                                              const HybridSetup& hs,
                                              const coupling::HybridPlate& plate,
                                              const dem::TensionTestSettings& loading) {
  const double L = scene.geometry.length, grip = scene.loading.grip_length;
  if (loading.gauge_length >= L - 2.0 * grip) {
    std::ostringstream msg;
    msg << "Loading/gauge length = " << loading.gauge_length
        << " m does not fit between the grips (free length " << L - 2.0 * grip << " m)";
    throw InputError(msg.str());
  }
  return {gauge_ball(plate.lattice, hs.plate.geometry, 0.5 * (L - loading.gauge_length)),
          gauge_ball(plate.lattice, hs.plate.geometry, 0.5 * (L + loading.gauge_length))};
}

/// The plate's CSVs and summary.json, then the plots and the console report.
void report_hybrid_plate(const input::SceneParameters& scene,
                         const ParticleSetup& setup,
                         const HybridSetup& hs,
                         const coupling::HybridPlate& plate,
                         coupling::HybridModel& model,
                         const coupling::Handshake& handshake,
                         const coupling::HybridGrippedSpecimen& specimen,
                         const coupling::CoupledStepBound& bound,
                         const TensionRun& run,
                         const RunCheckpoints& checkpoints,
                         double wall,
                         const fs::path& out) {
  const auto& g = scene.geometry;
  const auto& [result, status, error, loop_wall] = run;
  const dem::BondedParticleSimulation& sim = model.particles();
  // Every process takes part in the whole model's numbers; process 0, which holds the
  // particles, writes.
  const nlohmann::json hybrid =
      hybrid_summary(scene, hs, plate.domain.spec(), plate.element_size, model, handshake, specimen,
                     bound, result, plate.mesh->n_active_cells(), wall, loop_wall, checkpoints);
  const ParticleTotals totals = particle_totals(model);
  if (!writes_results(model))
    return;
  write_load_displacement(out, result, g.width * g.thickness);
  const BrokenBondTally tally = write_broken_bonds(out, result, sim.bonds());
  write_particles_final(out, sim.particles());
  nlohmann::json summary =
      tension_summary(scene, "hybrid", status, error, result, tally,
                      first_break_json(result, sim.bonds()), sim.softening_bond_count());
  summary.update(hybrid);
  summary.update({
      {"geometry",
       {{"length_m", g.length},
        {"width_m", g.width},
        {"thickness_m", g.thickness},
        {"hole_diameter_m", g.hole_diameter}}},
      {"lattice",
       {{"kind", dem::name(setup.kind)},
        {"radius_m", setup.radius},
        {"balls",
         nlohmann::json{plate.lattice.cells[0], plate.lattice.cells[1], plate.lattice.cells[2]}}}},
      {"joint", nullptr},
  });
  write_json_atomically(out / "summary.json", summary);

  const bool plotted = scene.output.plots && status != "interrupted" && write_plots(out);
  print_tension_report(
      scene, summary, {hybrid_report_line(model, specimen, totals, loop_wall)},
      std::to_string(sim.particles().size()) + " particles, " + std::to_string(sim.bonds().size()) +
          " bonds, " + std::to_string(model.continuum().n_dofs()) + " FE unknowns",
      out, plotted ? " (plots: load_displacement.png, damage_map.png, layout.png)" : "");
}

/// Scene/specimen = plate in the hybrid model.
int run_hybrid_plate(const input::SceneParameters& scene,
                     const fs::path& out,
                     bool quiet,
                     std::chrono::steady_clock::time_point start,
                     bool resume) {
  const auto& g = scene.geometry;
  ParticleSetup setup = particle_setup(scene);
  if (scene.solver.density_scaling)
    throw InputError("Solver/density scaling = true is not available in the hybrid model (the "
                     "coupled pair's step is found for the masses as weighted): use false");
  HybridSetup hs = hybrid_setup(scene, setup);
  coupling::HybridPlate plate = coupling::build_hybrid_plate(hs.plate); // checks the region
  choose_continuum_constants(hs, scene, setup);
  const coupling::BridgingDomain& domain = plate.domain;
  // On several processes (mpirun): process 0 holds every particle and the cells round the
  // overlaps, the continuum's other cells go to the rest (distribute_hybrid_mesh).
  const MPI_Comm world = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(world) == 0;
  const auto distributed =
      distribute_hybrid_mesh(*plate.mesh, plate.lattice.particles, plate.constrained, world);

  // The continuum on the far-field mesh, its weight the domain's.
  fem::ElasticitySolver fe(
      distributed ? static_cast<const dealii::Triangulation<3>&>(*distributed) : *plate.mesh,
      fem::ElasticSolid{hs.continuum_constants.stiffness(), scene.material.density},
      continuum_settings(hs, scene, setup, domain, {&plate.lattice}),
      distributed ? plate.mesh.get() : nullptr);
  const double T = g.thickness, L = g.length, grip = scene.loading.grip_length;
  const FeGripDofs grips = set_fe_grips(fe, scene, L, {0.0, T});
  // The gauge's points from the lattice every process built; then the balls are process 0's.
  const dem::TensionTestSettings loading = tension_settings(scene.loading);
  const std::array<Point<3>, 2> gauge_at = plate_gauge_positions(scene, hs, plate, loading);
  if (!root) {
    plate.lattice.particles = dem::Particles{};
    plate.lattice.bonds = dem::Bonds{};
    plate.constrained.clear();
  }

  // The handshake, then the pair's stable step.
  const std::vector<std::uint8_t> no_grips(plate.lattice.particles.size(), 0);
  coupling::Handshake handshake(fe, plate.lattice.particles, plate.constrained, no_grips, hs.kind,
                                hs.rotations);
  handshake.set_threads(static_cast<int>(scene.solver.threads));
  fe.set_threads(static_cast<int>(scene.solver.threads));
  dem::MassScaledStiffness A(plate.lattice.particles);
  A.add_bonds(plate.lattice.particles, plate.lattice.bonds, setup.types, setup.contact_kn,
              setup.contact_ks);
  const coupling::CoupledStepBound bound =
      coupling::coupled_stable_step(A, no_grips, fe, handshake, scene.solver.local_damping);
  dem::SimulationSettings settings = setup.settings;
  settings.time_step = hybrid_time_step(scene, bound);
  dem::BondedParticleSimulation sim(plate.lattice.particles, plate.lattice.bonds, setup.types,
                                    settings);
  coupling::HybridModel model(sim, fe, handshake, bound);

  // The loading: the particle model's control with the continuum's grips and the same gauge.
  const std::array<coupling::GaugePoint, 2> gauge = {
      coupling::make_gauge_point(plate.lattice.particles, fe, gauge_at[0]),
      coupling::make_gauge_point(plate.lattice.particles, fe, gauge_at[1])};
  const double spacing = 2.0 * plate.lattice.radius;
  coupling::HybridGrippedSpecimen specimen(model, domain, grips.moving, grips.fixed, gauge,
                                           wave_transit(setup, L, spacing, plate.ball_mass),
                                           L - 2.0 * grip);
  TensionLoading test(specimen, loading);

  // --- work ------------------------------------------------------------------------------------
  const std::unique_ptr<RunCheckpoints> checkpoints =
      RunCheckpoints::open(scene, out, resume, world);
  const ParticleTotals totals = particle_totals(model);
  if (!quiet && root)
    print_hybrid_start(scene, model, totals, plate.mesh->n_active_cells(), bound);
  std::unique_ptr<ParticleSnapshotSeries> series =
      wire_hybrid_test(test, specimen, scene, out, quiet || !root, start);
  const TensionRun run =
      run_hybrid_test(*checkpoints, test, specimen, nullptr, series.get(), quiet, start);
  report_hybrid_plate(scene, setup, hs, plate, model, handshake, specimen, bound, run, *checkpoints,
                      checkpoints->wall(start), out);
  return exit_status(run);
}

} // namespace

int run_hybrid(const input::SceneParameters& scene,
               const fs::path& out,
               bool quiet,
               std::chrono::steady_clock::time_point start,
               bool resume) {
  // Trilinos needs MPI (one process): initialised here, finalised when the run returns.
  int argc = 1;
  char name[] = "fdem";
  char* argv_storage[] = {name, nullptr};
  char** argv = argv_storage;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (scene.scene.specimen == input::Specimen::wave) {
    if (resume)
      throw std::logic_error("run_hybrid: the wave test does not checkpoint");
    return run_wave(scene, out, quiet, start);
  }
  if (scene.scene.specimen == input::Specimen::lap_joint)
    return run_hybrid_lap_joint(scene, out, quiet, start, resume);
  return run_hybrid_plate(scene, out, quiet, start, resume);
}

} // namespace fdem::app
