#include "dem/bolt_assembly.h"

#include "dem/local_damping.h"

#include <algorithm>
#include <cmath>

namespace fdem::dem {

double contact_gershgorin_row(
    double kn, double ks, double m_i, double I_i, double r_i, double m_j, double I_j, double r_j) {
  // A spring k along the unit vector t between the contact points moves with
  // a = [t, r_i x t, -t, -(r_j x t)] (translation and rotation of i, then of j), K = k a a^T.
  // |a_c| <= 1 for a translation, <= r for a rotation, and the three components of a vector sum
  // to at most sqrt(3) times its length.
  const double s3 = std::sqrt(3.0);
  const double k = kn + 2.0 * ks;
  const double translation = k * s3 *
                             (1.0 / m_i + r_i / std::sqrt(m_i * I_i) + 1.0 / std::sqrt(m_i * m_j) +
                              r_j / std::sqrt(m_i * I_j));
  const double rotation = k * r_i * s3 *
                          (1.0 / std::sqrt(I_i * m_i) + r_i / I_i + 1.0 / std::sqrt(I_i * m_j) +
                           r_j / std::sqrt(I_i * I_j));
  return std::max(translation, rotation);
}

BoltAssembly::BoltAssembly(const RigidBolt& bolt,
                           const Inertia& inertia,
                           const LinearContactCoefficients& contact,
                           const Particles& p,
                           std::vector<double> shank_reach)
    : bolt_(bolt)
    , axis0_(bolt.axis)
    , inertia_(inertia)
    , law_(contact)
    , reach_(std::move(shank_reach)) {
  if (reach_.empty())
    reach_ = p.radius;
  find_candidates(p);
}

void BoltAssembly::find_candidates(const Particles& p) {
  double rmax = 0.0;
  for (double r : p.radius)
    rmax = std::max(rmax, r);
  const double reach = std::max(bolt_.washer_radius, bolt_.radius) + 3.0 * rmax;
  std::vector<std::uint32_t> balls;
  std::vector<double> fs;
  std::size_t old = 0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const Vec3 x = Vec3::load(&p.x[3 * q]);
    if (bolt_.radial_distance(x) > reach ||
        std::abs(bolt_.height_of(x)) > bolt_.half_length + reach)
      continue;
    while (old < balls_.size() && balls_[old] < q)
      ++old;
    balls.push_back(static_cast<std::uint32_t>(q));
    for (int c = 0; c < 9; ++c)
      fs.push_back(old < balls_.size() && balls_[old] == q ? fs_[9 * old + c] : 0.0);
  }
  balls_.swap(balls);
  fs_.swap(fs);
  since_rebuild_ = 0;
}

void BoltAssembly::add_contact_forces(Particles& p, double dt) {
  if (++since_rebuild_ >= rebuild_every)
    find_candidates(p);
  const double kn = law_.coefficients().kn, ks = law_.coefficients().ks;
  force_ = {};
  torque_ = {};
  force_by_plate_ = {};
  n_shank_ = n_washer_ = 0;
  updates_ += balls_.size() * (bolt_.washer_radius > 0.0 ? 3 : 1);
  for (std::size_t c = 0; c < balls_.size(); ++c) {
    const std::uint32_t q = balls_[c];
    const Vec3 x = Vec3::load(&p.x[3 * q]), v = Vec3::load(&p.v[3 * q]),
               w = Vec3::load(&p.w[3 * q]);
    const double R = p.radius[q];
    Vec3& from_plate = force_by_plate_[plate_.empty() ? 0 : (plate_[q] != 0)];
    const auto apply = [&](const BoltContactUpdate& u) {
      if (!u.ball.touching)
        return false;
      u.ball.force_i.add_to(&p.f[3 * q]);
      u.ball.torque_i.add_to(&p.t[3 * q]);
      force_ += u.force_on_bolt;
      from_plate += u.force_on_bolt;
      torque_ += u.torque_on_bolt;
      return true;
    };
    Vec3 fs = Vec3::load(&fs_[9 * c]);
    n_shank_ += apply(bolt_contact(law_, bolt_, x, reach_[q], v, w, dt, kn, ks, fs));
    fs.store(&fs_[9 * c]);
    if (bolt_.washer_radius > 0.0)
      for (int s = 0; s < 2; ++s) {
        Vec3 fw = Vec3::load(&fs_[9 * c + 3 + 3 * s]);
        n_washer_ +=
            apply(washer_contact(law_, bolt_, s == 0 ? 1 : -1, x, R, v, w, dt, kn, ks, fw));
        fw.store(&fs_[9 * c + 3 + 3 * s]);
      }
  }
}

