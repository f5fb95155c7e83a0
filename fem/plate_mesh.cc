#include "fem/plate_mesh.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fdem::fem {

using namespace dealii;

namespace {

void require_positive(const char* entry, double value) {
  if (!(value > 0.0)) {
    std::ostringstream msg;
    msg << "plate mesh: " << entry << " must be positive, got " << value;
    throw std::invalid_argument(msg.str());
  }
}

// Boundary ids from where each boundary face lies: the ends by x, the hole's wall by its distance
// from the axis, everything else a free surface.
void set_plate_boundary_ids(Triangulation<3>& tria, const PlateMeshSpec& s) {
  const double tol = 1e-6 * std::max({s.length, s.width, s.thickness});
  const double R = 0.5 * s.hole_diameter;
  for (const auto& cell : tria.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary())
        continue;
      const Point<3> c = cell->face(f)->center();
      types::boundary_id id = plate_surface;
      if (std::abs(c[0]) < tol)
        id = plate_fixed_end;
      else if (std::abs(c[0] - s.length) < tol)
        id = plate_loaded_end;
      else if (R > 0.0 && std::hypot(c[0] - 0.5 * s.length, c[1] - 0.5 * s.width) < R + 0.05 * R)
        id = plate_hole;
      cell->face(f)->set_boundary_id(id);
    }
}

// The coarse O-grid has 8 cells round the hole, so a quarter arc has 2 cells, pi R / 4 each; it is
// refined globally until the arc cells are at most the element size.
double coarse_arc_cell(const PlateMeshSpec& s) {
  return M_PI * 0.5 * s.hole_diameter / 4.0;
}
unsigned global_refinements(const PlateMeshSpec& s) {
  return static_cast<unsigned>(
      std::max(0.0, std::ceil(std::log2(coarse_arc_cell(s) / s.element_size) - 1e-9)));
}

} // namespace

