#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fdem::dem {

/// Bond classes of the simple cubic lattice by direction: face bonds (length 2R) along x, y, z and
/// the edge diagonals (length 2 sqrt(2) R) in the xy, xz and yz planes.
enum class BondClass : std::uint8_t { xx = 0, yy, zz, xy, xz, yz };
inline constexpr int n_bond_classes = 6;
inline constexpr std::array<BondClass, n_bond_classes> all_bond_classes = {
    BondClass::xx, BondClass::yy, BondClass::zz, BondClass::xy, BondClass::xz, BondClass::yz};

const char* name(BondClass c);
inline bool is_face_bond(BondClass c) {
  return static_cast<int>(c) < 3;
}

/// Which neighbours a ball is bonded to.
///  - paper: the paper's Fig. 4 lattice, 6 face neighbours and the 4 in-plane (xy) diagonals, for
///    which the paper's Eq. 8 holds;
///  - full: all 18 neighbours of the 19-ball unit (its Fig. 2), for which Eq. 6 is the general
///    energy match.
enum class LatticeKind { paper, full };

const char* name(LatticeKind k);

bool lattice_has_class(LatticeKind k, BondClass c);

/// Offset to a neighbour in units of the lattice spacing 2R, and the class of the bond.
struct NeighbourOffset {
  std::array<int, 3> offset;
  BondClass bond_class;
};

/// Every neighbour of a ball (10 for `paper`, 18 for `full`).
std::vector<NeighbourOffset> neighbour_offsets(LatticeKind k);

/// The half of neighbour_offsets() that points "forward" (first non-zero component positive), so
/// that visiting every ball with these offsets creates every bond exactly once.
std::vector<NeighbourOffset> forward_neighbour_offsets(LatticeKind k);

} // namespace fdem::dem
