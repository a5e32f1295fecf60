#include <brachiate/error.hpp>
#include <brachiate/rig.hpp>

#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "vector_math.hpp"

namespace brachiate {

using detail::any_perpendicular;
using detail::rotation_between;

namespace {

constexpr std::array<const char*, kJointCount> kNames = {
    "Hips",          "Spine",    "Neck",         "Head",          "LeftShoulder", "LeftArm",
    "LeftForeArm",   "LeftHand", "RightShoulder", "RightArm",     "RightForeArm", "RightHand",
    "LeftUpLeg",     "LeftLeg",  "LeftFoot",      "RightUpLeg",   "RightLeg",     "RightFoot"};
constexpr std::array<int, kJointCount> kParents = {-1, 0, 1, 2, 0, 4, 5, 6, 0, 8, 9, 10, 0, 12, 13, 0, 15, 16};

double side(Hand h) { return h == Hand::Left ? -1.0 : 1.0; }

Quat from_columns(const Vec3& x, const Vec3& y, const Vec3& z) {
  glm::dmat3 m(x, y, z);
  return glm::normalize(glm::quat_cast(m));
}

// The arm's bend-plane normal: shoulder-to-hand axis x the pole's part across it. Upper arm and
// forearm share it, so the elbow turns about one hinge axis.
Vec3 bend_normal(const Vec3& axis, const Vec3& pole) {
  Vec3 n = glm::cross(axis, pole);
  if (glm::length(n) < 1e-9) n = any_perpendicular(axis);
  return glm::normalize(n);
}

// A frame for an arm segment: its direction, and the bend-plane normal as third axis.
glm::dmat3 segment_frame(const Vec3& dir, const Vec3& n) {
  const Vec3 m = glm::normalize(n - glm::dot(n, dir) * dir);
  return glm::dmat3(dir, glm::cross(m, dir), m);
}

}  // namespace

const char* hand_name(Hand h) { return h == Hand::Left ? "left" : "right"; }
const char* joint_name(Joint j) { return kNames[index(j)]; }
int joint_parent(Joint j) { return kParents[index(j)]; }
Joint clavicle_joint(Hand h) { return h == Hand::Left ? Joint::LeftShoulder : Joint::RightShoulder; }
Joint shoulder_joint(Hand h) { return h == Hand::Left ? Joint::LeftArm : Joint::RightArm; }
Joint elbow_joint(Hand h) { return h == Hand::Left ? Joint::LeftForeArm : Joint::RightForeArm; }
Joint hand_joint(Hand h) { return h == Hand::Left ? Joint::LeftHand : Joint::RightHand; }

Vec3 Rig::clavicle_rest_dir(Hand h) const {
  const double half = 0.5 * params.shoulder_width;
  const double up = std::sqrt(std::max(clavicle_length * clavicle_length - half * half,
                                       0.09 * clavicle_length * clavicle_length));
  return glm::normalize(Vec3{side(h) * half, 0.0, up});
}

// Elbows point back and a little outwards, as a hanging gibbon's do.
Vec3 Rig::pole_local(Hand h) const { return glm::normalize(Vec3{0.3 * side(h), -1.0, 0.0}); }

Rig make_rig(const GibbonParams& p) {
  Rig r;
  r.params = p;
  const double arm = p.upper_arm_length + p.forearm_length;
  // Long enough that a hand one reach from the body centre is within max_arm_extension of the
  // shoulder once the clavicle points at it: c + 0.9 (upper + fore) = reach.
  r.clavicle_length = std::max(p.arm_length - r.max_arm_extension * arm, 0.25 * p.shoulder_width);
  if (r.clavicle_length + r.max_arm_extension * arm < p.arm_length - 1e-12)
    throw InvalidArgument("rig: arm_length is longer than the clavicle and arm can reach");

  auto& P = r.rest_position;
  P[index(Joint::Hips)] = {0, 0, 0};
  for (Hand h : {Hand::Left, Hand::Right}) {
    const double s = side(h);
    P[index(clavicle_joint(h))] = {0, 0, 0};
    P[index(shoulder_joint(h))] = r.clavicle_length * r.clavicle_rest_dir(h);
    P[index(elbow_joint(h))] = P[index(shoulder_joint(h))] + Vec3{s * p.upper_arm_length, 0, 0};
    P[index(hand_joint(h))] = P[index(elbow_joint(h))] + Vec3{s * p.forearm_length, 0, 0};
  }
  const double shoulder_height = P[index(Joint::LeftArm)].z;
  P[index(Joint::Spine)] = {0, 0, 0.5 * shoulder_height};
  P[index(Joint::Neck)] = {0, 0, shoulder_height};
  P[index(Joint::Head)] = P[index(Joint::Neck)] + Vec3{0, 0.2, 1.0} * (0.3 * p.torso_length);
  // Hips joints sit at the bottom of the torso; legs are tucked: thighs forward, shins down.
  const double hip_drop = std::max(p.torso_length - shoulder_height, 0.1 * p.torso_length);
  const double thigh = 0.5 * p.leg_length, shin = 0.5 * p.leg_length;
  const Vec3 thigh_dir = glm::normalize(Vec3{0, 0.8, -0.6});
  const Vec3 shin_dir = glm::normalize(Vec3{0, -0.2, -1.0});
  const Joint up_leg[2] = {Joint::LeftUpLeg, Joint::RightUpLeg};
  const Joint leg[2] = {Joint::LeftLeg, Joint::RightLeg};
  const Joint foot[2] = {Joint::LeftFoot, Joint::RightFoot};
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? -1.0 : 1.0;
    P[index(up_leg[i])] = {s * 0.35 * p.shoulder_width, 0, -hip_drop};
    P[index(leg[i])] = P[index(up_leg[i])] + thigh * (thigh_dir + Vec3{s * 0.15, 0, 0});
    P[index(foot[i])] = P[index(leg[i])] + shin * shin_dir;
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const int parent = kParents[j];
    r.rest_offset[j] = parent < 0 ? P[j] : P[j] - P[static_cast<std::size_t>(parent)];
  }
  return r;
}

