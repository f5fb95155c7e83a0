#include "dem/bonded_particle_simulation.h"

#include "dem/local_damping.h"
#include "dem/parallel_bond_block.h"
#include "dem/simd.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <omp.h>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fdem::dem {

namespace {
// Elastic energy of one bond's springs: normal, shear, twist, bending, from the undamaged
// springs' forces; a softening bond (damage d) keeps (1 - d) of it, of the normal spring only in
// tension.
FDEM_INLINE double bond_energy(
    const BondType& t, double fn, const Vec3& fs, double mt, const Vec3& mb, double damage) {
  double e = 0.5 * fs.norm2() / t.ks_area;
  if (t.ks_polar > 0.0)
    e += 0.5 * mt * mt / t.ks_polar;
  if (t.kn_inertia > 0.0)
    e += 0.5 * mb.norm2() / t.kn_inertia;
  const double en = 0.5 * fn * fn / t.kn_area;
  const double q = 1.0 - damage;
  return q * e + (fn > 0.0 ? q : 1.0) * en;
}
} // namespace

BondedParticleSimulation::BondedParticleSimulation(Particles particles,
                                                   Bonds bonds,
                                                   std::vector<BondType> types,
                                                   const SimulationSettings& settings)
    : p_(std::move(particles))
    , b_(std::move(bonds))
    , types_(std::move(types))
    , settings_(settings)
    , bond_model_(settings.beta) {
  if (settings_.contact)
    contact_model_.emplace(*settings_.contact);
  const std::size_t N = p_.size(), M = b_.size();
  group_of_.assign(N, no_group);
  // the laminae serve the lattice's bond classes, built before; the engine needs none
  std::vector<std::uint8_t>().swap(p_.lamina);
  if (!b_.weight.empty()) {
    if (b_.weight.size() != M)
      throw std::invalid_argument("BondedParticleSimulation: " + std::to_string(b_.weight.size()) +
                                  " bond weights for " + std::to_string(M) + " bonds");
    for (std::size_t k = 0; k < M; ++k)
      if (!(b_.weight[k] > 0.0 && b_.weight[k] <= 1.0))
        throw std::invalid_argument("BondedParticleSimulation: bond " + std::to_string(k) +
                                    " has weight " + std::to_string(b_.weight[k]) +
                                    ", not in (0, 1]");
  }
  // Only bonds that can soften keep a damage (a brittle bond is intact or broken: its state).
  const bool softening =
      settings_.bond_law ||
      std::any_of(types_.begin(), types_.end(), [](const BondType& t) { return t.softens; });
  if (!b_.damage.empty() && b_.damage.size() != M)
    throw std::invalid_argument("BondedParticleSimulation: " + std::to_string(b_.damage.size()) +
                                " bond damages for " + std::to_string(M) + " bonds");
  if (softening)
    b_.damage.resize(M, 0.0);
  else
    std::vector<double>().swap(b_.damage);
  if (b_.length0.size() != M)
    throw std::invalid_argument("BondedParticleSimulation: " + std::to_string(b_.length0.size()) +
                                " bond reference lengths for " + std::to_string(M) + " bonds");
  // A regular lattice gives every bond of a type one reference length (its offset's): kept per
  // type, 8 bytes a bond less. Any bond whose length differs from its type's first by one bit
  // keeps the array.
  type_length0_.assign(types_.size(), -1.0);
  bool one_length = true;
  for (std::size_t k = 0; k < M && one_length; ++k) {
    double& L0 = type_length0_.at(b_.type[k]);
    if (L0 < 0.0)
      L0 = b_.length0[k];
    one_length = std::memcmp(&L0, &b_.length0[k], sizeof L0) == 0;
  }
  if (one_length)
    std::vector<double>().swap(b_.length0);
  else
    std::vector<double>().swap(type_length0_);
  colour_bonds();

  for (std::size_t k = 0; k < M; ++k)
    if (b_.state[k] != BondState::intact)
      ++n_broken_;
  if (contact_model_) {
    // CSR of bonds per particle (which bonds a ball has: the contact search asks).
    bond_offsets_.assign(N + 1, 0);
    for (std::size_t k = 0; k < M; ++k) {
      ++bond_offsets_[b_.i[k] + 1];
      ++bond_offsets_[b_.j[k] + 1];
    }
    for (std::size_t q = 0; q < N; ++q)
      bond_offsets_[q + 1] += bond_offsets_[q];
    bond_entries_.assign(bond_offsets_[N], 0);
    std::vector<std::uint32_t> fill(bond_offsets_.begin(), bond_offsets_.end() - 1);
    for (std::size_t k = 0; k < M; ++k) {
      bond_entries_[fill[b_.i[k]]++] = static_cast<std::uint32_t>(2 * k);
      bond_entries_[fill[b_.j[k]]++] = static_cast<std::uint32_t>(2 * k + 1);
    }
    rebuild_contact_candidates();
  }
}

namespace {
/// Greedy edge colouring in bond order: each bond takes the lowest colour that neither of its
/// balls has yet. At most 2 (max bonds per ball) - 1 colours. Returns the colour count.
std::size_t
colour_greedily(std::size_t n_particles, const Bonds& b, std::vector<std::uint8_t>& colour) {
  std::vector<std::uint64_t> used(n_particles, 0);
  colour.resize(b.size());
  std::size_t n_colours = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const std::uint64_t taken = used[b.i[k]] | used[b.j[k]];
    if (taken == ~std::uint64_t(0))
      throw std::invalid_argument("bond colouring: balls " + std::to_string(b.i[k]) + " and " +
                                  std::to_string(b.j[k]) +
                                  " have 64 colours taken (more than 32 bonds per ball)");
    const auto c = static_cast<std::size_t>(__builtin_ctzll(~taken));
    colour[k] = static_cast<std::uint8_t>(c);
    used[b.i[k]] |= std::uint64_t(1) << c;
    used[b.j[k]] |= std::uint64_t(1) << c;
    n_colours = std::max(n_colours, c + 1);
  }
  return n_colours;
}

/// The bonds grouped by colour, in their old order within a colour (a stable counting sort);
/// `offsets` gets each colour's first position.
std::vector<std::size_t> order_by_colour(const std::vector<std::uint8_t>& colour,
                                         std::size_t n_colours,
                                         std::vector<std::size_t>& offsets) {
  offsets.assign(n_colours + 1, 0);
  for (const std::uint8_t c : colour)
    ++offsets[c + 1];
  for (std::size_t c = 0; c < n_colours; ++c)
    offsets[c + 1] += offsets[c];
  std::vector<std::size_t> order(colour.size()), fill(offsets.begin(), offsets.end() - 1);
  for (std::size_t k = 0; k < colour.size(); ++k)
    order[fill[colour[k]]++] = k;
  return order;
}
} // namespace

