#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>
#include <brachiate/quality.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "vector_math.hpp"

namespace brachiate {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;
constexpr double kGravity = 9.81;  // m/s^2: the report judges motion against standard gravity

bool finite(const RigPose& p) {
  for (const Vec3& v : p.position)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  for (const Quat& q : p.rotation)
    if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return false;
  return true;
}

enum class Kind { HandFoot, HeadHips, Other };
Kind kind_of(std::size_t j) {
  switch (static_cast<Joint>(j)) {
    case Joint::LeftHand:
    case Joint::RightHand:
    case Joint::LeftFoot:
    case Joint::RightFoot: return Kind::HandFoot;
    case Joint::Head:
    case Joint::Hips: return Kind::HeadHips;
    default: return Kind::Other;
  }
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = glm::dot(ab, ab);
  const double u = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + u * ab));
}

double turn_angle(const Quat& a, const Quat& b) {
  const double c = std::min(1.0, std::abs(glm::dot(glm::normalize(a), glm::normalize(b))));
  return 2.0 * std::acos(c);
}

void check(SwingQuality& q, const char* name, double value, double limit, const char* unit) {
  if (!(value <= limit)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %.4g %s (limit %.4g)", name, value, unit, limit);
    q.broken.emplace_back(buf);
  }
}

void judge(SwingQuality& q, const QualityLimits& lim) {
  q.broken.clear();
  if (q.non_finite_frames > 0) q.broken.push_back(std::to_string(q.non_finite_frames) + " frames are not finite");
  check(q, "hand/foot speed", q.max_hand_foot_speed, lim.hand_foot_speed, "m/s");
  check(q, "head/hips speed", q.max_head_hips_speed, lim.head_hips_speed, "m/s");
  check(q, "joint speed", q.max_other_speed, lim.other_joint_speed, "m/s");
  check(q, "torso turn", q.max_torso_turn, lim.torso_turn, "deg/frame");
  check(q, ("joint step (" + q.max_step_joint + ", frame " + std::to_string(q.max_step_frame) + ")").c_str(),
        q.max_joint_step, lim.joint_step, "m/frame");
  check(q, "bone length error", q.bone_length_error, lim.bone_length, "m");
  check(q, "locked hand error", q.locked_hand_error, lim.locked_hand, "m");
  check(q, "limb detachment", q.limb_detachment, lim.limb_detachment, "m");
  check(q, "velocity jump at grasp", q.boundary_velocity_jump, lim.boundary_velocity_jump, "m/s");
  check(q, "grasp speed", q.grasp_speed, lim.grasp_speed, "m/s");
  check(q, "early release", q.early_release, lim.early_release, "s");
  if (q.loop_arounds > 0) q.broken.push_back(std::to_string(q.loop_arounds) + " loop-arounds");
  check(q, "hover time", q.hover_time, 0.25, "s");
  if (q.min_duration > 0 && q.duration < q.min_duration) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "duration %.3f s shorter than the arm's pendulum allows (%.3f s)", q.duration,
                  q.min_duration);
    q.broken.emplace_back(buf);
  }
}

void fold(SwingQuality& t, const SwingQuality& s) {
  t.max_hand_foot_speed = std::max(t.max_hand_foot_speed, s.max_hand_foot_speed);
  t.max_head_hips_speed = std::max(t.max_head_hips_speed, s.max_head_hips_speed);
  t.max_other_speed = std::max(t.max_other_speed, s.max_other_speed);
  if (s.max_torso_turn > t.max_torso_turn) {
    t.max_torso_turn = s.max_torso_turn;
    t.max_turn_frame = s.max_turn_frame;
  }
  if (s.max_joint_step > t.max_joint_step) {
    t.max_joint_step = s.max_joint_step;
    t.max_step_joint = s.max_step_joint;
    t.max_step_frame = s.max_step_frame;
  }
  t.bone_length_error = std::max(t.bone_length_error, s.bone_length_error);
  t.locked_hand_error = std::max(t.locked_hand_error, s.locked_hand_error);
  t.limb_detachment = std::max(t.limb_detachment, s.limb_detachment);
  t.boundary_velocity_jump = std::max(t.boundary_velocity_jump, s.boundary_velocity_jump);
  t.grasp_speed = std::max(t.grasp_speed, s.grasp_speed);
  t.early_release = std::max(t.early_release, s.early_release);
  t.loop_arounds += s.loop_arounds;
  t.hover_time += s.hover_time;
  t.non_finite_frames += s.non_finite_frames;
}

