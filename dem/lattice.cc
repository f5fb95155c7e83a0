#include "dem/lattice.h"

namespace fdem::dem {

const char* name(BondClass c) {
  switch (c) {
  case BondClass::xx:
    return "xx";
  case BondClass::yy:
    return "yy";
  case BondClass::zz:
    return "zz";
  case BondClass::xy:
    return "xy";
  case BondClass::xz:
    return "xz";
  case BondClass::yz:
    return "yz";
  }
  return "?";
}

const char* name(LatticeKind k) {
  return k == LatticeKind::paper ? "paper" : "full";
}

bool lattice_has_class(LatticeKind k, BondClass c) {
  return k == LatticeKind::full || (c != BondClass::xz && c != BondClass::yz);
}

std::vector<NeighbourOffset> neighbour_offsets(LatticeKind k) {
  std::vector<NeighbourOffset> result;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int l = -1; l <= 1; ++l) {
        const int nonzero = (i != 0) + (j != 0) + (l != 0);
        if (nonzero == 0 ||
            nonzero == 3) // the ball itself, and the 8 corners (not in 19-ball unit)
          continue;
        BondClass c;
        if (nonzero == 1)
          c = i != 0 ? BondClass::xx : (j != 0 ? BondClass::yy : BondClass::zz);
        else
          c = l == 0 ? BondClass::xy : (j == 0 ? BondClass::xz : BondClass::yz);
        if (lattice_has_class(k, c))
          result.push_back({{i, j, l}, c});
      }
  return result;
}

std::vector<NeighbourOffset> forward_neighbour_offsets(LatticeKind k) {
  std::vector<NeighbourOffset> result;
  for (const auto& n : neighbour_offsets(k)) {
    const auto& o = n.offset;
    const int first = o[0] != 0 ? o[0] : (o[1] != 0 ? o[1] : o[2]);
    if (first > 0)
      result.push_back(n);
  }
  return result;
}

} // namespace fdem::dem
