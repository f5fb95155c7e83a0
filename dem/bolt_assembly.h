#pragma once

#include "dem/external_body.h"
#include "dem/linear_contact.h"
#include "dem/rigid_bolt.h"
#include "dem/spectral_time_step.h"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace fdem::dem {

/// The bolt of a joint as a free rigid body: the shank and the two washers of a RigidBolt, loaded
/// only by its contacts with the balls (shank on the hole's wall, washers on the outer faces),
/// each the linear frictional contact law with the given coefficients. Translation and rotation
/// (about its centre) by central differences with local damping, as the balls.
///
/// Contact candidates: the balls whose centre lies within the washer radius + 3 R of the axis,
/// found again every `rebuild_every` steps from the current positions; a candidate that stays one
/// keeps its shear forces.
class BoltAssembly : public ExternalBody {
public:
  struct Inertia {
    double mass = 0.0;       ///< kg
    double axial = 0.0;      ///< moment of inertia about the axis, kg m^2
    double transverse = 0.0; ///< about an axis across it through the centre, kg m^2
  };

  /// `shank_reach`: per ball, how far it reaches towards the shank (the radius it meets the
  /// shank with; empty: the ball radii).
  BoltAssembly(const RigidBolt& bolt,
               const Inertia& inertia,
               const LinearContactCoefficients& contact,
               const Particles& p,
               std::vector<double> shank_reach = {});

  void add_contact_forces(Particles& p, double dt) override;
  void advance(double dt, double local_damping) override;
  double kinetic_energy() const override;
  void save_state(StateArchive& a, const std::string& prefix) const override;
  void restore_state(const StateArchive& a, const std::string& prefix) override;

  const RigidBolt& bolt() const { return bolt_; }
  RigidBolt& bolt() { return bolt_; }
  const Inertia& inertia() const { return inertia_; }
  /// Multiplies the mass and the moments of inertia (density scaling of the bolt).
  void scale_inertia(double factor);
  /// Resultant contact force and moment (about the centre) on the bolt at the last step.
  const Vec3& force() const { return force_; }
  const Vec3& torque() const { return torque_; }
  /// Each ball's plate (0 lower, 1 upper; by ball index), so that force_by_plate splits the
  /// contact force by the plate it comes from. Empty (the default): every ball counts as plate 0.
  void set_ball_plates(std::vector<std::uint8_t> plates) { plate_ = std::move(plates); }
  /// The contact force on the bolt from each plate's balls at the last step: in a lap joint each
  /// plate bears on the bolt, and the x part of the pulled plate's is the load the bolt carries.
  const std::array<Vec3, 2>& force_by_plate() const { return force_by_plate_; }
  std::size_t touching_shank() const { return n_shank_; }
  std::size_t touching_washers() const { return n_washer_; }
  const std::vector<std::uint32_t>& candidates() const { return balls_; }
  /// Ball-bolt pair updates (shank and washers) over all steps so far.
  std::uint64_t contact_updates() const { return updates_; }
  /// Turn of the axis from its start, radians.
  double tilt() const;

  /// Gershgorin bounds for the stable step (see stable_time_step.h): the row sum the bolt's
  /// contacts add to each candidate ball's row (added to `ball_rows`, indexed by ball), and the
  /// bolt's own largest row, as if every ball within R of touching the shank or a washer at the
  /// start touched it.
  double add_gershgorin_rows(const Particles& p, std::vector<double>& ball_rows) const;

  /// The same contacts as springs of the mass-scaled stiffness (spectral_time_step.h): adds the
  /// bolt as a rigid body and a spring set (kn, ks at the contact point) for every contact the
  /// Gershgorin rows count. Returns the bolt's node.
  std::size_t add_contact_springs(const Particles& p, MassScaledStiffness& A) const;

  unsigned rebuild_every = 100;

private:
  void find_candidates(const Particles& p);

  RigidBolt bolt_;
  Vec3 axis0_;
  Inertia inertia_;
  LinearContactModel law_;
  std::vector<double> reach_;        ///< per ball: its radius towards the shank
  std::vector<std::uint32_t> balls_; ///< candidates, ascending
  std::vector<double> fs_;           ///< per candidate: shear force of shank, washer +, washer -
  Vec3 force_, torque_;
  std::vector<std::uint8_t> plate_;      ///< per ball (empty: all 0)
  std::array<Vec3, 2> force_by_plate_{}; ///< from the lower, the upper plate's balls
  std::size_t n_shank_ = 0, n_washer_ = 0;
  unsigned since_rebuild_ = 0;
  std::uint64_t updates_ = 0;
};

/// Row sum of one frictional contact (a normal spring kn and two shear springs ks at the contact
/// point) in the Gershgorin bound of M^-1/2 K M^-1/2 for body i's degrees of freedom, whatever
/// the directions: body i of mass m_i, moment of inertia I_i and lever arm r_i from its centre to
/// the contact point, body j likewise. The larger of the translation and the rotation rows.
double contact_gershgorin_row(
    double kn, double ks, double m_i, double I_i, double r_i, double m_j, double I_j, double r_j);

} // namespace fdem::dem
