#pragma once

#include "dem/vec3.h"

#include <cmath>
#include <cstdint>

/// Four doubles in one vector register, for the bond loop's blocks of four bonds: GCC's and
/// Clang's vector extensions (the arithmetic operators act lane by lane, a comparison gives a
/// lane mask of all ones or all zeros, `mask ? a : b` picks lane by lane). Compiled for AVX2 the
/// four lanes are one ymm register; for the baseline x86-64 two xmm registers. Every operation
/// is the scalar one per lane, so a lane rounds as the scalar code does (with the same
/// contractions into fused multiply-adds, which the compiler forms the same way for both).
namespace fdem::dem::simd {

constexpr int lanes = 4;

typedef double Double4 __attribute__((vector_size(32)));
typedef std::int64_t Mask4 __attribute__((vector_size(32)));

FDEM_INLINE Double4 broadcast(double s) {
  return Double4{s, s, s, s};
}

FDEM_INLINE bool any(Mask4 m) {
  return (m[0] | m[1] | m[2] | m[3]) != 0;
}

FDEM_INLINE Double4 sqrt(Double4 a) {
  return Double4{__builtin_sqrt(a[0]), __builtin_sqrt(a[1]), __builtin_sqrt(a[2]),
                 __builtin_sqrt(a[3])};
}

/// |a| lane by lane (for finite values std::abs's).
FDEM_INLINE Double4 abs(Double4 a) {
  return a < 0.0 ? -a : a;
}

/// std::min(a, b) lane by lane: b if b < a, else a.
FDEM_INLINE Double4 min(Double4 a, Double4 b) {
  return b < a ? b : a;
}

/// std::max(a, b) lane by lane: b if a < b, else a.
FDEM_INLINE Double4 max(Double4 a, Double4 b) {
  return a < b ? b : a;
}

/// Four 3-vectors, one per lane: Vec3's operations lane by lane.
struct Vec3x4 {
  Double4 x, y, z;

  /// Lane l from p[3 * index[l]] (three doubles each).
  template <class Index>
  static FDEM_INLINE Vec3x4 gather(const double* p, const Index* index) {
    const double *a = p + 3 * index[0], *b = p + 3 * index[1], *c = p + 3 * index[2],
                 *d = p + 3 * index[3];
    return {Double4{a[0], b[0], c[0], d[0]}, Double4{a[1], b[1], c[1], d[1]},
            Double4{a[2], b[2], c[2], d[2]}};
  }
  /// Lanes from four consecutive triples p[0..11].
  static FDEM_INLINE Vec3x4 load(const double* p) {
    return {Double4{p[0], p[3], p[6], p[9]}, Double4{p[1], p[4], p[7], p[10]},
            Double4{p[2], p[5], p[8], p[11]}};
  }
  FDEM_INLINE void store(double* p) const {
    for (int l = 0; l < lanes; ++l) {
      p[3 * l] = x[l];
      p[3 * l + 1] = y[l];
      p[3 * l + 2] = z[l];
    }
  }
  FDEM_INLINE Vec3 lane(int l) const { return {x[l], y[l], z[l]}; }

  FDEM_INLINE Vec3x4 operator+(const Vec3x4& o) const { return {x + o.x, y + o.y, z + o.z}; }
  FDEM_INLINE Vec3x4 operator-(const Vec3x4& o) const { return {x - o.x, y - o.y, z - o.z}; }
  FDEM_INLINE Vec3x4 operator*(Double4 s) const { return {x * s, y * s, z * s}; }
  FDEM_INLINE Double4 dot(const Vec3x4& o) const { return x * o.x + y * o.y + z * o.z; }
  FDEM_INLINE Vec3x4 cross(const Vec3x4& o) const {
    return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
  }
  FDEM_INLINE Double4 norm2() const { return x * x + y * y + z * z; }
};

/// `m ? a : b` for each lane of the three components.
FDEM_INLINE Vec3x4 select(Mask4 m, const Vec3x4& a, const Vec3x4& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

} // namespace fdem::dem::simd