std::vector<std::size_t> BondedParticleSimulation::bond_order(std::size_t n_particles,
                                                              const Bonds& bonds) {
  std::vector<std::uint8_t> colour;
  const std::size_t n_colours = colour_greedily(n_particles, bonds, colour);
  std::vector<std::size_t> offsets;
  return order_by_colour(colour, n_colours, offsets);
}

void BondedParticleSimulation::colour_bonds() {
  std::vector<std::uint8_t> colour;
  const std::size_t n_colours = colour_greedily(p_.size(), b_, colour);
  b_.reorder(order_by_colour(colour, n_colours, colour_offsets_));
  // Each colour's bonds in fixed blocks (the unit of parallel work and of the energy sum).
  colour_first_block_.assign(n_colours + 1, 0);
  for (std::size_t c = 0; c < n_colours; ++c)
    colour_first_block_[c + 1] =
        colour_first_block_[c] +
        (colour_offsets_[c + 1] - colour_offsets_[c] + bond_block - 1) / bond_block;
  block_energy_.assign(colour_first_block_.back(), 0.0);
}

std::size_t BondedParticleSimulation::add_boundary_group(BoundaryGroup g) {
  const std::size_t k = groups_.size();
  if (k >= no_group)
    throw std::invalid_argument("BondedParticleSimulation::add_boundary_group: " +
                                std::to_string(no_group) + " groups at most");
  for (auto q : g.particles)
    group_of_[q] = static_cast<std::uint16_t>(k);
  groups_.push_back(std::move(g));
  held_fresh_ = false;
  return k;
}

void BondedParticleSimulation::refresh_held_bonds() {
  if (!settings_.skip_held_bonds || settings_.bond_law)
    return;
  const auto rigid = [](const BoundaryGroup& g) {
    return g.dofs == prescribe_all && g.angular_velocity.x == 0.0 && g.angular_velocity.y == 0.0 &&
           g.angular_velocity.z == 0.0;
  };
  bool changed = !held_fresh_, any_rigid = false;
  rigid_groups_.resize(groups_.size(), 2); // a new group: neither, so changed
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const std::uint8_t r = rigid(groups_[g]) ? 1 : 0;
    changed |= r != rigid_groups_[g];
    rigid_groups_[g] = r;
    any_rigid |= r != 0;
  }
  if (!changed)
    return;
  std::vector<std::uint64_t>().swap(held_);
  n_held_skipped_ = 0;
  held_fresh_ = true;
  if (!any_rigid)
    return;
  const std::size_t M = b_.size();
  std::vector<std::uint64_t> held((M + 63) / 64, 0);
  bool any_held = false, moving = false;
  for (std::size_t k = 0; k < M; ++k) {
    const std::uint32_t i = b_.i[k], j = b_.j[k];
    const std::uint16_t g = group_of_[i];
    if (g == no_group || g != group_of_[j] || !rigid_groups_[g] ||
        b_.state[k] != BondState::intact || b_.mt[k] != 0.0 ||
        (!b_.damage.empty() && b_.damage[k] != 0.0))
      continue;
    bool at_rest = true;
    for (int d = 0; d < 3; ++d)
      at_rest = at_rest && b_.fs[3 * k + d] == 0.0 && b_.mb[3 * k + d] == 0.0;
    const double L = (Vec3::load(&p_.x[3 * j]) - Vec3::load(&p_.x[3 * i])).norm();
    const double L0 = bond_length0(k);
    if (!at_rest || !(std::abs(L - L0) <= 1e-9 * L0))
      continue;
    // this step's update moves the springs by the balls' relative motion over the last step:
    // none only if the group's kick has already made the two balls' velocities its own
    bool still = true;
    for (int d = 0; d < 3; ++d)
      still = still && p_.v[3 * i + d] == p_.v[3 * j + d] && p_.w[3 * i + d] == 0.0 &&
              p_.w[3 * j + d] == 0.0;
    if (!still) {
      moving = true; // at rest but not yet still: looked at again at the next step
      continue;
    }
    held[k >> 6] |= std::uint64_t(1) << (k & 63);
    any_held = true;
  }
  held_fresh_ = !moving;
  if (!any_held)
    return;
  held_ = std::move(held);
  // the runs the bond loop skips: its units of simd::lanes bonds from each block's start
  constexpr std::size_t L = simd::lanes;
  for (std::size_t c = 0; c + 1 < colour_offsets_.size(); ++c) {
    const std::size_t k1 = colour_offsets_[c + 1];
    for (std::size_t k0 = colour_offsets_[c]; k0 < k1; k0 += bond_block)
      for (std::size_t k = k0; k < std::min(k1, k0 + bond_block); k += L) {
        const std::size_t e = std::min({k + L, k1, k0 + bond_block});
        if (all_held(k, e))
          n_held_skipped_ += e - k;
      }
  }
}

bool BondedParticleSimulation::all_held(std::size_t k, std::size_t e) const {
  for (; k < e; ++k)
    if (!((held_[k >> 6] >> (k & 63)) & 1u))
      return false;
  return true;
}

