#pragma once

// The scene file's choices as enums, read once where the file is read: each option's spellings
// are its values' `name`s (the engine's for the engine's enums), so the Selection pattern a .prm
// entry is declared with, the parse and summary.json's spelling come from one place.

#include "coupling/options.h"
#include "dem/lattice.h"
#include "dem/options.h"

#include <array>
#include <string>

namespace fdem::input {

/// Scene/model: particles everywhere, the continuum everywhere, or both joined.
enum class Model { dem, fem, hybrid };
/// Scene/specimen.
enum class Specimen { plate, lap_joint, wave };
/// Geometry/roving direction: x, along the length; y, across (a transverse coupon).
enum class RovingDirection { x, y };
/// Coupling/overlap unit: the overlap's width in ball spacings or in metres.
enum class OverlapUnit { spacings, metres };
/// Coupling/continuum constants: those the lattice delivers, or the Material section's.
enum class ContinuumConstants { lattice, input };
/// Wave/polarisation.
enum class Polarisation { longitudinal, shear };
/// Output/checkpoint unit: the checkpoint interval in wall-clock seconds or in time steps.
enum class CheckpointUnit { seconds, steps };

const char* name(Model m);
const char* name(Specimen s);
const char* name(RovingDirection d);
const char* name(OverlapUnit u);
const char* name(ContinuumConstants c);
const char* name(Polarisation p);
const char* name(CheckpointUnit u);

/// Throws the InputError of option_from.
[[noreturn]] void throw_unknown_option(const std::string& what,
                                       const std::string& text,
                                       const std::string& spellings);

/// Every value of an option, in the order the help text lists them.
template <typename E>
struct Values;
template <>
struct Values<Model> {
  static constexpr std::array<Model, 3> all{Model::dem, Model::fem, Model::hybrid};
};
template <>
struct Values<Specimen> {
  static constexpr std::array<Specimen, 3> all{Specimen::plate, Specimen::lap_joint,
                                               Specimen::wave};
};
template <>
struct Values<RovingDirection> {
  static constexpr std::array<RovingDirection, 2> all{RovingDirection::x, RovingDirection::y};
};
template <>
struct Values<OverlapUnit> {
  static constexpr std::array<OverlapUnit, 2> all{OverlapUnit::spacings, OverlapUnit::metres};
};
template <>
struct Values<ContinuumConstants> {
  static constexpr std::array<ContinuumConstants, 2> all{ContinuumConstants::lattice,
                                                         ContinuumConstants::input};
};
template <>
struct Values<Polarisation> {
  static constexpr std::array<Polarisation, 2> all{Polarisation::longitudinal, Polarisation::shear};
};
template <>
struct Values<CheckpointUnit> {
  static constexpr std::array<CheckpointUnit, 2> all{CheckpointUnit::seconds,
                                                     CheckpointUnit::steps};
};
template <>
struct Values<dem::LatticeKind> {
  static constexpr std::array<dem::LatticeKind, 2> all{dem::LatticeKind::paper,
                                                       dem::LatticeKind::full};
};
template <>
struct Values<dem::GripMode> {
  static constexpr std::array<dem::GripMode, 2> all{dem::GripMode::axial, dem::GripMode::clamped};
};
template <>
struct Values<dem::StableStepMethod> {
  static constexpr std::array<dem::StableStepMethod, 2> all{dem::StableStepMethod::gershgorin,
                                                            dem::StableStepMethod::lanczos};
};
template <>
struct Values<coupling::RegionKind> {
  static constexpr std::array<coupling::RegionKind, 2> all{coupling::RegionKind::band,
                                                           coupling::RegionKind::around_axis};
};
template <>
struct Values<coupling::WeightShape> {
  static constexpr std::array<coupling::WeightShape, 2> all{coupling::WeightShape::linear,
                                                            coupling::WeightShape::smooth};
};
template <>
struct Values<coupling::MultiplierKind> {
  static constexpr std::array<coupling::MultiplierKind, 2> all{coupling::MultiplierKind::full,
                                                               coupling::MultiplierKind::lumped};
};
template <>
struct Values<coupling::OverlapRotations> {
  static constexpr std::array<coupling::OverlapRotations, 2> all{coupling::OverlapRotations::free,
                                                                 coupling::OverlapRotations::tied};
};

/// "a|b|c": the option's deal.II Selection pattern.
template <typename E>
std::string selection() {
  std::string s;
  for (const E v : Values<E>::all)
    s += (s.empty() ? "" : "|") + std::string(name(v));
  return s;
}

/// The value spelled `text`; an InputError naming `what` (the entry or the option) and the
/// spellings otherwise.
template <typename E>
E option_from(const std::string& what, const std::string& text) {
  for (const E v : Values<E>::all)
    if (text == name(v))
      return v;
  throw_unknown_option(what, text, selection<E>());
}

} // namespace fdem::input
