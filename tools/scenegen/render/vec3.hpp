// SPDX-License-Identifier: Apache-2.0
// The small float vector the renderer's inner loops use (Embree's rays are float).
#pragma once

#include <cmath>

namespace panonav::scenegen {

struct Vec3f {
  float x = 0.0f, y = 0.0f, z = 0.0f;
};

inline Vec3f operator+(Vec3f a, Vec3f b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3f operator-(Vec3f a, Vec3f b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3f operator*(Vec3f a, Vec3f b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
inline Vec3f operator*(Vec3f a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline Vec3f operator*(float s, Vec3f a) {
  return {a.x * s, a.y * s, a.z * s};
}
inline Vec3f& operator+=(Vec3f& a, Vec3f b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
inline Vec3f& operator*=(Vec3f& a, Vec3f b) {
  a.x *= b.x;
  a.y *= b.y;
  a.z *= b.z;
  return a;
}
inline float dot(Vec3f a, Vec3f b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3f cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3f a) {
  return std::sqrt(dot(a, a));
}
inline Vec3f normalized(Vec3f a) {
  const float l = length(a);
  return l > 0.0f ? a * (1.0f / l) : Vec3f{0.0f, 0.0f, 1.0f};
}
// Rec. 709 luminance of linear RGB.
inline float luminance(Vec3f c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

}  // namespace panonav::scenegen
