#include "apps/input/options.h"

#include "common/errors.h"

namespace fdem::input {

const char* name(Model m) {
  switch (m) {
  case Model::dem:
    return "dem";
  case Model::fem:
    return "fem";
  case Model::hybrid:
    return "hybrid";
  }
  return "?";
}

const char* name(Specimen s) {
  switch (s) {
  case Specimen::plate:
    return "plate";
  case Specimen::lap_joint:
    return "lap joint";
  case Specimen::wave:
    return "wave";
  }
  return "?";
}

const char* name(RovingDirection d) {
  return d == RovingDirection::x ? "x" : "y";
}

const char* name(OverlapUnit u) {
  return u == OverlapUnit::spacings ? "spacings" : "m";
}

const char* name(ContinuumConstants c) {
  return c == ContinuumConstants::lattice ? "lattice" : "input";
}

const char* name(Polarisation p) {
  return p == Polarisation::longitudinal ? "longitudinal" : "shear";
}

const char* name(CheckpointUnit u) {
  return u == CheckpointUnit::seconds ? "seconds" : "steps";
}

void throw_unknown_option(const std::string& what,
                          const std::string& text,
                          const std::string& spellings) {
  throw InputError(what + " = '" + text + "' is not known: use one of " + spellings);
}

} // namespace fdem::input
