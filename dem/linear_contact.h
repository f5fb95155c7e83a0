#pragma once

#include "dem/contact_kinematics.h"
#include "dem/vec3.h"

#include <algorithm>
#include <cmath>

namespace fdem::dem {

/// Coefficients of the linear frictional contact (PFC's linear model without dashpots). These are
/// the defaults for any pair that comes to touch; a pair whose bond broke keeps its bond's kn A and
/// ks A (its interface is as stiff in compression as before, and the stable step stays valid).
struct LinearContactCoefficients {
  double kn = 0.0;       ///< normal stiffness, N/m
  double ks = 0.0;       ///< shear stiffness, N/m
  double friction = 0.5; ///< Coulomb coefficient mu
};

struct ContactUpdate {
  Vec3 force_i, torque_i, torque_j;
  bool touching = false;
  bool sliding = false;
};

/// Linear frictional contact between two unbonded balls: no tension, normal force kn times the
/// overlap, incremental shear force ks times the tangential relative displacement at the contact
/// point, capped at mu Fn (sliding). `fs` (force on i) is the contact's state and is reset when
/// the balls separate. kn and ks are per pair; the friction coefficient is the model's.
class LinearContactModel {
public:
  explicit LinearContactModel(const LinearContactCoefficients& c)
      : c_(c) {}
  const LinearContactCoefficients& coefficients() const { return c_; }

  ContactUpdate update(const PairState& pair, double dt, double kn, double ks, Vec3& fs) const {
    ContactUpdate u;
    const double L = (pair.xj - pair.xi).norm();
    const double overlap = pair.Ri + pair.Rj - L;
    if (overlap <= 0.0 || L <= 0.0) {
      fs = Vec3{};
      return u;
    }
    u.touching = true;
    const ContactKinematics k = contact_kinematics(pair, dt);
    rotate_into_plane(fs, k.n);
    fs += k.dus * ks;
    const double fn = kn * overlap; // compressive
    const double limit = c_.friction * fn;
    const double fs_mag = fs.norm();
    if (fs_mag > limit) {
      fs = fs * (limit / fs_mag);
      u.sliding = true;
    }
    u.force_i = fs - k.n * fn;
    u.torque_i = k.ri.cross(u.force_i);
    u.torque_j = k.rj.cross(-u.force_i);
    return u;
  }

private:
  LinearContactCoefficients c_;
};

} // namespace fdem::dem
