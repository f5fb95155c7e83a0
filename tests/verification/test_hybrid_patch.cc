// Patch tests of the hybrid model: a bar whose middle is particles, its whole outer boundary (the
// continuum's faces and the outer balls) moved into an affine displacement field and held, then
// settled (local damping): no ghost forces means the field stays affine through the overlaps.
//  - normal strains with in-plane shear (xx, yy, zz, xy): the lattice delivers the input's c11,
//    c12, c22, c66 (its virtual test), so both constant sets pass;
//  - shear in the xz plane: the lattice's G13 is 35 % below the input's, so with the input
//    constants the two models disagree on the shear stress across the overlap and the field
//    bends there; with the lattice's own constants it stays affine. Tied rotations hold the
//    overlap balls at the continuum's rotation (zero in pure shear) while the lattice's balls
//    rotate under it (the relaxation that lowers its G13): they bend the field too.
// (With free sides the bar's lattice is softer than its bulk constants: the edge balls of a
// section of n balls lack their outer xy diagonals, 1/n of the diagonals' share of c11. That is
// the lattice's size effect, not the handshake's: the outer boundary is held here.)
#include "tests/coupling/hybrid_bar.h"

#include <deal.II/dofs/dof_tools.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <vector>

namespace {

using namespace fdem;
using namespace fdem::test_hybrid;
using coupling::OverlapRotations;

enum class Patch { normal, shear };

struct PatchResult {
  double particles = 0.0; ///< max |u - u_affine| over the balls, over the largest affine value
  double continuum = 0.0; ///< the same over the nodes
  double overlap = 0.0;   ///< over the constrained balls only
};

PatchResult patch_test(Patch kind, bool lattice_constants, OverlapRotations rotations) {
  constexpr double strain = 1e-4;
  BarSpec s;
  s.length = 30e-3;
  s.band = 8e-3;
  s.overlap = 4 * spacing;
  s.element = 2 * spacing;
  s.width = 8 * spacing;
  s.layers = 4;
  s.lattice_constants = lattice_constants;
  s.rotations = rotations;
  s.local_damping = 0.7;
  s.track_energy = false;
  s.surface_layer = false; // the outer boundary is held: no free surface
  const double T = s.layers * spacing, W = s.width, L = s.length;
  // The affine displacement per unit strain.
  const auto affine = [&](const dealii::Point<3>& p, const OrthotropicElasticConstants&) {
    const double x = p[0] - 0.5 * L, y = p[1] - 0.5 * W, z = p[2] - 0.5 * T;
    dealii::Tensor<1, 3> u;
    if (kind == Patch::normal) {
      u[0] = x + 0.2 * y;
      u[1] = -0.3 * y + 0.2 * x;
      u[2] = -0.1 * z;
    } else {
      u[0] = 0.5 * z;
      u[2] = 0.5 * x;
    }
    return u;
  };
  const OrthotropicElasticConstants expected = s.material;
  for (const auto id : {fem::plate_surface, fem::plate_fixed_end, fem::plate_loaded_end})
    s.continuum_conditions.push_back(
        {id,
         {{true, true, true}},
         [&](const dealii::Point<3>& p) { return affine(p, expected); },
         {}});
  Bar bar(s);
  std::vector<dem::BoundaryGroup> groups;
  const auto& p0 = bar.plate.lattice.particles;
  // The balls of the outer faces follow the affine field too, outside the overlap (there they
  // follow the continuum, whose outer faces do).
  for (std::size_t q = 0; q < p0.size(); ++q) {
    const auto& g = bar.plate.lattice.grid_index[q];
    const auto& cells = bar.plate.lattice.cells;
    if ((g[1] == 0 || g[1] == cells[1] - 1 || g[2] == 0 || g[2] == cells[2] - 1) &&
        !bar.plate.domain.in_overlap(p0.x0[3 * q], p0.x0[3 * q + 1]))
      groups.push_back({{static_cast<std::uint32_t>(q)}, dem::prescribe_translation, {}, {}});
  }
  bar.couple(groups);
  const double dt = 0.8 * bar.stable_step().damped;
  bar.assemble(dt);
  // Ramp the strain smoothly over 10 wave transits, then hold for 40.
  const double c = std::sqrt(s.material.E1 / density);
  const double transit = L / c, ramp = 10.0 * transit;
  const auto ramp_steps = static_cast<unsigned>(std::ceil(ramp / dt));
  double applied = 0.0;
  for (unsigned n = 0; n < ramp_steps + static_cast<unsigned>(40.0 * transit / dt); ++n) {
    const double t = (n + 0.5) * dt;
    const double rate = t < ramp ? strain * M_PI / (2.0 * ramp) * std::sin(M_PI * t / ramp) : 0.0;
    applied += rate * dt;
    for (std::size_t k = 0; k < groups.size(); ++k) {
      const std::uint32_t q = groups[k].particles[0];
      const auto v =
          affine(dealii::Point<3>(p0.x0[3 * q], p0.x0[3 * q + 1], p0.x0[3 * q + 2]), expected);
      bar.particles->boundary_group(k).velocity = {rate * v[0], rate * v[1], rate * v[2]};
    }
    bar.model->step(rate);
  }
  // Deviation from the affine field.
  const auto& p = bar.particles->particles();
  const auto& u = bar.continuum->displacement();
  std::map<dealii::types::global_dof_index, dealii::Point<3>> support;
  dealii::DoFTools::map_dofs_to_support_points(bar.continuum->mapping(),
                                               bar.continuum->dof_handler(), support);
  const auto& fe = bar.continuum->dof_handler().get_fe();
  std::vector<unsigned> component(u.size());
  {
    std::vector<dealii::types::global_dof_index> idx(fe.n_dofs_per_cell());
    for (const auto& cell : bar.continuum->dof_handler().active_cell_iterators()) {
      cell->get_dof_indices(idx);
      for (unsigned i = 0; i < idx.size(); ++i)
        component[idx[i]] = fe.system_to_component_index(i).first;
    }
  }
  double scale = 0.0;
  PatchResult r;
  std::vector<bool> constrained(p.size(), false);
  for (auto q : bar.plate.constrained)
    constrained[q] = true;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const auto a =
        affine(dealii::Point<3>(p.x0[3 * q], p.x0[3 * q + 1], p.x0[3 * q + 2]), expected);
    for (int d = 0; d < 3; ++d) {
      const double dev = std::abs(p.x[3 * q + d] - p.x0[3 * q + d] - applied * a[d]);
      r.particles = std::max(r.particles, dev);
      if (constrained[q])
        r.overlap = std::max(r.overlap, dev);
      scale = std::max(scale, std::abs(applied * a[d]));
    }
  }
  for (const auto& [i, x] : support) {
    const auto a = affine(x, expected);
    const unsigned d = component[i];
    const double dev = std::abs(u[i] - applied * a[d]);
    r.continuum = std::max(r.continuum, dev);
    scale = std::max(scale, std::abs(applied * a[d]));
  }
  r.particles /= scale;
  r.continuum /= scale;
  r.overlap /= scale;
  return r;
}