Quat body_orientation(const Vec3& up, const Vec3& right) {
  const Vec3 z = glm::normalize(up);
  Vec3 x = right - glm::dot(right, z) * z;
  x = glm::length(x) < 1e-9 ? any_perpendicular(z) : glm::normalize(x);
  return from_columns(x, glm::cross(z, x), z);
}

Vec3 two_bone_elbow(const Vec3& s, const Vec3& t, double a, double b, const Vec3& pole) {
  const Vec3 st = t - s;
  const double d = glm::length(st);
  const Vec3 e = d > 1e-12 ? st / d : any_perpendicular(pole);
  const double dc = std::clamp(d, std::abs(a - b) + 1e-12, a + b);
  const double cos_phi = std::clamp((a * a + dc * dc - b * b) / (2.0 * a * dc), -1.0, 1.0);
  Vec3 perp = pole - glm::dot(pole, e) * e;
  perp = glm::length(perp) < 1e-9 ? any_perpendicular(e) : glm::normalize(perp);
  return s + a * (cos_phi * e + std::sqrt(std::max(0.0, 1.0 - cos_phi * cos_phi)) * perp);
}

RigPose pose_rig(const Rig& rig, const Vec3& body, const Quat& orientation,
                 const std::array<Vec3, 2>& hand_targets) {
  const GibbonParams& p = rig.params;
  const double a = p.upper_arm_length, b = p.forearm_length;
  const double reach_limit = rig.max_arm_extension * (a + b);
  RigPose pose;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    pose.position[j] = body + orientation * rig.rest_position[j];
    pose.rotation[j] = orientation;
  }
  for (Hand h : {Hand::Left, Hand::Right}) {
    Vec3 t = hand_targets[static_cast<std::size_t>(h)];
    const double max_reach = rig.clavicle_length + reach_limit;
    Vec3 to_t = t - body;
    double dist = glm::length(to_t);
    const Vec3 rest_dir = orientation * rig.clavicle_rest_dir(h);
    const Vec3 toward = dist > 1e-12 ? to_t / dist : rest_dir;
    if (dist > max_reach) {  // out of reach: the hand stops at full reach towards its target
      t = body + max_reach * toward;
      dist = max_reach;
    }
    const Vec3 body_y = orientation * Vec3{0, 1, 0};
    const Quat full = rotation_between(rest_dir, toward, body_y);
    auto clavicle_dir = [&](double alpha) { return glm::slerp(Quat(1, 0, 0, 0), full, alpha) * rest_dir; };
    auto gap = [&](double alpha) { return glm::length(t - (body + rig.clavicle_length * clavicle_dir(alpha))); };
    // The clavicle turns only as far as it must: the smallest alpha that brings the hand in reach.
    double alpha = 0.0;
    if (gap(0.0) > reach_limit) {
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (gap(mid) > reach_limit ? lo : hi) = mid;
      }
      alpha = hi;
    }
    const Vec3 cdir = clavicle_dir(alpha);
    const Vec3 shoulder = body + rig.clavicle_length * cdir;
    const Vec3 pole = orientation * rig.pole_local(h);
    const Vec3 elbow = two_bone_elbow(shoulder, t, a, b, pole);
    // The hand lies exactly on the target when reachable; otherwise at the end of the arm.
    const Vec3 hand = glm::length(t - shoulder) <= a + b
                          ? t
                          : elbow + b * glm::normalize(t - elbow);
    pose.position[index(shoulder_joint(h))] = shoulder;
    pose.position[index(elbow_joint(h))] = elbow;
    pose.position[index(hand_joint(h))] = hand;

    pose.rotation[index(clavicle_joint(h))] = glm::normalize(glm::slerp(Quat(1, 0, 0, 0), full, alpha) * orientation);
    const Vec3 rest_arm = Vec3{side(h), 0, 0};
    const glm::dmat3 rest = segment_frame(rest_arm, bend_normal(rest_arm, rig.pole_local(h)));
    const Vec3 n = bend_normal(glm::normalize(hand - shoulder), pole);
    const glm::dmat3 upper = segment_frame(glm::normalize(elbow - shoulder), n);
    const glm::dmat3 fore = segment_frame(glm::normalize(hand - elbow), n);
    const Quat qu = glm::normalize(glm::quat_cast(upper * glm::transpose(rest)));
    const Quat qf = glm::normalize(glm::quat_cast(fore * glm::transpose(rest)));
    pose.rotation[index(shoulder_joint(h))] = qu;
    pose.rotation[index(elbow_joint(h))] = qf;
    pose.rotation[index(hand_joint(h))] = qf;
  }
  return pose;
}

}  // namespace brachiate
