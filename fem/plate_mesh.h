#pragma once

// Hexahedral meshes of the plates: built with deal.II's GridGenerator, or read from a gmsh file
// (meshes/*.geo turned into .msh by gmsh).

#include "fem/elasticity_solver.h"

#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <string>
#include <vector>

namespace fdem::fem {

/// Boundary ids of a plate mesh (the same for generated and gmsh meshes: the .geo files name
/// their physical surfaces with these numbers).
enum PlateBoundary : dealii::types::boundary_id {
  plate_surface = 0,    ///< the free faces: sides, top, bottom
  plate_fixed_end = 1,  ///< x = 0
  plate_loaded_end = 2, ///< x = length
  plate_hole = 3,       ///< the hole's wall
  plate_interface = 4,  ///< an end of a far-field piece inside the plate (the particles go on)
};

/// A plate of length (x) x width (y) x thickness (z) with its corner at the origin, and an
/// optional central through hole.
struct PlateMeshSpec {
  double length = 0.0;
  double width = 0.0;
  double thickness = 0.0;
  double hole_diameter = 0.0; ///< 0: no hole
  double element_size = 0.0;  ///< target edge length (m); at the hole, the arc is resolved finer
  /// Local refinement round the hole (hanging nodes): level k = 1..n halves every cell with a
  /// vertex within refinement_radius / 2^(k-1) of the hole's wall, so each level halves the cells
  /// at the wall and the refined ring narrows with them. 0: none.
  unsigned hole_refinements = 0;
  double refinement_radius = 0.0; ///< m, from the hole's wall (> 0 when hole_refinements > 0)
};

/// Edge length of the cells along the hole's wall (a quarter arc's length over its cells) of the
/// mesh make_plate_mesh builds for `spec`; 0 without a hole.
double hole_wall_cell_size(const PlateMeshSpec& spec);

/// Builds the mesh: a box subdivided to the element size, or, with a hole, deal.II's
/// plate_with_a_hole (a transfinite O-grid round the hole, a cylindrical manifold on its wall)
/// refined globally until the hole's quarter arc has at least element-size resolution, then
/// locally round the hole (`hole_refinements`). Throws std::invalid_argument naming the entry for
/// an impossible geometry or refinement.
void make_plate_mesh(const PlateMeshSpec& spec, dealii::Triangulation<3>& tria);

/// One piece of a plate's far field: the box [x_begin, x_end] x [y_begin, y_end] x [z_begin,
/// z_end] in hexahedra graded along x. Within `fine_length` of the `fine_end` (the end where the
/// particles take over) the cells are `fine_size` long; beyond, each cell is at most `growth` times
/// the one before, up to `coarse_size`, the lengths scaled to fill the box exactly. Across (y, z)
/// the cells are `fine_size` from y_begin and z_begin on, the last ones shorter (so that a
/// lattice whose cells start there has its cells inside the elements). Boundary ids: an end at
/// x = 0 plate_fixed_end, at x = plate_length plate_loaded_end, any other end plate_interface, the
/// rest plate_surface.
struct GradedPieceSpec {
  double x_begin = 0.0, x_end = 0.0;
  double y_begin = 0.0, y_end = 0.0;
  double z_begin = 0.0, z_end = 0.0;
  double plate_length = 0.0;
  bool fine_at_end = true; ///< the fine end: x_end (true) or x_begin
  double fine_length = 0.0;
  double fine_size = 0.0;
  double coarse_size = 0.0; ///< 0: fine_size everywhere
  double growth = 1.3;
};

/// Builds the pieces of `pieces` into one triangulation (pieces that do not touch stay apart).
/// Throws std::invalid_argument naming the value for an empty or impossible piece.
void make_graded_plate_pieces(const std::vector<GradedPieceSpec>& pieces,
                              dealii::Triangulation<3>& tria);

/// The two plates of a lap joint with holes where the particle patches are (one disc per bolt,
/// the patch's particle-only region), meshed by gmsh from meshes/lap_joint_plates.geo: a
/// quadrilateral plan extruded through the thickness, cells `fine_size` within `fine_band` of a
/// hole's wall, growing towards `coarse_size` beyond. The plates touch where they lap but share no
/// node. Boundary ids: the lower plate's end at x_begin[0] plate_fixed_end, the upper one's at
/// x_end[1] plate_loaded_end, the holes' walls plate_interface, the rest plate_surface; material
/// ids 1 (lower) and 2 (upper).
struct LapJointPlatesMeshSpec {
  std::array<double, 2> x_begin{}, x_end{}; ///< each plate's extent along x, m
  std::array<double, 2> z_begin{}, z_end{}; ///< and through the thickness
  double y_begin = 0.0, y_end = 0.0;        ///< across, both plates
  std::vector<std::array<double, 2>> holes; ///< the holes' centres (x, y), m
  double hole_radius = 0.0;
  double fine_size = 0.0;   ///< m, of the cells within fine_band of a hole's wall
  double fine_band = 0.0;   ///< m
  double coarse_size = 0.0; ///< m, of the far cells (0: fine_size everywhere)
  double growth = 1.3;      ///< of the cells' size from the band outward
};

/// The .geo file make_lap_joint_plates_mesh runs (the project's meshes/).
std::string lap_joint_plates_geometry_file();

/// Runs gmsh (the `gmsh` on PATH) on lap_joint_plates_geometry_file() in a scratch directory it
/// removes again, and reads the mesh. Throws std::invalid_argument naming the value for an empty
/// plate or a hole of no size, std::runtime_error with gmsh's last message when gmsh is missing
/// or fails.
void make_lap_joint_plates_mesh(const LapJointPlatesMeshSpec& spec, dealii::Triangulation<3>& tria);

/// The mesh vertex nearest to p (for point supports).
dealii::Point<3> nearest_vertex(const dealii::Triangulation<3>& tria, const dealii::Point<3>& p);

/// Axial loading of a plate along x: x = 0 held along x; two vertices of that end nearest to
/// (0, W/2, 0) and (0, W/2, T) held across (y), the first also through the thickness (z): the rigid
/// motions and nothing more, so the plate contracts freely. The x = length end gets `pulled`
/// along x (a displacement for a static solve, a velocity for an explicit one).
std::vector<BoundaryCondition>
axial_plate_supports(const dealii::Triangulation<3>& tria,
                     double width,
                     double thickness,
                     const std::function<dealii::Tensor<1, 3>(const dealii::Point<3>&)>& pulled);

/// sigma_xx at the edge of a plate's central hole across the load, averaged over the thickness
/// (3-point Gauss) and over both sides (y = W/2 -+ D/2): the plane-stress value that Lekhnitskii's
/// stress concentration refers to, once divided by the remote stress.
double hole_edge_stress_xx(const ElasticitySolver& solver, const PlateMeshSpec& plate);

/// Reads a gmsh .msh file (format 2.2 or 4.1) into `tria`. Throws std::invalid_argument naming the
/// file if it cannot be read, is not a hexahedral 3D mesh, or lacks any of the boundary ids in
/// `required` (PlateBoundary values), naming those.
void read_gmsh_mesh(const std::string& path,
                    dealii::Triangulation<3>& tria,
                    const std::vector<dealii::types::boundary_id>& required = {});

} // namespace fdem::fem
