#pragma once

// The hybrid model as a specimen of the loading control (common/tension_loading.h): its grips are
// the continuum's end faces (or the faces' nodes within a grip length of the ends), its gauge two
// points, each a ball where the particles are and the continuum's interpolation elsewhere.

#include "common/tension_loading.h"
#include "coupling/bridging_domain.h"
#include "coupling/hybrid_model.h"

#include <Eigen/Sparse>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace fdem::coupling {

/// A gauge's target point: a ball (its x displacement) or the continuum at a point (its row of
/// the interpolation for u_x, columns the dofs' local indices), read on the process `owner`.
struct GaugePoint {
  std::int64_t particle = -1; ///< -1: the continuum
  Eigen::SparseVector<double> continuum_row;
  unsigned owner = 0; ///< the process that holds the ball or the cell

  /// On the owner (elsewhere 0).
  double displacement_x(const dem::Particles& p, const fem::DofVector& u) const;
};

/// The gauge at x: the ball there (its reference position within 1e-9 m) on whichever process
/// holds it, or else the continuum at x, on the process that owns the first cell (in the serial
/// mesh's order) that holds x. Collective. Throws InputError if x lies in neither model.
GaugePoint make_gauge_point(const dem::Particles& p,
                            const fem::ElasticitySolver& fe,
                            const dealii::Point<3>& x);

/// `moving_dofs`, `fixed_dofs`: the continuum's x dofs of the two grips (whose velocity the
/// continuum's explicit conditions prescribe: the moving grip's as 1 m/s, scaled by the grip
/// velocity each step). `transit`, `free_length`: the loading's time and length scales.
/// On several processes (the continuum's communicator) every reading is the whole model's, the
/// same on every process: the grips' loads summed in the serial mesh's dof order, the gauge read
/// by its owner, the kinetic energy summed, the broken bonds summed and the new damage gathered
/// (in the processes' order) at each step; every call but broken_count() (which a progress report
/// on one process alone may make) is then collective.
class HybridGrippedSpecimen : public GrippedSpecimen {
public:
  HybridGrippedSpecimen(HybridModel& model,
                        const BridgingDomain& domain,
                        std::vector<dealii::types::global_dof_index> moving_dofs,
                        std::vector<dealii::types::global_dof_index> fixed_dofs,
                        std::array<GaugePoint, 2> gauge,
                        double transit,
                        double free_length);

  void step(double v) override;
  double moving_grip_load() const override;
  double held_grip_load() const override;
  double gauge_displacement() const override;
  double time_step() const override { return model_.time_step(); }
  std::uint64_t steps_done() const override { return model_.steps_done(); }
  double kinetic_energy() const override;
  std::size_t broken_count() const override;
  const std::vector<DamageEvent>& new_damage() const override { return damage_; }
  double wave_transit_time() const override { return transit_; }
  double free_length() const override { return free_length_; }

  /// With the particles on several processes (a process's patches each): per bond of this
  /// process's particle model, its index in the whole run's (the bond order a one-process run
  /// has). The new damage then names those, each step's in that order on every process.
  void set_bond_ids(std::vector<std::uint32_t> ids) { bond_ids_ = std::move(ids); }
  /// Bonds that broke in the overlap so far (their midpoint in it).
  std::size_t overlap_breaks() const { return overlap_breaks_; }
  /// Called once, at the first bond that breaks in the overlap.
  std::function<void(const DamageEvent&)> on_first_overlap_break;
  HybridModel& model() { return model_; }
  /// Work done by the moving grip so far (J).
  double external_work() const { return work_; }

  /// The model's state and the specimen's own (the breaks in the overlap, the work), under
  /// `prefix`; restore_state() reads it back before the next step.
  void save_state(StateArchive& a, const std::string& prefix) const;
  void restore_state(const StateArchive& a, const std::string& prefix);

private:
  double sum_of(const std::vector<dealii::types::global_dof_index>& dofs) const;

  HybridModel& model_;
  const BridgingDomain& domain_;
  std::vector<dealii::types::global_dof_index> moving_dofs_, fixed_dofs_;
  std::array<GaugePoint, 2> gauge_;
  double transit_, free_length_;
  std::vector<DamageEvent> damage_;
  std::vector<std::uint32_t> bond_ids_; ///< set_bond_ids(); empty: this process's own
  std::size_t overlap_breaks_ = 0;
  std::size_t broken_ = 0;   ///< on several processes: all of them's, summed at each step
  double moving_load_ = 0.0; ///< the moving grip's reaction at the last step (sum_of: collective)
  double work_ = 0.0;
};

} // namespace fdem::coupling