// --- BEGIN compliance block (issue 16): hands on moving holds --------------------------------
// With the holds' tracks (hold_tracks) a hand in contact is measured against where its hold is at
// that frame, not its rest place: the hand on its moving hold to QualityLimits::locked_hand. While
// held, a track moves only along gravity, so the check is the hand's drift across it; along it the
// track is the hand's, whose pops the report's joint step and grasp checks catch as for any joint.
struct HoldPlaces {
  std::map<HandholdId, const HoldTrack*> tracks;
  Vec3 at(HandholdId id, std::size_t frame, const Vec3& rest) const {
    const auto it = tracks.find(id);
    if (it == tracks.end() || frame >= it->second->position.size()) return rest;
    return it->second->position[frame];
  }
};
MotionQuality quality_of(const Animation& anim, const QualityLimits& lim, const HoldPlaces& places);

}  // namespace

MotionQuality quality(const Animation& anim, const std::vector<HoldTrack>& tracks, const QualityLimits& lim) {
  HoldPlaces places;
  for (const HoldTrack& t : tracks) {
    if (t.position.size() != anim.frames.size())
      throw InvalidArgument("quality: the track of hold " + std::to_string(t.hold) + " has " +
                            std::to_string(t.position.size()) + " positions for " + std::to_string(anim.frames.size()) +
                            " frames; take the tracks from hold_tracks(scene, animation) of this animation");
    places.tracks[t.hold] = &t;
  }
  return quality_of(anim, lim, places);
}

MotionQuality quality(const Scene& scene, const Animation& anim, const QualityLimits& lim) {
  return quality(anim, hold_tracks(scene, anim), lim);
}
// --- END compliance block ---------------------------------------------------------------------

MotionQuality quality(const Animation& anim, const QualityLimits& lim) { return quality_of(anim, lim, {}); }

