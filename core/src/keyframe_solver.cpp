#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>
#include <brachiate/keyframe_solver.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "compliance_swing.hpp"
#include "pendulum_clock.hpp"
#include "vector_math.hpp"

namespace brachiate {

namespace {

constexpr double kPi = std::numbers::pi;

Vec3 horizontal(const Vec3& v, const Vec3& down) { return v - glm::dot(v, down) * down; }

using detail::any_perpendicular;
using detail::rotation_between;
constexpr auto wrap = detail::wrap_angle;

// glm::slerp(x, y, a) for fixed x and y, with their angle found once (the same arithmetic).
struct FixedSlerp {
  Quat x{1, 0, 0, 0}, z{1, 0, 0, 0};
  bool linear = true;
  double angle = 0.0, sin_angle = 1.0;
  FixedSlerp() = default;
  FixedSlerp(const Quat& from, const Quat& to) : x(from), z(to) {
    double cos_theta = glm::dot(x, to);
    if (cos_theta < 0.0) {
      z = -to;
      cos_theta = -cos_theta;
    }
    linear = cos_theta > 1.0 - glm::epsilon<double>();
    if (!linear) {
      angle = std::acos(cos_theta);
      sin_angle = std::sin(angle);
    }
  }
  Quat operator()(double a) const {
    if (linear) return Quat(glm::mix(x.w, z.w, a), glm::mix(x.x, z.x, a), glm::mix(x.y, z.y, a), glm::mix(x.z, z.z, a));
    return (std::sin((1.0 - a) * angle) * x + std::sin(a * angle) * z) / sin_angle;
  }
};

// Everything about one swing that does not depend on time.
struct Plan {
  const Rig* rig;
  Hand lead, locked;
  Vec3 a, b;          // locked hold, target hold
  Vec3 down;
  double g, reach;
  Vec3 e, w;          // swing basis: e horizontal towards the end, w = down x e
  double alpha0, alpha1, beta0, beta1;
  double amplitude, duration;
  double pendulum_duration;  // the pendulum's half period; `duration` is longer where the free hand
                             // would otherwise move faster than kFreeHandSpeed
  detail::PendulumClock clock;  // the pendulum of the swing's reach, gravity and amplitude
  Quat tilt0, tilt1;  // from "arm straight to the locked hold" to the torso's up at each end
  FixedSlerp tilt;    // tilt0 to tilt1
  double psi0, dpsi;  // yaw of the shoulder line about the torso axis
  Vec3 l0, lm, l1;    // free hand in the body frame: start, mid-swing, end
  // The free hand's path round the shoulder (free_hand_local), the parts that do not depend on
  // the time: set by plan_hand_path() once l0, lm and l1 are.
  struct HandPath {
    bool flat = false;  // a point within a micrometre of the shoulder: a plain Bezier
    Vec3 sh{0.0}, d0{0.0}, dm{0.0}, d1{0.0}, c{0.0}, q{0.0};
    double r0 = 0.0, r1 = 0.0, rq = 0.0;
    double theta0 = 0.0, sin0 = 0.0, theta1 = 0.0, sin1 = 0.0;  // the arcs d0 -> c and c -> d1
  } hand_path;
  Vec3 mean_axis{0, 0, 1}, mean_ref{1, 0, 0};  // the yaw reference's origin (see reference())
  Vec3 hand_start;    // free hand's world position at the start
  double lateral_gain;
  bool handover = false;  // the rig cannot hold both holds at the end: hand over before the catch
  detail::LockedHold hold;  // a compliant locked hold moves (compliance hook below); `a` is where
  double hold_x_end = 0.0;  // it is at the swing's end, hold_x_end its displacement there
  // --- swing-start thorax (lead): where the swing before left the thorax (see start_release)
  bool release = false;
  Quat release_chest{1.0, 0.0, 0.0, 0.0};
  // --- end
};

// --- BEGIN compliance hook (issue 16): a compliant locked hold moves under the gibbon --------
// The swing is planned about where the locked hold is at its end (the contact pose there reaches
// the target); every frame is carried with the hold's offset from that place, so the body stays
// one reach from the moving hold and the locked hand on it. The end depends on the duration,
// which depends on the end: a few rounds of the plan settle it (the hold is loaded in well under
// a swing on most branches, and then the first round is already exact). Rigid holds take none of
// this: their plan is today's, bit for bit.
Vec3 hold_offset(const Plan& p, double t) { return (p.hold.x(t) - p.hold_x_end) * p.hold.down; }
Vec3 locked_at(const Plan& p, double t) { return p.hold.moving() ? p.a + hold_offset(p, t) : p.a; }
Plan make_plan_about(const SwingInput& in, const KeyframeSettings& settings, const detail::LockedHold& hold,
                     double x_end);
// moving = false plans about the hold's rest place whatever it is (the physics solver's reference).
Plan make_plan(const SwingInput& in, const KeyframeSettings& settings, bool moving = true) {
  if (!in.scene || !in.rig) throw InvalidArgument("keyframe solver: the swing input has no scene or rig");
  detail::LockedHold hold = detail::locked_hold(in);
  if (!moving || !hold.moving()) {
    hold.compliance = nullptr;
    return make_plan_about(in, settings, hold, 0.0);
  }
  // --- sag reach: where the sag would take the target out of reach the hold is lifted to the cap
  // by the swing's end (compliance_swing.hpp); a sag that leaves it in reach changes nothing.
  hold.lift_cap = detail::reach_cap(hold.rest, in.scene->handhold(in.swing.to).position, hold.down,
                                    in.rig->params.arm_length);
  // Where the hold is at the swing's end: the load model's place then (eased to rest there on a
  // soft hold, compliance_swing.hpp), or lifted to the cap.
  auto at_end = [&](double duration) {
    detail::LockedHold model = hold;
    model.lift_end = 0.0;  // the model's place at the end is that of its window ending there
    return std::min(model.loaded_x(duration), hold.lift_cap);
  };
  // A lift or a soft hold's easing moves the hold otherwise than the model: such a swing is
  // planned again with its window, so the free hand's speed check sees the hold as the frames
  // will have it. (The window stays the one planned with: the hold rests at x_end from there.)
  auto needs_window = [&](double duration) {
    return hold.loaded_x(duration) > hold.lift_cap || load_time(*hold.compliance, hold.load_mass) > duration;
  };
  // --- end sag reach
  double x_end = at_end(INFINITY);
  Plan p = make_plan_about(in, settings, hold, x_end);
  for (int round = 0; round < 8; ++round) {
    const double x = at_end(p.duration);
    const bool window = needs_window(p.duration);
    if (std::abs(x - x_end) < 1e-12 && (!window || std::abs(p.duration - hold.lift_end) < 1e-9)) break;
    x_end = x;
    hold.lift_end = window ? p.duration : 0.0;
    p = make_plan_about(in, settings, hold, x_end);
  }
  p.hold.lift_end = hold.lift_end > 0.0 ? hold.lift_end : p.duration;  // sag reach: the lift ends with the swing
  // --- soft hold: a lift no swing could make stops the swing, naming the hold and what to do.
  if (const std::string why = detail::lift_refusal(p.hold, in, p.duration); !why.empty()) throw InvalidArgument(why);
  return p;
}
// --- END compliance hook ----------------------------------------------------------------------

// The torso's up axis between two arms (unit vectors from the body to each hand). Holds exactly
// two reaches apart stretch the arms into one line; the axis is then the limit of the general
// case: across the line, away from below.
Vec3 between_arms(const Vec3& arm_a, const Vec3& arm_b, const Vec3& down) {
  const Vec3 sum = arm_a + arm_b;
  if (glm::length(sum) > 1e-9) return glm::normalize(sum);
  Vec3 n = -down + glm::dot(down, arm_a) * arm_a;
  return glm::length(n) > 1e-9 ? glm::normalize(n) : any_perpendicular(arm_a);
}

Vec3 direction(const Plan& p, double alpha, double beta) {
  return std::cos(beta) * (std::sin(alpha) * p.e + std::cos(alpha) * p.down) + std::sin(beta) * p.w;
}
// The same with the in-plane part sin(alpha) e + cos(alpha) down given.
Vec3 direction(const Plan& p, const Vec3& in_plane, double beta) { return std::cos(beta) * in_plane + std::sin(beta) * p.w; }

// Progress of the swing in [0, 1], following a pendulum of the swing's amplitude.
double progress(const Plan& p, double t) {
  const double tp = p.duration > 0 ? t * p.pendulum_duration / p.duration : t;
  const double theta = p.clock.angle(std::clamp(tp, 0.0, p.pendulum_duration));
  const double s = p.amplitude > 1e-9 ? theta / p.amplitude : -std::cos(kPi * t / p.duration);
  return std::clamp(0.5 * (s + 1.0), 0.0, 1.0);
}

// The torso leans towards the second hand at the contact poses and hangs straight mid-swing.
Quat tilt_at(const Plan& p, double u) {
  return glm::slerp(Quat(1, 0, 0, 0), p.tilt(u), 1.0 - std::sin(kPi * u));
}
Vec3 up_at(const Quat& tilt, const Plan& p, const Vec3& body) { return tilt * glm::normalize(p.a - body); }
Vec3 up_at(const Plan& p, const Vec3& body, double u) { return up_at(tilt_at(p, u), p, body); }

// Yaw is measured from a reference carried to each torso axis by the shortest rotation from the
// swing's mean axis: smooth for every axis a swing passes through (they stay well within a half
// turn of the mean), where a fixed world direction is parallel to some axis on some course.
Vec3 reference(const Plan& p, const Vec3& up) {
  return detail::carried_reference(p.mean_axis, p.mean_ref, up);
}

double yaw_of(const Vec3& right, const Vec3& up, const Vec3& ref) {
  return std::atan2(glm::dot(right, glm::cross(up, ref)), glm::dot(right, ref));
}

// With the yaw's cosine and sine given, or found.
Quat orientation_at(const Plan& p, const Vec3& up, double cos_psi, double sin_psi) {
  const Vec3 r = reference(p, up);
  const Vec3 right = cos_psi * r + sin_psi * glm::cross(up, r);
  return body_orientation(up, right);
}
Quat orientation_at(const Plan& p, const Vec3& up, double psi) { return orientation_at(p, up, std::cos(psi), std::sin(psi)); }

// Unit vectors a to b by the fraction u along the great circle (a and b not opposite), with the
// angle between them and its sine given (arc_angle), or found.
void arc_angle(const Vec3& a, const Vec3& b, double& theta, double& s) {
  theta = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
  s = std::sin(theta);
}
Vec3 arc(const Vec3& a, const Vec3& b, double u, double theta, double s) {
  if (theta < 1e-9) return a;
  if (s < 1e-9) return glm::normalize(glm::mix(a, b, u));
  return (std::sin((1 - u) * theta) / s) * a + (std::sin(u * theta) / s) * b;
}
Vec3 arc(const Vec3& a, const Vec3& b, double u) {
  double theta, s;
  arc_angle(a, b, theta, s);
  return arc(a, b, u, theta, s);
}

// The free hand in the body frame: a quadratic Bezier through the mid-swing point, drawn on
// spheres about the shoulder (direction by spherical de Casteljau, distance by a quadratic) so
// the hand sweeps round the shoulder with the arm out, as a gibbon's does. A straight Bezier
// passes the hand within a few centimetres of the shoulder on its way from the old hold (up and
// back) to the front, where the folded arm's elbow plane spins: elbows at 8-17 m/s.
void plan_hand_path(Plan& p) {
  Plan::HandPath& h = p.hand_path;
  h.sh = p.rig->rest_position[index(shoulder_joint(p.lead))];
  const Vec3 v0 = p.l0 - h.sh, vm = p.lm - h.sh, v1 = p.l1 - h.sh;
  h.r0 = glm::length(v0);
  const double rm = glm::length(vm);
  h.r1 = glm::length(v1);
  h.flat = h.r0 < 1e-6 || rm < 1e-6 || h.r1 < 1e-6;
  if (h.flat) {
    h.q = 2.0 * p.lm - 0.5 * (p.l0 + p.l1);
    return;
  }
  h.d0 = v0 / h.r0;
  h.dm = vm / rm;
  h.d1 = v1 / h.r1;
  // The control direction that puts the curve through dm at u = 1/2 (to first order).
  h.c = detail::safe_normalize(2.0 * h.dm - 0.5 * (h.d0 + h.d1), h.dm);
  h.rq = 2.0 * rm - 0.5 * (h.r0 + h.r1);
  arc_angle(h.d0, h.c, h.theta0, h.sin0);
  arc_angle(h.c, h.d1, h.theta1, h.sin1);
}

Vec3 free_hand_local(const Plan& p, double u) {
  const Plan::HandPath& h = p.hand_path;
  if (h.flat) return (1 - u) * (1 - u) * p.l0 + 2 * u * (1 - u) * h.q + u * u * p.l1;
  const Vec3 d = arc(detail::safe_normalize(arc(h.d0, h.c, u, h.theta0, h.sin0), h.c),
                     detail::safe_normalize(arc(h.c, h.d1, u, h.theta1, h.sin1), h.c), u);
  const double r = (1 - u) * (1 - u) * h.r0 + 2 * u * (1 - u) * h.rq + u * u * h.r1;
  return h.sh + r * detail::safe_normalize(d, h.dm);
}

struct Frame {
  Vec3 body;
  Quat orientation;
  Vec3 free_hand;
};

// The free hand's own progress along its path round the shoulder. The swing's progress is a
// pendulum's, fastest mid-swing, when the body is fastest too: a hand keeping to it adds its
// speed round the shoulder to the body's (7 m/s and more). The hand goes ahead instead, reaching
// forward while the body is still slow and easing towards the hold as the body swings up (a cubic
// Bezier in u with control values 0, 0.73, 0.97, 1: monotone, and at rest where the swing is).
double hand_progress(double u) {
  constexpr double c1 = 0.73, c2 = 0.97;
  const double v = 1.0 - u;
  return 3 * u * v * v * c1 + 3 * u * u * v * c2 + u * u * u;
}

// The fastest a key-based free hand moves (m/s): under the motion-quality report's 5 cm a frame
// at 120 fps (6 m/s), with room for the rig's own reach near the ends.
constexpr double kFreeHandSpeed = 5.5;

Frame evaluate(const Plan& p, double t) {
  const double u = progress(p, t);
  const double alpha = p.alpha0 + (p.alpha1 - p.alpha0) * u;
  const double beta = p.beta0 + (p.beta1 - p.beta0) * u;
  Frame f;
  // The tilt, the yaw and the swing plane's direction depend on u alone: found once for both
  // bodies (with and without the lateral corrective).
  const Vec3 in_plane = std::sin(alpha) * p.e + std::cos(alpha) * p.down;
  // --- physics reference cost (issue 13): sin(pi u) found once, for the tilt and the corrective
  const double sin_pi_u = std::sin(kPi * u);
  const Quat tilt = glm::slerp(Quat(1, 0, 0, 0), p.tilt(u), 1.0 - sin_pi_u);  // tilt_at(p, u)
  // --- end
  const double psi = p.psi0 + p.dpsi * u, cos_psi = std::cos(psi), sin_psi = std::sin(psi);
  f.body = p.a + p.reach * direction(p, in_plane, beta);
  Vec3 up = up_at(tilt, p, f.body);
  f.orientation = orientation_at(p, up, cos_psi, sin_psi);
  Vec3 local = free_hand_local(p, hand_progress(u));
  if (p.lateral_gain != 0.0) {
    // Lateral corrective: the body moves against the free arm's sideways offset so that the
    // centre of gravity stays in the swing plane. It fades out at the contact poses.
    const Vec3 hand = f.body + f.orientation * local;
    const double side = glm::dot(hand - f.body, p.w);
    const double shift = -p.lateral_gain * side / p.reach * sin_pi_u;
    f.body = p.a + p.reach * direction(p, in_plane, beta + shift);
    up = up_at(tilt, p, f.body);
    f.orientation = orientation_at(p, up, cos_psi, sin_psi);
  }
  if (p.hold.moving()) f.body += hold_offset(p, t);  // compliance hook: carried with the hold
  f.free_hand = f.body + f.orientation * local;
  if (u <= 0.0) f.free_hand = p.hand_start;
  if (u >= 1.0) f.free_hand = p.b;
  return f;
}

// --- swing-start thorax (lead): a swing starts with its thorax where the swing before ended it.
// After a handover (spans both arms cannot hold) that swing's thorax ended turned to its grasping
// hand, this swing's locked one, with the other hand left short of its hold; this swing's first
// frame posed that short hand as a soft free hand, which turns the thorax less (pinned_chest's
// soft reach): the neck and shoulders jumped 1.6 cm and the locked elbow 3.8 cm in one frame (seen
// at 1000 fps, hidden within a 120 fps frame; a quarter of the swings after a handover). As the
// physics and blended swings do, the thorax keeps the turn it came with (release_weight) and eases
// to the locked hand's over kHandoverTime. The turn is the one a key-based swing before ended
// with, computed here from the start pose, so every frame rate shows the same frames (the
// incoming chest is the last frame shown's).
void start_release(Plan& p, const SwingInput& in) {
  const HandState& free_in = in.incoming.hands[static_cast<std::size_t>(p.lead)];
  if (!free_in.on_hold()) return;
  const Frame f0 = evaluate(p, 0.0);
  std::array<Vec3, 2> holds0;
  holds0[static_cast<std::size_t>(p.locked)] = locked_at(p, 0.0);
  // Where the hand is: on its hold (a compliant one where it has sagged to), or left short of it
  // by a handover (exact below 1), whose thorax the grasping hand's target alone decides.
  holds0[static_cast<std::size_t>(p.lead)] = free_in.position;
  const bool handed_over = free_in.exact < 1.0;
  const RigPose before = pose_rig(*p.rig, f0.body, f0.orientation, holds0, p.lead, handed_over ? 1.0 : 0.0);
  p.release = true;
  p.release_chest = glm::normalize(glm::inverse(before.rotation[index(Joint::Hips)]) * before.rotation[index(Joint::Spine)]);
}
// --- end

Plan make_plan_about(const SwingInput& in, const KeyframeSettings& settings, const detail::LockedHold& hold,
                     double x_end) {
  if (!in.scene || !in.rig) throw InvalidArgument("keyframe solver: the swing input has no scene or rig");
  const Scene& scene = *in.scene;
  Plan p;
  p.rig = in.rig;
  p.lead = in.swing.leading;
  p.locked = other(p.lead);
  p.a = scene.handhold(in.swing.from).position;
  p.hold = hold;  // compliance hook: the hold where the swing ends
  p.hold_x_end = x_end;
  if (hold.moving()) p.a += x_end * hold.down;
  p.b = scene.handhold(in.swing.to).position;
  p.reach = in.rig->params.arm_length;
  p.g = glm::length(scene.world.gravity);
  p.down = p.g > 0 ? scene.world.gravity / p.g : Vec3{0, 0, -1};
  if (p.g <= 0) p.g = 9.81;  // timing still needs a clock in zero gravity
  p.lateral_gain = settings.lateral_corrective * settings.arm_mass_fraction;

  Vec3 d0 = in.incoming.body - locked_at(p, 0.0);
  d0 = glm::length(d0) < 1e-9 ? p.down : glm::normalize(d0);
  const Vec3 p0 = p.a + p.reach * d0;
  const ContactPose end = contact_pose(p.a, p.b, p.reach, p.down, p0 - p.a);
  const Vec3 p1 = end.body;

  Vec3 e = horizontal(p1 - p0, p.down);
  if (glm::length(e) < 1e-6) e = horizontal(p.b - p.a, p.down);
  if (glm::length(e) < 1e-6) e = horizontal(in.incoming.orientation * Vec3{0, 1, 0}, p.down);
  if (glm::length(e) < 1e-6) e = any_perpendicular(p.down);
  p.e = glm::normalize(e);
  p.w = glm::normalize(glm::cross(p.down, p.e));
  auto angles = [&](const Vec3& pos, double& alpha, double& beta) {
    const Vec3 d = glm::normalize(pos - p.a);
    beta = std::asin(std::clamp(glm::dot(d, p.w), -1.0, 1.0));
    alpha = std::atan2(glm::dot(d, p.e), glm::dot(d, p.down));
  };
  angles(p0, p.alpha0, p.beta0);
  angles(p1, p.alpha1, p.beta1);
  p.amplitude = 0.5 * std::abs(p.alpha1 - p.alpha0);
  p.clock = detail::PendulumClock(p.reach, p.g, p.amplitude);
  p.duration = pendulum_half_period(p.reach, p.g, p.amplitude);
  p.pendulum_duration = p.duration;
  if (!std::isfinite(p.duration) || !(p.duration > 0) || !std::isfinite(p.alpha1) || !std::isfinite(p.beta1))
    throw InvalidArgument("keyframe solver: swing " + std::to_string(in.swing.index) +
                          " has no finite timing (check the holds, gravity and reach for NaN or extreme values)");

  // Torso axis at both ends: between the two arms when both hands hold, along the locked arm
  // when the free hand hangs.
  const HandState& free_in = in.incoming.hands[static_cast<std::size_t>(p.lead)];
  p.hand_start = free_in.position;
  const Vec3 arm0 = glm::normalize(p.a - p0), arm1 = glm::normalize(p.a - p1);
  // The torso starts as the last swing left it, whichever solver (or blend) made that.
  const Vec3 up0 = glm::normalize(in.incoming.orientation * Vec3{0, 0, 1});
  const Vec3 up1 = between_arms(arm1, glm::normalize(p.b - p1), p.down);
  p.tilt0 = rotation_between(arm0, up0);
  p.tilt1 = rotation_between(arm1, up1);
  p.tilt = FixedSlerp(p.tilt0, p.tilt1);
  p.mean_axis = detail::safe_normalize(up0 + up1, up0);
  p.mean_ref = detail::safe_normalize(p.w - glm::dot(p.w, p.mean_axis) * p.mean_axis, any_perpendicular(p.mean_axis));

  // Shoulder line: from the incoming orientation at the start; across the two holds at the end.
  const Vec3 right0 = in.incoming.orientation * Vec3{1, 0, 0};
  Vec3 across = p.lead == Hand::Left ? p.a - p.b : p.b - p.a;
  across -= glm::dot(across, up1) * up1;
  p.psi0 = yaw_of(right0, up0, reference(p, up0));
  double psi1 = glm::length(across) > 1e-6 ? yaw_of(glm::normalize(across), up1, reference(p, up1))
                                           : p.psi0 + kPi;
  const double short_way = wrap(psi1 - p.psi0);
  double dpsi = short_way;
  if (std::abs(short_way) > 0.75 * kPi) {
    // A half turn: go the way that has the chest face the travel mid-swing, so that the free
    // arm swings down in front of the torso rather than behind it.
    const double long_way = short_way > 0 ? short_way - 2 * kPi : short_way + 2 * kPi;
    auto chest_forward = [&](double d) {
      const double um = 0.5;
      const double alpha = p.alpha0 + (p.alpha1 - p.alpha0) * um;
      const Vec3 body = p.a + p.reach * direction(p, alpha, p.beta0 + (p.beta1 - p.beta0) * um);
      Plan q = p;
      const Quat o = orientation_at(q, up_at(q, body, um), p.psi0 + d * um);
      return glm::dot(o * Vec3{0, 1, 0}, p.e);
    };
    dpsi = chest_forward(short_way) >= chest_forward(long_way) ? short_way : long_way;
  }
  p.dpsi = dpsi;

  const Quat o0 = orientation_at(p, up0, p.psi0);
  const Quat o1 = orientation_at(p, up1, p.psi0 + p.dpsi);
  p.l0 = glm::inverse(o0) * (p.hold.moving() ? p.hand_start - (p0 + hold_offset(p, 0.0)) : p.hand_start - p0);
  p.l1 = glm::inverse(o1) * (p.b - p1);
  const double side = p.lead == Hand::Left ? -1.0 : 1.0;
  p.lm = p.reach * Vec3{side * 0.16, 0.47, -0.2};
  plan_hand_path(p);
  std::array<Vec3, 2> holds;
  holds[static_cast<std::size_t>(p.locked)] = p.a;
  holds[static_cast<std::size_t>(p.lead)] = p.b;
  // The free hand sweeps round the shoulder while the torso turns half round and the body swings:
  // on short reach-overs and on long swings alike that can take it past 7 m/s, over the 5 cm a
  // frame (6 m/s) an animator's joints keep to. Such a swing is slowed, as a whole, until its
  // free hand keeps to kFreeHandSpeed (sampled at 120 Hz, the report's rate; the motion is smooth between samples).
  double peak = 0.0;
  {
    const int n = std::max(2, static_cast<int>(std::ceil(p.duration * 120.0)));
    Vec3 prev = evaluate(p, 0.0).free_hand;
    for (int i = 1; i <= n; ++i) {
      const double t = p.duration * i / n;
      const Vec3 h = evaluate(p, t).free_hand;
      if (i > 1 && i < n) peak = std::max(peak, glm::length(h - prev) * n / p.duration);  // the end samples snap to the holds
      prev = h;
    }
  }
  if (peak > kFreeHandSpeed) p.duration *= peak / kFreeHandSpeed;
  const Frame last = evaluate(p, p.duration);
  p.handover = !holds_both(*p.rig, last.body, last.orientation, holds, p.locked);
  start_release(p, in);
  return p;
}

RigPose make_pose(const Plan& p, const Frame& f, const SwingInput& in, double t) {
  std::array<Vec3, 2> targets;
  const Vec3 a = locked_at(p, t);
  targets[static_cast<std::size_t>(p.locked)] = a;
  targets[static_cast<std::size_t>(p.lead)] = f.free_hand;
  // Beyond the span both arms can hold at once (about 1.2 m) the thorax hands the body over to the
  // grasping hand over the swing's last moment; the old hold's hand lets go and is left short.
  const double w = handover_weight(t, p.duration, p.handover);
  const double release = p.release ? release_weight(t) : 0.0;  // --- swing-start thorax (lead)
  RigPose pose = pose_rig(*p.rig, f.body, f.orientation, targets, p.locked, w,
                          free_reach_exact(t, p.duration, in.incoming.hands[static_cast<std::size_t>(p.lead)].exact), {},
                          release, p.release_chest);
  const auto F = static_cast<std::size_t>(p.lead);
  grip(pose, p.locked, in.swing.from, a);
  const HandState& free_in = in.incoming.hands[F];
  if (t <= 0.0 && free_in.on_hold())
    grip(pose, p.lead, free_in.hold, free_in.position);
  else if (t >= p.duration)
    grip(pose, p.lead, in.swing.to, p.b);
  return pose;
}

double body_energy(const Scene& s, double mass, const Vec3& pos, const Vec3& vel) {
  return 0.5 * mass * glm::dot(vel, vel) - mass * glm::dot(s.world.gravity, pos);
}

}  // namespace

ContactPose contact_pose(const Vec3& a, const Vec3& b, double reach, const Vec3& down_in, const Vec3& hint) {
  if (!(reach > 0.0)) throw InvalidArgument("contact pose: reach must be positive");
  const Vec3 down = glm::normalize(down_in);
  const Vec3 span = b - a;
  const double d = glm::length(span);
  if (!within_two_reaches(d, reach))
    throw InvalidArgument("contact pose: the holds are " + std::to_string(d) +
                          " m apart, more than two reaches (" + std::to_string(2 * reach) + " m)");
  ContactPose c;
  if (d < 1e-12) {  // both hands on one hold: hang straight below it
    c.body = a + reach * down;
    c.axis = any_perpendicular(down);
    c.angle = kPi / 2;
    return c;
  }
  const Vec3 s = span / d;
  Vec3 axis = glm::cross(s, down);
  Vec3 below;  // unit, across the span, pointing away from the holds
  if (glm::length(axis) < 1e-9) {
    c.vertical = true;
    Vec3 h = hint - glm::dot(hint, s) * s;
    if (glm::length(h) < 1e-9) h = any_perpendicular(s);
    below = glm::normalize(h);
    axis = glm::normalize(glm::cross(below, s));
  } else {
    axis = glm::normalize(axis);
    below = glm::normalize(glm::cross(axis, s));  // = down minus its part along the span
  }
  // The paper's construction: one reach along the span, rotated about span x down by the base
  // angle of the isosceles triangle.
  const double cos_angle = std::min(1.0, 0.5 * d / reach);
  c.angle = std::acos(cos_angle);
  c.axis = axis;
  c.body = a + reach * (cos_angle * s + std::sin(c.angle) * below);
  return c;
}

double pendulum_half_period(double length, double gravity, double amplitude) {
  const double k = std::sin(0.5 * std::min(std::abs(amplitude), 0.999 * kPi));
  return 2.0 * std::sqrt(length / gravity) * std::comp_ellint_1(k);
}

double pendulum_angle(double length, double gravity, double amplitude, double t) {
  return detail::PendulumClock(length, gravity, amplitude).angle(t);
}

KeyframeSolver::KeyframeSolver(KeyframeSettings settings) : settings_(settings) {
  auto in_range = [](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "KeyframeSettings.%s is %g; use a value in [%g, %g]", name, v, lo, hi);
      throw InvalidArgument(buf);
    }
  };
  in_range("lateral_corrective", settings.lateral_corrective, 0.0, 2.0);
  in_range("arm_mass_fraction", settings.arm_mass_fraction, 0.0, 0.25);
}

