#pragma once

#include <stdexcept>
#include <string>

namespace fdem {

/// Thrown for anything the user supplied that cannot be used: an entry out of range, a file that
/// cannot be read, elastic constants that are not admissible, a material a lattice cannot
/// represent. The message names the entry and the value; the command line turns it into a
/// non-zero exit before any result is written.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace fdem
