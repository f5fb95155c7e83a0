#pragma once

#include "dem/lattice.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fdem::dem {

/// What happened to a bond.
enum class BondState : std::uint8_t { intact = 0, broken_tension = 1, broken_shear = 2 };

/// The parallel bonds as a structure of arrays: built in the lattice's order (by their first
/// particle), reordered by colour in the simulation (BondedParticleSimulation: the bonds of one
/// colour share no particle, so a colour's bonds update in parallel). Stiffness and
/// strength are per bond *type* (class x interlaminar, a small table), the evolving force and
/// moment per bond. Forces are those acting on particle i; particle j gets the opposite.
struct Bonds {
  std::vector<std::uint32_t> i, j;
  std::vector<std::uint8_t> type; ///< index into the bond-type table
  std::vector<BondState> state;
  /// Reference centre distance (m). BondedParticleSimulation keeps it per type instead where
  /// every bond of a type has one (a regular lattice; then empty: its bond_length0()).
  std::vector<double> length0;
  std::vector<double> fs; ///< shear force on i (3M), in the contact plane
  std::vector<double> mt; ///< twisting moment on i about n (M)
  std::vector<double> mb; ///< bending moment on i (3M), normal to n
  /// 0 sound, (0, 1) softening, 1 broken; empty in a simulation whose bonds cannot soften
  /// (BondedParticleSimulation drops it: every bond type brittle, no plugged-in law).
  std::vector<double> damage;
  /// The bridging-domain weight of each bond's stiffness, 1 - alpha at its midpoint (floored):
  /// the bond transmits this fraction of its springs' forces and moments, while its state and
  /// its breakage stay those of the unweighted springs. Empty (every bond whole): no coupling.
  std::vector<double> weight;

  /// What a bond type is: one class, within a lamina or across two. A bond's class and side are
  /// its type's (kept per type, not per bond: a byte less per bond twice over).
  struct Kind {
    BondClass cls = BondClass::xx;
    bool interlaminar = false;
    bool used = false; ///< some bond has the type
  };
  std::vector<Kind> kind_of_type; ///< by type index

  std::size_t size() const { return i.size(); }
  BondClass bond_class(std::size_t k) const { return kind_of_type[type[k]].cls; }
  bool is_interlaminar(std::size_t k) const { return kind_of_type[type[k]].interlaminar; }

  /// Puts the bonds in the given order: bond k becomes old bond order[k] (a permutation, or a
  /// selection: the bonds not in `order` are dropped; the balls' indices i, j stay as they were).
  /// Every per-bond array is taken here, beside the list of arrays, so a new array cannot be
  /// forgotten.
  void reorder(const std::vector<std::size_t>& order) {
    permute(i, order, 1);
    permute(j, order, 1);
    permute(type, order, 1);
    permute(state, order, 1);
    permute(length0, order, 1);
    permute(fs, order, 3);
    permute(mt, order, 1);
    permute(mb, order, 3);
    permute(damage, order, 1);
    permute(weight, order, 1);
  }

  /// Appends a bond of type t, which is class c within a lamina (inter false) or across two;
  /// throws std::invalid_argument if an earlier bond gave type t another class or side.
  void add(std::uint32_t a, std::uint32_t b, std::uint8_t t, BondClass c, bool inter, double L0) {
    if (kind_of_type.size() <= t)
      kind_of_type.resize(t + std::size_t(1));
    Kind& kind = kind_of_type[t];
    if (kind.used && (kind.cls != c || kind.interlaminar != inter))
      throw std::invalid_argument("Bonds::add: bond type " + std::to_string(t) + " is " +
                                  name(kind.cls) + (kind.interlaminar ? " interlaminar" : "") +
                                  ", not " + name(c) + (inter ? " interlaminar" : ""));
    kind = {c, inter, true};
    i.push_back(a);
    j.push_back(b);
    type.push_back(t);
    state.push_back(BondState::intact);
    length0.push_back(L0);
    for (int k = 0; k < 3; ++k) {
      fs.push_back(0.0);
      mb.push_back(0.0);
    }
    mt.push_back(0.0);
    damage.push_back(0.0);
  }

private:
  template <class T>
  static void permute(std::vector<T>& v, const std::vector<std::size_t>& order, std::size_t per) {
    if (v.empty()) // an optional array
      return;
    std::vector<T> out(per * order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t c = 0; c < per; ++c)
        out[per * k + c] = v[per * order[k] + c];
    v.swap(out);
  }
};

} // namespace fdem::dem