double KeyframeSolver::duration(const SwingInput& input) const { return make_plan(input, settings_).duration; }

KeyframeSolver::Path KeyframeSolver::reference_path(const SwingInput& input, double step) const {
  const Plan p = make_plan(input, settings_, false);  // compliance hook: physics follows the rigid plan for now
  Path out;
  const auto n = static_cast<std::size_t>(std::ceil(p.duration / step));
  out.body.reserve(n + 1);
  out.hand.reserve(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const Frame f = evaluate(p, std::min(static_cast<double>(i) * step, p.duration));
    out.body.push_back(f.body);
    out.hand.push_back(f.free_hand);
  }
  return out;
}

RigPose KeyframeSolver::pose_at(const SwingInput& input, double t) const {
  const Plan p = make_plan(input, settings_);
  return make_pose(p, evaluate(p, t), input, t);
}

SwingResult KeyframeSolver::solve(const SwingInput& in) const {
  // ---- flight (issue 14): ricochetal swings and swings caught from a flight (flight_swing.cpp).
  // A ricochetal swing no tangent flight joins, within two reaches, swings continuously.
  if (auto r = solve_continuous_fallback(*this, in)) return std::move(*r);
  if (flight_swing_applies(in)) return solve_flight_swing(in, settings_);
  // ---- end flight
  Plan p;
  try {
    p = make_plan(in, settings_);
  } catch (const InvalidArgument& error) {
    // A span no contact pose can bridge: the swing fails where it starts.
    const double gap = glm::length(in.scene->handhold(in.swing.to).position - in.scene->handhold(in.swing.from).position);
    if (within_two_reaches(gap, in.rig->params.arm_length)) return failed_at_start(in, error.what());
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "swing %zu: handholds %lld and %lld are %.2f m apart, more than two reaches (%.2f m); "
                  "move them closer or re-plan",
                  in.swing.index, static_cast<long long>(in.swing.from), static_cast<long long>(in.swing.to), gap,
                  2 * in.rig->params.arm_length);
    return failed_at_start(in, buf);
  }
  SwingResult r;
  r.duration = p.duration;
  const double dt = 1.0 / in.sample_rate;
  double max_err = 0.0;
  auto track = [&](const RigPose& pose, double t) {
    // The locked hand is held exactly until a handover (if any) begins.
    if (handover_weight(t, p.duration, p.handover) <= 0.0)
      max_err = std::max(max_err, glm::length(pose.position[index(hand_joint(p.locked))] - locked_at(p, t)));
    max_err = std::max(max_err, std::abs(glm::length(pose.body() - locked_at(p, t)) - p.reach));
  };
  for (std::size_t i = 0;; ++i) {
    const double t = in.first_sample + static_cast<double>(i) * dt;
    if (t >= p.duration - 1e-12) break;
    r.times.push_back(t);
    r.poses.push_back(make_pose(p, evaluate(p, t), in, t));
    track(r.poses.back(), t);
    if (p.hold.moving()) r.locked_hold.push_back(p.hold.x(t));  // compliance hook: where the hold is
  }
  const Frame end = evaluate(p, p.duration);
  r.end_pose = make_pose(p, end, in, p.duration);
  if (p.hold.moving()) r.locked_hold.push_back(p.hold.x(p.duration));
  max_err = std::max(max_err, std::abs(glm::length(r.end_pose.body() - locked_at(p, p.duration)) - p.reach));
  max_err = std::max(max_err, glm::length(r.end_pose.position[index(hand_joint(p.lead))] - p.b));

  SwingState& out = r.outgoing;
  out.body = end.body;
  out.body_velocity = Vec3{0.0};  // the swing ends at its turning point
  out.orientation = end.orientation;
  out.hands[static_cast<std::size_t>(p.locked)] = HandState{locked_at(p, p.duration), in.swing.from, p.handover ? 0.0 : 1.0};
  out.hands[static_cast<std::size_t>(p.lead)] = HandState{p.b, in.swing.to};

  SwingDiagnostics& d = r.diagnostics;
  d.reached = max_err < 1e-6;
  d.max_constraint_error = max_err;
  const double m = in.rig->params.mass;
  d.energy_start = body_energy(*in.scene, m, in.incoming.body, in.incoming.body_velocity);
  d.energy_end = body_energy(*in.scene, m, out.body, out.body_velocity);
  if (p.hold.moving()) {  // compliance hook: the hold's energy as the load model moves it
    const detail::HoldEnergy e = detail::hold_energy(p.hold, p.duration);
    d.hold_energy_start = e.start;
    d.hold_energy_end = e.end;
    d.hold_damping_loss = e.damping_loss;
  }
  if (!d.reached) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "swing %zu: constraint error %.3g m", in.swing.index, max_err);
    d.message = buf;
  }
  return r;
}

}  // namespace brachiate