void BoltAssembly::advance(double dt, double alpha) {
  // Translation: as a ball, per component with local damping.
  const double F[3] = {force_.x, force_.y, force_.z};
  double v[3] = {bolt_.velocity.x, bolt_.velocity.y, bolt_.velocity.z};
  for (int d = 0; d < 3; ++d)
    v[d] += dt * locally_damped(F[d], v[d], alpha) / inertia_.mass;
  bolt_.velocity = {v[0], v[1], v[2]};
  bolt_.centre += bolt_.velocity * dt;
  // Rotation: the damped moment through the inverse of the inertia tensor
  // I = I_t (1 - a a^T) + I_a a a^T (a the axis); the gyroscopic term is left out (the bolt turns
  // slowly in a quasi-static test).
  const Vec3& a = bolt_.axis;
  const double M[3] = {torque_.x, torque_.y, torque_.z};
  const double w[3] = {bolt_.angular_velocity.x, bolt_.angular_velocity.y,
                       bolt_.angular_velocity.z};
  Vec3 Md;
  double* md = &Md.x;
  for (int d = 0; d < 3; ++d)
    md[d] = locally_damped(M[d], w[d], alpha);
  const Vec3 along = a * Md.dot(a);
  bolt_.angular_velocity +=
      ((Md - along) * (1.0 / inertia_.transverse) + along * (1.0 / inertia_.axial)) * dt;
  const Vec3 axis = a + bolt_.angular_velocity.cross(a) * dt;
  bolt_.axis = axis * (1.0 / axis.norm());
}

double BoltAssembly::kinetic_energy() const {
  const Vec3& w = bolt_.angular_velocity;
  const double wa = w.dot(bolt_.axis);
  return 0.5 * inertia_.mass * bolt_.velocity.norm2() +
         0.5 * (inertia_.axial * wa * wa + inertia_.transverse * (w.norm2() - wa * wa));
}

void BoltAssembly::save_state(StateArchive& a, const std::string& prefix) const {
  const RigidBolt& b = bolt_;
  std::vector<double> motion;
  for (const Vec3* v : {&b.centre, &b.velocity, &b.angular_velocity, &b.axis, &force_, &torque_,
                        &force_by_plate_[0], &force_by_plate_[1]})
    motion.insert(motion.end(), {v->x, v->y, v->z});
  a.put(prefix + ".motion", motion);
  a.put(prefix + ".counts",
        std::vector<std::uint64_t>{n_shank_, n_washer_, since_rebuild_, updates_});
  a.put(prefix + ".candidates", balls_);
  a.put(prefix + ".shear_forces", fs_);
}

void BoltAssembly::restore_state(const StateArchive& a, const std::string& prefix) {
  std::vector<double> motion;
  std::vector<std::uint64_t> counts;
  a.get(prefix + ".motion", motion, 24);
  a.get(prefix + ".counts", counts, 4);
  std::vector<std::uint32_t> balls;
  a.get(prefix + ".candidates", balls);
  for (std::uint32_t q : balls)
    if (q >= reach_.size())
      throw StateMismatch("checkpoint: " + prefix + " names ball " + std::to_string(q) + " of " +
                          std::to_string(reach_.size()));
  a.get(prefix + ".shear_forces", fs_, 9 * balls.size());
  balls_ = std::move(balls);
  RigidBolt& b = bolt_;
  Vec3* targets[] = {&b.centre, &b.velocity, &b.angular_velocity, &b.axis,
                     &force_,   &torque_,    &force_by_plate_[0], &force_by_plate_[1]};
  for (std::size_t k = 0; k < 8; ++k)
    *targets[k] = Vec3::load(&motion[3 * k]);
  n_shank_ = counts[0];
  n_washer_ = counts[1];
  since_rebuild_ = static_cast<unsigned>(counts[2]);
  updates_ = counts[3];
}

