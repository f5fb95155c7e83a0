// The hybrid lap joint's geometry: its balls are the pure particle joint's within the band, each
// overlap lies in one plate (so each constrained ball has its own plate's elements), the two
// far-field pieces cover exactly the lattice's cells outside the band, and a band that misses the
// lap, cuts a washer or reaches a grip is refused naming the entry. With a patch per bolt: the
// balls are the pure joint's round the axes, each plate's mesh is the plate less the discs, the
// plates share no node, each constrained ball lies in its own plate's elements, and a patch that
// misses its hole or washer or reaches a grip is refused.
#include "common/errors.h"
#include "coupling/hybrid_lap_joint.h"
#include "fem/plate_mesh.h"

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

using namespace fdem;
using namespace fdem::coupling;

namespace {

// The paper's 25 mm joint at 3 layers (R = 1.0667 mm), a band 27 mm either side of the bolt.
HybridLapJointSpec joint_e25() {
  HybridLapJointSpec s;
  s.geometry = dem::LapJointGeometry{};
  s.lattice = {dem::LatticeKind::paper, 3, 1.0, 5};
  s.density = 1800.0;
  s.domain.region = RegionKind::band;
  const double bolt_x = s.geometry.free_length + 0.5 * s.geometry.lap_length;
  s.domain.x0 = bolt_x - 0.027;
  s.domain.x1 = bolt_x + 0.027;
  const double h = s.geometry.thickness / 3.0;
  s.domain.overlap_width = 4 * h;
  s.element_size = 2 * h;
  s.far_element_size = 0.008;
  s.grip_length = 0.05;
  s.washer_diameter = 0.02;
  return s;
}

// Four bolts, 2 x 2 (pitch and gauge 40 mm, end and edge distances 25 and 20 mm) in plates 80 mm
// wide, a patch of 14 mm radius round each bolt.
HybridLapJointSpec joint_2x2() {
  HybridLapJointSpec s = joint_e25();
  s.geometry.width = 0.08;
  s.geometry.lap_length = 0.09;
  s.geometry.bolt_rows = 2;
  s.geometry.bolt_columns = 2;
  s.geometry.pitch = 0.04;
  s.geometry.gauge = 0.04;
  s.geometry.washer_diameter = 0.02;
  s.domain = {};
  s.domain.region = RegionKind::around_axis;
  s.domain.radius = 0.014;
  const double h = s.geometry.thickness / 3.0;
  s.domain.overlap_width = 4 * h;
  return s;
}

// Distance in plan from (x, y) to the nearest patch axis.
double d_nearest(const BridgingDomain& d, double x, double y) {
  return d.signed_distance(x, y) + d.spec().radius;
}

std::string refusal(const HybridLapJointSpec& s) {
  try {
    build_hybrid_lap_joint(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(HybridLapJoint, KeepsThePureJointsBallsInTheBandAndEachOverlapInOnePlate) {
  const HybridLapJointSpec s = joint_e25();
  const HybridLapJoint j = build_hybrid_lap_joint(s);
  const dem::LapJointLattice whole = dem::build_lap_joint_lattice(s.geometry, s.lattice, s.density);
  const BridgingDomain& d = j.domain;
  // Every ball of the whole joint that lies in the band (with its overlaps) is a ball of the
  // hybrid's, at the same place, of the same plate; there are no others.
  const auto key = [](double x, double y, double z) {
    return std::make_tuple(std::lround(x * 1e7), std::lround(y * 1e7), std::lround(z * 1e7));
  };
  std::map<std::tuple<long, long, long>, int> hybrid;
  const auto& p = j.lattice.particles;
  for (std::size_t q = 0; q < p.size(); ++q)
    hybrid[key(p.x0[3 * q], p.x0[3 * q + 1], p.x0[3 * q + 2])] = j.lattice.plate[q];
  std::size_t in_band = 0;
  const auto& w = whole.particles;
  for (std::size_t q = 0; q < w.size(); ++q) {
    if (!d.has_particles(w.x0[3 * q], w.x0[3 * q + 1]))
      continue;
    ++in_band;
    const auto it = hybrid.find(key(w.x0[3 * q], w.x0[3 * q + 1], w.x0[3 * q + 2]));
    ASSERT_NE(it, hybrid.end()) << "ball " << q;
    EXPECT_EQ(it->second, whole.plate[q]);
  }
  EXPECT_EQ(in_band, p.size());
  // The left overlap holds lower-plate balls only, the right one upper-plate balls only, and the
  // band every plate-on-plate pair of the lap.
  ASSERT_FALSE(j.constrained.empty());
  for (const auto q : j.constrained) {
    const bool left = p.x0[3 * q] < 0.5 * (d.spec().x0 + d.spec().x1);
    EXPECT_EQ(j.lattice.plate[q], left ? 0 : 1) << "ball " << q << " at x = " << p.x0[3 * q];
  }
  EXPECT_EQ(dem::interface_contact_pairs(j.lattice).size(),
            dem::interface_contact_pairs(whole).size());
  // Balls in the particle-only band keep their whole mass.
  for (std::size_t q = 0; q < p.size(); ++q)
    if (d.alpha(p.x0[3 * q], p.x0[3 * q + 1]) == 0.0) {
      EXPECT_DOUBLE_EQ(p.mass[q], w.mass[0]);
    }
}

TEST(HybridLapJoint, TheFarFieldCoversTheLatticesCellsOutsideTheBandInEachPlate) {
  const HybridLapJointSpec s = joint_e25();
  const HybridLapJoint j = build_hybrid_lap_joint(s);
  const auto& g = s.geometry;
  const double h = g.thickness / 3.0;
  const double lattice_width = std::lround(g.width / h) * h;
  const double x0 = j.domain.spec().x0, x1 = j.domain.spec().x1;
  EXPECT_NEAR(dealii::GridTools::volume(*j.mesh),
              lattice_width * g.thickness * (x0 + j.joint_length - x1),
              1e-9 * lattice_width * g.thickness * j.joint_length);
  // The lower plate's piece below z = T left of the band, the upper one's above it on the right.
  for (const auto& cell : j.mesh->active_cell_iterators()) {
    const auto c = cell->center();
    if (c[0] < x0)
      EXPECT_LT(c[2], g.thickness);
    else
      EXPECT_GT(c[2], g.thickness);
  }
  EXPECT_NEAR(j.joint_length, std::round(g.free_length / h) * h + g.free_length + g.lap_length,
              1e-12);
}

TEST(HybridLapJoint, RefusesABandThatMissesTheLapCutsAWasherOrReachesAGrip) {
  HybridLapJointSpec s = joint_e25();
  const double bolt_x = s.geometry.free_length + 0.5 * s.geometry.lap_length;
  s.domain.x0 = bolt_x - 0.02;
  s.domain.x1 = bolt_x + 0.02;
  EXPECT_NE(refusal(s).find("must hold the lap"), std::string::npos) << refusal(s);
  s = joint_e25();
  s.washer_diameter = 0.06;
  EXPECT_NE(refusal(s).find("cuts a washer"), std::string::npos) << refusal(s);
  s = joint_e25();
  s.grip_length = 0.083;
  EXPECT_NE(refusal(s).find("reaches a grip"), std::string::npos) << refusal(s);
}

TEST(HybridLapJoint, APatchPerBoltHoldsThePureJointsBallsRoundEachAxisInBothPlates) {
  const HybridLapJointSpec s = joint_2x2();
  const HybridLapJoint j = build_hybrid_lap_joint(s);
  const dem::LapJointLattice whole = dem::build_lap_joint_lattice(s.geometry, s.lattice, s.density);
  const BridgingDomain& d = j.domain;
  ASSERT_EQ(d.spec().more_axes.size(), 3u);
  const std::vector<dem::Vec3> axes = dem::bolt_axes(s.geometry);
  // The patches are centred on the bolts, whatever the spec's centre said.
  EXPECT_DOUBLE_EQ(d.spec().cx, axes[0].x);
  EXPECT_DOUBLE_EQ(d.spec().more_axes[2][1], axes[3].y);
  std::size_t in_patches = 0, lower = 0;
  const auto& w = whole.particles;
  for (std::size_t q = 0; q < w.size(); ++q)
    if (d.has_particles(w.x0[3 * q], w.x0[3 * q + 1])) {
      ++in_patches;
      lower += whole.plate[q] == 0;
    }
  EXPECT_EQ(in_patches, j.lattice.particles.size());
  EXPECT_EQ(lower, j.lattice.n_lower);
  // Every patch lies in the lap, so both plates have balls in each: plate-on-plate pairs as in
  // the whole joint within the patches, and some in each.
  EXPECT_GT(dem::interface_contact_pairs(j.lattice).size(), 0u);
  EXPECT_LT(dem::interface_contact_pairs(j.lattice).size(),
            dem::interface_contact_pairs(whole).size());
}

TEST(HybridLapJoint, EachPlatesMeshIsThePlateLessThePatchesAndTheTwoShareNoNode) {
  const HybridLapJointSpec s = joint_2x2();
  const HybridLapJoint j = build_hybrid_lap_joint(s);
  const auto& g = s.geometry;
  const double h = g.thickness / 3.0, r = s.domain.radius;
  // Each plate from its grip's end to its lattice's end in the lap (the lattice's cells centred
  // on the plate), across the lattice's cells.
  const dem::PlateLattice grid =
      dem::plate_lattice_grid({g.free_length + g.lap_length, g.width, g.thickness, 0.0}, s.lattice);
  const double plate_length = grid.origin[0] + (grid.cells[0] - 0.5) * h;
  const double lattice_width = grid.cells[1] * h;
  // The discs lie inside both plates: each plate less four discs. gmsh's holes are polygons of
  // chords about an element long, which miss (e / r)^2 / 6 of a disc (1.5 % here).
  const double holes = 2.0 * g.thickness * 4.0 * M_PI * r * r;
  const double volume = 2.0 * g.thickness * lattice_width * plate_length - holes;
  const double e = s.element_size;
  EXPECT_GT(dealii::GridTools::volume(*j.mesh), volume);
  EXPECT_LT(dealii::GridTools::volume(*j.mesh), volume + e * e / (6.0 * r * r) * holes);
  std::map<unsigned, int> plate_of_vertex;
  std::size_t cells[2] = {0, 0};
  for (const auto& cell : j.mesh->active_cell_iterators()) {
    const int plate = static_cast<int>(cell->material_id()) - 1;
    ASSERT_TRUE(plate == 0 || plate == 1) << cell->material_id();
    ++cells[plate];
    const auto c = cell->center();
    EXPECT_EQ(c[2] > g.thickness, plate == 1);
    for (const unsigned v : cell->vertex_indices()) {
      const auto [it, fresh] = plate_of_vertex.emplace(cell->vertex_index(v), plate);
      EXPECT_EQ(it->second, plate) << "vertex " << cell->vertex_index(v) << " in both plates";
    }
    for (const unsigned f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == fem::plate_interface) {
        const auto p = cell->face(f)->center();
        EXPECT_NEAR(d_nearest(j.domain, p[0], p[1]), r, 0.05 * r);
      }
  }
  EXPECT_GT(cells[0], 0u);
  EXPECT_GT(cells[1], 0u);
  // Each constrained ball lies in an element of its own plate.
  const auto& p = j.lattice.particles;
  const dealii::GridTools::Cache<3> cache(*j.mesh);
  for (const auto q : j.constrained) {
    const dealii::Point<3> x(p.x0[3 * q], p.x0[3 * q + 1], p.x0[3 * q + 2]);
    const auto found = dealii::GridTools::find_active_cell_around_point(cache, x).first;
    ASSERT_TRUE(found.state() == dealii::IteratorState::valid) << "ball " << q;
    EXPECT_EQ(static_cast<int>(found->material_id()) - 1, j.lattice.plate[q]) << "ball " << q;
  }
}

TEST(HybridLapJoint, RefusesAPatchThatCutsAWasherOrReachesAGrip) {
  HybridLapJointSpec s = joint_2x2();
  s.domain.radius = 0.006;
  EXPECT_NE(refusal(s).find("must hold its hole"), std::string::npos) << refusal(s);
  s.domain.radius = 0.011;
  EXPECT_NE(refusal(s).find("cuts a washer"), std::string::npos) << refusal(s);
  s = joint_2x2();
  s.domain.radius = 0.019; // 2 mm of elements between the patches
  EXPECT_NE(refusal(s).find("leave a ligament"), std::string::npos) << refusal(s);
  s.domain.radius = 0.0165; // 3.5 mm from the outer rows' plate edges
  EXPECT_NE(refusal(s).find("grazes a plate's edge"), std::string::npos) << refusal(s);
  s = joint_2x2();
  s.grip_length = 0.09; // the first patch's overlap reaches x = 88.5 mm
  EXPECT_NE(refusal(s).find("reach a grip"), std::string::npos) << refusal(s);
}

TEST(LapJointPlatesMesh, AllHexahedraWhereBlossomLeavesATriangle) {
  // Three holes 2 mm apart at a ligament (the three-bolt joint with 14 mm patches): gmsh's plain
  // Blossom recombination leaves triangles there, and the full-quad fallback takes over.
  fem::LapJointPlatesMeshSpec m;
  m.x_begin = {0.0, 0.086};
  m.x_end = {0.196, 0.282};
  m.z_begin = {0.0, 0.0064};
  m.z_end = {0.0064, 0.0128};
  m.y_begin = 0.0;
  m.y_end = 0.04;
  m.holes = {{0.111, 0.02}, {0.141, 0.02}, {0.171, 0.02}};
  m.hole_radius = 0.014;
  m.fine_size = 0.00427;
  m.fine_band = 0.0085;
  m.coarse_size = 0.008;
  dealii::Triangulation<3> tria;
  fem::make_lap_joint_plates_mesh(m, tria);
  EXPECT_TRUE(tria.all_reference_cells_are_hyper_cube());
  EXPECT_GT(tria.n_active_cells(), 0u);
  const auto ids = tria.get_boundary_ids();
  for (const auto id : {fem::plate_fixed_end, fem::plate_loaded_end, fem::plate_interface})
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << unsigned(id);
}

TEST(LapJointPlatesMesh, RefusesAnEmptyPlateNamingIt) {
  fem::LapJointPlatesMeshSpec m;
  m.x_begin = {0.0, 0.1};
  m.x_end = {0.0, 0.2};
  m.z_end = {0.0064, 0.0128};
  m.z_begin = {0.0, 0.0064};
  m.y_end = 0.04;
  m.fine_size = 0.002;
  dealii::Triangulation<3> tria;
  try {
    fem::make_lap_joint_plates_mesh(m, tria);
    FAIL() << "an empty plate was meshed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lap joint plate 0"), std::string::npos) << e.what();
  }
}
