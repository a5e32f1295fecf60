#include <brachiate/error.hpp>
#include <brachiate/rig.hpp>

#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <sstream>

#include "vector_math.hpp"

namespace brachiate {

using detail::any_perpendicular;
using detail::rotation_between;

namespace {

constexpr std::array<const char*, kJointCount> kNames = {
    "Hips",          "Spine",    "Neck",         "Head",          "LeftShoulder", "LeftArm",
    "LeftForeArm",   "LeftHand", "RightShoulder", "RightArm",     "RightForeArm", "RightHand",
    "LeftUpLeg",     "LeftLeg",  "LeftFoot",      "RightUpLeg",   "RightLeg",     "RightFoot"};
// Clavicles hang from the Spine (the thorax), not the pelvis: the shoulders go where the chest goes.
constexpr std::array<int, kJointCount> kParents = {-1, 0, 1, 2, 1, 4, 5, 6, 1, 8, 9, 10, 0, 12, 13, 0, 15, 16};

double side(Hand h) { return h == Hand::Left ? -1.0 : 1.0; }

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

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// A finite value in [lo, hi] (lo excluded when open_lo), or an InvalidArgument naming the field.
void check(const char* field, double v, double lo, double hi, bool open_lo = true) {
  if (!std::isfinite(v) || (open_lo ? v <= lo : v < lo) || v > hi)
    throw InvalidArgument("rig: gibbon." + std::string(field) + " is " + fmt(v) + "; it must be in " +
                          (open_lo ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "] m");
}

// The thorax in a pose: where the Spine joint is and how the chest is turned (rest -> world).
struct Chest {
  Vec3 spine;
  Quat q;
};

Vec3 chest_point(const Rig& r, const Chest& c, Joint j) {
  return c.spine + c.q * (r.rest_position[index(j)] - r.rest_position[index(Joint::Spine)]);
}

// The arm's reach near full extension, softened: exact up to soft_start of the hard limit, then
// easing (C1) towards the limit instead of stopping dead on it. A two-bone elbow moves 3.5 times
// as fast as the hand's extension at 99% of the arm's length; the ease keeps it near 1 times.
double soft_reach(double d, double soft_start, double limit) {
  if (d <= soft_start || limit <= soft_start) return std::min(d, limit);
  const double w = limit - soft_start;
  return soft_start + w * (1.0 - std::exp(-(d - soft_start) / w));
}

// The least x in [lo, hi] where `excess` (continuous, falling through zero once: over zero at lo,
// at most zero at hi, whose values e_lo and e_hi are) is at most zero, within 1e-15: regula falsi
// with the Illinois correction, halving the bracket where that stalls. The thorax and clavicle
// searches below took 60 halvings each (over a third of a blend's time); this takes about ten
// evaluations for the same point (what a halving found to the last bit, this to a few).
template <class Excess>
double least_not_over(const Excess& excess, double lo, double hi, double e_lo, double e_hi) {
  constexpr double kTolerance = 1e-15;
  int kept = 0;  // which end the last step kept: +1 lo, -1 hi
  double width = hi - lo;
  for (int it = 0; it < 200 && hi - lo > kTolerance; ++it) {
    double x = hi - e_hi * ((hi - lo) / (e_hi - e_lo));
    // Halve instead where the step would not move inside the bracket, and on every third step
    // where the last three have not halved it (a flat or a sharply bent excess).
    const bool halve = it % 3 == 2 && hi - lo > 0.5 * width;
    if (it % 3 == 2) width = hi - lo;
    if (halve || !(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double e = excess(x);
    if (e <= 0.0) {
      hi = x;
      e_hi = e;
      if (kept == 1) e_lo *= 0.5;
      kept = 1;
    } else {
      lo = x;
      e_lo = e;
      if (kept == -1) e_hi *= 0.5;
      kept = -1;
    }
  }
  return hi;
}

// The clavicle for one hand: its rotation (world, applied after the chest's) and the shoulder
// position it gives.
struct Girdle {
  Quat turn{1, 0, 0, 0};
  Vec3 shoulder{0.0};
  bool reaches = false;  // the target is within max_arm_extension of the shoulder
};

// `extra` (0 to 1) scales the turn beyond girdle_follow that a target out of reach asks for: a
// free hand in mid-swing (see pose_rig's free_exact) does not drag its shoulder after it.
Girdle girdle(const Rig& r, const Chest& c, Hand h, const Vec3& target, bool as_far_as_allowed, double extra = 1.0) {
  const Vec3 root = chest_point(r, c, clavicle_joint(h));
  const Vec3 d0 = c.q * r.clavicle_rest_dir(h);
  const Vec3 to_t = target - root;
  const double limit = r.max_arm_extension * (r.params.upper_arm_length + r.params.forearm_length);
  const double dist = glm::length(to_t);
  const Vec3 dir = dist > 1e-12 ? to_t / dist : d0;
  const double angle = std::acos(std::clamp(glm::dot(d0, dir), -1.0, 1.0));
  Vec3 axis = glm::cross(d0, dir);
  axis = glm::length(axis) > 1e-12 ? glm::normalize(axis) : any_perpendicular(d0);
  const double amax = angle > 1e-12 ? std::min(1.0, r.girdle_max_angle / angle) : 0.0;
  // Towards a target nearly opposite the clavicle's rest direction (an arm raised forward over
  // the head and across) the least turn's axis is undefined, and it flipped round as a hand
  // passed there: the shoulder jumped 10-12 cm in a frame. From 126 to 171 degrees the turn
  // goes over to one about a fixed axis, the one that lifts the clavicle towards the chest's up.
  // (Over 153-171 degrees only, a physics hand sweeping through the band at 6 degrees a frame
  // swung the clavicle 37 degrees in a frame, its shoulder 6 cm.)
  const Vec3 lift = detail::safe_normalize(glm::cross(d0, c.q * Vec3{0, 0, 1}), any_perpendicular(d0));
  const double over = detail::smoothstep((angle - 0.7 * std::numbers::pi) / (0.25 * std::numbers::pi));
  auto at = [&](double a) {
    Girdle g;
    g.turn = glm::angleAxis(a * angle, axis);
    if (over > 0.0) g.turn = glm::normalize(glm::slerp(g.turn, glm::angleAxis(a * angle, lift), over));
    g.shoulder = root + r.clavicle_length * (g.turn * d0);
    g.reaches = glm::length(target - g.shoulder) <= limit;
    return g;
  };
  if (as_far_as_allowed) return at(amax);
  // The clavicle follows the arm part of the way, and shrugs further as the arm nears full
  // extension. The least turn that brings the target within reach is ill-conditioned (the
  // clavicle gains the shoulder only a centimetre or two, flattening as it comes round to the
  // target, so a millimetre of target can ask for 30 degrees more), so the shrug grows in
  // proportion to the arm's extension from soft_reach_start x (upper + fore) instead, reaching
  // the full turn where that turn is just enough. That is at least the least turn (the distance
  // falls fastest first) and spreads the clavicle's range over centimetres of the arm's reach.
  const double a = std::min(r.girdle_follow, amax);
  const Girdle g = at(a);
  const double onset = std::min(limit, r.soft_reach_start * (r.params.upper_arm_length + r.params.forearm_length));
  const double d_follow = glm::length(target - g.shoulder);
  if (d_follow <= onset || extra <= 0.0) return g;
  const Girdle far = at(amax);
  const double d_far = glm::length(target - far.shoulder);
  // A soft hand (extra below 1, see pose_rig's free_exact) need not reach: its shrug spreads over
  // at least kMinGirdleGain more, continuously in `extra`.
  constexpr double kMinGirdleGain = 0.05;  // m
  const double ex = std::clamp(extra, 0.0, 1.0);
  const double gain = std::max(0.0, d_follow - d_far) + (1.0 - ex) * std::max(0.0, kMinGirdleGain - (d_follow - d_far));
  const double span = limit - onset + gain;
  const double share = span > 1e-12 ? std::clamp((d_follow - onset) / span, 0.0, 1.0) : 1.0;
  double turn = a + share * (amax - a);
  // No further from its shoulder than soft_reach of the distance the following clavicle leaves
  // (easing towards full reach instead of stopping dead on it, where an exact hand's elbow whipped
  // straight at 6 m/s and stopped), the clavicle turning further as far as it goes; a soft hand
  // by `extra` of that turn, continuously.
  const double want = soft_reach(d_follow, onset, limit);
  const double d_turn = glm::length(target - at(turn).shoulder);
  if (d_turn > want) {
    if (d_far >= want) {
      turn = amax;
    } else {
      turn = least_not_over([&](double x) { return glm::length(target - at(x).shoulder) - want; }, turn, amax,
                            d_turn - want, d_far - want);
    }
  }
  return at(a + ex * (turn - a));
}

// girdle(r, c, h, target, true).shoulder, the shoulder with the clavicle raised as far as allowed
// towards the target, without girdle()'s quaternions: the clavicle turns onto the target's
// direction where that is within girdle_max_angle of its rest direction, else by that angle
// towards it (cos_max and sin_max its cosine and sine). Past 0.7 pi, where girdle() eases over to
// its lift axis, it is girdle() itself. The thorax searches below evaluate this a score of times
// a pose.
// (rest_dir is r.clavicle_rest_dir(h), found once by the caller for its search.)
Vec3 raised_shoulder(const Rig& r, const Chest& c, Hand h, const Vec3& target, double cos_max, double sin_max,
                     const Vec3& rest_dir) {
  static const double kCosLiftBand = std::cos(0.7 * std::numbers::pi);
  const Vec3 root = chest_point(r, c, clavicle_joint(h));
  const Vec3 d0 = c.q * rest_dir;
  const Vec3 to_t = target - root;
  const double dist = glm::length(to_t);
  if (!(dist > 1e-12)) return root + r.clavicle_length * d0;
  const Vec3 dir = to_t / dist;
  const double cosang = std::clamp(glm::dot(d0, dir), -1.0, 1.0);
  if (cosang < kCosLiftBand) return girdle(r, c, h, target, true).shoulder;
  if (cosang >= cos_max) return root + r.clavicle_length * dir;
  const Vec3 across = detail::safe_normalize(dir - cosang * d0, any_perpendicular(d0));
  return root + r.clavicle_length * (cos_max * d0 + sin_max * across);
}

// The cosine and sine of the girdle's largest turn, found once per angle (every pose reads them).
struct CosSin {
  double c = 1.0, s = 0.0;
};
CosSin girdle_max_cos_sin(const Rig& r) {
  thread_local double angle = 0.0;
  thread_local CosSin cs{};
  if (!(r.girdle_max_angle == angle)) {
    angle = r.girdle_max_angle;
    cs = {std::cos(angle), std::sin(angle)};
  }
  return cs;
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
  return glm::normalize(rest_position[index(shoulder_joint(h))] - rest_position[index(clavicle_joint(h))]);
}

// Elbows point back and a little down with the arm straight out sideways (the rest pose).
Vec3 Rig::pole_local(Hand h) const {
  (void)h;
  return glm::normalize(Vec3{0.0, -1.0, -0.2});
}

// The rest pole carried to the arm's direction by the shortest turn from raised sideways (45
// degrees up, in the body's side plane): back for an arm overhead or hanging, out for an arm
// reaching forward. It turns smoothly with the arm everywhere except pointing down and across into
// the belly, where no hand goes. (A fixed pole flips the elbow round whenever the arm passes
// through it: a gibbon's arm reaching back and up to the hold it leaves passed through "back",
// and its elbow spun at up to 16 m/s. Carried from straight out sideways, the pole flipped for an
// arm across the chest, where a physics free hand passes: the elbow jumped 0.43 m in a frame.)
// In the side plane (overhead, out, hanging) both carries give the same pole.
namespace {
Vec3 carry(const Vec3& from, const Vec3& to, const Vec3& p) {
  // Rodrigues' rotation of p by the shortest turn taking unit `from` to unit `to` (axis from x to).
  const double c = glm::dot(from, to);
  const Vec3 k = glm::cross(from, to);
  return p * c + glm::cross(k, p) + k * (glm::dot(k, p) / (1.0 + c));
}

// What pole_for and the arm's rotations read of each arm's rest pose, the same for every rig:
// found once (the same arithmetic) instead of at every pose.
struct ArmRest {
  Vec3 pole, raised, pole_raised;
  glm::dmat3 frame_t;  // the rest segment frame, transposed
};
const ArmRest& arm_rest(Hand h) {
  static const std::array<ArmRest, 2> rests = [] {
    std::array<ArmRest, 2> r;
    for (Hand hand : {Hand::Left, Hand::Right}) {
      ArmRest& a = r[static_cast<std::size_t>(hand)];
      a.pole = glm::normalize(Vec3{0.0, -1.0, -0.2});  // Rig::pole_local
      a.raised = glm::normalize(Vec3{side(hand), 0.0, 1.0});
      a.pole_raised = carry(Vec3{side(hand), 0.0, 0.0}, a.raised, a.pole);
      const Vec3 rest_arm = Vec3{side(hand), 0, 0};
      a.frame_t = glm::transpose(segment_frame(rest_arm, bend_normal(rest_arm, a.pole)));
    }
    return r;
  }();
  return rests[static_cast<std::size_t>(h)];
}
}  // namespace

Vec3 Rig::pole_for(Hand h, const Vec3& arm) const {
  const ArmRest& rest = arm_rest(h);
  const double n = glm::length(arm);
  if (!(n > 1e-12)) return pole_local(h);
  const Vec3 d = arm / n;
  if (glm::dot(rest.raised, d) < -0.999999) return glm::normalize(rest.pole_raised);
  return glm::normalize(carry(rest.raised, d, rest.pole_raised));
}

double Rig::max_reach() const {
  // Straight down from the body centre, where the thorax must turn right round to face the
  // target: every direction reaches at least as far (the thorax turns on the body centre, and
  // facing the target is the same turned girdle in every direction). By bisection.
  double lo = 0.0, hi = 2.0 * (shoulder_height + clavicle_length + params.upper_arm_length + params.forearm_length);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const Vec3 t{0, 0, -mid};
    const RigPose p = pose_rig(*this, Vec3{0.0}, Quat(1, 0, 0, 0), {t, Vec3{-0.3, 0, 0}}, Hand::Left);
    (glm::length(p.at(Joint::LeftHand) - t) < 1e-12 ? lo : hi) = mid;
  }
  return lo;
}

Rig make_rig(const GibbonParams& p) {
  check("mass", p.mass, 0.0, 200.0);
  check("arm_length", p.arm_length, 0.0, 5.0);
  check("upper_arm_length", p.upper_arm_length, 0.0, 5.0);
  check("forearm_length", p.forearm_length, 0.0, 5.0);
  check("shoulder_width", p.shoulder_width, 0.0, 5.0);
  check("torso_length", p.torso_length, 0.0, 5.0);
  check("leg_length", p.leg_length, 0.0, 5.0);
  Rig r;
  r.params = p;
  const double T = p.torso_length, W = p.shoulder_width;
  // The body centre (the pendulum point) sits low in the trunk of a gibbon hanging with its legs
  // tucked: the shoulders 0.8 of the torso above it, the hip joints the rest below.
  r.shoulder_height = 0.8 * T;

  auto& P = r.rest_position;
  P[index(Joint::Hips)] = {0, 0, 0};
  // The thorax turns on the pelvis about the body centre, so a hand reaches equally far in every
  // direction once the chest faces it.
  P[index(Joint::Spine)] = {0, 0, 0};
  P[index(Joint::Neck)] = {0, -0.02 * T, r.shoulder_height + 0.1 * W};
  P[index(Joint::Head)] = P[index(Joint::Neck)] + Vec3{0, 0.05 * T, 0.18 * T};
  for (Hand h : {Hand::Left, Hand::Right}) {
    const double s = side(h);
    // Sternoclavicular joints: at the top of the sternum, in front, close to the midline, a little
    // above the shoulder joints; the girdle runs out, back and down to the humeral head, so that
    // turning it up (a gibbon's shrug) lifts the shoulder towards the ears.
    P[index(clavicle_joint(h))] = {s * 0.11 * W, 0.15 * W, r.shoulder_height + 0.23 * W};
    P[index(shoulder_joint(h))] = {s * 0.5 * W, 0, r.shoulder_height};
    P[index(elbow_joint(h))] = P[index(shoulder_joint(h))] + Vec3{s * p.upper_arm_length, 0, 0};
    P[index(hand_joint(h))] = P[index(elbow_joint(h))] + Vec3{s * p.forearm_length, 0, 0};
  }
  // Legs tucked as a brachiating gibbon holds them: thighs drawn up forward to about level, knees
  // bent about 140 degrees, the feet tucked under, 0.22 m from the body centre. The feet are the
  // joints farthest from the hold; hanging 0.37 m below the body (knees bent 90 degrees, shins
  // down) they swept 6-7 m/s through the bottom of a two-reach swing where the body moves at 4.
  // (Leg flexion is also one of a gibbon's levers on its swing: Usherwood, Larson and Bertram.)
  const double hip_drop = T - r.shoulder_height;
  const double thigh = 0.5 * p.leg_length, shin = 0.5 * p.leg_length;  // femur about as long as tibia
  const Joint up_leg[2] = {Joint::LeftUpLeg, Joint::RightUpLeg};
  const Joint leg[2] = {Joint::LeftLeg, Joint::RightLeg};
  const Joint foot[2] = {Joint::LeftFoot, Joint::RightFoot};
  for (int i = 0; i < 2; ++i) {
    const double s = i == 0 ? -1.0 : 1.0;
    P[index(up_leg[i])] = {s * 0.3 * W, 0, -hip_drop};
    P[index(leg[i])] = P[index(up_leg[i])] + thigh * glm::normalize(Vec3{s * 0.25, 0.9, 0.09});
    P[index(foot[i])] = P[index(leg[i])] + shin * glm::normalize(Vec3{s * 0.05, -0.76, -0.72});
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const int parent = kParents[j];
    r.rest_offset[j] = parent < 0 ? P[j] : P[j] - P[static_cast<std::size_t>(parent)];
  }
  r.clavicle_length = glm::length(r.rest_offset[index(Joint::LeftArm)]);
  // The shoulder moves at most a chord of the clavicle's turn from its rest place.
  r.shoulder_zone_radius = 2.0 * r.clavicle_length * std::sin(0.5 * r.girdle_max_angle) + 1e-3;
  const double reach = r.max_reach();
  if (p.arm_length > reach)
    throw InvalidArgument("rig: gibbon.arm_length is " + fmt(p.arm_length) + " m; it must be in (0, " + fmt(reach) +
                          "] m, the farthest the shoulder girdle and arm (upper_arm_length + forearm_length = " +
                          fmt(p.upper_arm_length + p.forearm_length) +
                          " m) reach from the body centre; lengthen the arm segments or shorten arm_length");
  return r;
}

Quat body_orientation(const Vec3& up, const Vec3& right) {
  const Vec3 z = glm::normalize(up);
  Vec3 x = right - glm::dot(right, z) * z;
  const double n = glm::length(x);
  x = n < 1e-9 ? any_perpendicular(z) : x / n;
  // (Normalised: for `right` within a few degrees of `up` the frame is orthogonal only to about
  // 1e-16 / |x|, and quat_cast's quaternion as far from unit.)
  return glm::normalize(glm::quat_cast(glm::dmat3(x, glm::cross(z, x), z)));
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

namespace {

// The thorax for a pinned hand: turned on the pelvis only if the hand is out of reach with the
// girdle raised as far as it goes, towards the target, just as far as needed (monotone in the turn).
// By `soft` (0 to 1: the other hand's freedom, 1 - its exactness) it turns further, as far as
// keeps the raised shoulder soft_reach of the untouched distance from the target: the thorax
// starts turning as the arm nears full reach and takes over smoothly. (Turning only once the arm
// was straight, a physics elbow whipped straight at 6 m/s and the neck's speed halved in a frame.)
// A hand that must be exact too (soft 0: both on holds) keeps the least turn, which lets it reach.
Chest pinned_chest(const Rig& rig, const Vec3& body, const Quat& orientation, Hand pin, const Vec3& target,
                   double soft = 0.0) {
  Chest chest{body + orientation * rig.rest_position[index(Joint::Spine)], orientation};
  const double span = rig.params.upper_arm_length + rig.params.forearm_length;
  const double limit = rig.max_arm_extension * span, onset = std::min(limit, rig.soft_reach_start * span);
  const CosSin most = girdle_max_cos_sin(rig);
  const double cos_max = most.c, sin_max = most.s;
  const Vec3 rest_dir = rig.clavicle_rest_dir(pin);
  const double d0 = glm::length(target - raised_shoulder(rig, chest, pin, target, cos_max, sin_max, rest_dir));
  const double sf = std::isfinite(soft) ? std::clamp(soft, 0.0, 1.0) : 0.0;
  const double want = sf > 0.0 ? soft_reach(d0, onset, limit) : limit;
  if (d0 <= want) return chest;
  const Vec3 from = glm::normalize(orientation * (rig.rest_position[index(shoulder_joint(pin))] -
                                                  rig.rest_position[index(Joint::Spine)]));
  const Vec3 to = detail::safe_normalize(target - chest.spine, from);
  const Quat full = rotation_between(from, to, orientation * Vec3{0, 1, 0});
  // slerp(identity, full, beta) is the turn about full's axis by beta of its angle (full's w is
  // never negative: the least turn).
  const Vec3 full_axis{full.x, full.y, full.z};
  const double full_sin = glm::length(full_axis), full_half = std::atan2(full_sin, full.w);
  const Vec3 axis = full_sin > 0.0 ? full_axis / full_sin : Vec3{1, 0, 0};
  auto chest_at = [&](double beta) {
    const double a = beta * full_half;
    const Vec3 v = std::sin(a) * axis;
    return Chest{chest.spine, glm::normalize(Quat(std::cos(a), v.x, v.y, v.z) * orientation)};
  };
  auto least = [&](double reach) {
    auto excess = [&](double beta) {
      return glm::length(target - raised_shoulder(rig, chest_at(beta), pin, target, cos_max, sin_max, rest_dir)) - reach;
    };
    const double e_hi = excess(1.0);
    return e_hi > 0.0 ? 1.0 : least_not_over(excess, 0.0, 1.0, d0 - reach, e_hi);
  };
  const double hard = d0 <= limit ? 0.0 : least(limit);
  if (sf <= 0.0) return chest_at(hard);
  return chest_at(hard + sf * (std::max(hard, least(want)) - hard));
}

// A clavicle held through a handover: its turn in the thorax frame where the locked hand had it
// (`local`), easing by `w` to the turn that merely follows the arm.
struct HeldClavicle {
  int hand = -1;  // the hand, or -1 for none
  Quat local{1, 0, 0, 0};
  double w = 0.0;
};

RigPose pose_with_chest(const Rig& rig, const Vec3& body, const Quat& orientation,
                        const std::array<Vec3, 2>& hand_targets, const Chest& chest,
                        const std::array<double, 2>& exact = {1.0, 1.0}, const HeldClavicle& held = {},
                        const ElbowMemory& memory = {}) {
  const GibbonParams& p = rig.params;
  const double a = p.upper_arm_length, b = p.forearm_length;
  auto target = [&](Hand h) { return hand_targets[static_cast<std::size_t>(h)]; };
  RigPose pose;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    pose.position[j] = body + orientation * rig.rest_position[j];
    pose.rotation[j] = orientation;
  }
  for (Joint j : {Joint::Spine, Joint::Neck, Joint::Head, Joint::LeftShoulder, Joint::RightShoulder}) {
    pose.position[index(j)] = chest_point(rig, chest, j);
    pose.rotation[index(j)] = chest.q;
  }
  const double reach_limit = rig.max_arm_extension * (a + b);
  for (Hand h : {Hand::Left, Hand::Right}) {
    Vec3 t = target(h);
    const double ex = std::clamp(exact[static_cast<std::size_t>(h)], 0.0, 1.0);
    Girdle g;
    if (held.hand != static_cast<int>(h)) {
      g = girdle(rig, chest, h, t, false, ex);
    } else {
      const Girdle follow = girdle(rig, chest, h, t, false, 0.0);
      const Quat follow_local = glm::inverse(chest.q) * follow.turn * chest.q;
      g.turn = glm::normalize(chest.q * glm::slerp(held.local, follow_local, held.w) * glm::inverse(chest.q));
      g.shoulder = chest_point(rig, chest, clavicle_joint(h)) + rig.clavicle_length * (g.turn * (chest.q * rig.clavicle_rest_dir(h)));
    }
    const Vec3 shoulder = g.shoulder;
    const double dist = glm::length(t - shoulder);
    // Out of reach: the hand stops at full reach towards its target; closer to the shoulder than
    // the arm can fold (|upper - fore|), at the folded length.
    // A hand that need not be exact (`exact` below 1: a free hand in mid-swing) eases into full
    // reach (soft_reach) so the elbow does not whip straight.
    const double fold = std::abs(a - b) + 1e-9;
    const double soft_start = rig.soft_reach_start * (a + b);
    const double reach = ex >= 1.0 || dist <= soft_start
                             ? std::min(dist, reach_limit)
                             : ex * std::min(dist, reach_limit) + (1.0 - ex) * soft_reach(dist, soft_start, reach_limit);
    double d_new = reach < dist || dist < fold ? std::max(reach, fold) : dist;
    const double radial = std::clamp(memory.radial, 0.0, 1.0);
    if (memory.previous && memory.hand == static_cast<int>(h) && radial > 0.0 && memory.dt > 0.0) {
      // The free arm's extension changes no faster than keeps its elbow under kElbowRadialSpeed
      // from it: near straight, a two-bone elbow moves 1 / (2 sin phi) times as fast as the
      // shoulder-to-hand distance changes (phi the upper arm's angle off that line), so a physics
      // hand folding a straight arm at release, or straightening it towards the next hold, at
      // 4 m/s swung the elbow over 6 m/s. The hand lags its target by up to a few centimetres
      // there (a free hand in mid-swing; exact again over the grasp's last kHandoverTime).
      constexpr double kElbowRadialSpeed = 3.0;  // m/s
      const RigPose& prev = *memory.previous;
      const double d_prev = glm::length(prev.at(hand_joint(h)) - prev.at(shoulder_joint(h)));
      const double d = std::clamp(std::max(d_prev, d_new), fold, a + b);
      const double cos_phi = std::clamp((a * a + d * d - b * b) / (2.0 * a * d), -1.0, 1.0);
      const double sin_phi = std::sqrt(std::max(0.0, 1.0 - cos_phi * cos_phi));
      const double gain = (d * d - a * a + b * b) / (2.0 * d * d);  // |d elbow / d distance| x sin phi
      const double rate = gain > 1e-12 ? kElbowRadialSpeed * sin_phi / gain : 1e9;
      // Only straightening is held: a folding arm held out while its target dives past the
      // shoulder swung the hand round it faster than the target (5-6 cm a frame).
      const double limited = std::min(d_new, d_prev + rate * memory.dt);
      d_new += radial * (limited - d_new);
    }
    if (d_new != dist)
      t = shoulder + d_new * detail::safe_normalize(t - shoulder, chest.q * Vec3{side(h), 0, 0});
    Vec3 pole = chest.q * rig.pole_for(h, glm::inverse(chest.q) * (t - shoulder));
    const double keep = std::clamp(memory.keep, 0.0, 1.0);
    if (memory.previous && keep > 0.0 && memory.hand == static_cast<int>(h)) {
      const RigPose& prev = *memory.previous;
      const Vec3 was = prev.at(elbow_joint(h)) - prev.at(shoulder_joint(h));
      const Vec3 kept = chest.q * (glm::inverse(prev.rotation[index(Joint::Spine)]) * detail::safe_normalize(was, pole));
      pole = detail::safe_normalize(keep * kept + (1.0 - keep) * pole, pole);
    }
    Vec3 elbow = two_bone_elbow(shoulder, t, a, b, pole);
    // The hand lies exactly on the target when reachable. (A soft hand passing close by its
    // shoulder once had its elbow eased towards hanging folded over a band of distances; a hand
    // crossing that band in two or three frames swung the elbow 10 cm a frame, and the memory
    // above, which keeps the elbow's direction through such a pass, does better without it.)
    Vec3 hand = t;
    // The free arm by `radial`; the locked arm through a handover soon after its hand starts to
    // let go (by a quarter of the way the elbow is capped in full).
    // The free elbow is capped in full until its hand is halfway into landing (radial 1/2), then
    // less and less: eased from the first moment, a quarter in let a sixth of an elbow's turn
    // onto its pole through uncapped (6 m/s in a blend at 0.75).
    const double capped_by = memory.hand == static_cast<int>(h) ? std::min(1.0, 2.0 * radial) : std::min(1.0, 4.0 * (1.0 - ex));
    if (memory.previous && memory.hand >= 0 && capped_by > 0.0 && memory.dt > 0.0) {
      // A free elbow moves no faster than kElbowSpeed. Near straight, an arm folding or
      // straightening swings its elbow sideways 1 / (2 sin phi) times the hand's radial speed, on
      // top of the shoulder's own motion: a physics hand folding a straight arm at 4.8 m/s moved
      // the elbow 6.3 m/s (over 5 cm a 1/120 s frame), and a shoulder leaving a just-released
      // hand at 5 m/s, 6.7. The elbow steps towards where the arm wants it at most that fast, on
      // the upper arm's sphere round the shoulder, and the forearm points from it to the target:
      // the free hand lags its target there by a few centimetres (exact again over the grasp's
      // last kHandoverTime, where `radial` eases to 0).
      constexpr double kElbowSpeed = 5.4;  // m/s: 4.5 cm a 1/120 s frame, under the 5 cm step limit
      const Vec3 was = memory.previous->at(elbow_joint(h));
      const Vec3 step = elbow - was;
      const double len = glm::length(step), cap = kElbowSpeed * memory.dt;
      if (len > cap) {
        const Vec3 slow = shoulder + a * detail::safe_normalize(was + step * (cap / len) - shoulder, elbow - shoulder);
        const Vec3 e = shoulder + a * detail::safe_normalize(glm::mix(elbow, slow, capped_by) - shoulder, elbow - shoulder);
        // The forearm from the slowed elbow points at the target; where that elbow still lies
        // one forearm from it, the hand lands on it exactly.
        hand = e + b * detail::safe_normalize(t - e, t - elbow);
        if (glm::length(hand - t) <= 1e-12) hand = t;
        elbow = e;
      }
    }
    pose.position[index(shoulder_joint(h))] = shoulder;
    pose.position[index(elbow_joint(h))] = elbow;
    pose.position[index(hand_joint(h))] = hand;

    pose.rotation[index(clavicle_joint(h))] = glm::normalize(g.turn * chest.q);
    const Vec3 rest_arm = Vec3{side(h), 0, 0};
    const glm::dmat3& rest_t = arm_rest(h).frame_t;
    const Vec3 n = bend_normal(detail::safe_normalize(hand - shoulder, chest.q * rest_arm), pole);
    const glm::dmat3 upper = segment_frame(glm::normalize(elbow - shoulder), n);
    const glm::dmat3 fore = segment_frame(glm::normalize(hand - elbow), n);
    const Quat qu = glm::normalize(glm::quat_cast(upper * rest_t));
    const Quat qf = glm::normalize(glm::quat_cast(fore * rest_t));
    pose.rotation[index(shoulder_joint(h))] = qu;
    pose.rotation[index(elbow_joint(h))] = qf;
    pose.rotation[index(hand_joint(h))] = qf;
  }
  return pose;
}

}  // namespace

RigPose pose_rig(const Rig& rig, const Vec3& body, const Quat& orientation,
                 const std::array<Vec3, 2>& hand_targets, std::optional<Hand> pinned) {
  const Vec3 up = orientation * Vec3{0, 0, 1};
  auto off_up = [&](Hand h) {
    const Vec3 d = hand_targets[static_cast<std::size_t>(h)] - body;
    const double n = glm::length(d);
    return n > 1e-12 ? glm::dot(d, up) / n : 1.0;
  };
  const Hand pin = pinned ? *pinned : (off_up(Hand::Left) >= off_up(Hand::Right) ? Hand::Left : Hand::Right);
  return pose_with_chest(rig, body, orientation, hand_targets,
                         pinned_chest(rig, body, orientation, pin, hand_targets[static_cast<std::size_t>(pin)]));
}

double elbow_keep(double dt) { return std::isfinite(dt) && dt > 0.0 ? std::exp(-dt / 0.1) : 0.0; }

ElbowMemory swing_elbow_memory(const RigPose* previous, double previous_t, double t, double duration) {
  if (!previous) return {};
  ElbowMemory m{previous, elbow_keep(t - previous_t) * (1.0 - handover_weight(t, duration, true))};
  m.dt = t - previous_t;
  if (duration > 0.0 && std::isfinite(m.dt) && m.dt > 0.0) {
    const double window = std::min(kHandoverTime, 0.5 * duration);
    m.radial = 1.0 - detail::smoothstep((t - (duration - window)) / window);
  }
  return m;
}

RigPose pose_rig(const Rig& rig, const Vec3& body, const Quat& orientation,
                 const std::array<Vec3, 2>& hand_targets, Hand pinned, double handover, double free_exact,
                 const ElbowMemory& memory_in, double release, const Quat& release_chest) {
  const double w = std::isfinite(handover) ? std::clamp(handover, 0.0, 1.0) : 0.0;
  const double rel = std::isfinite(release) ? std::clamp(release, 0.0, 1.0) : 0.0;
  const auto at = [&](Hand h) { return hand_targets[static_cast<std::size_t>(h)]; };
  // The free hand as the caller asks; the locked hand through a handover lets go as gently: it
  // follows its hold less exactly as the thorax turns to the grasping hand.
  std::array<double, 2> exact{1.0, 1.0};
  exact[static_cast<std::size_t>(other(pinned))] = std::isfinite(free_exact) ? std::clamp(free_exact, 0.0, 1.0) : 1.0;
  // The thorax the locked hand needs, or through a release still partly turned as the last swing
  // left it.
  auto locked_chest = [&]() {
    Chest c = pinned_chest(rig, body, orientation, pinned, at(pinned), 1.0 - exact[static_cast<std::size_t>(other(pinned))]);
    if (rel <= 0.0) return c;
    const Quat held = glm::normalize(orientation * release_chest);
    auto turned = [&](double u) { return Chest{c.spine, glm::normalize(glm::slerp(c.q, held, u))}; };
    // No more of the old turn than lets the locked hand still reach its hold exactly.
    const double limit = rig.max_arm_extension * (rig.params.upper_arm_length + rig.params.forearm_length);
    const CosSin most = girdle_max_cos_sin(rig);
    const double cos_max = most.c, sin_max = most.s;
    const Vec3 rest_dir = rig.clavicle_rest_dir(pinned);
    auto reaches = [&](const Chest& ch) {
      return glm::length(at(pinned) - raised_shoulder(rig, ch, pinned, at(pinned), cos_max, sin_max, rest_dir)) <= limit;
    };
    if (reaches(turned(rel))) return turned(rel);
    double lo = 0.0, hi = rel;
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      (reaches(turned(mid)) ? lo : hi) = mid;
    }
    return turned(lo);
  };
  ElbowMemory memory = memory_in;
  memory.hand = static_cast<int>(other(pinned));
  exact[static_cast<std::size_t>(pinned)] = 1.0 - w;
  if (w <= 0.0) return pose_with_chest(rig, body, orientation, hand_targets, locked_chest(), exact, {}, memory);
  const Hand next = other(pinned);
  if (w >= 1.0)
    return pose_with_chest(rig, body, orientation, hand_targets, pinned_chest(rig, body, orientation, next, at(next)), exact, {}, memory);
  const Chest from = locked_chest();
  const Chest to = pinned_chest(rig, body, orientation, next, at(next));
  // The locked hand's clavicle stays where it held the hold, in the thorax frame, and eases back
  // to following the arm as the thorax turns away: the hand slides off its hold smoothly instead
  // of the clavicle chasing it (a centimetre of reach for 30 degrees of clavicle).
  HeldClavicle held;
  held.hand = static_cast<int>(pinned);
  held.w = w;
  held.local = glm::inverse(from.q) * girdle(rig, from, pinned, at(pinned), false).turn * from.q;
  return pose_with_chest(rig, body, orientation, hand_targets, Chest{from.spine, glm::normalize(glm::slerp(from.q, to.q, w))},
                         exact, held, memory);
}

bool holds_both(const Rig& rig, const Vec3& body, const Quat& orientation, const std::array<Vec3, 2>& holds, Hand pinned) {
  const RigPose p = pose_rig(rig, body, orientation, holds, pinned, 0.0);
  for (Hand h : {Hand::Left, Hand::Right})
    if (!(glm::length(p.at(hand_joint(h)) - holds[static_cast<std::size_t>(h)]) <= 1e-9)) return false;
  return true;
}

double release_weight(double t) { return std::isfinite(t) ? 1.0 - detail::smoothstep(t / kHandoverTime) : 0.0; }

double handover_weight(double t, double duration, bool needed) {
  if (!needed) return 0.0;
  if (t >= duration) return 1.0;
  if (!(duration > 0.0)) return 0.0;
  const double window = std::min(kHandoverTime, 0.5 * duration);
  return detail::smoothstep((t - (duration - window)) / window);
}

double free_reach_exact(double t, double duration, double start) {
  const double s = std::isfinite(start) ? std::clamp(start, 0.0, 1.0) : 1.0;
  if (!(duration > 0.0) || t >= duration) return 1.0;
  if (t <= 0.0) return s;
  const double window = std::min(kHandoverTime, 0.5 * duration);
  // Exact as it leaves its old hold and as it takes the new one, soft in between.
  return std::max(s * (1.0 - detail::smoothstep(t / window)), detail::smoothstep((t - (duration - window)) / window));
}

void grip(RigPose& pose, Hand h, HandholdId hold, const Vec3& at) {
  const auto i = static_cast<std::size_t>(h);
  const bool on = hold >= 0 && glm::length(pose.at(hand_joint(h)) - at) <= kHoldTolerance;
  pose.contact[i] = on;
  pose.hold[i] = on ? hold : -1;
}

double shoulder_detachment(const Rig& rig, const RigPose& pose, Hand h) {
  const Vec3 spine_rest = rig.rest_position[index(Joint::Spine)];
  const Vec3 local = glm::inverse(pose.rotation[index(Joint::Spine)]) *
                         (pose.at(shoulder_joint(h)) - pose.at(Joint::Spine)) + spine_rest;
  const Vec3 l = rig.rest_position[index(Joint::LeftArm)], r = rig.rest_position[index(Joint::RightArm)];
  const double u = std::clamp(glm::dot(local - l, r - l) / glm::dot(r - l, r - l), 0.0, 1.0);
  return std::max(0.0, glm::length(local - (l + u * (r - l))) - rig.shoulder_zone_radius);
}

}  // namespace brachiate
