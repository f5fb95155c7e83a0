#pragma once

// The particle model's choices that a scene makes, as enums (the input layer reads them from the
// scene file: apps/input/options.h). `name` spells each as summary.json and the scene files do.

namespace fdem::dem {

/// How the grips hold the specimen.
///  - clamped: every degree of freedom of the grip balls is prescribed (the moving grip translates
///    along x, nothing rotates). Holds back the Poisson contraction under the grips.
///  - axial: only the x velocity of the grip balls is prescribed; they slide freely across and
///    rotate (a frictionless wedge grip). The plate contracts freely.
enum class GripMode { clamped, axial };
const char* name(GripMode m);

/// How a run finds its stable step: the Gershgorin bound of the mass-scaled stiffness, or its
/// largest eigenvalue by Lanczos iteration (dem/stable_time_step.h).
enum class StableStepMethod { gershgorin, lanczos };
const char* name(StableStepMethod m);

} // namespace fdem::dem
