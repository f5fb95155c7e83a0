#include "coupling/hybrid_tension.h"

namespace fdem::coupling {

double GaugePoint::displacement_x(const dem::Particles& p, const fem::DofVector& u) const {
  if (particle >= 0)
    return p.x[3 * particle] - p.x0[3 * particle];
  double s = 0.0;
  for (Eigen::SparseVector<double>::InnerIterator it(continuum_row); it; ++it)
    s += it.value() * u[static_cast<dealii::types::global_dof_index>(it.index())];
  return s;
}

HybridGrippedSpecimen::HybridGrippedSpecimen(
    HybridModel& model,
    const BridgingDomain& domain,
    std::vector<dealii::types::global_dof_index> moving_dofs,
    std::vector<dealii::types::global_dof_index> fixed_dofs,
    std::array<GaugePoint, 2> gauge,
    double transit,
    double free_length)
    : model_(model)
    , domain_(domain)
    , moving_dofs_(std::move(moving_dofs))
    , fixed_dofs_(std::move(fixed_dofs))
    , gauge_(std::move(gauge))
    , transit_(transit)
    , free_length_(free_length) {}

void HybridGrippedSpecimen::step(double v) {
  model_.step(v);
  work_ += moving_grip_load() * v * model_.time_step();
  damage_.clear();
  const auto& sim = model_.particles();
  const auto& p = sim.particles();
  for (const auto& br : sim.new_breaks()) {
    const auto i = sim.bonds().i[br.bond], j = sim.bonds().j[br.bond];
    const DamageEvent e{br.bond,
                        br.step,
                        static_cast<std::uint8_t>(br.mode),
                        0.5 * (p.x0[3 * i] + p.x0[3 * j]),
                        0.5 * (p.x0[3 * i + 1] + p.x0[3 * j + 1]),
                        0.5 * (p.x0[3 * i + 2] + p.x0[3 * j + 2])};
    if (domain_.in_overlap(e.x, e.y) && overlap_breaks_++ == 0 && on_first_overlap_break)
      on_first_overlap_break(e);
    damage_.push_back(e);
  }
}

double
HybridGrippedSpecimen::sum_of(const std::vector<dealii::types::global_dof_index>& dofs) const {
  const fem::DofVector& f = model_.continuum().internal_force();
  double s = 0.0;
  for (const auto i : dofs)
    s += f[i];
  return s;
}

// The elements' force on the nodes is -K u: at the moving grip the reaction (tension positive)
// is sum (K u)_x, at the held one -sum (K u)_x.
double HybridGrippedSpecimen::moving_grip_load() const {
  return sum_of(moving_dofs_);
}

double HybridGrippedSpecimen::held_grip_load() const {
  return -sum_of(fixed_dofs_);
}

double HybridGrippedSpecimen::gauge_displacement() const {
  const auto& p = model_.particles().particles();
  const auto& u = model_.continuum().displacement();
  return gauge_[1].displacement_x(p, u) - gauge_[0].displacement_x(p, u);
}

double HybridGrippedSpecimen::kinetic_energy() const {
  return model_.particles().kinetic_energy() + model_.continuum().kinetic_energy();
}

void HybridGrippedSpecimen::save_state(StateArchive& a, const std::string& prefix) const {
  model_.save_state(a, prefix + ".model");
  a.put(prefix + ".overlap_breaks", static_cast<std::uint64_t>(overlap_breaks_));
  a.put(prefix + ".work", work_);
}

void HybridGrippedSpecimen::restore_state(const StateArchive& a, const std::string& prefix) {
  model_.restore_state(a, prefix + ".model");
  overlap_breaks_ = static_cast<std::size_t>(a.get_uint64(prefix + ".overlap_breaks"));
  work_ = a.get_double(prefix + ".work");
  damage_.clear();
}

} // namespace fdem::coupling
