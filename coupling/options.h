#pragma once

// The hybrid model's choices that a scene makes, as enums (the input layer reads them from the
// scene file: apps/input/options.h). `name` spells each as summary.json and the scene files do.

namespace fdem::coupling {

/// Where the particles are: a band across the plate (x0 <= x <= x1, every y and z) or the
/// neighbourhood of through-thickness axes (a hole's or each bolt's: distance in plan from
/// (cx, cy) or from one of `more_axes` at most `radius`; a union of discs, its edge the nearest
/// disc's).
enum class RegionKind { band, around_axis };
/// How the continuum's weight alpha rises across the overlap with t = distance into it / width:
/// linear, alpha = t; smooth, alpha = t^2 (3 - 2 t) (C1 at both edges, so the weighted stiffness
/// has no kink where the overlap starts and ends).
enum class WeightShape { linear, smooth };
/// How the multipliers are found: `full`, A mu = g with the sparse Cholesky factor of A (the
/// constraint then holds to round-off: the correction is the mass-orthogonal projection onto the
/// constrained velocities, and the leapfrog's energy is conserved); `lumped`, A replaced by the
/// diagonal of its absolute row sums (cheap; the constraint holds only approximately and the
/// correction takes energy out: with A_lumped - A positive semi-definite, it never adds any).
enum class MultiplierKind { full, lumped };
/// What the overlap particles' rotations do: `free`, nothing ties them (common practice: the
/// continuum has no rotations); `tied`, they follow half the curl of the continuum's velocity,
/// omega_p = 1/2 curl v(x_p), as three more constraint rows per particle.
enum class OverlapRotations { free, tied };

const char* name(RegionKind k);
const char* name(WeightShape s);
const char* name(MultiplierKind k);
const char* name(OverlapRotations r);

} // namespace fdem::coupling