void BondedParticleSimulation::save_state(StateArchive& a, const std::string& prefix) const {
  const auto n = [&](const char* name) { return prefix + "." + name; };
  a.put(n("x"), p_.x);
  a.put(n("v"), p_.v);
  a.put(n("w"), p_.w);
  a.put(n("f"), p_.f);
  a.put(n("t"), p_.t);
  a.put(n("bond_i"), b_.i);
  a.put(n("bond_j"), b_.j);
  std::vector<std::uint8_t> state(b_.size());
  for (std::size_t k = 0; k < b_.size(); ++k)
    state[k] = static_cast<std::uint8_t>(b_.state[k]);
  a.put(n("bond_state"), state);
  a.put(n("bond_fs"), b_.fs);
  a.put(n("bond_mt"), b_.mt);
  a.put(n("bond_mb"), b_.mb);
  a.put(n("bond_damage"), b_.damage);
  a.put(n("contacts_i"), contacts_i_);
  a.put(n("contacts_j"), contacts_j_);
  a.put(n("contacts_fs"), contacts_fs_);
  a.put(n("contacts_kn"), contacts_kn_);
  a.put(n("contacts_ks"), contacts_ks_);
  a.put(n("x_at_rebuild"), x_at_rebuild_);
  a.put(n("v_prev"), v_prev_);
  a.put(n("w_prev"), w_prev_);
  a.put(n("block_energy"), block_energy_);
  std::vector<double> groups;
  for (const BoundaryGroup& g : groups_)
    groups.insert(groups.end(), {g.velocity.x, g.velocity.y, g.velocity.z, g.angular_velocity.x,
                                 g.angular_velocity.y, g.angular_velocity.z});
  a.put(n("group_velocities"), groups);
  a.put(n("counts"), std::vector<std::uint64_t>{step_, n_broken_, n_touching_, bond_updates_,
                                                contact_updates_, bodies_.size()});
  a.put(n("strain_energy"), strain_energy_);
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    bodies_[k]->save_state(a, prefix + ".body" + std::to_string(k));
}

void BondedParticleSimulation::restore_state(const StateArchive& a, const std::string& prefix) {
  const auto n = [&](const char* name) { return prefix + "." + name; };
  const std::size_t N = p_.size(), M = b_.size();
  if (a.get<std::uint32_t>(n("bond_i")) != b_.i || a.get<std::uint32_t>(n("bond_j")) != b_.j)
    throw StateMismatch(
        "checkpoint: its bonds (" + std::to_string(a.get<std::uint32_t>(n("bond_i")).size()) +
        ") are not this model's (" + std::to_string(M) + "): another scene or another lattice");
  std::vector<std::uint64_t> counts;
  a.get(n("counts"), counts, 6);
  if (counts[5] != bodies_.size())
    throw StateMismatch("checkpoint: " + std::to_string(counts[5]) + " bodies, this model has " +
                        std::to_string(bodies_.size()));
  a.get(n("x"), p_.x, 3 * N);
  a.get(n("v"), p_.v, 3 * N);
  a.get(n("w"), p_.w, 3 * N);
  a.get(n("f"), p_.f, 3 * N);
  a.get(n("t"), p_.t, 3 * N);
  const auto& state = a.get<std::uint8_t>(n("bond_state"));
  if (state.size() != M)
    throw StateMismatch("checkpoint: bond_state has " + std::to_string(state.size()) +
                        " entries, this model " + std::to_string(M));
  for (std::size_t k = 0; k < M; ++k) {
    if (state[k] > 2)
      throw StateMismatch("checkpoint: bond_state[" + std::to_string(k) +
                          "] = " + std::to_string(state[k]) + ", expected 0..2");
    b_.state[k] = static_cast<BondState>(state[k]);
  }
  a.get(n("bond_fs"), b_.fs, 3 * M);
  a.get(n("bond_mt"), b_.mt, M);
  a.get(n("bond_mb"), b_.mb, 3 * M);
  a.get(n("bond_damage"), b_.damage, b_.damage.size());
  a.get(n("contacts_i"), contacts_i_);
  contacts_indexed_ = false;
  const std::size_t C = contacts_i_.size();
  a.get(n("contacts_j"), contacts_j_, C);
  for (std::size_t c = 0; c < C; ++c)
    if (contacts_i_[c] >= N || contacts_j_[c] >= N)
      throw StateMismatch("checkpoint: contact " + std::to_string(c) + " names a ball past " +
                          std::to_string(N));
  a.get(n("contacts_fs"), contacts_fs_, 3 * C);
  a.get(n("contacts_kn"), contacts_kn_, C);
  a.get(n("contacts_ks"), contacts_ks_, C);
  a.get(n("x_at_rebuild"), x_at_rebuild_, contact_model_ ? 3 * N : 0);
  a.get(n("v_prev"), v_prev_);
  a.get(n("w_prev"), w_prev_, v_prev_.size());
  if (!v_prev_.empty() && v_prev_.size() != 3 * N)
    throw StateMismatch("checkpoint: v_prev does not fit the balls");
  a.get(n("block_energy"), block_energy_, block_energy_.size());
  std::vector<double> groups;
  a.get(n("group_velocities"), groups, 6 * groups_.size());
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    groups_[g].velocity = Vec3::load(&groups[6 * g]);
    groups_[g].angular_velocity = Vec3::load(&groups[6 * g + 3]);
  }
  step_ = counts[0];
  n_broken_ = counts[1];
  n_touching_ = counts[2];
  bond_updates_ = counts[3];
  contact_updates_ = counts[4];
  strain_energy_ = a.get_double(n("strain_energy"));
  new_breaks_.clear();
  held_fresh_ = false;
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    bodies_[k]->restore_state(a, prefix + ".body" + std::to_string(k));
}

void BondedParticleSimulation::step() {
  // update_velocities() and update_positions() in one pass over the balls: a ball's drift needs
  // only its own kick, so the arithmetic is theirs, with one parallel sweep fewer.
  compute_forces();
  keep_previous_velocities();
  const std::size_t N = p_.size();
  const int T = std::max(1, settings_.threads);
  bool finite = true;
  double max_move2 = 0.0;
#pragma omp parallel for schedule(static) num_threads(T) reduction(&& : finite) \
    reduction(max : max_move2)
  for (std::size_t q = 0; q < N; ++q) {
    const bool kicked = kick(q, q + 1);
    finite = drift(q, q + 1, max_move2) && kicked && finite;
  }
  if (!finite)
    report_non_finite();
  finish_step(max_move2);
}

void BondedParticleSimulation::keep_previous_velocities() {
  if (settings_.track_energy) {
    v_prev_ = p_.v;
    w_prev_ = p_.w;
  }
}

void BondedParticleSimulation::compute_forces() {
  refresh_held_bonds();
  bond_updates_ += b_.size() - n_broken_ - n_held_skipped_;
  compute_bond_forces();
  if (contact_model_)
    compute_contact_forces();
  for (auto* body : bodies_)
    body->add_contact_forces(p_, settings_.time_step);
}

void BondedParticleSimulation::update_velocities() {
  keep_previous_velocities();
  const std::size_t N = p_.size();
  const int T = std::max(1, settings_.threads);
  bool finite = true;
#pragma omp parallel for schedule(static) num_threads(T) reduction(&& : finite)
  for (std::size_t q = 0; q < N; ++q)
    finite = kick(q, q + 1) && finite;
  if (!finite)
    report_non_finite();
}

