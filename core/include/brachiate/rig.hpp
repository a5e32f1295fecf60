#pragma once
// The gibbon rig: the paper's five parts (torso, two upper arms, two forearms) with joints at
// shoulders, elbows and hands, plus a shoulder girdle (clavicles rooted at the top of the thorax,
// the gibbon's very mobile shoulders), a spine that lets the thorax turn on the pelvis, a neck and
// head, and tucked legs, so that exports look like a gibbon.
//
// Body frame: X to the gibbon's right, Y forward (out of the chest), Z up the spine; right-handed.
#include <brachiate/scene.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace brachiate {

using Quat = glm::dquat;

enum class Hand : int { Left = 0, Right = 1 };
constexpr Hand other(Hand h) { return h == Hand::Left ? Hand::Right : Hand::Left; }
const char* hand_name(Hand h);  // "left", "right"

// Joint names follow the convention Blender, Maya and Unreal retargeting tools recognise.
enum class Joint : int {
  Hips,  // root: the body centre, the pendulum point one reach from the locked hold; the pelvis
  Spine,  // lower back: the thorax turns on the pelvis here
  Neck,   // top of the thorax
  Head,
  LeftShoulder,  // clavicle: rooted at the top of the sternum (a child of Spine)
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
  double clavicle_length = 0.0;      // sternoclavicular joint to shoulder joint
  double shoulder_height = 0.0;      // shoulder joints above the body centre at rest
  double max_arm_extension = 0.99;   // shoulder-to-hand distance at most this x (upper + fore)
  double soft_reach_start = 0.9;     // a free hand in mid-swing eases into full extension from
                                     // this x (upper + fore), so its elbow never whips straight
  double girdle_follow = 0.25;       // share of the arm's swing the clavicle turns with it
  double girdle_max_angle = 0.96;    // radians (55 deg) the clavicle turns from rest at most
  double shoulder_zone_radius = 0.0; // the torso's shoulder zone: a capsule between the rest
                                     // shoulders, this thick, that each shoulder joint stays in
  // Rest pose (a T-pose, body frame = world): each joint's offset from its parent.
  std::array<Vec3, kJointCount> rest_offset{};
  // Rest position of each joint relative to the body centre, body frame.
  std::array<Vec3, kJointCount> rest_position{};
  Vec3 clavicle_rest_dir(Hand h) const;  // unit, body frame
  Vec3 pole_local(Hand h) const;         // elbow pole direction at rest (arm out sideways), body frame
  Vec3 pole_for(Hand h, const Vec3& arm) const;  // elbow pole for an arm pointing along `arm`
                                                 // (thorax frame): smooth in the arm's direction
  // The farthest a hand can be from the body centre (the thorax turned towards it, the girdle
  // raised and the arm at max_arm_extension).
  double max_reach() const;
};

// Dimensions come from the parameters (see docs/parameters.md for each rule and its source).
// Throws InvalidArgument naming the field and its range for a NaN, out-of-range or
// inconsistent value (an arm_length the shoulder and arm cannot reach).
Rig make_rig(const GibbonParams& params);

struct RigPose {
  std::array<Vec3, kJointCount> position{};  // world
  std::array<Quat, kJointCount> rotation{};  // world; maps rest (T-pose) to current
  std::array<bool, 2> contact{false, false};           // left, right: hand on a hold
  std::array<HandholdId, 2> hold{-1, -1};               // the hold each hand is on, -1 if none

  const Vec3& at(Joint j) const { return position[index(j)]; }
  Vec3 body() const { return position[index(Joint::Hips)]; }
};

// Poses the whole rig from the body's position and orientation (body frame -> world: the pelvis)
// and a target for each hand. Each clavicle turns with its arm (girdle_follow of the way) and
// further, up to girdle_max_angle, only if the hand needs it to be within reach. If the `pinned`
// hand (the locked hand; by default the one nearer the body's up axis) is still out of reach, the
// thorax turns on the pelvis towards it just as far as needed, so a pinned hand within max_reach()
// of the body lands exactly on its target. Elbows come from two-bone IK with a pole fixed in the
// thorax frame (so they never flip). A hand target out of reach is pulled in towards its shoulder.
// Every bone keeps its rest length.
RigPose pose_rig(const Rig& rig, const Vec3& body, const Quat& orientation,
                 const std::array<Vec3, 2>& hand_targets, std::optional<Hand> pinned = std::nullopt);

// A hand counts as on its hold (RigPose::contact) only within this distance of it.
inline constexpr double kHoldTolerance = 1e-3;  // m
// How long before a grasp the thorax hands the body over from the locked hand to the grasping
// hand when the rig cannot hold both holds at once (spans over about 1.2 m: two arms and the
// shoulders, Reda et al. 2022's dimensions, span 1.23 m at most).
inline constexpr double kHandoverTime = 0.25;  // s

