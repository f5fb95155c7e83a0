#pragma once

#include <cmath>

/// Forces inlining of the functions of the force loops into the loop bodies (also into the loop
/// compiled for another instruction set, where GCC would not inline on its own).
#if defined(__GNUC__)
#define FDEM_INLINE inline __attribute__((always_inline))
#else
#define FDEM_INLINE inline
#endif

namespace fdem::dem {

/// A 3-vector for the hot loops: plain doubles, everything inline.
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  static Vec3 load(const double* p) { return {p[0], p[1], p[2]}; }
  void store(double* p) const {
    p[0] = x;
    p[1] = y;
    p[2] = z;
  }
  void add_to(double* p) const {
    p[0] += x;
    p[1] += y;
    p[2] += z;
  }
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator-() const { return {-x, -y, -z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  double dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
  Vec3 cross(const Vec3& o) const {
    return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
  }
  double norm2() const { return x * x + y * y + z * z; }
  double norm() const { return std::sqrt(norm2()); }
};

inline Vec3 operator*(double s, const Vec3& v) {
  return v * s;
}

} // namespace fdem::dem