void BondedParticleSimulation::update_positions() {
  const std::size_t N = p_.size();
  const int T = std::max(1, settings_.threads);
  bool finite = true;
  double max_move2 = 0.0;
#pragma omp parallel for schedule(static) num_threads(T) reduction(&& : finite) \
    reduction(max : max_move2)
  for (std::size_t q = 0; q < N; ++q)
    finite = drift(q, q + 1, max_move2) && finite;
  if (!finite)
    report_non_finite();
  finish_step(max_move2);
}

void BondedParticleSimulation::finish_step(double max_move2) {
  if (contact_model_ && settings_.max_over_partners)
    settings_.max_over_partners(&max_move2, 1);
  rebuild_if_moved(max_move2);
  for (auto* body : bodies_)
    body->advance(settings_.time_step, settings_.local_damping);
  ++step_;
}

template <bool energy, bool weighted, bool plugged>
FDEM_INLINE double BondedParticleSimulation::update_bond(std::size_t k,
                                                         std::vector<BondBreak>& broken) {
  const double dt = settings_.time_step;
  const double* x = p_.x.data();
  const double* v = p_.v.data();
  const double* w = p_.w.data();
  const double* R = p_.radius.data();
  double* f = p_.f.data();
  double* torque = p_.t.data();
  const std::uint32_t i = b_.i[k], j = b_.j[k];
  Vec3 fs = Vec3::load(&b_.fs[3 * k]);
  Vec3 mb = Vec3::load(&b_.mb[3 * k]);
  double mt = b_.mt[k];
  const PairState pair{Vec3::load(x + 3 * i),
                       Vec3::load(x + 3 * j),
                       R[i],
                       R[j],
                       Vec3::load(v + 3 * i),
                       Vec3::load(v + 3 * j),
                       Vec3::load(w + 3 * i),
                       Vec3::load(w + 3 * j)};
  const BondType& t = types_[b_.type[k]];
  // the damage is written only where it changes (a softening or breaking bond); brittle bonds
  // keep none (their state says all)
  double no_damage = 0.0;
  double& damage = b_.damage.empty() ? no_damage : b_.damage[k];
  const BondUpdate u =
      plugged ? settings_.bond_law->update(t, bond_length0(k), pair, dt, fs, mt, mb, damage)
              : bond_model_.update(t, bond_length0(k), pair, dt, fs, mt, mb, damage);
  fs.store(&b_.fs[3 * k]);
  mb.store(&b_.mb[3 * k]);
  b_.mt[k] = mt;
  // A weighted bond (the bridging domain's overlap) passes on its weight's share of what its
  // springs carry; its state above, and so its breakage, is the unweighted springs'.
  const double wk = weighted ? b_.weight[k] : 1.0;
  const Vec3 force_i = weighted ? u.force_i * wk : u.force_i;
  // No other bond of this colour touches i or j: no race, and each ball sums its bonds in
  // colour order whatever the thread count.
  force_i.add_to(f + 3 * i);
  (-force_i).add_to(f + 3 * j);
  (weighted ? u.torque_i * wk : u.torque_i).add_to(torque + 3 * i);
  (weighted ? u.torque_j * wk : u.torque_j).add_to(torque + 3 * j);
  if (u.state != BondState::intact) {
    b_.state[k] = u.state;
    broken.push_back({k, step_ + 1, u.state});
    return 0.0;
  }
  return energy ? wk * bond_energy(t, u.spring_normal_force, fs, mt, mb, damage) : 0.0;
}

template <bool weighted>
FDEM_INLINE bool BondedParticleSimulation::update_bond_block(std::size_t k) {
  using simd::DoubleN;
  using simd::Vec3xN;
  constexpr int L = simd::lanes;
  const std::uint32_t* i = &b_.i[k];
  const std::uint32_t* j = &b_.j[k];
  const ParallelBondBlock::Pairs pair{
      Vec3xN::gather(p_.x.data(), i),    Vec3xN::gather(p_.x.data(), j),
      Vec3xN::gather(p_.v.data(), i),    Vec3xN::gather(p_.v.data(), j),
      Vec3xN::gather(p_.w.data(), i),    Vec3xN::gather(p_.w.data(), j),
      simd::gather(p_.radius.data(), i), simd::gather(p_.radius.data(), j)};
  // a block of one type (most are: a colour's bonds run along the lattice, direction by
  // direction) takes that type's fields broadcast, a mixed one gathers them lane by lane
  std::uint32_t type_word;
  std::memcpy(&type_word, &b_.type[k], sizeof type_word);
  const bool one_type = type_word == 0x01010101u * (type_word & 0xffu);
  Vec3xN fs = Vec3xN::load(&b_.fs[3 * k]);
  Vec3xN mb = Vec3xN::load(&b_.mb[3 * k]);
  DoubleN mt = simd::load(&b_.mt[k]);
  double* dk = b_.damage.empty() ? nullptr : &b_.damage[k];
  DoubleN damage = dk ? simd::load(dk) : simd::broadcast(0.0);
  ParallelBondBlock::Result u;
  const ParallelBondBlock block(settings_.beta);
  ParallelBondBlock::Types types;
  if (one_type) {
    types = ParallelBondBlock::Types::broadcast(types_[b_.type[k]]);
  } else {
    const BondType* t[L];
    for (int l = 0; l < L; ++l)
      t[l] = &types_[b_.type[k + l]];
    types = ParallelBondBlock::Types::gather(t);
  }
  const DoubleN length0 = !b_.length0.empty() ? simd::load(&b_.length0[k])
                          : one_type          ? simd::broadcast(type_length0_[b_.type[k]])
                                              : simd::gather(type_length0_.data(), &b_.type[k]);
  if (!block.update(types, length0, pair, settings_.time_step, fs, mt, mb, damage, u))
    return false;
  fs.store(&b_.fs[3 * k]);
  mb.store(&b_.mb[3 * k]);
  simd::store(mt, &b_.mt[k]);
  if (dk)
    simd::store(damage, dk);
  double* f = p_.f.data();
  double* torque = p_.t.data();
  for (int l = 0; l < L; ++l) {
    // as update_bond(): no other bond of this colour touches i or j
    const double wk = weighted ? b_.weight[k + l] : 1.0;
    const Vec3 force_i = weighted ? u.force_i.lane(l) * wk : u.force_i.lane(l);
    force_i.add_to(f + 3 * i[l]);
    (-force_i).add_to(f + 3 * j[l]);
    (weighted ? u.torque_i.lane(l) * wk : u.torque_i.lane(l)).add_to(torque + 3 * i[l]);
    (weighted ? u.torque_j.lane(l) * wk : u.torque_j.lane(l)).add_to(torque + 3 * j[l]);
  }
  return true;
}

