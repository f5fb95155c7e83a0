#include "dem/lap_joint_model.h"

#include "dem/spectral_time_step.h"

#include <algorithm>
#include <cmath>

namespace fdem::dem {

std::vector<std::unique_ptr<BoltAssembly>> make_bolts(const LapJointLattice& lattice,
                                                      const LapJointGeometry& g,
                                                      const BoltSpec& b,
                                                      const LinearContactCoefficients& contact) {
  const std::vector<double> reach = hole_wall_reach(lattice, g.hole_diameter);
  std::vector<std::unique_ptr<BoltAssembly>> bolts;
  for (const Vec3& axis : lattice.bolt_axes) {
    RigidBolt shank;
    shank.centre = axis;
    shank.radius = 0.5 * g.hole_diameter;
    shank.half_length = g.thickness;
    shank.washer_radius = 0.5 * b.washer_diameter;
    const double r = shank.radius, L = 2.0 * shank.half_length;
    bolts.push_back(std::make_unique<BoltAssembly>(
        shank,
        BoltAssembly::Inertia{b.mass, 0.5 * b.mass * r * r, b.mass * (3.0 * r * r + L * L) / 12.0},
        LinearContactCoefficients{contact.kn, contact.ks, b.friction}, lattice.particles, reach));
    bolts.back()->set_ball_plates(lattice.plate);
  }
  return bolts;
}

MassScaledStiffness
joint_mass_scaled_stiffness(const LapJointLattice& lattice,
                            const std::vector<std::unique_ptr<BoltAssembly>>& bolts,
                            const std::vector<BondType>& types,
                            const LinearContactCoefficients& contact) {
  const Particles& p = lattice.particles;
  MassScaledStiffness A(p);
  A.add_bonds(p, lattice.bonds, types, contact.kn, contact.ks);
  for (const auto& [lower, upper] : interface_contact_pairs(lattice))
    A.add_springs(lower, upper, Vec3{0.0, 0.0, 1.0}, Vec3{0.0, 0.0, p.radius[lower]},
                  Vec3{0.0, 0.0, -p.radius[upper]}, contact.kn, contact.ks);
  for (const auto& bolt : bolts)
    bolt->add_contact_springs(p, A);
  return A;
}

LapJointModel build_lap_joint_model(const LapJointGeometry& g,
                                    const LatticeSpec& spec,
                                    double density,
                                    const std::vector<BondType>& types,
                                    const LinearContactCoefficients& contact,
                                    const BoltSpec& b,
                                    StableStepMethod method,
                                    double local_damping) {
  LapJointModel m;
  m.lattice = build_lap_joint_lattice(g, spec, density);
  const Particles& p = m.lattice.particles;
  m.bolts = make_bolts(m.lattice, g, b, contact);

  m.stable = compute_stable_time_step(p, m.lattice.bonds, types, contact.kn, contact.ks);
  add_interface_gershgorin_rows(m.lattice, contact.kn, contact.ks, m.stable.bound);
  std::vector<double> bolt_rows;
  for (const auto& bolt : m.bolts)
    bolt_rows.push_back(bolt->add_gershgorin_rows(p, m.stable.bound));
  const auto worst = std::max_element(m.stable.bound.begin(), m.stable.bound.end());
  m.stable.limiting_particle = static_cast<std::size_t>(worst - m.stable.bound.begin());
  const double bolt_row = *std::max_element(bolt_rows.begin(), bolt_rows.end());
  const auto joint_operator = [&] {
    return joint_mass_scaled_stiffness(m.lattice, m.bolts, types, contact);
  };
  if (method == StableStepMethod::lanczos) {
    m.stable.critical = 2.0 / std::sqrt(std::max(*worst, bolt_row));
    refine_with_lanczos(m.stable, joint_operator(), local_damping);
    return m;
  }
  double slowest_bolt = 0.0;
  for (std::size_t k = 0; k < m.bolts.size(); ++k) {
    if (bolt_rows[k] > *worst) {
      // The bolt's row falls at least as 1 / sqrt(mass) (every term has the bolt's mass or
      // moment of inertia under a root or alone).
      const double scale = std::pow(bolt_rows[k] / *worst, 2) * 1.01;
      m.bolts[k]->scale_inertia(scale);
      m.bolt_mass_scale = std::max(m.bolt_mass_scale, scale);
      std::vector<double> scratch(p.size(), 0.0);
      bolt_rows[k] = m.bolts[k]->add_gershgorin_rows(p, scratch);
    }
    slowest_bolt = std::max(slowest_bolt, bolt_rows[k]);
  }
  m.stable.critical = m.stable.gershgorin_critical =
      2.0 / std::sqrt(std::max(*worst, slowest_bolt));
  find_damped_limit(m.stable, joint_operator(), local_damping);
  return m;
}

} // namespace fdem::dem
