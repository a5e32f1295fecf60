#pragma once
// The gibbon rig: the paper's five parts (torso, two upper arms, two forearms) with joints at
// shoulders, elbows and hands, plus clavicles (the gibbon's very mobile shoulder girdle), a head
// and tucked legs that follow the body, so that exports look like a gibbon.
//
// Body frame: X to the gibbon's right, Y forward (out of the chest), Z up the spine; right-handed.
#include <brachiate/scene.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <cstddef>
#include <string_view>

namespace brachiate {

using Quat = glm::dquat;

enum class Hand : int { Left = 0, Right = 1 };
constexpr Hand other(Hand h) { return h == Hand::Left ? Hand::Right : Hand::Left; }
const char* hand_name(Hand h);  // "left", "right"

// Joint names follow the convention Blender, Maya and Unreal retargeting tools recognise.
enum class Joint : int {
  Hips,  // root: the body centre, the pendulum point one reach from the locked hold
  Spine,
  Neck,
  Head,
  LeftShoulder,  // clavicle: pivots at the body centre
  LeftArm,       // shoulder joint (upper arm)
  LeftForeArm,   // elbow
  LeftHand,
  RightShoulder,
  RightArm,
  RightForeArm,
  RightHand,
  LeftUpLeg,
  LeftLeg,
  LeftFoot,
  RightUpLeg,
  RightLeg,
  RightFoot,
};
inline constexpr std::size_t kJointCount = 18;
const char* joint_name(Joint j);
int joint_parent(Joint j);  // index of the parent joint, -1 for Hips
constexpr std::size_t index(Joint j) { return static_cast<std::size_t>(j); }
Joint clavicle_joint(Hand h);
Joint shoulder_joint(Hand h);
Joint elbow_joint(Hand h);
Joint hand_joint(Hand h);

struct Rig {
  GibbonParams params;
  double clavicle_length = 0.0;  // body centre to shoulder joint
  double max_arm_extension = 0.9;  // shoulder-to-hand distance at most this x (upper + fore)
  // Rest pose (a T-pose, body frame = world): each joint's offset from its parent.
  std::array<Vec3, kJointCount> rest_offset{};
  // Rest position of each joint relative to the body centre, body frame.
  std::array<Vec3, kJointCount> rest_position{};
  Vec3 clavicle_rest_dir(Hand h) const;  // unit, body frame
  Vec3 pole_local(Hand h) const;         // elbow pole direction, body frame
};

// Dimensions come from the parameters: reach arm_length from body centre to hand, arm segments
// upper_arm_length and forearm_length, clavicles long enough that a hand one reach away is
// always within max_arm_extension of its shoulder.
Rig make_rig(const GibbonParams& params);

struct RigPose {
  std::array<Vec3, kJointCount> position{};  // world
  std::array<Quat, kJointCount> rotation{};  // world; maps rest (T-pose) to current
  std::array<bool, 2> contact{false, false};           // left, right: hand on a hold
  std::array<HandholdId, 2> hold{-1, -1};               // the hold each hand is on, -1 if none

  const Vec3& at(Joint j) const { return position[index(j)]; }
  Vec3 body() const { return position[index(Joint::Hips)]; }
};

// Poses the whole rig from the body's position and orientation (body frame -> world) and a
// target for each hand. Clavicles turn towards a hand only as far as needed to bring it within
// reach; elbows come from two-bone IK with a pole fixed in the body frame (so they never flip).
// A hand target out of reach is pulled in towards its shoulder.
RigPose pose_rig(const Rig& rig, const Vec3& body, const Quat& orientation,
                 const std::array<Vec3, 2>& hand_targets);

// The body orientation whose up axis is `up` and whose right axis is `right` projected to be
// perpendicular to it. `right` parallel to `up` falls back to any perpendicular.
Quat body_orientation(const Vec3& up, const Vec3& right);

// Two-bone IK: elbow position for shoulder s, target t, segment lengths a, b, pole direction.
// The target is reached exactly when |t - s| <= a + b.
Vec3 two_bone_elbow(const Vec3& s, const Vec3& t, double a, double b, const Vec3& pole);

}  // namespace brachiate
