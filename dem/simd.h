#pragma once

#include "dem/vec3.h"

#include <cmath>
#include <cstdint>
#include <cstring>

/// `lanes` doubles in vector registers, for the bond loop's blocks of bonds: GCC's and Clang's
/// vector extensions (the arithmetic operators act lane by lane, a comparison gives a lane mask of
/// all ones or all zeros, `mask ? a : b` picks lane by lane). The compiler maps a vector onto the
/// registers of the instruction set it compiles for (four lanes: one ymm register with AVX2 or
/// AVX-512, two xmm registers for the baseline x86-64). Four, not eight: measured on this
/// project's machine (dem_bench plate_step/1), eight lanes in AVX-512's zmm registers ran at 0.86
/// of four in ymm, and at 0.55 with AVX2 (register spills). Every operation is the scalar one per
/// lane, so a lane rounds as the scalar code does where neither contracts multiply-adds.
namespace fdem::dem::simd {

constexpr int lanes = 4;

typedef double DoubleN __attribute__((vector_size(8 * lanes)));
typedef std::int64_t MaskN __attribute__((vector_size(8 * lanes)));

FDEM_INLINE DoubleN broadcast(double s) {
  DoubleN v{};
  for (int l = 0; l < lanes; ++l)
    v[l] = s;
  return v;
}

/// Lane l from p[index[l]].
template <class Index>
FDEM_INLINE DoubleN gather(const double* p, const Index* index) {
  DoubleN v{};
  for (int l = 0; l < lanes; ++l)
    v[l] = p[index[l]];
  return v;
}

/// Lanes from p[0..lanes - 1].
FDEM_INLINE DoubleN load(const double* p) {
  DoubleN v{};
  for (int l = 0; l < lanes; ++l)
    v[l] = p[l];
  return v;
}

FDEM_INLINE void store(DoubleN v, double* p) {
  for (int l = 0; l < lanes; ++l)
    p[l] = v[l];
}

FDEM_INLINE bool any(MaskN m) {
  std::int64_t a = 0;
  for (int l = 0; l < lanes; ++l)
    a |= m[l];
  return a != 0;
}

FDEM_INLINE DoubleN sqrt(DoubleN a) {
  DoubleN v{};
  for (int l = 0; l < lanes; ++l)
    v[l] = __builtin_sqrt(a[l]);
  return v;
}

/// |a| lane by lane (for finite values std::abs's).
FDEM_INLINE DoubleN abs(DoubleN a) {
  return a < 0.0 ? -a : a;
}

/// std::min(a, b) lane by lane: b if b < a, else a.
FDEM_INLINE DoubleN min(DoubleN a, DoubleN b) {
  return b < a ? b : a;
}

/// std::max(a, b) lane by lane: b if a < b, else a.
FDEM_INLINE DoubleN max(DoubleN a, DoubleN b) {
  return a < b ? b : a;
}

/// `lanes` 3-vectors, one per lane: Vec3's operations lane by lane.
struct Vec3xN {
  DoubleN x, y, z;

  /// Lane l from p[3 * index[l]] (three doubles each).
  template <class Index>
  static FDEM_INLINE Vec3xN gather(const double* p, const Index* index) {
    // through arrays: GCC warns falsely of uninitialised lanes when they are inserted one by one
    double x[lanes], y[lanes], z[lanes];
    for (int l = 0; l < lanes; ++l) {
      const double* a = p + 3 * index[l];
      x[l] = a[0];
      y[l] = a[1];
      z[l] = a[2];
    }
    Vec3xN v;
    std::memcpy(&v.x, x, sizeof x);
    std::memcpy(&v.y, y, sizeof y);
    std::memcpy(&v.z, z, sizeof z);
    return v;
  }
  /// Lanes from consecutive triples p[0 .. 3 lanes - 1].
  static FDEM_INLINE Vec3xN load(const double* p) {
    Vec3xN v{};
    for (int l = 0; l < lanes; ++l) {
      v.x[l] = p[3 * l];
      v.y[l] = p[3 * l + 1];
      v.z[l] = p[3 * l + 2];
    }
    return v;
  }
  FDEM_INLINE void store(double* p) const {
    for (int l = 0; l < lanes; ++l) {
      p[3 * l] = x[l];
      p[3 * l + 1] = y[l];
      p[3 * l + 2] = z[l];
    }
  }
  FDEM_INLINE Vec3 lane(int l) const { return {x[l], y[l], z[l]}; }
  FDEM_INLINE void set_lane(int l, const Vec3& v) {
    x[l] = v.x;
    y[l] = v.y;
    z[l] = v.z;
  }

  FDEM_INLINE Vec3xN operator+(const Vec3xN& o) const { return {x + o.x, y + o.y, z + o.z}; }
  FDEM_INLINE Vec3xN operator-(const Vec3xN& o) const { return {x - o.x, y - o.y, z - o.z}; }
  FDEM_INLINE Vec3xN operator*(DoubleN s) const { return {x * s, y * s, z * s}; }
  FDEM_INLINE DoubleN dot(const Vec3xN& o) const { return x * o.x + y * o.y + z * o.z; }
  FDEM_INLINE Vec3xN cross(const Vec3xN& o) const {
    return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
  }
  FDEM_INLINE DoubleN norm2() const { return x * x + y * y + z * z; }
};

/// `m ? a : b` for each lane of the three components.
FDEM_INLINE Vec3xN select(MaskN m, const Vec3xN& a, const Vec3xN& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

} // namespace fdem::dem::simd