namespace {

MotionQuality quality_of(const Animation& anim, const QualityLimits& lim, const HoldPlaces& places) {
  MotionQuality mq;
  mq.fps = anim.fps;
  mq.limits = lim;
  const Rig& rig = anim.rig;
  const double fps = anim.fps;
  const double to120 = fps / 120.0;  // a step per frame at this rate times this is a step per 1/120 s
  const double L = rig.params.arm_length;
  const std::size_t n = anim.frames.size();

  std::map<HandholdId, Vec3> holds;
  for (const SwingRecord& s : anim.swings) {
    holds[s.swing.from] = s.from_position;
    holds[s.swing.to] = s.to_position;
  }
  // Frame f belongs to the swing that runs at its time; frames after the last swing (the hang at
  // the goal) to a last entry of their own.
  const std::size_t ns = anim.swings.size();
  std::vector<SwingQuality> parts(ns + 1);
  for (std::size_t i = 0; i < ns; ++i) {
    const SwingRecord& s = anim.swings[i];
    SwingQuality& q = parts[i];
    q.swing = i;
    q.start_time = s.start_time;
    q.duration = s.duration;
    q.gap = glm::length(s.to_position - s.from_position);
    if (q.gap >= lim.reach_over_gap * L / 0.75) q.min_duration = lim.min_swing_fraction * kPi * std::sqrt(L / kGravity);
    // --- wind-up (issue 14): a swing that failed with a diagnostic stops the animation where it
    // began (no frames of its own): no least duration for it.
    if (!s.diagnostics.reached && s.duration <= 0.0) q.min_duration = 0.0;
    // --- end
  }
  parts[ns].swing = ns;
  const double goal_time = ns > 0 ? anim.swings[ns - 1].start_time + anim.swings[ns - 1].duration : 0.0;
  parts[ns].start_time = goal_time;
  parts[ns].duration = std::max(0.0, anim.time(n > 0 ? n - 1 : 0) - goal_time);
  auto part_of = [&](std::size_t f) -> std::size_t {
    const double t = anim.time(f);
    for (std::size_t i = 0; i < ns; ++i)
      if (t < anim.swings[i].start_time + anim.swings[i].duration - 1e-9) return i;
    return ns;
  };

  std::array<double, kJointCount> rest_len{};
  for (std::size_t j = 0; j < kJointCount; ++j) rest_len[j] = glm::length(rig.rest_offset[j]);
  const double zone = 0.75 * rig.params.shoulder_width;

  // Loop-around and hover watch per swing: the free hand's winding round the locked hold in the
  // swing plane (half turns), the body's angle round it; the body's height over its hold.
  struct Watch {
    bool started = false;
    double prev = 0, acc = 0, lo = 0, hi = 0;  // prev: the hand's offset along the swing (m)
    bool over = false;
    bool above = false;  // the body above its hold (hover watch), since at most `high`
    double high = 0;
  };
  std::vector<Watch> watch(ns);

  const Vec3 up{0, 0, 1};
  constexpr double kThrough = 0.1;  // m: beside the locked hand on the hold (see the winding below)
  for (std::size_t f = 0; f < n; ++f) {
    const RigPose& p = anim.frames[f];
    const std::size_t pi = part_of(f);
    SwingQuality& q = parts[pi];
    if (!finite(p)) {
      ++q.non_finite_frames;
      continue;
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const int parent = joint_parent(static_cast<Joint>(j));
      if (parent < 0) continue;
      const double len = glm::length(p.position[j] - p.position[static_cast<std::size_t>(parent)]);
      q.bone_length_error = std::max(q.bone_length_error, std::abs(len - rest_len[j]));
    }
    for (int h = 0; h < 2; ++h) {
      if (!p.contact[static_cast<std::size_t>(h)]) continue;
      const auto it = holds.find(p.hold[static_cast<std::size_t>(h)]);
      if (it == holds.end()) continue;
      const double err = glm::length(p.at(hand_joint(static_cast<Hand>(h))) - places.at(it->first, f, it->second));
      q.locked_hand_error = std::max(q.locked_hand_error, err);
    }
    if (pi < ns) {
      // The swing's locked hand holds its hold until the catch (or its handover) begins.
      const SwingRecord& sw = anim.swings[pi];
      const auto lk = static_cast<std::size_t>(other(sw.swing.leading));
      if (!(p.contact[lk] && p.hold[lk] == sw.swing.from))
        q.early_release = std::max(q.early_release, sw.start_time + sw.duration - anim.time(f));
    }
    for (Hand h : {Hand::Left, Hand::Right}) {
      const double d = segment_distance(p.at(shoulder_joint(h)), p.at(Joint::Hips), p.at(Joint::Neck));
      q.limb_detachment = std::max(q.limb_detachment, std::max(0.0, d - zone));
    }
    if (f > 0 && finite(anim.frames[f - 1])) {
      const RigPose& a = anim.frames[f - 1];
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const double step = glm::length(p.position[j] - a.position[j]);
        const double speed = step * fps;
        if (step * to120 > q.max_joint_step) {
          q.max_joint_step = step * to120;
          q.max_step_joint = joint_name(static_cast<Joint>(j));
          q.max_step_frame = f;
        }
        switch (kind_of(j)) {
          case Kind::HandFoot: q.max_hand_foot_speed = std::max(q.max_hand_foot_speed, speed); break;
          case Kind::HeadHips: q.max_head_hips_speed = std::max(q.max_head_hips_speed, speed); break;
          case Kind::Other: q.max_other_speed = std::max(q.max_other_speed, speed); break;
        }
      }
      const double turn = turn_angle(a.rotation[index(Joint::Hips)], p.rotation[index(Joint::Hips)]) * kDeg;
      if (turn * to120 > q.max_torso_turn) {
        q.max_torso_turn = turn * to120;
        q.max_turn_frame = f;
      }
    }
    if (pi < ns) {
      const SwingRecord& s = anim.swings[pi];
      const Vec3 A = s.from_position, B = s.to_position;
      const Vec3 down{0, 0, -1};
      const Vec3 e = detail::swing_heading(A, B, down, Vec3{1, 0, 0});
      Watch& w = watch[pi];
      // The free hand's winding round the hold, by ray crossings (a winding number): a half turn
      // each time the hand crosses the vertical through the hold, above it or below, farther than
      // kThrough from it; a loop-around is a full turn one way. A hand at its hold (beside the
      // locked hand, within 10 cm) crosses neither ray: its angle about the hold means nothing
      // there (unwrapping it counted passes by the hold as half turns at random). The band was
      // once a fifth of a reach: a reach-over's hand that passed under the hold forwards, back
      // 13 cm under it (not counted) and forwards again 15 cm under it counted a full turn.
      const Vec3 dh = p.at(hand_joint(s.swing.leading)) - A;
      const double he = glm::dot(dh, e), hd = glm::dot(dh, down);
      // The hand's offset across the swing plane: a hand farther out of the plane than over or
      // under the hold (within 45 degrees of the plane, seen from the hold) passes beside it.
      // A zig-zag's free hand leaves an old hold a metre to the side, and its shadow on the
      // plane crossed over the hold 13 cm above it: counted as a half turn over the top.
      const double across = glm::length(dh - he * e - hd * down);
      // The body over its hold: within 18 degrees of straight above it (read in the plane, a
      // body starting beside its hold, 34 degrees over the level and off the plane after a
      // steep zig-zag descent, counted as over the top).
      const Vec3 db = p.body() - A;
      const bool over = glm::dot(detail::safe_normalize(db, down), down) < std::cos(0.9 * kPi);
      if (!w.started) {
        w.started = true;
        w.prev = he;
        w.over = over;  // a body that starts over its hold has not gone round it
      }
      if ((w.prev < 0.0) != (he < 0.0) && std::abs(hd) > kThrough && std::abs(hd) >= across) {
        // Crossing the ray below the hold (hd > 0) forwards (he rising) turns one way; the ray
        // above it forwards, the other way.
        const double sense = (he > w.prev ? 1.0 : -1.0) * (hd > 0.0 ? 1.0 : -1.0);
        w.acc += sense;
        w.lo = std::min(w.lo, w.acc);
        w.hi = std::max(w.hi, w.acc);
        if (w.hi - w.lo >= 2.0) {
          ++q.loop_arounds;
          w.lo = w.hi = w.acc;
        }
      }
      w.prev = he;
      if (over && !w.over) ++q.loop_arounds;
      w.over = over;
      // Hovering: the body held up above both its hold and the midpoint of the two holds by a
      // tenth of a reach (a contact pose never is). A body that starts there (the contact pose
      // of a steep descent leaves it above the next hold) and falls round its arm is not held up;
      // one that falls slower than from the highest point it reached up there, by 30% (a brake
      // holding it), or hangs near still (under 0.3 m/s) is.
      const double top = std::max(A.z, 0.5 * (A.z + B.z)) + 0.1 * L;
      const double z = glm::dot(p.body(), up);
      if (z > top) {
        w.high = w.above ? std::max(w.high, z) : z;
        w.above = true;
        if (f + 1 < n && finite(anim.frames[f + 1])) {
          const double speed = glm::length(anim.frames[f + 1].body() - p.body()) * fps;
          if (speed < std::max(0.3, 0.7 * std::sqrt(2.0 * kGravity * (w.high - z)))) q.hover_time += 1.0 / fps;
        }
      } else {
        w.above = false;
      }
    }
  }

