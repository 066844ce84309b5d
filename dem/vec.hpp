#pragma once
// A plain 3-vector for the DEM kernels (lab frame unless said). Arithmetic is written so that
// swapping the two bodies of a contact negates every intermediate exactly, which keeps the
// pair forces exactly antisymmetric (momentum conserved to round-off of the sums).
#include <cmath>

#include "core/chute.hpp"

namespace cf::dem {

struct V3 {
  double x = 0, y = 0, z = 0;
};

inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator-(V3 a) { return {-a.x, -a.y, -a.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3& operator+=(V3& a, V3 b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
inline V3& operator-=(V3& a, V3 b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 to_v3(const Vec3& a) { return {a[0], a[1], a[2]}; }
inline Vec3 to_vec3(V3 a) { return {a.x, a.y, a.z}; }

}  // namespace cf::dem