void make_plate_mesh(const PlateMeshSpec& s, Triangulation<3>& tria) {
  require_positive("length", s.length);
  require_positive("width", s.width);
  require_positive("thickness", s.thickness);
  require_positive("element size", s.element_size);
  if (s.hole_diameter < 0.0 || s.hole_diameter >= std::min(s.length, s.width)) {
    std::ostringstream msg;
    msg << "plate mesh: hole diameter " << s.hole_diameter
        << " m must be >= 0 and smaller than the width and length (" << s.width << ", " << s.length
        << " m)";
    throw std::invalid_argument(msg.str());
  }
  const auto cells = [&](double extent) {
    return std::max(1u, static_cast<unsigned>(std::ceil(extent / s.element_size - 1e-9)));
  };
  if (s.hole_refinements > 0 && s.hole_diameter == 0.0)
    throw std::invalid_argument("plate mesh: hole refinements = " +
                                std::to_string(s.hole_refinements) + " asks for a hole");
  if (s.hole_refinements > 0)
    require_positive("refinement radius", s.refinement_radius);
  if (s.hole_diameter == 0.0) {
    GridGenerator::subdivided_hyper_rectangle(
        tria, {cells(s.length), cells(s.width), cells(s.thickness)}, Point<3>(0, 0, 0),
        Point<3>(s.length, s.width, s.thickness));
    set_plate_boundary_ids(tria, s);
    return;
  }
  // The O-grid box round the hole: half side a, at most 2R, inside the plate.
  const double R = 0.5 * s.hole_diameter;
  const double a = std::min({2.0 * R, 0.5 * s.width, 0.5 * s.length});
  if (!(a > R * (1.0 + 1e-6)))
    throw std::invalid_argument("plate mesh: the hole leaves no room for the mesh round it");
  // The thickness gets as many slices as the arc cells' size.
  const unsigned refinements = global_refinements(s);
  const double h = coarse_arc_cell(s) / std::pow(2.0, refinements);
  const unsigned slices = std::max(
      2u, static_cast<unsigned>(std::ceil(s.thickness / h / std::pow(2.0, refinements) - 1e-9)));
  const double cx = 0.5 * s.length, cy = 0.5 * s.width;
  GridGenerator::plate_with_a_hole(tria, R, a, cy - a, cy - a, cx - a, cx - a,
                                   Point<3>(cx, cy, 0.5 * s.thickness), 0, 1, s.thickness, slices,
                                   false);
  tria.refine_global(refinements);
  set_plate_boundary_ids(tria, s); // the local refinement's children inherit them
  if (s.hole_refinements > 0) {
    // A hanging node sits where its coarse neighbour's shape functions put it only if the refined
    // cell places its new vertices as that neighbour's mapping does: flat inside the plate (the
    // O-grid's transfinite manifold would bend them), the cylinder only on the hole's wall, whose
    // cells are all refined at every level (so no hanging node lies on it).
    tria.set_all_manifold_ids(numbers::flat_manifold_id);
    for (const auto& cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == plate_hole)
          cell->face(f)->set_all_manifold_ids(0); // the face and its lines: plate_with_a_hole's
                                                  // polar manifold
  }
  for (unsigned level = 0; level < s.hole_refinements; ++level) {
    const double reach = R + s.refinement_radius / std::pow(2.0, level);
    for (const auto& cell : tria.active_cell_iterators())
      for (const unsigned v : cell->vertex_indices())
        if (std::hypot(cell->vertex(v)[0] - cx, cell->vertex(v)[1] - cy) <= reach * (1.0 + 1e-9)) {
          cell->set_refine_flag();
          break;
        }
    tria.execute_coarsening_and_refinement(); // keeps one hanging node per face at most
  }
  const BoundingBox<3> box = GridTools::compute_bounding_box(tria);
  const auto [lo, hi] = box.get_boundary_points();
  if (std::abs(lo[0]) > 1e-9 || std::abs(lo[1]) > 1e-9 || std::abs(lo[2]) > 1e-9 ||
      std::abs(hi[0] - s.length) > 1e-9 || std::abs(hi[1] - s.width) > 1e-9 ||
      std::abs(hi[2] - s.thickness) > 1e-9) {
    std::ostringstream msg;
    msg << "plate mesh: the generated plate spans (" << lo << ") to (" << hi
        << "), not the requested box";
    throw std::logic_error(msg.str());
  }
}

double hole_wall_cell_size(const PlateMeshSpec& s) {
  if (!(s.hole_diameter > 0.0) || !(s.element_size > 0.0))
    return 0.0;
  return coarse_arc_cell(s) / std::pow(2.0, global_refinements(s) + s.hole_refinements);
}

namespace {
// Cell lengths along one piece, from its fine end outward: fine over fine_length, then growing by
// `growth` per cell to the coarse size, the growing and coarse cells scaled to fill the length.
std::vector<double> graded_steps(const GradedPieceSpec& s) {
  const double L = s.x_end - s.x_begin;
  const double coarse = s.coarse_size > 0.0 ? std::max(s.coarse_size, s.fine_size) : s.fine_size;
  const auto n_fine =
      static_cast<unsigned>(std::max(1.0, std::round(std::min(s.fine_length, L) / s.fine_size)));
  std::vector<double> fine(n_fine, std::min(s.fine_length, L) / n_fine), rest;
  double left = L - std::min(s.fine_length, L);
  double h = s.fine_size;
  while (left > 1e-12 * L) {
    h = std::min(h * s.growth, coarse);
    const double take = std::min(h, left);
    rest.push_back(take);
    left -= take;
  }
  // A short last cell is merged into the one before, then the rest is scaled to fill exactly.
  if (rest.size() > 1 && rest.back() < 0.5 * rest[rest.size() - 2]) {
    rest[rest.size() - 2] += rest.back();
    rest.pop_back();
  }
  std::vector<double> steps(fine);
  steps.insert(steps.end(), rest.begin(), rest.end());
  return steps;
}
} // namespace

