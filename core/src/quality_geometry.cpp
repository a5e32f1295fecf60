#include <brachiate/error.hpp>
#include <brachiate/quality_geometry.hpp>
#include <brachiate/swing_clearance.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace brachiate {

namespace {

// A capsule of the rig: a segment carried by joints (each end a point in the rest pose, body
// frame, moved by its joint's pose) and a radius. The sizes are the body mesh's parts
// (body_mesh.cpp), each cone or ellipsoid taken at its mean cross-section.
struct Capsule {
  const char* name;
  Joint ja;
  Vec3 a;  // rest position, body frame
  Joint jb;
  Vec3 b;
  double radius;
  bool arm;              // reported apart from the body
  int forearm_of = -1;   // a Hand: the segment stops hold_zone short of that hand
};

std::vector<Capsule> rig_capsules(const Rig& rig) {
  const GibbonParams& g = rig.params;
  const auto P = [&](Joint j) { return rig.rest_position[index(j)]; };
  const double s = g.torso_length / 0.30;                            // trunk and head
  const double ka = (g.upper_arm_length + g.forearm_length) / 0.54;  // arms
  const double kl = g.leg_length / 0.415;                            // legs and feet
  std::vector<Capsule> c;
  // Pelvis and belly (the Hips), chest (the Spine: it turns on the pelvis).
  c.push_back({"pelvis", Joint::Hips, Vec3{0, 0, -0.043} * s, Joint::Hips, Vec3{0, 0, 0.09} * s, 0.066 * s, false});
  c.push_back({"chest", Joint::Spine, Vec3{0, 0, 0.121} * s, Joint::Spine, Vec3{0, 0, 0.189} * s, 0.076 * s, false});
  c.push_back({"neck", Joint::Neck, P(Joint::Neck), Joint::Head, P(Joint::Head), 0.032 * s, false});
  const Vec3 head_c = P(Joint::Head) + Vec3{0, 0.012, 0.045} * s;
  c.push_back({"head", Joint::Head, head_c, Joint::Head, head_c + Vec3{0, 0.03, -0.012} * s, 0.049 * s, false});
  for (Hand h : {Hand::Left, Hand::Right}) {
    const bool left = h == Hand::Left;
    c.push_back({left ? "left shoulder" : "right shoulder", clavicle_joint(h), P(clavicle_joint(h)), shoulder_joint(h),
                 P(shoulder_joint(h)), 0.04 * s, false});
    c.push_back({left ? "left upper arm" : "right upper arm", shoulder_joint(h), P(shoulder_joint(h)), elbow_joint(h),
                 P(elbow_joint(h)), 0.0285 * ka, true});
    c.push_back({left ? "left forearm" : "right forearm", elbow_joint(h), P(elbow_joint(h)), hand_joint(h),
                 P(hand_joint(h)), 0.02 * ka, true, static_cast<int>(h)});
  }
  const Joint legs[2][3] = {{Joint::LeftUpLeg, Joint::LeftLeg, Joint::LeftFoot},
                            {Joint::RightUpLeg, Joint::RightLeg, Joint::RightFoot}};
  const char* names[2][3] = {{"left thigh", "left shin", "left foot"}, {"right thigh", "right shin", "right foot"}};
  for (int k = 0; k < 2; ++k) {
    const auto& l = legs[k];
    c.push_back({names[k][0], l[0], P(l[0]), l[1], P(l[1]), 0.0345 * kl, false});
    c.push_back({names[k][1], l[1], P(l[1]), l[2], P(l[2]), 0.0225 * kl, false});
    const Vec3 toe = P(l[2]) + 0.085 * kl * glm::normalize(Vec3{0, 0.85, -0.5});
    c.push_back({names[k][2], l[2], P(l[2]), l[2], toe, 0.015 * kl, false});
  }
  return c;
}

Vec3 posed(const Rig& rig, const RigPose& pose, Joint j, const Vec3& rest) {
  return pose.at(j) + pose.rotation[index(j)] * (rest - rig.rest_position[index(j)]);
}

void check_length(const char* what, double x, bool negative_ok) {
  if (std::isfinite(x) && (negative_ok || x >= 0.0)) return;
  char buf[160];
  std::snprintf(buf, sizeof buf, "mesh clearance: %s is %g m; it must be a finite length%s", what, x,
                negative_ok ? "" : " >= 0");
  throw InvalidArgument(buf);
}

struct FrameMeasure {
  double body = MeshClearance::kNone;
  double rig = MeshClearance::kNone, arm = MeshClearance::kNone;
  const char* rig_part = "";
  const char* arm_part = "";
};

void add(MeshClearance& m, const FrameMeasure& f, std::size_t frame, double radius) {
  if (f.body < m.body_distance) m.body_distance = f.body, m.body_frame = frame;
  if (f.body < radius) ++m.body_penetrations;
  if (f.rig < m.rig_gap) m.rig_gap = f.rig, m.rig_part = f.rig_part, m.rig_frame = frame;
  if (f.rig < 0.0) ++m.rig_penetrations;
  if (f.arm < m.arm_gap) m.arm_gap = f.arm, m.arm_part = f.arm_part, m.arm_frame = frame;
  if (f.arm < 0.0) ++m.arm_penetrations;
}

std::string gap_text(double gap, const std::string& part, std::size_t frame, int penetrations) {
  if (!std::isfinite(gap)) return "no mesh";
  char buf[200];
  std::snprintf(buf, sizeof buf, "%+.3f m (%s, frame %zu; %d frame%s inside)", gap, part.c_str(), frame,
                penetrations, penetrations == 1 ? "" : "s");
  return buf;
}

}  // namespace