// The settled patch tests: overlap 4 ball spacings, elements of 2, a bar 8 balls wide and 4 thick.
// What is left of the affine field in the normal case (a few 1e-3 of the largest displacement)
// comes from the overlap's surface balls, which lack their outer xy diagonals (the lattice's edge
// softening) while the continuum beside them does not; the exact balance of the interior is
// GhostForces.VanishInTheOverlapsInteriorUnderAUniformStrain.
TEST(HybridPatch, NormalStrainsStayAffineWithEitherConstants) {
  for (bool lattice : {true, false}) {
    const PatchResult r = patch_test(Patch::normal, lattice, OverlapRotations::free);
    std::printf("[ measured ] xx, yy, zz, xy strains, %s constants: max deviation from affine "
                "%.2e (balls), %.2e (overlap balls), %.2e (nodes)\n",
                lattice ? "lattice" : "input", r.particles, r.overlap, r.continuum);
    EXPECT_LT(r.particles, 5e-3);
    EXPECT_LT(r.continuum, 5e-3);
  }
}

TEST(HybridPatch, XzShearStaysAffineOnlyWithTheLatticesConstantsAndFreeRotations) {
  PatchResult r[2][2]; // [tied][lattice constants]
  for (auto rot : {OverlapRotations::free, OverlapRotations::tied})
    for (bool lattice : {true, false}) {
      PatchResult& x = r[rot == OverlapRotations::tied][lattice];
      x = patch_test(Patch::shear, lattice, rot);
      std::printf("[ measured ] xz shear, %s constants, %s rotations: max deviation from affine "
                  "%.2e (balls), %.2e (overlap balls), %.2e (nodes)\n",
                  lattice ? "lattice" : "input", coupling::name(rot), x.particles, x.overlap,
                  x.continuum);
    }
  // The lattice's own constants, free rotations: the continuum and the overlap stay affine (the
  // balls inside the particle region bend by about 1 % next to the held boundary whatever the
  // coupling: the lattice's rotations relax there).
  EXPECT_LT(r[0][1].continuum, 5e-3);
  EXPECT_LT(r[0][1].overlap, 5e-3);
  EXPECT_LT(r[0][1].particles, 1.5e-2);
  // The input's G13, or tied rotations: the field bends through the overlap.
  EXPECT_GT(r[0][0].continuum, 4.0 * r[0][1].continuum);
  EXPECT_GT(r[1][1].continuum, 4.0 * r[0][1].continuum);
  EXPECT_GT(r[1][1].overlap, 4.0 * r[0][1].overlap);
}