  // At each grasp: the body's velocity change between the frames around it, and the free hand's
  // speed as it arrives (the holds do not move).
  for (const ContactEvent& ev : anim.events) {
    if (ev.kind != ContactEvent::Kind::Grasp || ev.frame == 0 || ev.swing >= ns) continue;
    SwingQuality& q = parts[ev.swing];
    const std::size_t f = std::min(ev.frame, n - 1);
    for (std::size_t c = f; c + 1 < n && c <= f + 1; ++c) {
      if (c < 1) continue;
      const Vec3 v0 = (anim.frames[c].body() - anim.frames[c - 1].body()) * fps;
      const Vec3 v1 = (anim.frames[c + 1].body() - anim.frames[c].body()) * fps;
      q.boundary_velocity_jump = std::max(q.boundary_velocity_jump, glm::length(v1 - v0));
    }
    const Joint hj = hand_joint(ev.hand);
    if (f >= 2 && fps < 120.0) {
      // Read as at 120 fps, whatever the file's rate: the hand's path through its last three
      // frames as a parabola, and its mean speed over the last two 1/120 s before the grasp (at
      // 120 fps exactly the reading below). A hand easing onto its hold read over one 1/30 s
      // frame showed four times the speed it arrives with.
      const Vec3 p0 = anim.frames[f - 2].at(hj), p1 = anim.frames[f - 1].at(hj), p2 = anim.frames[f].at(hj);
      const double h = 1.0 / fps;
      auto at = [&](double t) {  // t in (-2h, 0], Lagrange through (-2h, p0), (-h, p1), (0, p2)
        const double l0 = (t + h) * t / (2.0 * h * h), l1 = -(t + 2.0 * h) * t / (h * h),
                     l2 = (t + 2.0 * h) * (t + h) / (2.0 * h * h);
        return p0 * l0 + p1 * l1 + p2 * l2;
      };
      const double d = 1.0 / 120.0;
      q.grasp_speed = std::max(q.grasp_speed, glm::length(at(-d) - at(-2.0 * d)) / d);
      q.grasp_speed = std::max(q.grasp_speed, glm::length(at(0.0) - at(-d)) / d);
    } else {
      for (std::size_t c = f >= 2 ? f - 1 : 1; c <= f; ++c) {
        const double v = glm::length(anim.frames[c].at(hj) - anim.frames[c - 1].at(hj)) * fps;
        q.grasp_speed = std::max(q.grasp_speed, v);
      }
    }
  }