void make_graded_plate_pieces(const std::vector<GradedPieceSpec>& pieces, Triangulation<3>& tria) {
  if (pieces.empty())
    throw std::invalid_argument("plate mesh: no far-field piece to mesh");
  std::vector<Triangulation<3>> built(pieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const GradedPieceSpec& s = pieces[k];
    if (!(s.x_end > s.x_begin)) {
      std::ostringstream msg;
      msg << "plate mesh: a far-field piece from x = " << s.x_begin << " to " << s.x_end
          << " m is empty";
      throw std::invalid_argument(msg.str());
    }
    require_positive("width", s.y_end - s.y_begin);
    require_positive("thickness", s.z_end - s.z_begin);
    require_positive("element size", s.fine_size);
    if (!(s.growth >= 1.0))
      throw std::invalid_argument("plate mesh: the growth of the cell lengths must be >= 1");
    std::vector<double> x = graded_steps(s);
    if (s.fine_at_end)
      std::reverse(x.begin(), x.end());
    // Whole cells of fine_size from the start, the last one what is left (merged into the one
    // before when under a fifth of a cell).
    const auto across = [&](double extent) {
      std::vector<double> steps;
      double left = extent;
      while (left > 1e-9 * extent) {
        steps.push_back(std::min(s.fine_size, left));
        left -= steps.back();
      }
      if (steps.size() > 1 && steps.back() < 0.2 * s.fine_size) {
        steps[steps.size() - 2] += steps.back();
        steps.pop_back();
      }
      return steps;
    };
    GridGenerator::subdivided_hyper_rectangle(
        built[k], {x, across(s.y_end - s.y_begin), across(s.z_end - s.z_begin)},
        Point<3>(s.x_begin, s.y_begin, s.z_begin), Point<3>(s.x_end, s.y_end, s.z_end));
  }
  if (built.size() == 1)
    tria.copy_triangulation(built[0]);
  else {
    std::vector<const Triangulation<3>*> all;
    for (const auto& t : built)
      all.push_back(&t);
    GridGenerator::merge_triangulations(all, tria, 1e-12, false);
  }
  const double L = pieces.front().plate_length;
  const double tol = 1e-9 * std::max(L, pieces.front().y_end - pieces.front().y_begin);
  for (const auto& cell : tria.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary())
        continue;
      const Point<3> c = cell->face(f)->center();
      types::boundary_id id = plate_surface;
      for (const auto& s : pieces)
        if (std::abs(c[0] - s.x_begin) < tol || std::abs(c[0] - s.x_end) < tol)
          id = plate_interface;
      if (std::abs(c[0]) < tol)
        id = plate_fixed_end;
      else if (std::abs(c[0] - L) < tol)
        id = plate_loaded_end;
      cell->face(f)->set_boundary_id(id);
    }
}

Point<3> nearest_vertex(const Triangulation<3>& tria, const Point<3>& p) {
  Point<3> best = tria.get_vertices().front();
  for (const auto& v : tria.get_vertices())
    if (v.distance_square(p) < best.distance_square(p))
      best = v;
  return best;
}

std::vector<BoundaryCondition>
axial_plate_supports(const Triangulation<3>& tria,
                     double width,
                     double thickness,
                     const std::function<Tensor<1, 3>(const Point<3>&)>& pulled) {
  const Point<3> a = nearest_vertex(tria, Point<3>(0.0, 0.5 * width, 0.0));
  const Point<3> b = nearest_vertex(tria, Point<3>(0.0, 0.5 * width, thickness));
  const double tol = 1e-9 * std::max(width, thickness);
  const auto at = [tol](const Point<3>& q) {
    return [q, tol](const Point<3>& p) { return p.distance(q) < tol; };
  };
  return {{plate_fixed_end, {{true, false, false}}, {}, {}},
          {plate_loaded_end, {{true, false, false}}, pulled, {}},
          {plate_fixed_end, {{false, true, true}}, {}, at(a)},
          {plate_fixed_end, {{false, true, false}}, {}, at(b)}};
}

