#pragma once

#include "common/tension_loading.h"
#include "dem/bonded_particle_simulation.h"
#include "dem/options.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fdem::dem {

/// A tension test of the particle model: how the grips hold the specimen and where the gauge is,
/// with the loading control (common/tension_loading.h).
struct TensionTestSettings : LoadingControl {
  GripMode grip_mode = GripMode::axial;
  double grip_length = 0.05;  ///< m at each end; 0: the end layer of balls only
  double gauge_length = 0.05; ///< m between the two surface target points, centred
};

using fdem::BrokenBondRecord;
using fdem::CurvePoint;
using fdem::TensionTestProgress;
using fdem::TensionTestResult;

/// What a tension test needs of its specimen: the balls of the two grips, how they are held, the
/// two gauge target points, and the sizes that set the loading's time scale.
struct TensionSpecimen {
  std::vector<std::uint32_t> fixed_grip, moving_grip;
  std::uint8_t grip_dofs = prescribe_vx;
  std::array<std::size_t, 2> gauge{}; ///< deformation = u_x(gauge[1]) - u_x(gauge[0])
  double length = 0.0;                ///< end to end along x, m (for the wave transit time)
  double free_length = 0.0; ///< between the grips, m (the default displacement limit: 5 %)
  double spacing = 0.0;     ///< ball spacing 2R, m
};

/// Grips of a specimen: the balls within `grip_length` of each end (x0 < lo + g and x0 > hi - g),
/// held as `mode` says. Throws InputError if a grip has no ball.
std::array<std::vector<std::uint32_t>, 2>
end_grips(const Particles& p, double lo, double hi, double grip_length);
std::uint8_t grip_dofs(GripMode mode);
/// A gauge target point: of the balls `accept` admits, the one whose reference position is nearest
/// to (x, y) in plan.
std::size_t nearest_ball_in_plan(const Particles& p,
                                 double x,
                                 double y,
                                 const std::function<bool(std::size_t)>& accept);

/// The particle model as a GrippedSpecimen: the grips are boundary groups of balls (their x
/// velocity prescribed, the rest as the grip mode says), the load their internal force, the gauge
/// two balls. The wave transit is the specimen's length over the stiffest bond's wave speed
/// (spacing sqrt(kn A / m), an upper bound on the lattice's), with the ball mass `ball_mass`
/// (0: particle 0's).
class ParticleGrippedSpecimen : public GrippedSpecimen {
public:
  ParticleGrippedSpecimen(BondedParticleSimulation& sim,
                          const TensionSpecimen& specimen,
                          double ball_mass = 0.0);

  void step(double v) override;
  double moving_grip_load() const override { return -sim_.internal_force_on(moving_group_).x; }
  double held_grip_load() const override { return sim_.internal_force_on(fixed_group_).x; }
  double gauge_displacement() const override;
  double time_step() const override { return sim_.settings().time_step; }
  std::uint64_t steps_done() const override { return sim_.steps_done(); }
  double kinetic_energy() const override { return sim_.kinetic_energy(); }
  std::size_t broken_count() const override { return sim_.broken_bond_count(); }
  const std::vector<DamageEvent>& new_damage() const override { return damage_; }
  double wave_transit_time() const override { return transit_; }
  double free_length() const override { return specimen_.free_length; }

private:
  BondedParticleSimulation& sim_;
  TensionSpecimen specimen_;
  std::size_t fixed_group_ = 0, moving_group_ = 0;
  double transit_ = 0.0;
  std::vector<DamageEvent> damage_;
};

/// A tension test in the particle model: ParticleGrippedSpecimen under TensionLoading. Specimens
/// (a plate, a lap joint) say where their grips and gauge points are.
class TensionTest {
public:
  TensionTest(BondedParticleSimulation& sim,
              const TensionSpecimen& specimen,
              const TensionTestSettings& settings);

  /// Called every `progress_every` steps and at the end.
  std::function<void(const TensionTestProgress&)> on_progress;
  std::uint64_t progress_every = 2000;
  /// Called at `snapshot_count` evenly spaced grip displacements (up to the limit) and at the end.
  std::function<void(const BondedParticleSimulation&)> on_snapshot;
  std::size_t snapshot_count = 0;
  /// Called at each step that sets a new peak load.
  std::function<void()> on_new_peak;
  /// Called with each point of the curve as it is recorded.
  std::function<void(const CurvePoint&)> on_record;

  TensionTestResult run();

  double max_grip_displacement() const { return loading_.max_grip_displacement(); }
  double wave_transit_time() const { return model_.wave_transit_time(); }
  /// The loading control with the callbacks above attached (set them first), for a caller that
  /// drives it itself: a checkpointed run (its hooks, TensionLoading::save_state). run() is
  /// loading().run().
  TensionLoading& loading();

private:
  BondedParticleSimulation& sim_;
  ParticleGrippedSpecimen model_;
  TensionLoading loading_;
};

} // namespace fdem::dem