MeshClearanceReport mesh_clearance(const Animation& anim, const Geometry& geometry, const MeshClearanceOptions& options) {
  check_length("body_radius", options.body_radius, true);
  check_length("hold_zone", options.hold_zone, false);
  const Rig& rig = anim.rig;
  MeshClearanceReport report;
  report.body_radius = options.body_radius >= 0.0 ? options.body_radius : body_radius(rig.params);
  report.hold_zone = options.hold_zone * rig.params.arm_length / 0.75;
  const std::vector<Capsule> capsules = rig_capsules(rig);

  const std::size_t ns = anim.swings.size(), n = anim.frames.size();
  report.swings.resize(ns);
  for (std::size_t i = 0; i < ns; ++i) report.swings[i].swing = i, report.swings[i].first_frame = n;
  report.total.swing = ns;
  report.total.end_frame = n;
  // Frame f belongs to the swing running at its time (as quality() assigns them); the hang at the
  // goal to the whole clip only.
  std::size_t part = 0;
  MeshClearance settle;  // the frames after the last swing
  for (std::size_t f = 0; f < n; ++f) {
    const RigPose& pose = anim.frames[f];
    const double t = anim.time(f);
    while (part < ns && t >= anim.swings[part].start_time + anim.swings[part].duration - 1e-9) ++part;
    // Only a gap below the least so far of this frame's swing (or below 0: inside) can change its
    // figures, so each part's query needs look no farther than that beyond its radius.
    const MeshClearance& cur = part < ns ? report.swings[part] : settle;
    FrameMeasure m;
    m.body = geometry.signed_distance(pose.body());
    for (const Capsule& c : capsules) {
      Vec3 a = posed(rig, pose, c.ja, c.a), b = posed(rig, pose, c.jb, c.b);
      if (c.forearm_of >= 0) {
        const double len = glm::length(b - a);
        if (len <= report.hold_zone) continue;
        b = a + (b - a) * ((len - report.hold_zone) / len);
      }
      const double least = c.arm ? cur.arm_gap : cur.rig_gap;
      double d = geometry.segment_distance(a, b, c.radius + std::max(least, 0.0) + 1e-9);
      // A segment that does not reach the surface lies wholly inside or wholly outside the mesh;
      // inside, its distance to the wall is wanted whatever it is.
      if (d > 0.0 && geometry.inside(a)) d = -geometry.segment_distance(a, b);
      const double gap = d - c.radius;
      if (c.arm && gap < m.arm) m.arm = gap, m.arm_part = c.name;
      if (!c.arm && gap < m.rig) m.rig = gap, m.rig_part = c.name;
    }
    if (part < ns) {
      MeshClearance& s = report.swings[part];
      s.first_frame = std::min(s.first_frame, f);
      s.end_frame = f + 1;
      add(s, m, f, report.body_radius);
    } else {
      add(settle, m, f, report.body_radius);
    }
    add(report.total, m, f, report.body_radius);
  }
  for (MeshClearance& s : report.swings)
    if (s.first_frame > s.end_frame) s.first_frame = s.end_frame;
  return report;
}

std::string MeshClearanceReport::summary() const {
  std::string out;
  char buf[200];
  const MeshClearance& t = total;
  if (std::isfinite(t.body_distance))
    std::snprintf(buf, sizeof buf, "body sphere  %.3f m from the mesh at least, radius %.3f m (frame %zu; %d frame%s inside)\n",
                  t.body_distance, body_radius, t.body_frame, t.body_penetrations, t.body_penetrations == 1 ? "" : "s");
  else
    std::snprintf(buf, sizeof buf, "body sphere  no mesh\n");
  out += buf;
  out += "rig gap      " + gap_text(t.rig_gap, t.rig_part, t.rig_frame, t.rig_penetrations) + "\n";
  out += "arms' gap    " + gap_text(t.arm_gap, t.arm_part, t.arm_frame, t.arm_penetrations) + " (not counted)\n";
  for (const MeshClearance& s : swings) {
    if (s.ok()) continue;
    std::snprintf(buf, sizeof buf, "swing %-6zu body %.3f m (frame %zu; %d inside), rig %s\n", s.swing, s.body_distance,
                  s.body_frame, s.body_penetrations, gap_text(s.rig_gap, s.rig_part, s.rig_frame, s.rig_penetrations).c_str());
    out += buf;
  }
  return out;
}

}  // namespace brachiate