template <bool energy, bool weighted, bool plugged>
FDEM_INLINE double BondedParticleSimulation::update_bonds_impl(std::size_t k0,
                                                               std::size_t k1,
                                                               std::vector<BondBreak>& broken) {
  double e = 0.0;
  // Runs of simd::lanes bonds: one all held (refresh_held_bonds()) is skipped; a full run of
  // intact bonds goes in vector registers (ParallelBondBlock); a run with a broken bond, one in
  // which a bond breaks, and the block's short tail go bond by bond. Without energy only: the
  // vector path does not sum the strain energy.
  constexpr std::size_t L = simd::lanes;
  static_assert(sizeof(BondState) == 1 && L == 4, "the intact test reads the states as one word");
  static_assert(sizeof(b_.type[0]) == 1, "the one-type test reads the types as one word");
  const bool lanes = !energy && !plugged && settings_.vector_bonds;
  const bool any_held = !held_.empty();
  for (std::size_t k = k0; k < k1; k += L) {
    const std::size_t end = std::min(k + L, k1);
    if (any_held && all_held(k, end))
      continue;
    if (lanes && end == k + L) {
      std::uint32_t states;
      std::memcpy(&states, &b_.state[k], sizeof states);
      if (states == 0 && update_bond_block<weighted>(k))
        continue;
    }
    for (std::size_t q = k; q < end; ++q)
      if (b_.state[q] == BondState::intact)
        e += update_bond<energy, weighted, plugged>(q, broken);
  }
  return e;
}

// The bond loop is compiled three times: for x86-64 with AVX-512 (the vector path's four lanes in
// one ymm register, of 32: fewer spills), with AVX2 (one ymm register, of 16) and for the
// baseline (two xmm); the first call picks one for the machine, so every thread runs the same code
// and 1 and 2 threads stay bit-identical. This file is compiled without contractions into fused
// multiply-adds (dem/CMakeLists.txt), so all three give the same results to the last bit.
template <bool energy>
FDEM_INLINE double BondedParticleSimulation::update_bonds_dispatch(std::size_t k0,
                                                                   std::size_t k1,
                                                                   std::vector<BondBreak>& broken) {
  if (settings_.bond_law)
    return b_.weight.empty() ? update_bonds_impl<energy, false, true>(k0, k1, broken)
                             : update_bonds_impl<energy, true, true>(k0, k1, broken);
  return b_.weight.empty() ? update_bonds_impl<energy, false, false>(k0, k1, broken)
                           : update_bonds_impl<energy, true, false>(k0, k1, broken);
}

#if defined(__GNUC__) && defined(__x86_64__)
#define FDEM_HAVE_X86_CLONES 1
__attribute__((target("avx2"))) double BondedParticleSimulation::update_bonds_avx2(
    std::size_t k0, std::size_t k1, bool energy, std::vector<BondBreak>& broken) {
  return energy ? update_bonds_dispatch<true>(k0, k1, broken)
                : update_bonds_dispatch<false>(k0, k1, broken);
}
__attribute__((target("avx512f,avx512dq,avx512vl"))) double
BondedParticleSimulation::update_bonds_avx512(std::size_t k0,
                                              std::size_t k1,
                                              bool energy,
                                              std::vector<BondBreak>& broken) {
  return energy ? update_bonds_dispatch<true>(k0, k1, broken)
                : update_bonds_dispatch<false>(k0, k1, broken);
}
#endif

double BondedParticleSimulation::update_bonds(std::size_t k0,
                                              std::size_t k1,
                                              bool energy,
                                              std::vector<BondBreak>& broken) {
#ifdef FDEM_HAVE_X86_CLONES
  static const bool avx512 = __builtin_cpu_supports("avx512f") &&
                             __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512vl");
  if (avx512)
    return update_bonds_avx512(k0, k1, energy, broken);
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2)
    return update_bonds_avx2(k0, k1, energy, broken);
#endif
  return energy ? update_bonds_dispatch<true>(k0, k1, broken)
                : update_bonds_dispatch<false>(k0, k1, broken);
}

void BondedParticleSimulation::compute_bond_forces() {
  const std::size_t N = p_.size();
  const int T = std::max(1, settings_.threads);
  std::vector<std::vector<BondBreak>> broken(T);
  const bool energy = settings_.track_energy;
  // Colour by colour, blocks of bonds in parallel: the bonds of one colour share no ball, so each
  // adds its force to its two balls directly. Nothing depends on which thread takes a block; the
  // strain energy is summed per fixed block, then over the blocks in order.
  const auto& first_block = colour_first_block_;
  constexpr std::size_t block = bond_block;
#pragma omp parallel num_threads(T)
  {
    auto& mine = broken[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < 3 * N; ++q) {
      p_.f[q] = 0.0;
      p_.t[q] = 0.0;
    }
    for (std::size_t c = 0; c + 1 < colour_offsets_.size(); ++c) {
      const std::size_t k0 = colour_offsets_[c], k1 = colour_offsets_[c + 1];
      const std::size_t n_blocks = first_block[c + 1] - first_block[c];
      // dynamic: a thread that finishes its blocks early takes the next instead of waiting at
      // the colour's barrier (the sums are per fixed block either way)
#pragma omp for schedule(dynamic, 2)
      for (std::size_t kb = 0; kb < n_blocks; ++kb)
        block_energy_[first_block[c] + kb] =
            update_bonds(k0 + kb * block, std::min(k1, k0 + (kb + 1) * block), energy, mine);
    }
  }
  if (energy) {
    strain_energy_ = 0.0;
    for (double e : block_energy_)
      strain_energy_ += e;
  }
  new_breaks_.clear();
  for (auto& list : broken)
    new_breaks_.insert(new_breaks_.end(), list.begin(), list.end());
  std::sort(new_breaks_.begin(), new_breaks_.end(),
            [](const BondBreak& a, const BondBreak& b) { return a.bond < b.bond; });
  n_broken_ += new_breaks_.size();
  if (contact_model_ && !new_breaks_.empty()) {
    // A broken pair may touch again: it becomes a contact candidate at once.
    contacts_indexed_ = false;
    for (const auto& br : new_breaks_) {
      contacts_i_.push_back(b_.i[br.bond]);
      contacts_j_.push_back(b_.j[br.bond]);
      for (int c = 0; c < 3; ++c)
        contacts_fs_.push_back(0.0);
      const BondType& t = types_[b_.type[br.bond]];
      // in the overlap the pair's contact keeps the bond's weight
      const double w = b_.weight.empty() ? 1.0 : b_.weight[br.bond];
      contacts_kn_.push_back(w * t.kn_area);
      contacts_ks_.push_back(w * t.ks_area);
    }
  }
}

