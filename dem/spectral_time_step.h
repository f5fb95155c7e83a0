#pragma once

#include "common/lanczos.h"
#include "dem/bonds.h"
#include "dem/parallel_bond.h"
#include "dem/particles.h"
#include "dem/stable_time_step.h"
#include "dem/vec3.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fdem::dem {

/// The mass-scaled stiffness A = M^-1/2 K M^-1/2 of an assembly of rigid nodes (the balls, and
/// rigid bodies such as a bolt), matrix-free: the same eigenvalues as M^-1 K, so central
/// differences are stable for dt < 2 / sqrt(lambda_max(A)). Six degrees of freedom per node
/// (translation, rotation about its centre).
///
/// K is a sum of spring sets: between nodes a and b a normal spring kn along the unit vector n and
/// two shear springs ks across it, all acting at a contact point (ra and rb from the two centres),
/// plus a twist spring kt and two bending springs kb on the relative rotation, so
/// K = sum of k m m^T over the modes m of each set, as in the Gershgorin bound of
/// stable_time_step.h. The Gershgorin row sums bound lambda_max from above; in the 19-ball
/// lattice they overestimate it 1.7 times, and much more where a contact with a heavy rigid body
/// is counted through its conservative row. Lanczos iteration (largest_eigenvalue) finds
/// lambda_max itself.
class MassScaledStiffness {
public:
  /// One node per ball, with its mass and (isotropic) moment of inertia.
  explicit MassScaledStiffness(const Particles& p);

  /// A rigid body: mass, moments of inertia about its axis (unit vector) and across it. Returns
  /// its node index.
  std::size_t add_rigid_body(double mass, double axial, double transverse, const Vec3& axis);

  /// One spring set (see the class comment); kt, kb are 0 for a contact.
  void add_springs(std::size_t a,
                   std::size_t b,
                   const Vec3& n,
                   const Vec3& ra,
                   const Vec3& rb,
                   double kn,
                   double ks,
                   double kt = 0.0,
                   double kb = 0.0);

  /// Every bond of `b` at its current geometry (positions of `p`): normal and shear at the bond's
  /// contact point, twist and bending from its section. As in compute_stable_time_step, a face
  /// bond's pair may also meet as a plain contact with kn, ks: the larger stiffness is taken.
  void add_bonds(const Particles& p,
                 const Bonds& b,
                 const std::vector<BondType>& types,
                 double contact_kn,
                 double contact_ks);

  std::size_t n_nodes() const { return nodes_.size(); }
  std::size_t size() const { return 6 * nodes_.size(); }
  std::size_t n_spring_sets() const { return springs_.size(); }

  /// y = A x (both of size()).
  void apply(const std::vector<double>& x, std::vector<double>& y) const;

private:
  struct Node {
    double inv_sqrt_mass;
    double inv_sqrt_axial, inv_sqrt_transverse; ///< rotation, about the axis and across it
    Vec3 axis;
  };
  struct SpringSet {
    std::uint32_t a, b;
    Vec3 n, ra, rb;
    double kn, ks, kt, kb;
  };
  /// M^-1/2 applied to the rotation part of a node's dofs (and to a torque).
  static Vec3 scale_rotation(const Node& node, const Vec3& v) {
    const Vec3 along = node.axis * v.dot(node.axis);
    return along * node.inv_sqrt_axial + (v - along) * node.inv_sqrt_transverse;
  }

  std::vector<Node> nodes_;
  std::vector<SpringSet> springs_;
};

/// The largest eigenvalue of A by Lanczos iteration (common/lanczos.h).
using fdem::EigenvalueEstimate;

/// Iterates until the residual falls below `tolerance` times theta, or `max_iterations`.
EigenvalueEstimate largest_eigenvalue(const MassScaledStiffness& A,
                                      unsigned max_iterations = 150,
                                      double tolerance = 1e-3);

/// Sets s.damped_limit, the stable step of central differences with PFC's local damping alpha
/// (F_d = -alpha |F| sign(v)):
///   dt_crit = 2 / sqrt((1 + alpha) lambda_max),
/// lambda_max from largest_eigenvalue(A).upper() (capped by the Gershgorin bound of `s`, an upper
/// bound on it). The factor 1 + alpha: in the highest mode the displacement and the velocity of
/// the step before keep one sign (both alternate every step), so the damping term always adds to
/// the restoring force, as a stiffness (1 + alpha) k. Undamped (alpha = 0) it is the usual
/// 2 / omega_max. A must hold the same assembly, its possible contacts included.
void find_damped_limit(StableTimeStep& s, const MassScaledStiffness& A, double local_damping);

/// find_damped_limit, then takes the limit as the stable step (s.lanczos; the Gershgorin bound's
/// stays in s.gershgorin_critical).
void refine_with_lanczos(StableTimeStep& s, const MassScaledStiffness& A, double local_damping);

} // namespace fdem::dem