void BoltAssembly::scale_inertia(double factor) {
  inertia_.mass *= factor;
  inertia_.axial *= factor;
  inertia_.transverse *= factor;
}

double BoltAssembly::tilt() const {
  return std::acos(std::clamp(bolt_.axis.dot(axis0_), -1.0, 1.0));
}

namespace {
// The contacts a ball can have at the start: the shank if it stands within R of touching it, a
// washer if it stands within R of touching its face (the outer layers under the rings).
struct PossibleContacts {
  bool shank = false;
  int washer_side = 0; ///< +1, -1, or 0 for none
};
PossibleContacts
possible_contacts(const RigidBolt& bolt, const Vec3& x, double radius, double reach) {
  const double R = std::max(radius, reach);
  const double r = bolt.radial_distance(x), h = bolt.height_of(x);
  PossibleContacts c;
  c.shank = r < bolt.radius + reach + radius;
  if (bolt.washer_radius > 0.0 && r <= bolt.washer_radius + R &&
      std::abs(h) > bolt.half_length - 2.0 * R)
    c.washer_side = h > 0.0 ? 1 : -1;
  return c;
}
} // namespace

std::size_t BoltAssembly::add_contact_springs(const Particles& p, MassScaledStiffness& A) const {
  const double kn = law_.coefficients().kn, ks = law_.coefficients().ks;
  const std::size_t bolt =
      A.add_rigid_body(inertia_.mass, inertia_.axial, inertia_.transverse, bolt_.axis);
  for (auto q : balls_) {
    const Vec3 x = Vec3::load(&p.x[3 * q]);
    const PossibleContacts c = possible_contacts(bolt_, x, p.radius[q], reach_[q]);
    if (c.shank) {
      // As bolt_contact: the ball (its reach towards the shank) against a ball of the shank's
      // radius on the axis, the contact point between them.
      const Vec3 d = bolt_.axis_point_near(x) - x;
      const double L = d.norm();
      const Vec3 n = d * (1.0 / L);
      const double a = 0.5 * (L + reach_[q] - bolt_.radius);
      A.add_springs(q, bolt, n, n * a, x + n * a - bolt_.centre, kn, ks);
    }
    if (c.washer_side != 0) {
      // Normal along the axis, towards the face; the contact point a radius in front of the ball.
      const Vec3 n = bolt_.axis * double(c.washer_side);
      const Vec3 ra = n * p.radius[q];
      A.add_springs(q, bolt, n, ra, x + ra - bolt_.centre, kn, ks);
    }
  }
  return bolt;
}

double BoltAssembly::add_gershgorin_rows(const Particles& p, std::vector<double>& ball_rows) const {
  const double kn = law_.coefficients().kn, ks = law_.coefficients().ks;
  const double m_b = inertia_.mass, I_b = std::min(inertia_.axial, inertia_.transverse);
  const double r_b = std::hypot(std::max(bolt_.washer_radius, bolt_.radius), bolt_.half_length);
  double bolt_row = 0.0;
  for (auto q : balls_) {
    const double m = p.mass[q], I = p.inertia[q], R = std::max(p.radius[q], reach_[q]);
    const PossibleContacts c =
        possible_contacts(bolt_, Vec3::load(&p.x[3 * q]), p.radius[q], reach_[q]);
    const int n = int(c.shank) + int(c.washer_side != 0);
    if (n == 0)
      continue;
    ball_rows[q] += n * contact_gershgorin_row(kn, ks, m, I, R, m_b, I_b, r_b);
    bolt_row += n * contact_gershgorin_row(kn, ks, m_b, I_b, r_b, m, I, R);
  }
  return bolt_row;
}

} // namespace fdem::dem