void BondedParticleSimulation::index_contacts() {
  contact_entries_.clear();
  contact_entries_.reserve(2 * contacts_i_.size());
  for (std::size_t c = 0; c < contacts_i_.size(); ++c) {
    contact_entries_.push_back((std::uint64_t(contacts_i_[c]) << 32) | (2 * c));
    contact_entries_.push_back((std::uint64_t(contacts_j_[c]) << 32) | (2 * c + 1));
  }
  std::sort(contact_entries_.begin(), contact_entries_.end());
  contacts_indexed_ = true;
}

void BondedParticleSimulation::compute_contact_forces() {
  const double dt = settings_.time_step;
  const std::size_t C = contacts_i_.size();
  contact_updates_ += C;
  n_touching_ = 0;
  if (C == 0)
    return;
  if (2 * C >= (std::uint64_t(1) << 32))
    throw std::runtime_error("BondedParticleSimulation: " + std::to_string(C) +
                             " contact candidates, more than the contact index holds");
  if (!contacts_indexed_)
    index_contacts();
  contact_results_.resize(9 * C);
  contact_touching_.resize(C);
  const std::size_t E = contact_entries_.size();
  // where thread t of n starts on the entries: at E t / n, moved on to a ball's first entry
  const auto split = [&](int t, int n) {
    std::size_t e = E * static_cast<std::size_t>(t) / static_cast<std::size_t>(n);
    while (e > 0 && e < E && (contact_entries_[e] >> 32) == (contact_entries_[e - 1] >> 32))
      ++e;
    return e;
  };
  std::size_t touching = 0;
  // Each contact's update first, in parallel (a contact writes only its own spring and result);
  // then each ball adds its contacts' results in contact order, which is the order the contacts
  // would add them one after the other: the sums are the serial loop's, on any thread count.
#pragma omp parallel num_threads(std::max(1, settings_.threads)) reduction(+ : touching)
  {
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < C; ++c) {
      const std::uint32_t i = contacts_i_[c], j = contacts_j_[c];
      Vec3 fs = Vec3::load(&contacts_fs_[3 * c]);
      const PairState pair{Vec3::load(&p_.x[3 * i]),
                           Vec3::load(&p_.x[3 * j]),
                           p_.radius[i],
                           p_.radius[j],
                           Vec3::load(&p_.v[3 * i]),
                           Vec3::load(&p_.v[3 * j]),
                           Vec3::load(&p_.w[3 * i]),
                           Vec3::load(&p_.w[3 * j])};
      const ContactUpdate u =
          contact_model_->update(pair, dt, contacts_kn_[c], contacts_ks_[c], fs);
      fs.store(&contacts_fs_[3 * c]);
      contact_touching_[c] = u.touching ? 1 : 0;
      if (!u.touching)
        continue;
      ++touching;
      u.force_i.store(&contact_results_[9 * c]);
      u.torque_i.store(&contact_results_[9 * c + 3]);
      u.torque_j.store(&contact_results_[9 * c + 6]);
    }
    const int t = omp_get_thread_num(), n = omp_get_num_threads();
    const std::size_t e1 = split(t + 1, n);
    for (std::size_t e = split(t, n); e < e1; ++e) {
      const std::size_t q = contact_entries_[e] >> 32;
      const std::size_t c = (contact_entries_[e] & 0xffffffffu) >> 1;
      if (!contact_touching_[c])
        continue;
      const double* r = &contact_results_[9 * c];
      if (contact_entries_[e] & 1u) { // ball j: the opposite force, torque_j
        (-Vec3::load(r)).add_to(&p_.f[3 * q]);
        Vec3::load(r + 6).add_to(&p_.t[3 * q]);
      } else {
        Vec3::load(r).add_to(&p_.f[3 * q]);
        Vec3::load(r + 3).add_to(&p_.t[3 * q]);
      }
    }
  }
  n_touching_ = touching;
}

void BondedParticleSimulation::set_undamped(std::vector<std::uint8_t> mask) {
  if (!mask.empty() && mask.size() != p_.size())
    throw std::invalid_argument(
        "BondedParticleSimulation::set_undamped: " + std::to_string(mask.size()) + " masks for " +
        std::to_string(p_.size()) + " particles");
  undamped_ = std::move(mask);
}

FDEM_INLINE bool BondedParticleSimulation::kick(std::size_t q0, std::size_t q1) {
  const double dt = settings_.time_step;
  const double alpha = settings_.local_damping;
  bool finite = true;
  for (std::size_t q = q0; q < q1; ++q) {
    const double inv_m = 1.0 / p_.mass[q], inv_I = 1.0 / p_.inertia[q];
    const BoundaryGroup* g = group_of_[q] == no_group ? nullptr : &groups_[group_of_[q]];
    const std::uint8_t mask = g ? g->dofs : 0;
    const std::uint8_t free_of_damping = undamped_.empty() ? 0 : undamped_[q];
    for (int d = 0; d < 3; ++d) {
      const std::size_t k = 3 * q + d;
      double& vk = p_.v[k];
      if (mask & (1u << d)) {
        vk = d == 0 ? g->velocity.x : (d == 1 ? g->velocity.y : g->velocity.z);
      } else {
        const double F = p_.f[k];
        vk += dt * (free_of_damping & (1u << d) ? F : locally_damped(F, vk, alpha)) * inv_m;
      }
      double& wk = p_.w[k];
      if (mask & prescribe_rotation) {
        wk = d == 0 ? g->angular_velocity.x
                    : (d == 1 ? g->angular_velocity.y : g->angular_velocity.z);
      } else {
        const double M = p_.t[k];
        wk +=
            dt * (free_of_damping & prescribe_rotation ? M : locally_damped(M, wk, alpha)) * inv_I;
      }
      finite = finite && std::isfinite(vk) && std::isfinite(wk);
    }
  }
  return finite;
}