  // ---- flight (issue 14): a ricochetal swing lets its locked hand go on purpose at the release
  // (SwingDiagnostics::release_time) and flies to the catch at the swing's end; the swing the
  // catch begins comes in at flight speed. Their measures are read again here:
  // - early release counts from the planned release, not from the catch;
  // - the body's centre and head are judged as they move, against the head/hips limit (a leap's
  //   take-off, 8.3 m/s in Channon et al. 2011, is its bound); every other joint by the slower
  //   of its motion in the world and against the body's centre, as the arm swings round the
  //   shoulder and the legs tuck: over a gap beyond two reaches the reaching hand carried at 3-4
  //   m/s passes 6 m/s in the world, smoothly, and the hand on its hold moves against the body
  //   at the body's speed (in the torso's frame, the arms' swing against its turn read larger);
  // - the pops at the release and the catch: the body's velocity on each side of the moment
  //   (a velocity jump shows whole; the turn from the circle onto the parabola, a change of
  //   acceleration, does not: frame differences read it as 0.7 m/s at 30 fps); the steps of the
  //   frames across them against the body's, and the torso's turns, as in the air;
  // - a swing begun by a catch is not a pendulum from rest: no least duration.
  {
    auto flies = [&](std::size_t i) {
      return i < ns && anim.swings[i].diagnostics.release_time >= 0.0 && anim.swings[i].diagnostics.flight_time > 0.0;
    };
    // The body's velocity at time t from the frames at or before it (side -1) or after (side +1):
    // the derivative at t of the cubic through the four nearest frames on that side (a quadratic
    // read the swing's own curvature as 0.3-0.45 m/s at 30 fps; the cubic 0.1).
    constexpr int kNodes = 4;
    auto one_sided_velocity = [&](double t, int side, Vec3& out) {
      const double ft = t * fps;
      const long k = side < 0 ? static_cast<long>(std::floor(ft + 1e-9)) : static_cast<long>(std::ceil(ft - 1e-9));
      const long k0 = side < 0 ? k - (kNodes - 1) : k;
      if (k0 < 0 || k0 + kNodes - 1 >= static_cast<long>(n)) return false;
      std::array<double, kNodes> ts;
      std::array<Vec3, kNodes> xs;
      for (int m = 0; m < kNodes; ++m) {
        const auto f = static_cast<std::size_t>(k0 + m);
        if (!finite(anim.frames[f])) return false;
        ts[m] = anim.time(f);
        xs[m] = anim.frames[f].body();
      }
      out = Vec3{0.0};
      for (int a = 0; a < kNodes; ++a) {  // d/dt of node a's Lagrange basis at t
        double den = 1.0, num = 0.0;
        for (int b = 0; b < kNodes; ++b) {
          if (b == a) continue;
          den *= ts[a] - ts[b];
          double prod = 1.0;
          for (int c = 0; c < kNodes; ++c)
            if (c != a && c != b) prod *= t - ts[c];
          num += prod;
        }
        out += xs[a] * (num / den);
      }
      return true;
    };
    for (std::size_t i = 0; i < ns; ++i) {
      const bool caught = i > 0 && flies(i - 1);
      if (!flies(i) && !caught) continue;
      const SwingRecord& s = anim.swings[i];
      SwingQuality& q = parts[i];
      if (caught) q.min_duration = 0.0;
      const double t_release = flies(i) ? s.start_time + s.diagnostics.release_time : -1.0;
      const auto lk = static_cast<std::size_t>(other(s.swing.leading));
      if (flies(i)) q.early_release = 0.0;
      q.max_hand_foot_speed = q.max_head_hips_speed = q.max_other_speed = q.max_joint_step = 0.0;
      q.max_step_joint.clear();
      q.max_step_frame = 0;
      const auto first = static_cast<std::size_t>(std::max(0.0, std::floor(s.start_time * fps) - 1.0));
      const auto last = std::min(n, static_cast<std::size_t>(std::ceil((s.start_time + s.duration) * fps)) + 2);
      for (std::size_t f = first; f < last; ++f) {
        if (part_of(f) != i) continue;
        const RigPose& p = anim.frames[f];
        if (!finite(p)) continue;
        if (flies(i) && !(p.contact[lk] && p.hold[lk] == s.swing.from))
          q.early_release = std::max(q.early_release, t_release - anim.time(f));
        if (f == 0 || !finite(anim.frames[f - 1])) continue;
        const RigPose& a = anim.frames[f - 1];
        const Vec3 carried = p.body() - a.body();
        for (std::size_t j = 0; j < kJointCount; ++j) {
          const double world = glm::length(p.position[j] - a.position[j]);
          const double step =
              kind_of(j) == Kind::HeadHips ? world : std::min(world, glm::length(p.position[j] - a.position[j] - carried));
          if (kind_of(j) != Kind::HeadHips && step * to120 > q.max_joint_step) {
            q.max_joint_step = step * to120;
            q.max_step_joint = joint_name(static_cast<Joint>(j));
            q.max_step_frame = f;
          }
          switch (kind_of(j)) {
            case Kind::HandFoot: q.max_hand_foot_speed = std::max(q.max_hand_foot_speed, step * fps); break;
            case Kind::HeadHips: q.max_head_hips_speed = std::max(q.max_head_hips_speed, step * fps); break;
            case Kind::Other: q.max_other_speed = std::max(q.max_other_speed, step * fps); break;
          }
        }
      }
      if (!flies(i)) continue;
      q.boundary_velocity_jump = 0.0;
      const double t_catch = t_release + s.diagnostics.flight_time;
      for (const double t : {t_release, t_catch}) {
        Vec3 before, after;
        if (one_sided_velocity(t, -1, before) && one_sided_velocity(t, +1, after))
          q.boundary_velocity_jump = std::max(q.boundary_velocity_jump, glm::length(after - before));
      }
    }
  }
  // ---- end flight

