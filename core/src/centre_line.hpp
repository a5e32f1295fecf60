#pragma once
// A branch's centre line as points with arc lengths (internal): the closest point of it and the
// radius along it, for the branch's compliance (compliance.cpp) and the bark's bend
// (compliance_bend.cpp).
#include <brachiate/rig.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace brachiate::detail {

// Arc length at each point, from the first.
inline std::vector<double> arc_lengths(const std::vector<Vec3>& points) {
  std::vector<double> arc(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) arc[i] = arc[i - 1] + glm::length(points[i] - points[i - 1]);
  return arc;
}

// The closest point of the centre line to p: its distance and its arc length.
inline std::pair<double, double> closest_on_line(const std::vector<Vec3>& points, const std::vector<double>& arc,
                                                 const Vec3& p) {
  double best = INFINITY, s = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec3 d = points[i + 1] - points[i];
    const double len2 = glm::dot(d, d);
    const double u = len2 > 0 ? std::clamp(glm::dot(p - points[i], d) / len2, 0.0, 1.0) : 0.0;
    const double dist = glm::length(points[i] + u * d - p);
    if (dist < best) best = dist, s = arc[i] + u * (arc[i + 1] - arc[i]);
  }
  return {best, s};
}

// The radius at arc length s, linear between points, held at the ends, at least 1 um.
inline double radius_along(const std::vector<double>& arc, const std::vector<double>& radii, double s) {
  const auto it = std::upper_bound(arc.begin(), arc.end(), s);
  if (it == arc.begin()) return radii.front();
  if (it == arc.end()) return radii.back();
  const auto j = static_cast<std::size_t>(it - arc.begin());
  const double span = arc[j] - arc[j - 1];
  const double u = span > 0 ? (s - arc[j - 1]) / span : 0.0;
  return std::max(1e-6, radii[j - 1] + u * (radii[j] - radii[j - 1]));
}

}  // namespace brachiate::detail
