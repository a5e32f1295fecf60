#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>
#include <brachiate/export.hpp>

#include <cmath>
#include <cstdio>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <string>

#include "atomic_file.hpp"

namespace brachiate {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCm = 100.0;

void append(std::string& out, const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  out += buf;
}

// Euler angles (z, x, y) with R = Rz Rx Ry, the order of "Zrotation Xrotation Yrotation".
Vec3 euler_zxy(const Quat& q) {
  const glm::dmat3 m = glm::mat3_cast(q);  // m[col][row]
  const double x = std::asin(std::clamp(m[1][2], -1.0, 1.0));
  double y, z;
  if (std::abs(m[1][2]) < 1.0 - 1e-12) {
    y = std::atan2(-m[0][2], m[2][2]);
    z = std::atan2(-m[1][0], m[1][1]);
  } else {  // gimbal lock: put all of the twist in z
    y = 0.0;
    z = std::atan2(m[0][1], m[0][0]);
  }
  return {z, x, y};
}

double nearest(double a, double ref) { return a + 2 * kPi * std::round((ref - a) / (2 * kPi)); }

// Of the two Euler triples of a rotation, and their 2 pi shifts, the one closest to `prev`.
Vec3 unwrap(const Vec3& zxy, const Vec3& prev) {
  Vec3 a{nearest(zxy.x, prev.x), nearest(zxy.y, prev.y), nearest(zxy.z, prev.z)};
  Vec3 b{nearest(zxy.x + kPi, prev.x), nearest(kPi - zxy.y, prev.y), nearest(zxy.z + kPi, prev.z)};
  return glm::length(a - prev) <= glm::length(b - prev) ? a : b;
}

void write_joint(std::string& out, const Animation& a, std::size_t j, int depth) {
  const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
  const Vec3 off = kCm * to_y_up(a.rig.rest_offset[j]);
  out += pad + (depth == 0 ? "ROOT " : "JOINT ") + joint_name(static_cast<Joint>(j)) + "\n" + pad + "{\n";
  append(out, "%s  OFFSET %.6f %.6f %.6f\n", pad.c_str(), off.x, off.y, off.z);
  out += pad + (depth == 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                           : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
  bool leaf = true;
  for (std::size_t c = 0; c < kJointCount; ++c)
    if (joint_parent(static_cast<Joint>(c)) == static_cast<int>(j)) {
      leaf = false;
      write_joint(out, a, c, depth + 1);
    }
  if (leaf) {
    // End sites continue the last bone a little, so viewers draw the hand, foot and head.
    Vec3 tip = a.rig.rest_offset[j];
    tip = glm::length(tip) > 1e-9 ? 0.3 * tip : Vec3{0, 0, 0.05};
    const Vec3 t = kCm * to_y_up(tip);
    out += pad + "  End Site\n" + pad + "  {\n";
    append(out, "%s    OFFSET %.6f %.6f %.6f\n", pad.c_str(), t.x, t.y, t.z);
    out += pad + "  }\n";
  }
  out += pad + "}\n";
}

// Joints in the order their channels appear: depth first, as written above.
void channel_order(std::size_t j, std::vector<std::size_t>& order) {
  order.push_back(j);
  for (std::size_t c = 0; c < kJointCount; ++c)
    if (joint_parent(static_cast<Joint>(c)) == static_cast<int>(j)) channel_order(c, order);
}

void write_bvh(const Animation& a, const std::filesystem::path& file, const std::vector<HoldTrack>& holds) {
  if (a.frames.empty()) throw InvalidArgument("export_bvh: the animation has no frames");
  std::string out = "HIERARCHY\n";
  write_joint(out, a, 0, 0);
  for (const HoldTrack& h : holds) {  // compliant holds: a root each, moved by its position channels
    append(out, "ROOT Handhold_%lld\n{\n  OFFSET 0.000000 0.000000 0.000000\n", static_cast<long long>(h.hold));
    out += "  CHANNELS 3 Xposition Yposition Zposition\n  End Site\n  {\n    OFFSET 0.000000 3.000000 0.000000\n  }\n}\n";
  }
  std::vector<std::size_t> order;
  channel_order(0, order);
  out += "MOTION\n";
  append(out, "Frames: %zu\n", a.frames.size());
  append(out, "Frame Time: %.9f\n", 1.0 / a.fps);
  std::vector<Vec3> prev(kJointCount, Vec3{0.0});
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    const RigPose& pose = a.frames[f];
    const auto local = local_rotations_y_up(pose);
    const Vec3 root = kCm * to_y_up(pose.body());
    append(out, "%.6f %.6f %.6f", root.x, root.y, root.z);
    for (std::size_t j : order) {
      Vec3 e = euler_zxy(local[j]);
      e = f == 0 ? unwrap(e, Vec3{0.0}) : unwrap(e, prev[j]);
      prev[j] = e;
      const Vec3 d = e * (180.0 / kPi);
      append(out, " %.6f %.6f %.6f", d.x, d.y, d.z);
    }
    for (const HoldTrack& h : holds) {
      const Vec3 p = kCm * to_y_up(h.position[f]);
      append(out, " %.6f %.6f %.6f", p.x, p.y, p.z);
    }
    out += "\n";
  }
  detail::write_file_atomically(file, out);
}

}  // namespace

void export_bvh(const Animation& a, const std::filesystem::path& file) { write_bvh(a, file, {}); }

void export_bvh_with_holds(const Animation& a, const Scene& scene, const std::filesystem::path& file) {
  write_bvh(a, file, hold_tracks(scene, a));
}

}  // namespace brachiate