// The balance itself, without dynamics: the bar in an affine state and the linearised forces of
// both models gathered on the reduced system (free particles; continuum nodes with the constrained
// particles' forces through N^T), against the largest nodal force. The continuum's constants are
// the lattice's rotation-free affine stiffness (the input's: Eq. 6 is that energy match, exact for
// the paper lattice and EXTREN 500).
struct GhostResidual {
  double nodes = 0.0, balls = 0.0;
  std::size_t overlap_dofs = 0;
};

GhostResidual ghost_residual(const BarSpec& s,
                             const std::function<double(double, double, double, unsigned)>& affine,
                             const std::function<bool(double, double)>& checked) {
  Bar bar(s);
  bar.couple();
  const double L = s.length;
  // K_D d of the particles (unit masses: MassScaledStiffness is then the stiffness itself).
  dem::Particles unit = bar.plate.lattice.particles;
  std::fill(unit.mass.begin(), unit.mass.end(), 1.0);
  std::fill(unit.inertia.begin(), unit.inertia.end(), 1.0);
  dem::MassScaledStiffness K(unit);
  K.add_bonds(unit, bar.plate.lattice.bonds, bar.types, 0.0, 0.0);
  std::vector<double> d(K.size(), 0.0), fD;
  for (std::size_t q = 0; q < unit.size(); ++q)
    for (unsigned c = 0; c < 3; ++c)
      d[6 * q + c] = affine(unit.x0[3 * q], unit.x0[3 * q + 1], unit.x0[3 * q + 2], c);
  K.apply(d, fD);
  // K_C u of the continuum.
  std::map<dealii::types::global_dof_index, dealii::Point<3>> support;
  dealii::DoFTools::map_dofs_to_support_points(bar.continuum->mapping(),
                                               bar.continuum->dof_handler(), support);
  const auto& fe = bar.continuum->dof_handler().get_fe();
  std::vector<unsigned> component(bar.continuum->n_dofs());
  std::vector<dealii::types::global_dof_index> idx(fe.n_dofs_per_cell());
  for (const auto& cell : bar.continuum->dof_handler().active_cell_iterators()) {
    cell->get_dof_indices(idx);
    for (unsigned i = 0; i < idx.size(); ++i)
      component[idx[i]] = fe.system_to_component_index(i).first;
  }
  fem::DofVector u(bar.continuum->n_dofs()), fC;
  for (const auto& [i, x] : support)
    u[i] = affine(x[0], x[1], x[2], component[i]);
  bar.continuum->apply_stiffness(u, fC);
  // The reduced residual.
  std::vector<dealii::Point<3>> points;
  std::vector<bool> constrained(unit.size(), false);
  for (auto q : bar.plate.constrained) {
    points.emplace_back(unit.x0[3 * q], unit.x0[3 * q + 1], unit.x0[3 * q + 2]);
    constrained[q] = true;
  }
  const auto N = coupling::interpolation_rows(*bar.continuum, points);
  std::vector<double> R(fC.begin(), fC.end());
  for (std::size_t c = 0; c < points.size(); ++c)
    for (unsigned k = 0; k < 3; ++k)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(N, 3 * c + k); it; ++it)
        R[static_cast<std::size_t>(it.col())] += it.value() * fD[6 * bar.plate.constrained[c] + k];
  double scale = 0.0;
  GhostResidual r;
  for (const auto& [i, x] : support) {
    scale = std::max(scale, std::abs(fC[i]));
    if (x[0] > 1e-9 && x[0] < L - 1e-9 && checked(x[1], x[2])) {
      r.nodes = std::max(r.nodes, std::abs(R[i]));
      r.overlap_dofs += bar.plate.domain.in_overlap(x[0], x[1]);
    }
  }
  for (std::size_t q = 0; q < unit.size(); ++q)
    if (!constrained[q] && checked(unit.x0[3 * q + 1], unit.x0[3 * q + 2]))
      for (unsigned c = 0; c < 3; ++c)
        r.balls = std::max(r.balls, std::abs(fD[6 * q + c]));
  r.nodes /= scale;
  r.balls /= scale;
  return r;
}