  mq.total.swing = ns;
  mq.total.duration = n > 0 ? anim.time(n - 1) : 0.0;
  for (std::size_t i = 0; i <= ns; ++i) {
    judge(parts[i], lim);
    fold(mq.total, parts[i]);
  }
  for (std::size_t i = 0; i < ns; ++i) {
    if (!parts[i].ok()) {
      for (const std::string& b : parts[i].broken) mq.total.broken.push_back("swing " + std::to_string(i) + ": " + b);
    }
  }
  if (!parts[ns].ok())
    for (const std::string& b : parts[ns].broken) mq.total.broken.push_back("hang at the goal: " + b);
  parts.pop_back();
  mq.swings = std::move(parts);
  return mq;
}

}  // namespace

std::string MotionQuality::summary() const {
  char buf[1024];
  const SwingQuality& t = total;
  std::snprintf(buf, sizeof buf,
                "motion quality at %.0f fps: %s\n"
                "  max speed: hands/feet %.2f m/s (limit %.1f), head/hips %.2f m/s (limit %.1f), other %.2f m/s\n"
                "  max per 1/120 s frame: torso turn %.2f deg (limit %.1f), joint step %.4f m (limit %.3f)\n"
                "  bone length error %.2g m, locked hand error %.2g m, limb detachment %.3f m\n"
                "  at grasps: velocity jump %.3f m/s (limit %.2f), hand speed %.3f m/s (limit %.2f), early release %.3f s\n"
                "  loop-arounds %d, hover %.2f s, swings %zu\n",
                fps, ok() ? "ok" : "limits broken", t.max_hand_foot_speed, limits.hand_foot_speed,
                t.max_head_hips_speed, limits.head_hips_speed, t.max_other_speed, t.max_torso_turn, limits.torso_turn,
                t.max_joint_step, limits.joint_step, t.bone_length_error, t.locked_hand_error, t.limb_detachment,
                t.boundary_velocity_jump, limits.boundary_velocity_jump, t.grasp_speed, limits.grasp_speed,
                t.early_release, t.loop_arounds, t.hover_time, swings.size());
  std::string out = buf;
  const std::size_t shown = std::min<std::size_t>(t.broken.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) out += "  broken: " + t.broken[i] + "\n";
  if (t.broken.size() > shown) out += "  ... and " + std::to_string(t.broken.size() - shown) + " more\n";
  return out;
}

}  // namespace brachiate
