// The rigid-wall example: a bar of the paper's lattice (EXTREN 500, unbreakable bonds) held along
// x at x = 0 and compressed by a RigidWall at its other end, read from a scene file
// (rigid_wall.prm). What it checks, and says on stdout (exit status 1 if either fails):
//  - equilibrium: once the wall has stopped and the bar has settled, the wall's push and the held
//    end's reaction agree within 1 %;
//  - stiffness: the bar's strain between two gauge sections away from the ends gives the wall's
//    stress over E1 of the lattice (the constants it delivers, dem::delivered_elastic_constants)
//    within 10 % (three ball layers: the outer rows, two of the three, lack their outer bonds and
//    are softer).
// Usage: rigid_wall SCENE.prm
#include "dem/bonded_particle_simulation.h"
#include "dem/contact_stiffness.h"
#include "dem/plate_lattice.h"
#include "dem/stable_time_step.h"
#include "rigid_wall.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

using namespace fdem;
using namespace fdem::dem;

namespace {

struct Scene {
  double length = 0.0, width = 0.0, thickness = 0.0, speed = 0.0, displacement = 0.0;
  unsigned layers = 0;
};

Scene read_scene(const char* file) {
  dealii::ParameterHandler prm;
  using dealii::Patterns::Double;
  prm.enter_subsection("Bar");
  prm.declare_entry("length", "0.04", Double(1e-3, 1.0), "m");
  prm.declare_entry("width", "0.008", Double(1e-4, 1.0), "m");
  prm.declare_entry("thickness", "0.00384", Double(1e-4, 1.0), "m");
  prm.declare_entry("layers", "3", dealii::Patterns::Integer(1, 20), "ball layers through it");
  prm.leave_subsection();
  prm.enter_subsection("Wall");
  prm.declare_entry("speed", "0.05", Double(1e-6, 10.0), "m/s, into the bar");
  prm.declare_entry("displacement", "2e-5", Double(1e-9, 1e-3), "m the wall travels");
  prm.leave_subsection();
  prm.parse_input(file);
  Scene s;
  prm.enter_subsection("Bar");
  s.length = prm.get_double("length");
  s.width = prm.get_double("width");
  s.thickness = prm.get_double("thickness");
  s.layers = static_cast<unsigned>(prm.get_integer("layers"));
  prm.leave_subsection();
  prm.enter_subsection("Wall");
  s.speed = prm.get_double("speed");
  s.displacement = prm.get_double("displacement");
  prm.leave_subsection();
  return s;
}

OrthotropicElasticConstants extren500() {
  OrthotropicElasticConstants m;
  m.E1 = 17.46e9;
  m.E2 = m.E3 = 5.52e9;
  m.G12 = m.G13 = m.G23 = 2.93e9;
  m.nu12 = 0.303;
  m.nu13 = m.nu23 = 0.0;
  return m;
}

// The mean x displacement of the balls within a spacing of x.
double displacement_at(const Particles& p, double x, double R) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t q = 0; q < p.size(); ++q)
    if (std::abs(p.x0[3 * q] - x) < R) {
      sum += p.x[3 * q] - p.x0[3 * q];
      ++n;
    }
  return n ? sum / n : 0.0;
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: rigid_wall SCENE.prm\n";
    return 2;
  }
  Scene s;
  try {
    s = read_scene(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "rigid_wall: error: " << e.what() << "\n";
    return 2;
  }
  const double R = s.thickness / (2.0 * s.layers);
  LatticeSpec spec;
  spec.layers = s.layers;
  spec.laminae = 1;
  const PlateGeometry g{s.length, s.width, s.thickness, 0.0};
  PlateLattice lattice = build_plate_lattice(g, spec, 1800.0);
  const ContactStiffness k = calibrate_contact_stiffness(extren500(), {LatticeKind::paper, R, 1.0});
  BondStrengths unbreakable;
  for (auto& c : unbreakable.by_class)
    c = {1e12, 1e12, 0.0};
  unbreakable.interlaminar = {1e12, 1e12, 0.0};
  const std::vector<BondType> types = make_bond_types(k, unbreakable);
  const double kn = types[bond_type_index(BondClass::xx, false)].kn_area;

  SimulationSettings ss;
  ss.time_step = 0.5 * compute_stable_time_step(lattice.particles, lattice.bonds, types, kn,
                                                0.5 * kn)
                           .critical; // the wall's penalty kn is counted as a contact's
  ss.local_damping = 0.7;
  BondedParticleSimulation sim(lattice.particles, lattice.bonds, types, ss);
  std::vector<std::uint32_t> held;
  double x_min = 1e300, x_max = -1e300;
  for (std::size_t q = 0; q < lattice.particles.size(); ++q) {
    x_min = std::min(x_min, lattice.particles.x0[3 * q]);
    x_max = std::max(x_max, lattice.particles.x0[3 * q] + R);
  }
  for (std::size_t q = 0; q < lattice.particles.size(); ++q)
    if (lattice.particles.x0[3 * q] < x_min + 0.5 * R)
      held.push_back(static_cast<std::uint32_t>(q));
  sim.add_boundary_group({held, prescribe_vx, {}, {}});
  // The wall starts touching the last row; it moves the displacement asked, then stands.
  const double t_move = s.displacement / s.speed;
  example::RigidWall wall(x_max, kn, [&](double t) { return t < t_move ? s.speed : 0.0; });
  sim.add_body(&wall);

  const auto steps_moving = static_cast<std::uint64_t>(std::ceil(t_move / ss.time_step));
  for (std::uint64_t n = 0; n < 3 * steps_moving + 20000; ++n)
    sim.step();

  double reaction = 0.0;
  for (const auto q : held)
    reaction -= sim.particles().f[3 * q];
  const double F = wall.force();
  const double area = s.width * s.thickness;
  const double x1 = 0.3 * s.length, x2 = 0.7 * s.length;
  const double strain =
      (displacement_at(sim.particles(), x2, R) - displacement_at(sim.particles(), x1, R)) /
      (x2 - x1);
  const double E1 = delivered_elastic_constants(k).E1;
  const double E_measured = -F / area / strain;
  const double balance = std::abs(F - std::abs(reaction)) / F;
  std::printf("rigid_wall: %zu balls, wall force %.4g N, held end %.4g N (off by %.3g %%)\n",
              sim.particles().size(), F, std::abs(reaction), 100.0 * balance);
  std::printf("rigid_wall: stress over strain %.4g GPa, the lattice's E1 %.4g GPa (%+.2f %%)\n",
              E_measured / 1e9, E1 / 1e9, 100.0 * (E_measured / E1 - 1.0));
  const bool ok = F > 0.0 && balance < 0.01 && std::abs(E_measured / E1 - 1.0) < 0.10;
  std::printf("rigid_wall: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