FDEM_INLINE bool
BondedParticleSimulation::drift(std::size_t q0, std::size_t q1, double& max_move2) {
  const double dt = settings_.time_step;
  const bool track_moves = contact_model_.has_value();
  bool finite = true;
  for (std::size_t q = q0; q < q1; ++q) {
    for (int d = 0; d < 3; ++d) {
      const std::size_t k = 3 * q + d;
      p_.x[k] += dt * p_.v[k];
      finite = finite && std::isfinite(p_.x[k]) && std::isfinite(p_.v[k]) && std::isfinite(p_.w[k]);
    }
    if (track_moves) {
      const double dx = p_.x[3 * q] - x_at_rebuild_[3 * q];
      const double dy = p_.x[3 * q + 1] - x_at_rebuild_[3 * q + 1];
      const double dz = p_.x[3 * q + 2] - x_at_rebuild_[3 * q + 2];
      max_move2 = std::max(max_move2, dx * dx + dy * dy + dz * dz);
    }
  }
  return finite;
}

void BondedParticleSimulation::report_non_finite() const {
  for (std::size_t q = 0; q < p_.size(); ++q)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(p_.x[3 * q + d]) || !std::isfinite(p_.v[3 * q + d]) ||
          !std::isfinite(p_.w[3 * q + d])) {
        std::ostringstream msg;
        msg << "non-finite state at step " << step_ + 1 << ": particle " << q << " at ("
            << p_.x0[3 * q] << ", " << p_.x0[3 * q + 1] << ", " << p_.x0[3 * q + 2]
            << ") m has position " << p_.x[3 * q + d] << ", velocity " << p_.v[3 * q + d]
            << ", force " << p_.f[3 * q + d] << " (time step " << settings_.time_step << " s)";
        throw std::runtime_error(msg.str());
      }
  throw std::runtime_error("non-finite state at step " + std::to_string(step_ + 1));
}

void BondedParticleSimulation::rebuild_if_moved(double max_move2) {
  if (contact_model_ && 4.0 * max_move2 > settings_.verlet_skin * settings_.verlet_skin)
    rebuild_contact_candidates();
}

const BondType*
BondedParticleSimulation::broken_bond_type(std::uint32_t a, std::uint32_t b, double& weight) const {
  for (std::uint32_t e = bond_offsets_[a]; e < bond_offsets_[a + 1]; ++e) {
    const std::uint32_t k = bond_entries_[e] >> 1;
    const std::uint32_t other = (bond_entries_[e] & 1u) ? b_.i[k] : b_.j[k];
    if (other == b) {
      weight = b_.weight.empty() ? 1.0 : b_.weight[k];
      return b_.state[k] == BondState::intact ? nullptr : &types_[b_.type[k]];
    }
  }
  return nullptr;
}

bool BondedParticleSimulation::bonded_intact(std::uint32_t a, std::uint32_t b) const {
  for (std::uint32_t e = bond_offsets_[a]; e < bond_offsets_[a + 1]; ++e) {
    const std::uint32_t k = bond_entries_[e] >> 1;
    const std::uint32_t other = (bond_entries_[e] & 1u) ? b_.i[k] : b_.j[k];
    if (other == b)
      return b_.state[k] == BondState::intact;
  }
  return false;
}

void BondedParticleSimulation::rebuild_contact_candidates() {
  const std::size_t N = p_.size();
  x_at_rebuild_ = p_.x;
  double rmax = 0.0;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (std::size_t q = 0; q < N; ++q) {
    rmax = std::max(rmax, p_.radius[q]);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p_.x[3 * q + d]);
      hi[d] = std::max(hi[d], p_.x[3 * q + d]);
    }
  }
  if (settings_.max_over_partners) {
    // the grid of the whole model: a ball's candidates come in the same order in any part of it
    double v[7] = {rmax, -lo[0], -lo[1], -lo[2], hi[0], hi[1], hi[2]};
    settings_.max_over_partners(v, 7);
    rmax = v[0];
    for (int d = 0; d < 3; ++d) {
      lo[d] = -v[1 + d];
      hi[d] = v[4 + d];
    }
  }
  if (N == 0)
    return;
  const double h = 2.0 * rmax + settings_.verlet_skin;
  long nc[3];
  for (int d = 0; d < 3; ++d)
    nc[d] = std::max(1L, static_cast<long>((hi[d] - lo[d]) / h) + 1);
  const auto cell_of = [&](std::size_t q, int d) {
    return std::min(nc[d] - 1, static_cast<long>((p_.x[3 * q + d] - lo[d]) / h));
  };
  const std::size_t n_cells = static_cast<std::size_t>(nc[0] * nc[1] * nc[2]);
  std::vector<std::uint32_t> start(n_cells + 1, 0), order(N);
  std::vector<std::size_t> cell(N);
  for (std::size_t q = 0; q < N; ++q) {
    cell[q] =
        static_cast<std::size_t>((cell_of(q, 2) * nc[1] + cell_of(q, 1)) * nc[0] + cell_of(q, 0));
    ++start[cell[q] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c)
    start[c + 1] += start[c];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t q = 0; q < N; ++q)
    order[fill[cell[q]]++] = static_cast<std::uint32_t>(q);

  // Old shear forces are carried over to pairs that stay candidates.
  std::vector<std::uint32_t> old_i, old_j;
  std::vector<double> old_fs;
  contacts_indexed_ = false;
  std::swap(old_i, contacts_i_);
  std::swap(old_j, contacts_j_);
  std::swap(old_fs, contacts_fs_);
  contacts_kn_.clear();
  contacts_ks_.clear();
  std::vector<std::pair<std::uint64_t, std::size_t>> old_keys;
  for (std::size_t c = 0; c < old_i.size(); ++c)
    old_keys.emplace_back(
        (std::uint64_t(std::min(old_i[c], old_j[c])) << 32) | std::max(old_i[c], old_j[c]), c);
  std::sort(old_keys.begin(), old_keys.end());

  for (std::size_t q = 0; q < N; ++q) {
    const long cx = cell_of(q, 0), cy = cell_of(q, 1), cz = cell_of(q, 2);
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          const long x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nc[0] || y >= nc[1] || z >= nc[2])
            continue;
          const std::size_t c = static_cast<std::size_t>((z * nc[1] + y) * nc[0] + x);
          for (std::uint32_t e = start[c]; e < start[c + 1]; ++e) {
            const std::uint32_t r = order[e];
            if (r <= q)
              continue;
            double dist2 = 0.0;
            for (int d = 0; d < 3; ++d) {
              const double delta = p_.x[3 * r + d] - p_.x[3 * q + d];
              dist2 += delta * delta;
            }
            const double reach = p_.radius[q] + p_.radius[r] + settings_.verlet_skin;
            if (dist2 > reach * reach || bonded_intact(static_cast<std::uint32_t>(q), r))
              continue;
            contacts_i_.push_back(static_cast<std::uint32_t>(q));
            contacts_j_.push_back(r);
            double w = 1.0;
            const BondType* t = broken_bond_type(static_cast<std::uint32_t>(q), r, w);
            contacts_kn_.push_back(t ? w * t->kn_area : contact_model_->coefficients().kn);
            contacts_ks_.push_back(t ? w * t->ks_area : contact_model_->coefficients().ks);
            const std::uint64_t key = (std::uint64_t(q) << 32) | r;
            const auto it = std::lower_bound(old_keys.begin(), old_keys.end(),
                                             std::make_pair(key, std::size_t(0)));
            for (int d = 0; d < 3; ++d)
              contacts_fs_.push_back(
                  it != old_keys.end() && it->first == key ? old_fs[3 * it->second + d] : 0.0);
          }
        }
  }
}

