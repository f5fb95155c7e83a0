#include "coupling/hybrid_tension.h"

#include "common/errors.h"
#include "coupling/handshake.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fdem::coupling {

namespace {

bool several(const HybridModel& m) {
  return m.continuum().n_processes() > 1;
}

} // namespace

double GaugePoint::displacement_x(const dem::Particles& p, const fem::DofVector& u) const {
  if (particle >= 0)
    return p.x[3 * particle] - p.x0[3 * particle];
  double s = 0.0;
  for (Eigen::SparseVector<double>::InnerIterator it(continuum_row); it; ++it)
    s += it.value() * u.local_element(static_cast<unsigned>(it.index()));
  return s;
}

GaugePoint make_gauge_point(const dem::Particles& p,
                            const fem::ElasticitySolver& fe,
                            const dealii::Point<3>& x) {
  const MPI_Comm comm = fe.communicator();
  const unsigned n = fe.n_processes(), rank = dealii::Utilities::MPI::this_mpi_process(comm);
  GaugePoint g;
  for (std::size_t q = 0; q < p.size() && g.particle < 0; ++q)
    if (std::abs(p.x0[3 * q] - x[0]) < 1e-9 && std::abs(p.x0[3 * q + 1] - x[1]) < 1e-9 &&
        std::abs(p.x0[3 * q + 2] - x[2]) < 1e-9)
      g.particle = static_cast<std::int64_t>(q);
  const unsigned ball_owner = n > 1 ? dealii::Utilities::MPI::min(g.particle >= 0 ? rank : n, comm)
                                    : (g.particle >= 0 ? 0 : n);
  if (ball_owner < n) {
    g.owner = ball_owner;
    if (rank != ball_owner)
      g.particle = -1;
    return g;
  }
  g.owner = fe.owner_of_point(x);
  if (g.owner == n) {
    std::ostringstream msg;
    msg << "the gauge point (" << x << ") m lies in neither the particles nor the continuum";
    throw InputError(msg.str());
  }
  if (rank == g.owner)
    g.continuum_row = interpolation_rows(fe, {x}).row(0);
  return g;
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
  moving_load_ = sum_of(moving_dofs_);
  work_ += moving_load_ * v * model_.time_step();
  damage_.clear();
  const auto& sim = model_.particles();
  const auto& p = sim.particles();
  std::vector<DamageEvent> mine;
  for (const auto& br : sim.new_breaks()) {
    const auto i = sim.bonds().i[br.bond], j = sim.bonds().j[br.bond];
    const DamageEvent e{bond_ids_.empty() ? br.bond : bond_ids_[br.bond],
                        br.step,
                        static_cast<std::uint8_t>(br.mode),
                        0.5 * (p.x0[3 * i] + p.x0[3 * j]),
                        0.5 * (p.x0[3 * i + 1] + p.x0[3 * j + 1]),
                        0.5 * (p.x0[3 * i + 2] + p.x0[3 * j + 2])};
    mine.push_back(e);
  }
  if (several(model_)) {
    // six numbers an event (the counts exact as doubles below 2^53)
    std::vector<double> packed;
    for (const auto& e : mine)
      packed.insert(packed.end(), {static_cast<double>(e.bond), static_cast<double>(e.step),
                                   static_cast<double>(e.mode), e.x, e.y, e.z});
    for (const auto& part :
         dealii::Utilities::MPI::all_gather(model_.continuum().communicator(), packed))
      for (std::size_t k = 0; k + 5 < part.size(); k += 6)
        damage_.push_back(
            {static_cast<std::size_t>(part[k]), static_cast<std::uint64_t>(part[k + 1]),
             static_cast<std::uint8_t>(part[k + 2]), part[k + 3], part[k + 4], part[k + 5]});
    if (!bond_ids_.empty())
      std::stable_sort(damage_.begin(), damage_.end(),
                       [](const DamageEvent& a, const DamageEvent& b) { return a.bond < b.bond; });
  } else
    damage_ = std::move(mine);
  for (const auto& e : damage_)
    if (domain_.in_overlap(e.x, e.y) && overlap_breaks_++ == 0 && on_first_overlap_break)
      on_first_overlap_break(e);
  if (several(model_))
    broken_ = dealii::Utilities::MPI::sum(model_.particles().broken_bond_count(),
                                          model_.continuum().communicator());
}

std::size_t HybridGrippedSpecimen::broken_count() const {
  return several(model_) ? broken_ : model_.particles().broken_bond_count();
}

double
HybridGrippedSpecimen::sum_of(const std::vector<dealii::types::global_dof_index>& dofs) const {
  return model_.continuum().sum_in_serial_order(dofs, model_.continuum().internal_force());
}

// The elements' force on the nodes is -K u: at the moving grip the reaction (tension positive)
// is sum (K u)_x, at the held one -sum (K u)_x.
double HybridGrippedSpecimen::moving_grip_load() const {
  return moving_load_;
}

double HybridGrippedSpecimen::held_grip_load() const {
  return -sum_of(fixed_dofs_);
}

double HybridGrippedSpecimen::gauge_displacement() const {
  const auto& p = model_.particles().particles();
  const auto& u = model_.continuum().displacement();
  if (!several(model_))
    return gauge_[1].displacement_x(p, u) - gauge_[0].displacement_x(p, u);
  const unsigned rank = dealii::Utilities::MPI::this_mpi_process(model_.continuum().communicator());
  double d[2];
  for (int side = 0; side < 2; ++side)
    d[side] = gauge_[side].owner == rank ? gauge_[side].displacement_x(p, u) : 0.0;
  dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(d, 2),
                              model_.continuum().communicator(), dealii::ArrayView<double>(d, 2));
  return d[1] - d[0];
}

double HybridGrippedSpecimen::kinetic_energy() const {
  double e = model_.particles().kinetic_energy();
  if (several(model_))
    e = dealii::Utilities::MPI::sum(e, model_.continuum().communicator());
  return e + model_.continuum().kinetic_energy();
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
  moving_load_ = sum_of(moving_dofs_);
  damage_.clear();
}

} // namespace fdem::coupling
