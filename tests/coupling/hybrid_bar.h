#pragma once

// A small hybrid bar for the handshake's tests: a plate of the paper's lattice (R = 0.64 mm) with
// its particles in a band across the middle, the far field on both sides in elements, EXTREN 500
// (or another material) in both models. Nothing breaks: the bonds are unbreakable.

#include "coupling/handshake.h"
#include "coupling/hybrid_model.h"
#include "coupling/hybrid_plate.h"
#include "coupling/lattice_continuum.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/spectral_time_step.h"
#include "fem/elasticity_solver.h"
#include "fem/plate_mesh.h"
#include "tests/test_materials.h"

#include <map>
#include <memory>
#include <vector>

namespace fdem::test_hybrid {

constexpr double radius = 0.64e-3;
constexpr double spacing = 2.0 * radius;
constexpr double density = 1800.0;

/// The constants the paper lattice delivers for a material: its stiffness with the balls free to
/// rotate (dem::delivered_elastic_constants, what the virtual material test measures).
inline OrthotropicElasticConstants
lattice_constants(const OrthotropicElasticConstants& m,
                  dem::LatticeKind kind = dem::LatticeKind::paper) {
  return dem::delivered_elastic_constants(dem::calibrate_contact_stiffness(m, {kind, radius, 1.0}));
}

/// EXTREN 500's lattice constants (the default material of a bar).
inline OrthotropicElasticConstants lattice_constants_of_material() {
  return lattice_constants(test_materials::extren500());
}

struct BarSpec {
  double length = 40e-3;
  double width = 4 * spacing;
  unsigned layers = 3;
  double band = 10e-3;          ///< length of the particle-only band, centred
  double overlap = 2 * spacing; ///< overlap width
  double element = spacing;     ///< element size in the overlap
  double far_element = 0.0;     ///< 0: element everywhere
  double floor = 1e-3;
  coupling::WeightShape shape = coupling::WeightShape::linear;
  coupling::MultiplierKind kind = coupling::MultiplierKind::full;
  coupling::OverlapRotations rotations = coupling::OverlapRotations::free;
  OrthotropicElasticConstants material = test_materials::extren500();
  bool lattice_constants = true; ///< the continuum takes the lattice's measured constants
  /// The continuum's surface rows lack what the lattice's surface balls lack
  /// (coupling::lattice_continuum); false: its constants everywhere.
  bool surface_layer = true;
  unsigned degree = 1;
  double local_damping = 0.0;
  bool track_energy = true;
  /// Prescribed velocity conditions of the continuum (set before the handshake is built).
  std::vector<fem::BoundaryCondition> continuum_conditions;
};

inline coupling::HybridPlateSpec plate_spec(const BarSpec& s) {
  coupling::HybridPlateSpec h;
  const double T = s.layers * spacing;
  h.geometry = {s.length, s.width, T, 0.0};
  h.lattice.kind = dem::LatticeKind::paper;
  h.lattice.layers = s.layers;
  h.lattice.laminae = 1;
  h.density = density;
  h.domain.region = coupling::RegionKind::band;
  h.domain.x0 = 0.5 * (s.length - s.band);
  h.domain.x1 = 0.5 * (s.length + s.band);
  h.domain.overlap_width = s.overlap;
  h.domain.shape = s.shape;
  h.domain.floor = s.floor;
  h.element_size = s.element;
  h.far_element_size = s.far_element;
  return h;
}

/// Built in place (the continuum's weight refers to the plate's domain): not copied or moved.
struct Bar {
  explicit Bar(const BarSpec& s);
  Bar(const Bar&) = delete;
  Bar& operator=(const Bar&) = delete;

  BarSpec spec;
  OrthotropicElasticConstants continuum_constants;
  std::vector<dem::BondType> types;
  coupling::HybridPlate plate;
  std::unique_ptr<fem::ElasticitySolver> continuum;
  std::unique_ptr<dem::BondedParticleSimulation> particles;
  std::unique_ptr<coupling::Handshake> handshake;
  std::unique_ptr<coupling::HybridModel> model;
  coupling::CoupledStepBound bound;

  std::vector<dem::BoundaryGroup> groups;
  std::vector<std::uint8_t> masks;

  /// The handshake, with the particles' boundary groups `g` (their prescribed dofs).
  void couple(const std::vector<dem::BoundaryGroup>& g = {});
  /// The coupled pair's stable step (Lanczos on the projected operator); after couple().
  coupling::CoupledStepBound stable_step();
  /// The particles' engine with step dt and the model; after stable_step(). `unchecked`: the
  /// model accepts dt above the bound (for the tests that show it growing there).
  void assemble(double dt, bool unchecked = false);
};

inline Bar::Bar(const BarSpec& s)
    : spec(s)
    , plate(coupling::build_hybrid_plate(plate_spec(s))) {
  const auto k =
      dem::calibrate_contact_stiffness(s.material, {dem::LatticeKind::paper, radius, 1.0});
  dem::BondStrengths unbreakable;
  for (auto& c : unbreakable.by_class)
    c = {1e30, 1e30, 0.0};
  unbreakable.interlaminar = {1e30, 1e30, 0.0};
  types = dem::make_bond_types(k, unbreakable);
  continuum_constants = s.lattice_constants ? lattice_constants(s.material) : s.material;
  fem::ElasticitySettings fs;
  fs.degree = s.degree;
  const coupling::BridgingDomain& d = plate.domain;
  fs.weight = [&d](const dealii::Point<3>& p) { return d.continuum_weight(p[0], p[1]); };
  if (s.surface_layer) {
    const auto lc = coupling::lattice_continuum(continuum_constants.stiffness(),
                                                dem::LatticeKind::paper, k.springs, plate.lattice);
    fs.stiffness = lc.stiffness;
    fs.subdivisions = lc.subdivisions;
  }
  continuum = std::make_unique<fem::ElasticitySolver>(
      *plate.mesh, fem::ElasticSolid{continuum_constants.stiffness(), density}, fs);
  continuum->set_explicit_conditions(s.continuum_conditions, 0.0);
  continuum->set_local_damping(s.local_damping);
}

inline void Bar::couple(const std::vector<dem::BoundaryGroup>& g) {
  groups = g;
  masks.assign(plate.lattice.particles.size(), 0);
  for (const auto& group : groups)
    for (auto q : group.particles)
      masks[q] |= group.dofs;
  handshake = std::make_unique<coupling::Handshake>(
      *continuum, plate.lattice.particles, plate.constrained, masks, spec.kind, spec.rotations);
}

inline coupling::CoupledStepBound Bar::stable_step() {
  const auto& p = plate.lattice.particles;
  dem::MassScaledStiffness A(p);
  A.add_bonds(p, plate.lattice.bonds, types, 0.0, 0.0);
  bound = coupling::coupled_stable_step(A, masks, *continuum, *handshake, spec.local_damping);
  return bound;
}

inline void Bar::assemble(double dt, bool unchecked) {
  dem::SimulationSettings ss;
  ss.time_step = dt;
  ss.local_damping = spec.local_damping;
  ss.beta = 1.0;
  ss.threads = 1;
  ss.track_energy = spec.track_energy;
  particles = std::make_unique<dem::BondedParticleSimulation>(plate.lattice.particles,
                                                              plate.lattice.bonds, types, ss);
  for (const auto& group : groups)
    particles->add_boundary_group(group);
  coupling::CoupledStepBound b = bound;
  if (unchecked)
    b.undamped = b.damped = 1.0;
  model = std::make_unique<coupling::HybridModel>(*particles, *continuum, *handshake, b);
}

} // namespace fdem::test_hybrid