double hole_edge_stress_xx(const ElasticitySolver& solver, const PlateMeshSpec& s) {
  const double gp[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double edge = 0.0;
  for (const double side : {-1.0, 1.0})
    for (int k = 0; k < 3; ++k) {
      // just outside the wall, inside the solid
      const Point<3> p(0.5 * s.length, 0.5 * s.width + side * 0.5 * s.hole_diameter * (1.0 + 1e-6),
                       0.5 * s.thickness * (1.0 + gp[k]));
      edge += 0.25 * gw[k] * solver.stress_at(p)[0][0];
    }
  return edge;
}

void read_gmsh_mesh(const std::string& path,
                    Triangulation<3>& tria,
                    const std::vector<types::boundary_id>& required) {
  std::ifstream in(path);
  if (!in)
    throw std::invalid_argument("mesh file '" + path + "' cannot be opened");
  GridIn<3> grid_in;
  grid_in.attach_triangulation(tria);
  try {
    grid_in.read_msh(in);
  } catch (const std::exception& e) {
    std::string what = e.what();
    // deal.II's messages carry a stack trace: keep the line that says what is wrong.
    const auto pos = what.find("Additional information:");
    if (pos != std::string::npos)
      what = what.substr(pos + 23);
    while (!what.empty() && (what.front() == '\n' || what.front() == ' '))
      what.erase(what.begin());
    what = what.substr(0, what.find("\n\nStacktrace"));
    throw std::invalid_argument("mesh file '" + path +
                                "' is not a gmsh mesh deal.II can read: " + what);
  }
  if (tria.n_active_cells() == 0)
    throw std::invalid_argument("mesh file '" + path + "' has no cells");
  if (!tria.all_reference_cells_are_hyper_cube())
    throw std::invalid_argument("mesh file '" + path +
                                "' is not all hexahedra (the continuum model needs hexahedral "
                                "cells: recombine the mesh in gmsh)");
  const std::vector<types::boundary_id> ids = tria.get_boundary_ids();
  std::ostringstream missing;
  for (const auto id : required)
    if (std::find(ids.begin(), ids.end(), id) == ids.end())
      missing << (missing.str().empty() ? "" : ", ") << static_cast<unsigned>(id);
  if (!missing.str().empty())
    throw std::invalid_argument("mesh file '" + path + "' has no boundary with id " +
                                missing.str() + " (a physical surface with that tag)");
}

} // namespace fdem::fem