Vec3 BondedParticleSimulation::bond_force_on_i(std::size_t k) const {
  if (b_.state[k] != BondState::intact)
    return {};
  const BondType& t = types_[b_.type[k]];
  const Vec3 d = Vec3::load(&p_.x[3 * b_.j[k]]) - Vec3::load(&p_.x[3 * b_.i[k]]);
  const double L = d.norm();
  const Vec3 f = d * (t.kn_area * (L - bond_length0(k)) / L) + Vec3::load(&b_.fs[3 * k]);
  return b_.weight.empty() ? f : f * b_.weight[k];
}

Vec3 BondedParticleSimulation::internal_force_on(std::size_t group) const {
  Vec3 sum;
  for (auto q : groups_[group].particles)
    sum += Vec3::load(&p_.f[3 * q]);
  return sum;
}

double BondedParticleSimulation::kinetic_energy() const {
  double e = 0.0;
  const bool centred = settings_.track_energy && v_prev_.size() == p_.v.size();
  for (std::size_t q = 0; q < p_.size(); ++q)
    for (int d = 0; d < 3; ++d) {
      const std::size_t k = 3 * q + d;
      // v at the integer step: the mean of the half-step velocities on either side
      const double v = centred ? 0.5 * (p_.v[k] + v_prev_[k]) : p_.v[k];
      const double w = centred ? 0.5 * (p_.w[k] + w_prev_[k]) : p_.w[k];
      e += 0.5 * (p_.mass[q] * v * v + p_.inertia[q] * w * w);
    }
  for (const auto* body : bodies_)
    e += body->kinetic_energy();
  return e;
}

double BondedParticleSimulation::leapfrog_kinetic_energy() const {
  if (!(settings_.track_energy && v_prev_.size() == p_.v.size()))
    return kinetic_energy();
  double e = 0.0;
  for (std::size_t q = 0; q < p_.size(); ++q)
    for (int d = 0; d < 3; ++d) {
      const std::size_t k = 3 * q + d;
      e += 0.5 * (p_.mass[q] * v_prev_[k] * p_.v[k] + p_.inertia[q] * w_prev_[k] * p_.w[k]);
    }
  for (const auto* body : bodies_)
    e += body->kinetic_energy();
  return e;
}

Vec3 BondedParticleSimulation::momentum() const {
  Vec3 m;
  for (std::size_t q = 0; q < p_.size(); ++q)
    m += Vec3::load(&p_.v[3 * q]) * p_.mass[q];
  return m;
}

namespace {
template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
} // namespace

std::size_t BondedParticleSimulation::memory_bytes() const {
  std::size_t n = 0;
  for (const auto* v : {&p_.x,
                        &p_.x0,
                        &p_.v,
                        &p_.w,
                        &p_.f,
                        &p_.t,
                        &p_.radius,
                        &p_.mass,
                        &p_.inertia,
                        &b_.length0,
                        &b_.fs,
                        &b_.mt,
                        &b_.mb,
                        &b_.damage,
                        &b_.weight,
                        &contacts_fs_,
                        &contacts_kn_,
                        &contacts_ks_,
                        &x_at_rebuild_,
                        &v_prev_,
                        &w_prev_,
                        &block_energy_,
                        &contact_results_})
    n += bytes_of(*v);
  for (const auto* v : {&b_.i, &b_.j, &bond_offsets_, &bond_entries_, &contacts_i_, &contacts_j_})
    n += bytes_of(*v);
  for (const auto* v : {&p_.lamina, &b_.type})
    n += bytes_of(*v);
  n += bytes_of(contact_entries_) + bytes_of(contact_touching_);
  n += bytes_of(b_.state) + bytes_of(b_.kind_of_type) + bytes_of(group_of_) + bytes_of(undamped_) +
       bytes_of(colour_offsets_) + bytes_of(colour_first_block_) + bytes_of(held_) +
       bytes_of(rigid_groups_) + bytes_of(type_length0_);
  return n;
}

std::size_t BondedParticleSimulation::softening_bond_count() const {
  std::size_t n = 0;
  for (double d : b_.damage)
    n += d > 0.0 && d < 1.0;
  return n;
}

double BondedParticleSimulation::bond_strain_energy() const {
  if (settings_.track_energy && step_ > 0) // the value at the last force evaluation
    return strain_energy_;
  double e = 0.0;
  for (std::size_t k = 0; k < b_.size(); ++k) {
    if (b_.state[k] != BondState::intact)
      continue;
    const BondType& t = types_[b_.type[k]];
    const std::uint32_t i = b_.i[k], j = b_.j[k];
    const double L = (Vec3::load(&p_.x[3 * j]) - Vec3::load(&p_.x[3 * i])).norm();
    e += (b_.weight.empty() ? 1.0 : b_.weight[k]) *
         bond_energy(t, t.kn_area * (L - bond_length0(k)), Vec3::load(&b_.fs[3 * k]), b_.mt[k],
                     Vec3::load(&b_.mb[3 * k]), b_.damage.empty() ? 0.0 : b_.damage[k]);
  }
  return e;
}

} // namespace fdem::dem