// A swing's frame: as pose_rig with `pinned` the locked hand, but by `handover` (0 to 1) the thorax
// turns from where the locked hand needs it to where the other (grasping) hand needs it, so at 1
// the grasping hand lands exactly and the locked hand may fall short of its hold: it lets go a
// moment before the catch instead of the arm stretching or the body snapping.
// `free_exact` (0 to 1) is how exactly the other, free hand follows a target near full reach: 1
// stops it dead at max_arm_extension (a grasp); 0 eases it from soft_reach_start (mid-swing),
// so the elbow moves no faster than the hand. Solvers pass free_reach_exact(t, duration).
//
// `memory` carries a free elbow on from the frame before. No pole the elbow's bend can follow is
// smooth for every arm direction (a field of directions across every arm direction has a
// singularity somewhere: the hairy-ball theorem), and a simulated free hand goes everywhere: where
// it crosses the pole's singular direction the elbow flipped round, up to 0.45 m in a frame.
// The free elbow instead keeps `keep` of its direction in the thorax from the previous frame and
// turns towards the pole by the rest. Solvers take it from swing_elbow_memory, which lets it
// settle onto the pole over a swing's last moment, where the next swing, starting from the pole,
// picks it up.
struct ElbowMemory {
  const RigPose* previous = nullptr;  // the frame before, or none
  double keep = 0.0;                  // 0 to 1
  int hand = -1;                      // set by pose_rig: the free hand
  double dt = 0.0;                    // s since the frame before
  double radial = 0.0;                // 0 to 1: how far the hand's reach rate is held (see pose_rig)
};
// A swing's free elbow memory at time t of a swing of `duration`, the frame before posed at
// previous_t (none: no memory): elbow_keep(t - previous_t) x (1 - handover_weight(t, duration, true)).
// Its reach rate is held (radial 1) from the start until the grasp's last kHandoverTime, where it
// eases to 0 so the hand lands exactly.
ElbowMemory swing_elbow_memory(const RigPose* previous, double previous_t, double t, double duration);
double elbow_keep(double dt);  // exp(-dt / 0.1 s): the elbow turns onto its pole over about 0.3 s, under 5 degrees a frame

//
// `release` (0 to 1) is the handover's mirror at a swing's start: by that weight the thorax keeps
// the turn on the pelvis the last swing left it with (`release_chest`, in the hips frame: the
// incoming SwingState::chest), easing to where the locked hand needs it. Solvers pass
// release_weight(t) when the swing starts from the other hand's hold.
RigPose pose_rig(const Rig& rig, const Vec3& body, const Quat& orientation,
                 const std::array<Vec3, 2>& hand_targets, Hand pinned, double handover, double free_exact = 1.0,
                 const ElbowMemory& memory = {}, double release = 0.0, const Quat& release_chest = Quat(1, 0, 0, 0));
// 1 - smoothstep(t / kHandoverTime): the thorax turns from the old hold's hand to the locked one
// over a swing's first quarter second (a physics grasp, short of the contact pose, left the
// thorax turned; the next swing's first frame straightened it, the shoulders 5-6 cm in a frame).
double release_weight(double t);

// How exactly a swing's free hand follows its target at time t (0 mid-swing, easing to 1 over the
// last kHandoverTime, 1 at and after the end): it lands exactly, at the low speed of a grasp.
// It starts at `start` (the incoming HandState::exact: 0 for a hand a handover let go, which the
// last swing left at a softened reach; 1 for a hand leaving its hold) and eases to 0 over the
// first kHandoverTime. Starting exact after a handover, the arm snapped out to full reach in the
// first frame (the elbow 5 cm, just over the joint-step limit, in every such swing).
double free_reach_exact(double t, double duration, double start = 1.0);

// True when, with the body here, both hands lie exactly (1e-9 m) on their holds with `pinned`
// pinned: no handover is needed.
bool holds_both(const Rig& rig, const Vec3& body, const Quat& orientation, const std::array<Vec3, 2>& holds,
                Hand pinned);

// The handover at time t of a swing of `duration`: 0 when not needed, else 0 until the last
// kHandoverTime (at most half the swing), then easing (zero speed at both ends) to 1 at the end
// and after it.
double handover_weight(double t, double duration, bool needed);

// Marks hand h in the pose as on `hold` (at `at`) when it lies within kHoldTolerance of it, and
// as free otherwise: a pose never claims a grip its hand does not have.
void grip(RigPose& pose, Hand h, HandholdId hold, const Vec3& at);

// How far (m) a shoulder joint lies outside the torso's shoulder zone, measured in the thorax
// frame (0 when it is on the torso, as it always should be).
double shoulder_detachment(const Rig& rig, const RigPose& pose, Hand h);

// The body orientation whose up axis is `up` and whose right axis is `right` projected to be
// perpendicular to it. `right` parallel to `up` falls back to any perpendicular.
Quat body_orientation(const Vec3& up, const Vec3& right);

// Two-bone IK: elbow position for shoulder s, target t, segment lengths a, b, pole direction.
// The target is reached exactly when |t - s| <= a + b.
Vec3 two_bone_elbow(const Vec3& s, const Vec3& t, double a, double b, const Vec3& pole);

}  // namespace brachiate
