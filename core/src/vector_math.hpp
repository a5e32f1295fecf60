#pragma once
// Small vector helpers shared by the rig and the solvers (internal).
#include <brachiate/rig.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace brachiate::detail {

// A unit vector perpendicular to v (v need not be normalised).
inline Vec3 any_perpendicular(const Vec3& v) {
  const Vec3 a = std::abs(v.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return glm::normalize(glm::cross(v, a));
}

inline Vec3 safe_normalize(const Vec3& v, const Vec3& fallback) {
  const double n = glm::length(v);
  return n > 1e-12 ? v / n : fallback;
}

// An angle to (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  while (a > pi) a -= 2 * pi;
  while (a <= -pi) a += 2 * pi;
  return a;
}

// Rotation taking unit vector a onto unit vector b by the shortest arc; about `fallback_axis`
// when they are opposite.
inline Quat rotation_between(const Vec3& a, const Vec3& b, const Vec3& fallback_axis) {
  const double c = std::clamp(glm::dot(a, b), -1.0, 1.0);
  if (c > 1.0 - 1e-15) return Quat(1, 0, 0, 0);
  Vec3 axis = glm::cross(a, b);
  if (glm::length(axis) < 1e-12) axis = fallback_axis;
  return glm::angleAxis(std::acos(c), glm::normalize(axis));
}
inline Quat rotation_between(const Vec3& a, const Vec3& b) { return rotation_between(a, b, any_perpendicular(a)); }

}  // namespace brachiate::detail