namespace fdem::fem {

std::string lap_joint_plates_geometry_file() {
  const std::string name = "lap_joint_plates.geo";
  const char* dir = std::getenv("FDEM_MESHES_DIR");
  if (dir != nullptr && *dir != '\0')
    return std::string(dir) + "/" + name;
  // The source tree it was built from, else an installed copy: <prefix>/share/fdem/meshes beside
  // the <prefix>/lib or <prefix>/bin this code was loaded from.
  const std::filesystem::path source = std::filesystem::path(FDEM_MESHES_DIR) / name;
  if (std::filesystem::exists(source))
    return source.string();
  static const char anchor = 0; // an address inside the loaded library or executable
  Dl_info info;
  if (dladdr(&anchor, &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    const auto loaded = std::filesystem::canonical(info.dli_fname, ec);
    const auto installed = loaded.parent_path().parent_path() / "share/fdem/meshes" / name;
    if (!ec && std::filesystem::exists(installed))
      return installed.string();
  }
  return source.string();
}

void make_lap_joint_plates_mesh(const LapJointPlatesMeshSpec& s, Triangulation<3>& tria) {
  for (int p = 0; p < 2; ++p)
    if (!(s.x_end[p] > s.x_begin[p]) || !(s.z_end[p] > s.z_begin[p]) || !(s.y_end > s.y_begin)) {
      std::ostringstream msg;
      msg << "lap joint plate " << p << ": the box [" << s.x_begin[p] << ", " << s.x_end[p]
          << "] x [" << s.y_begin << ", " << s.y_end << "] x [" << s.z_begin[p] << ", "
          << s.z_end[p] << "] m is empty";
      throw std::invalid_argument(msg.str());
    }
  if (!s.holes.empty() && !(s.hole_radius > 0.0))
    throw std::invalid_argument("lap joint plates: hole radius = " + std::to_string(s.hole_radius) +
                                " m must be positive");
  if (!(s.fine_size > 0.0) || s.coarse_size < 0.0 || !(s.growth > 1.0))
    throw std::invalid_argument("lap joint plates: fine size = " + std::to_string(s.fine_size) +
                                " m, coarse size = " + std::to_string(s.coarse_size) +
                                " m, growth = " + std::to_string(s.growth) +
                                ": need fine > 0, coarse >= 0, growth > 1");
  const std::string geo = lap_joint_plates_geometry_file();
  if (!std::filesystem::exists(geo))
    throw std::runtime_error("the lap joint plates' geometry '" + geo +
                             "' is missing (set FDEM_MESHES_DIR to the project's meshes/)");
  // A scratch directory of its own, removed whatever happens.
  std::string pattern = (std::filesystem::temp_directory_path() / "fdem-gmsh-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("cannot make a scratch directory for gmsh in " +
                             std::filesystem::temp_directory_path().string());
  const std::filesystem::path dir = pattern;
  struct Remove {
    std::filesystem::path d;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  } remove{dir};

  const double coarse = s.coarse_size > s.fine_size ? s.coarse_size : s.fine_size;
  const auto layers = static_cast<unsigned>(
      std::max(1.0, std::ceil((s.z_end[0] - s.z_begin[0]) / s.fine_size - 1e-9)));
  std::vector<types::boundary_id> required = {plate_fixed_end, plate_loaded_end};
  if (!s.holes.empty())
    required.push_back(plate_interface);
  // The geometry's parameters, the same for both tries.
  std::ostringstream params;
  params << std::setprecision(17);
  const auto set = [&](const std::string& name, double v) {
    params << " -setnumber " << name << ' ' << v;
  };
  for (int p = 0; p < 2; ++p) {
    const std::string i = std::to_string(p + 1);
    set("x0_" + i, s.x_begin[p]);
    set("x1_" + i, s.x_end[p]);
    set("z0_" + i, s.z_begin[p]);
    set("z1_" + i, s.z_end[p]);
  }
  set("y0", s.y_begin);
  set("y1", s.y_end);
  set("nz", layers);
  set("n_holes", static_cast<double>(s.holes.size()));
  for (std::size_t k = 0; k < s.holes.size(); ++k) {
    set("hx_" + std::to_string(k + 1), s.holes[k][0]);
    set("hy_" + std::to_string(k + 1), s.holes[k][1]);
  }
  set("r", s.holes.empty() ? 0.0 : s.hole_radius);
  set("h", s.fine_size);
  set("H", coarse);
  set("band", s.fine_band);
  set("grow", std::max((coarse - s.fine_size) / (s.growth - 1.0), s.fine_size));
  const std::filesystem::path msh = dir / "plates.msh", log = dir / "gmsh.log";
  for (const int full_quad : {0, 1}) {
    std::filesystem::remove(msh);
    const std::string cmd = "gmsh -3 -nt 1 -format msh2" + params.str() + " -setnumber full_quad " +
                            std::to_string(full_quad) + " '" + geo + "' -o '" + msh.string() +
                            "' > '" + log.string() + "' 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0 || !std::filesystem::exists(msh)) {
      std::ifstream in(log);
      std::string line, last;
      while (std::getline(in, line))
        if (line.find("Error") != std::string::npos || last.empty())
          last = line;
      throw std::runtime_error("gmsh failed on '" + geo + "' (exit status " + std::to_string(rc) +
                               (rc == 127 * 256 ? ": no gmsh on PATH, Debian package gmsh" : "") +
                               ")" + (last.empty() ? "" : ": " + last));
    }
    // Blossom's plain recombination may leave a triangle (a prism once extruded): then once more
    // with its full-quad variant.
    try {
      tria.clear();
      read_gmsh_mesh(msh.string(), tria, required);
      return;
    } catch (const std::invalid_argument&) {
      if (full_quad == 1)
        throw;
    }
  }
}

} // namespace fdem::fem
