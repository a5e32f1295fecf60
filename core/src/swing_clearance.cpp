#include <brachiate/error.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/swing_clearance.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace brachiate {

namespace {

// A length with the digits it needs, as the planner's messages write them.
std::string metres(double x) {
  char buf[48];
  if (std::abs(x) >= 0.01 || x == 0.0) std::snprintf(buf, sizeof buf, "%.2f m", x);
  else std::snprintf(buf, sizeof buf, "%.1f mm", x * 1e3);
  return buf;
}

Vec3 perpendicular(const Vec3& v) {
  const Vec3 t = std::abs(v.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return glm::normalize(glm::cross(v, t));
}

// Unit vectors from u0 to u1 by the fraction s along the great circle; the half turn (opposite
// vectors) goes round any perpendicular.
Vec3 slerp(const Vec3& u0, const Vec3& u1, double s) {
  const double c = std::clamp(glm::dot(u0, u1), -1.0, 1.0);
  const double theta = std::acos(c);
  if (theta < 1e-9) return u0;
  if (std::sin(theta) < 1e-9) {
    const Vec3 w = perpendicular(u0);
    return std::cos(s * theta) * u0 + std::sin(s * theta) * w;
  }
  return (std::sin((1 - s) * theta) * u0 + std::sin(s * theta) * u1) / std::sin(theta);
}

// The n + 1 points of the arc round `centre`, radius r, from direction u0 to u1.
void arc(std::vector<Vec3>& out, const Vec3& centre, double r, const Vec3& u0, const Vec3& u1, int n, bool skip_first) {
  for (int i = skip_first ? 1 : 0; i <= n; ++i) out.push_back(centre + r * slerp(u0, u1, static_cast<double>(i) / n));
}

double angle_between(const Vec3& u0, const Vec3& u1) { return std::acos(std::clamp(glm::dot(u0, u1), -1.0, 1.0)); }

Vec3 contact_body(const Vec3& a, const Vec3& b, double reach, const Vec3& down) {
  if (glm::length(b - a) >= 2.0 * reach) return 0.5 * (a + b);  // both arms straight along the span
  return contact_pose(a, b, reach, down).body;
}

}  // namespace

double body_radius(const GibbonParams& gibbon) { return 0.5 * std::max(gibbon.torso_length, gibbon.shoulder_width); }

std::string BlockedSwing::reason(const std::string& mesh_name) const {
  char buf[400];
  if (by_solver()) {
    std::snprintf(buf, sizeof buf,
                  "the %s solver's swing between handholds %lld and %lld meets %s: least distance %s (%s) at frame "
                  "%lld, at (%.2f, %.2f, %.2f) m",
                  solver.c_str(), static_cast<long long>(a), static_cast<long long>(b), mesh_name.c_str(),
                  metres(clearance).c_str(), part.c_str(), static_cast<long long>(frame), on_path.x, on_path.y,
                  on_path.z);
    return buf;
  }
  if (clearance < 0.0) {
    std::snprintf(buf, sizeof buf,
                  "the body's path between handholds %lld and %lld runs inside %s, %s from its surface at (%.2f, "
                  "%.2f, %.2f) m",
                  static_cast<long long>(a), static_cast<long long>(b), mesh_name.c_str(), metres(-clearance).c_str(),
                  on_path.x, on_path.y, on_path.z);
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "the body's path between handholds %lld and %lld comes %s from %s at (%.2f, %.2f, %.2f) m; the "
                "body's radius is %s",
                static_cast<long long>(a), static_cast<long long>(b), metres(clearance).c_str(), mesh_name.c_str(),
                on_path.x, on_path.y, on_path.z, metres(body_radius).c_str());
  return buf;
}

std::vector<Vec3> swing_body_path(const Vec3& a, const Vec3& b, double reach, const Vec3& down_in, int samples_per_arc) {
  const Vec3 down = glm::normalize(down_in);
  const int n = std::max(1, samples_per_arc);
  const Vec3 c = contact_body(a, b, reach, down);
  std::vector<Vec3> out;
  out.reserve(2 * static_cast<std::size_t>(n) + 1);
  const Vec3 ca = glm::length(c - a) > 1e-12 ? glm::normalize(c - a) : down;
  const Vec3 cb = glm::length(c - b) > 1e-12 ? glm::normalize(c - b) : down;
  arc(out, a, glm::length(c - a) > 1e-12 ? glm::length(c - a) : reach, down, ca, n, false);
  arc(out, b, glm::length(c - b) > 1e-12 ? glm::length(c - b) : reach, cb, down, n, true);
  out[static_cast<std::size_t>(n)] = c;  // the two arcs meet exactly at the contact pose
  return out;
}

SwingObstacles SwingObstacles::for_scene(const Scene& scene, Geometry geometry, double radius_override) {
  SwingObstacles o;
  o.geometry = std::move(geometry);
  o.reach = scene.gibbon.arm_length;
  o.radius = radius_override >= 0.0 ? radius_override : body_radius(scene.gibbon);
  const double g = glm::length(scene.world.gravity);
  if (g > 0.0) o.down = scene.world.gravity / g;
  o.check();
  return o;
}

void SwingObstacles::check() const {
  char buf[200];
  if (!(reach > 0.0) || !std::isfinite(reach)) {
    std::snprintf(buf, sizeof buf, "swing obstacles: reach is %g m; it must be a positive, finite length", reach);
    throw InvalidArgument(buf);
  }
  if (!(radius >= 0.0) || !std::isfinite(radius)) {
    std::snprintf(buf, sizeof buf, "swing obstacles: body_radius is %g m; it must be a finite length >= 0", radius);
    throw InvalidArgument(buf);
  }
  const double dl = glm::length(down);
  if (!std::isfinite(dl) || std::abs(dl - 1.0) > 1e-9)
    throw InvalidArgument("swing obstacles: down must be a unit vector");
  if (samples_per_arc < 1 || samples_per_arc > 1000) {
    std::snprintf(buf, sizeof buf, "swing obstacles: samples_per_arc is %d; it must be 1 to 1000", samples_per_arc);
    throw InvalidArgument(buf);
  }
}

std::optional<BlockedSwing> SwingObstacles::blocks(const Handhold& ha, const Handhold& hb) const {
  if (!vetoed.empty()) {
    auto it = vetoed.find({std::min(ha.id, hb.id), std::max(ha.id, hb.id)});
    if (it != vetoed.end()) return it->second;
  }
  if (geometry.empty()) return std::nullopt;
  const Vec3 a = ha.position, b = hb.position;
  const std::vector<Vec3> path = swing_body_path(a, b, reach, down, samples_per_arc);
  // The chords cut inside the arcs by up to r (1 - cos(step / 2)): the test widens the radius by
  // that, so a path between the chords and the arcs is never called clear.
  const std::size_t n = static_cast<std::size_t>(std::max(1, samples_per_arc));
  const Vec3 c = path[n];
  double sag = 0.0;
  for (const auto& [centre, end] : {std::pair{a, path.front()}, std::pair{b, path.back()}}) {
    const double r = glm::length(c - centre);
    if (r <= 1e-12) continue;
    const double step = angle_between(glm::normalize(c - centre), glm::normalize(end - centre)) / static_cast<double>(n);
    sag = std::max(sag, r * (1.0 - std::cos(0.5 * step)));
  }
  const double need = radius + sag;
  BlockedSwing out;
  out.a = std::min(ha.id, hb.id);
  out.b = std::max(ha.id, hb.id);
  out.body_radius = radius;
  if (geometry.polyline_clear(path, need)) {  // segment_clear of each segment
    // Clear of the surface, so wholly outside or wholly inside: one point tells.
    if (!geometry.inside(path.front())) return std::nullopt;
    out.clearance = -geometry.distance(path.front());
    out.on_path = path.front();
    out.on_mesh = geometry.closest_point(path.front());
    return out;
  }
  const SweepClearance s = geometry.sweep_clearance(path, need);
  out.clearance = s.min_distance;
  out.on_path = s.on_path;
  out.on_mesh = s.on_mesh;
  return out;
}

}  // namespace brachiate
