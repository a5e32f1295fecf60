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

// Smoothstep of u clamped to [0, 1]: 0 to 1 with zero slope at both ends.
inline double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

inline Vec3 safe_normalize(const Vec3& v, const Vec3& fallback) {
  const double n = glm::length(v);
  return n > 1e-12 ? v / n : fallback;
}

// The horizontal heading of a swing from hold a to hold b: the span without its part along
// `down`, normalised, or `fallback` for a span within a micrometre of vertical. The physics free
// hand's wedge over its locked hold and the quality report's winding test read this one axis.
inline Vec3 swing_heading(const Vec3& a, const Vec3& b, const Vec3& down, const Vec3& fallback) {
  const Vec3 s = (b - a) - glm::dot(b - a, down) * down;
  const double n = glm::length(s);
  return n > 1e-6 ? s / n : fallback;
}

// An angle to (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  while (a > pi) a -= 2 * pi;
  while (a <= -pi) a += 2 * pi;
  return a;
}

// Rotation taking unit vector a onto unit vector b by the shortest arc; about `fallback_axis`
// when they are opposite. The half-vector form, (1 + a.b, a x b) normalised, with no acos, sin or
// cos; 1 + a.b is |a + b|^2 / 2, which keeps its digits near a half turn.
inline Quat rotation_between(const Vec3& a, const Vec3& b, const Vec3& fallback_axis) {
  const Vec3 axis = glm::cross(a, b);
  const Vec3 h = a + b;
  const double w = 0.5 * glm::dot(h, h);
  if (w < 1.0 && glm::dot(axis, axis) < 1e-24) {
    const Vec3 n = glm::normalize(fallback_axis);
    return Quat(0.0, n.x, n.y, n.z);  // a half turn
  }
  return glm::normalize(Quat(w, axis.x, axis.y, axis.z));
}
inline Quat rotation_between(const Vec3& a, const Vec3& b) { return rotation_between(a, b, any_perpendicular(a)); }

// A yaw reference for torso axis `up`: `ref` (perpendicular to `mean`) carried from `mean` to
// `up` by the shortest rotation. Smooth for every axis short of the opposite of `mean`.
// Rodrigues' formula for the least turn (k = mean x up, 1 + cos = |mean + up|^2 / 2), without
// building the quaternion.
inline Vec3 carried_reference(const Vec3& mean, const Vec3& ref, const Vec3& up) {
  const Vec3 k = glm::cross(mean, up);
  const Vec3 h = mean + up;
  const double w = 0.5 * glm::dot(h, h);
  const Vec3 r = w < 1.0 && glm::dot(k, k) < 1e-24
                     ? rotation_between(mean, up) * ref
                     : ref * glm::dot(mean, up) + glm::cross(k, ref) + k * (glm::dot(k, ref) / w);
  return safe_normalize(r - glm::dot(r, up) * up, any_perpendicular(up));
}

// The torso's up axis from unit vectors body->locked hand `a` and body->free hand `b`: along the
// locked arm, leaning by `lean` in [0, 1] towards the free arm, and by three quarters of that towards
// the world's `up`. The last term keeps the axis defined, and continuous, when the two arms
// stretch into one line (holds exactly two reaches apart): the torso then hangs upright between
// them. Both solvers use it, so a swing made by one starts where the other's ended.
// q turned from prev by at most `most` radians (q taken on prev's side of the quaternion sphere):
// an orientation following its target a step behind where the target turns faster.
inline Quat turn_at_most(const Quat& prev, Quat q, double most) {
  if (glm::dot(prev, q) < 0.0) q = -q;
  const double angle = 2.0 * std::acos(std::clamp(glm::dot(prev, q), -1.0, 1.0));
  return angle > most ? glm::normalize(glm::slerp(prev, q, most / angle)) : q;
}

inline Vec3 torso_up(const Vec3& a, const Vec3& b, double lean, const Vec3& up) {
  const Vec3 v = a + lean * (b + 0.75 * up);
  return safe_normalize(v, a);
}

// Smallest-magnitude lambda with |r + lambda w| = len, or 0 if none (w nearly tangent): the
// multiplier of one SHAKE/RATTLE iteration of a distance constraint, moving along the gradient w.
inline double sphere_root(const Vec3& r, const Vec3& w, double len) {
  const double a = glm::dot(w, w), b = 2 * glm::dot(r, w), c = glm::dot(r, r) - len * len;
  const double disc = b * b - 4 * a * c;
  if (a < 1e-300 || disc < 0) return 0.0;
  const double s = std::sqrt(disc);
  const double l1 = (-b + s) / (2 * a), l2 = (-b - s) / (2 * a);
  return std::abs(l1) < std::abs(l2) ? l1 : l2;
}

// One SHAKE/RATTLE iteration of the free hand's tether (at most `tether` from the body), along the
// step-start direction g2 = hand - body, shared by body and hand by inverse mass; positions and
// velocities move together. Returns the constraint's error before the correction (0 if slack).
inline double tether_correction(Vec3& xb, Vec3& vb, Vec3& xh, Vec3& vh, const Vec3& g2, double tether, double inv_mb,
                                double inv_mh, double dt) {
  const Vec3 q = xh - xb;
  const double ql = glm::length(q);
  if (ql <= tether) return 0.0;
  const double w = inv_mb + inv_mh;
  const double denom = glm::dot(q / ql, g2) * w;
  if (std::abs(denom) > 1e-12) {
    const double mu = (tether - ql) / denom;
    xh += mu * inv_mh * g2;
    xb -= mu * inv_mb * g2;
    vh += (mu * inv_mh / dt) * g2;
    vb -= (mu * inv_mb / dt) * g2;
  }
  return ql - tether;
}

}  // namespace brachiate::detail