BarSpec ghost_bar(int overlap_spacings, int element_spacings) {
  BarSpec s;
  s.length = 30e-3;
  s.band = 8e-3;
  s.overlap = overlap_spacings * spacing;
  s.element = element_spacings * spacing;
  s.width = 16 * spacing;
  s.layers = 8;
  s.lattice_constants = false;
  return s;
}

// Any affine field: away from the lateral surfaces every node and every free ball must be in
// equilibrium to round-off, whatever the overlap's width and its elements: the band's edges and
// cells lie on lattice planes (BridgingDomain).
TEST(GhostForces, VanishInTheOverlapsInteriorUnderAUniformStrain) {
  for (auto [w, h] : std::vector<std::pair<int, int>>{{2, 1}, {4, 1}, {4, 2}, {8, 2}}) {
    const BarSpec s = ghost_bar(w, h);
    const double W = s.width, T = s.layers * spacing;
    const auto affine = [&](double x, double y, double z, unsigned c) {
      x -= 0.5 * s.length;
      y -= 0.5 * W;
      z -= 0.5 * T;
      return c == 0 ? x + 0.2 * y : (c == 1 ? -0.3 * y + 0.2 * x : -0.1 * z);
    };
    // Nodes whose support holds no surface ball (more than an element and a ball spacing from
    // the sides), and balls off the surfaces.
    const double margin = s.element + spacing;
    const auto interior = [&](double y, double z) {
      return y > margin - 1e-9 && y < W - margin + 1e-9 && z > margin - 1e-9 &&
             z < T - margin + 1e-9;
    };
    const GhostResidual r = ghost_residual(s, affine, interior);
    std::printf("[ measured ] overlap %d spacings, elements of %d: largest residual %.1e (nodes), "
                "%.1e (free balls) of the largest nodal force; %zu overlap node dofs checked\n",
                w, h, r.nodes, r.balls, r.overlap_dofs);
    EXPECT_LT(r.nodes, 1e-12);
    EXPECT_LT(r.balls, 1e-12);
    EXPECT_GT(r.overlap_dofs, 20u);
  }
}

// Uniaxial stress along x (free lateral faces, the state of a coupon's gauge): the lattice's
// surface balls are in equilibrium in it, carrying less axial force than the bulk (their outer
// diagonals are missing). With the bulk constants up to the faces the continuum's surface rows
// carry more, and the overlap's face nodes are out of balance by 1-2 % of a nodal force; with the
// surface rows of coupling::lattice_continuum the imbalance drops 8-30 fold. What is left is a
// force across the face (y) on the face nodes at the overlap's two edges only, where the weight's
// slope jumps: inside the lattice the jump acts on a ball's pair of diagonals (1, +-1) alike and
// cancels, on a face one of the pair is missing. It does not shrink with the floor; in absolute
// terms it is the same for every element size.
TEST(GhostForces, ShrinkOnTheFreeFacesUnderUniaxialStressWithTheLatticesSurfaceRows) {
  for (auto [w, h] : std::vector<std::pair<int, int>>{{2, 1}, {4, 2}, {8, 4}}) {
    GhostResidual r[2];
    for (bool layer : {false, true}) {
      BarSpec s = ghost_bar(w, h);
      s.surface_layer = layer;
      const auto& m = s.material;
      const auto affine = [&](double x, double y, double z, unsigned c) {
        x -= 0.5 * s.length;
        return c == 0 ? x : (c == 1 ? -m.nu12 * y : -m.nu13 * z);
      };
      r[layer] = ghost_residual(s, affine, [](double, double) { return true; });
      std::printf("[ measured ] overlap %d spacings, elements of %d, %s: largest residual %.1e "
                  "(nodes), %.1e (free balls) of the largest nodal force\n",
                  w, h, layer ? "surface rows" : "bulk to the faces", r[layer].nodes,
                  r[layer].balls);
    }
    EXPECT_LT(r[1].nodes, 3e-3);
    EXPECT_LT(r[1].nodes, 0.2 * r[0].nodes);
    EXPECT_LT(r[1].balls, 1e-12);
    EXPECT_LT(r[0].balls, 1e-12);
  }
}

} // namespace
