#include <brachiate/animation.hpp>
#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>

#include "vector_math.hpp"

#include <algorithm>
#include <cmath>

namespace brachiate {

RigPose Animation::sample(double t) const {
  if (frames.empty()) throw InvalidArgument("animation: no frames to sample");
  if (!std::isfinite(t)) throw InvalidArgument("animation: sample time " + std::to_string(t) + " is not finite");
  const double f = std::clamp(t * fps, 0.0, static_cast<double>(frames.size() - 1));
  const auto i = static_cast<std::size_t>(std::floor(f));
  if (i + 1 >= frames.size()) return frames.back();
  const double u = f - static_cast<double>(i);
  const RigPose& a = frames[i];
  const RigPose& b = frames[i + 1];
  RigPose out = u < 0.5 ? a : b;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    out.position[j] = glm::mix(a.position[j], b.position[j], u);
    out.rotation[j] = glm::slerp(a.rotation[j], b.rotation[j], u);
  }
  return out;
}

namespace {

bool finite_pose(const RigPose& p) {
  for (const Vec3& v : p.position)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  for (const Quat& q : p.rotation)
    if (!std::isfinite(q.w + q.x + q.y + q.z)) return false;
  return true;
}

bool finite_result(const SwingResult& r) {
  if (!std::isfinite(r.duration) || r.duration < 0) return false;
  for (const RigPose& p : r.poses)
    if (!finite_pose(p)) return false;
  return finite_pose(r.end_pose);
}

// The pose a failed swing leaves: hanging from the locked hold as the swing began.
RigPose hold_pose(const Scene& scene, const Rig& rig, const SwingState& state, const Swing& sw) {
  std::array<Vec3, 2> targets{state.hands[0].position, state.hands[1].position};
  RigPose p = pose_rig(rig, state.body, state.orientation, targets);
  grip(p, other(sw.leading), sw.from, scene.handhold(sw.from).position);
  return p;
}

// --- BEGIN compliance block (issue 16): the hang at the goal from a compliant hold -------------
// The goal hold takes the gibbon's weight as a key-based swing's locked hold does (loaded(): from
// where the grasp left it to the static sag m g / k, continuous in place and speed), and the
// hanging body is carried with it, so the hand stays on the moving hold. Zero for a rigid hold.
struct GoalSway {
  const Compliance* compliance = nullptr;
  Vec3 down{0.0, 0.0, -1.0};
  double mass = 0.0, gravity = 0.0;
  HoldState at_grasp;
  Vec3 offset(double tau) const {  // the hold's move since the grasp
    if (!compliance) return Vec3{0.0};
    return (loaded(*compliance, mass, gravity, at_grasp, tau).x - at_grasp.x) * down;
  }
};
GoalSway goal_sway(const Scene& scene, const Rig& rig, const SwingState& state, const Swing& sw) {
  GoalSway s;
  const Handhold& goal = scene.handhold(sw.to);
  s.compliance = active_compliance(scene, goal);
  if (!s.compliance) return s;
  s.gravity = glm::length(scene.world.gravity);
  s.down = s.gravity > 0 ? scene.world.gravity / s.gravity : Vec3{0, 0, -1};
  s.mass = rig.params.mass;
  // Grasped where the last swing's hand took it, at rest (a planned path reaches it only once).
  s.at_grasp = {glm::dot(state.hands[static_cast<std::size_t>(sw.leading)].position - goal.position, s.down), 0.0};
  return s;
}
// --- END compliance block ---------------------------------------------------------------------

// After the last grasp the gibbon hangs from the goal hold: the body swings on as a damped
// pendulum from where and how fast the grasp left it (so there is no velocity jump), the torso
// turns from its two-armed lean to hang below the hold over 0.6 s, and the other hand lets go
// and drops to hang by the body over 0.7 s. Damping ratio 0.5 of the arm's pendulum: the swing
// falls to under a tenth within 1.5 s, settling "over about a second".
void settle_at_goal(Animation& anim, const Scene& scene, const SwingState& state, const RigPose& last,
                    const Swing& sw, double duration) {
  const Rig& rig = anim.rig;
  const Hand lead = sw.leading, trailing = other(lead);
  const Vec3 A = scene.handhold(sw.to).position;
  const Vec3 g = scene.world.gravity;
  Vec3 x = state.body, v = state.body_velocity;
  const double L = glm::length(x - A);
  const double omega = std::sqrt(glm::length(g) / std::max(L, 1e-6));
  const double c = 2.0 * 0.5 * omega;
  const Vec3 r0 = detail::safe_normalize(x - A, detail::safe_normalize(g, Vec3{0, 0, -1}));
  v -= glm::dot(v, r0) * r0;
  const Quat o0 = last.rotation[index(Joint::Hips)];
  const Vec3 up0 = o0 * Vec3{0, 0, 1};
  const Vec3 h0 = last.at(hand_joint(trailing));
  const auto ti = static_cast<std::size_t>(trailing);
  if (last.contact[ti])
    anim.events.push_back({ContactEvent::Kind::Release, trailing, last.hold[ti],
                           static_cast<std::size_t>(std::ceil(anim.end_time * anim.fps - 1e-9)), anim.end_time, sw.index});
  // The dropped hand: hanging a little forward of the shoulder, the elbow slightly bent.
  const double arm = rig.params.upper_arm_length + rig.params.forearm_length;
  const Vec3 rest_hand = rig.rest_position[index(shoulder_joint(trailing))] + arm * Vec3{0.1 * (trailing == Hand::Left ? -1 : 1), 0.25, -0.85};
  const double end = anim.end_time + duration;
  const Vec3 shoulder_rest = rig.rest_position[index(shoulder_joint(trailing))];
  const Vec3 drop_from = glm::inverse(o0) * (h0 - x) - shoulder_rest;  // the hand from its shoulder's rest place
  // Semi-implicit Euler on the sphere about the hold (a rod of the body's reach) on a fixed 1 ms
  // grid, frames read between grid points: the same motion at every frame rate.
  const double dt = 1e-3;
  auto step = [&](Vec3& xs, Vec3& vs) {
    const Vec3 r = detail::safe_normalize(xs - A, r0);
    vs += dt * (g - glm::dot(g, r) * r - c * vs);
    vs -= glm::dot(vs, r) * r;
    xs = A + L * detail::safe_normalize(xs + dt * vs - A, r);
  };
  // The time-step part of a frame at tau: the body there, the hanging torso carried from
  // `hang` (at hang_up), and the dropping elbow's memory of the pose before.
  // (xb already carried with a compliant goal hold: lift_at(tau), zero for a rigid one.)
  const GoalSway sway = goal_sway(scene, rig, state, sw);  // compliance: the goal hold may move
  auto lift_at = [&](double tau) { return sway.offset(tau); };
  auto pose_at = [&](double tau, const Vec3& xb, const Quat& hang_in, const Vec3& hang_up_in, const ElbowMemory& memory,
                     Quat* hang_out, Vec3* hang_up_out) {
    const Vec3 lift = lift_at(tau);
    const Vec3 to_hold = detail::safe_normalize(A + lift - xb, up0);
    const double e = detail::smoothstep(tau / 0.6);
    // The hanging torso, its up axis towards the hold, carried by the least turn (one turn from
    // the last swing's torso flipped by a half turn when the hold's direction passed opposite
    // that torso's up: 47 degrees in a frame after a blended course).
    const Quat hang = glm::normalize(detail::rotation_between(hang_up_in, to_hold) * hang_in);
    if (hang_out) *hang_out = hang;
    if (hang_up_out) *hang_up_out = to_hold;
    const Quat o = glm::normalize(glm::slerp(o0, hang, e));
    std::array<Vec3, 2> targets;
    targets[static_cast<std::size_t>(lead)] = A + lift;
    // The dropping hand goes round its shoulder, not straight: its direction from the shoulder's
    // rest place turns (in the torso's frame) and its distance changes evenly, from where the
    // grasp left it to the hang. Straight, from an old hold behind the body it passed through the
    // shoulder and the elbow flipped round (0.36 m in a frame).
    {
      const double u = detail::smoothstep(tau / 0.7);
      const Vec3 from = drop_from, to = rest_hand - shoulder_rest;
      const double n0 = glm::length(from), n1 = glm::length(to);
      Vec3 dir = detail::safe_normalize(to, Vec3{0, 0, -1});
      if (n0 > 1e-9) {
        const Vec3 d0 = from / n0, d1 = dir;
        const double angle = std::acos(std::clamp(glm::dot(d0, d1), -1.0, 1.0));
        dir = angle > 1e-6 && std::sin(angle) > 1e-6
                  ? glm::normalize(d0 * (std::sin((1 - u) * angle) / std::sin(angle)) + d1 * (std::sin(u * angle) / std::sin(angle)))
                  : detail::safe_normalize(glm::mix(d0, d1, u), d1);
      }
      targets[ti] = xb + o * (shoulder_rest + ((1 - u) * n0 + u * n1) * dir);
    }
    // A hand a handover had already let go starts as softly placed as the last swing left it,
    // easing to exact.
    const double exact = state.hands[ti].exact + (1.0 - state.hands[ti].exact) * detail::smoothstep(tau / kHandoverTime);
    // As a swing's start does, the thorax eases from the turn the last swing left it with (a
    // grasp that both arms could hold, with no handover, left it turned to the other hand: the
    // first frame of the hang turned the chest round, the shoulder 7 cm in a frame).
    const double release = state.hands[ti].on_hold() ? release_weight(tau) : 0.0;
    return pose_rig(rig, xb, o, targets, lead, 0.0, exact, memory, release, state.chest);
  };
  // The dropping elbow keeps its direction from the pose before (ElbowMemory), as in a swing:
  // its pole's field has a singular direction that a dropping hand can pass (the elbow spun
  // round, 0.19 m in a frame). The memory runs on the body's 1 ms grid and a frame takes it from
  // the grid pose just before it, so the hang is the same at every frame rate.
  auto memory_from = [](const RigPose& previous, double since) {
    ElbowMemory m{&previous, elbow_keep(since)};
    m.dt = since;
    m.radial = 1.0;
    return m;
  };
  Vec3 x_next = x, v_next = v;
  step(x_next, v_next);
  Quat hang = o0;     // the torso hanging from the hold, at the grid's time
  Vec3 hang_up = up0;
  // The hang's first pose keeps the dropping elbow of the last swing's final contact pose, one
  // grid step before it (the same at every frame rate): posed afresh, that elbow took its pole's
  // direction at once (4 cm in a frame at 1000 fps, hidden within a 120 fps frame).
  RigPose grid_pose = pose_at(0.0, lift_at(0.0) + A + L * r0, o0, up0, memory_from(last, dt), &hang, &hang_up);
  double grid = 0.0;  // time of x and grid_pose (x_next is one step later)
  for (std::size_t f = anim.frames.size();; ++f) {
    const double t = anim.time(f);
    if (t > end + 1e-9) break;
    const double tau = std::max(0.0, t - anim.end_time);
    while (grid + dt < tau) {
      x = x_next;
      v = v_next;
      step(x_next, v_next);
      const RigPose next = pose_at(grid + dt, lift_at(grid + dt) + A + L * detail::safe_normalize(x - A, r0), hang, hang_up,
                                   memory_from(grid_pose, dt), &hang, &hang_up);
      grid_pose = next;
      grid += dt;
    }
    const double frac = std::clamp((tau - grid) / dt, 0.0, 1.0);
    const Vec3 xb = lift_at(tau) + A + L * detail::safe_normalize(glm::mix(x, x_next, frac) - A, r0);
    RigPose p = tau > grid ? pose_at(tau, xb, hang, hang_up, memory_from(grid_pose, tau - grid), nullptr, nullptr) : grid_pose;
    grip(p, lead, sw.to, A + lift_at(tau));
    grip(p, trailing, tau <= 0.0 ? last.hold[ti] : -1, h0);  // let go once the settle begins
    anim.frames.push_back(p);
  }
  anim.end_time = end;
}

}  // namespace

Animation animate(const Scene& scene, const std::vector<HandholdId>& path, const SwingSolver& solver,
                  const AnimateOptions& options) {
  validate(scene, "animate: scene");
  if (!(options.fps >= 1.0 && options.fps <= 1000.0))
    throw InvalidArgument("animate: fps is " + std::to_string(options.fps) + "; use a rate in [1, 1000] (24, 30, 60, 120)");
  if (path.size() < 2) throw InvalidArgument("animate: a path needs at least two handholds");
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0 && path[i] == path[i - 1])
      throw InvalidArgument("animate: path[" + std::to_string(i) + "] is handhold " + std::to_string(path[i]) +
                            " again; a swing needs two different handholds (remove the repeat)");
    if (scene.index_of(path[i]) < 0)
      throw InvalidArgument("animate: path[" + std::to_string(i) + "] " + std::to_string(path[i]) +
                            " is not a handhold of the scene");
  }
  for (std::size_t i = 0; i < options.weights.size(); ++i)
    if (!(options.weights[i] >= 0.0 && options.weights[i] <= 1.0))
      throw InvalidArgument("animate: weights[" + std::to_string(i) + "] is " + std::to_string(options.weights[i]) +
                            "; a blend weight is in [0, 1] (0 key-based, 1 physics)");
  if (!(options.default_weight >= 0.0 && options.default_weight <= 1.0))
    throw InvalidArgument("animate: default_weight must be in [0, 1]");
  if (!(options.settle >= 0.0 && options.settle <= 60.0))
    throw InvalidArgument("animate: settle is " + std::to_string(options.settle) +
                          " s; the hang at the goal lasts [0, 60] s (0 ends on the contact pose)");
  Animation anim;
  anim.fps = options.fps;
  anim.rig = make_rig(scene.gibbon);
  std::vector<Swing> swings = plan_swings(path, options.first_leading);
  for (Swing& sw : swings)
    sw.weight = sw.index < options.weights.size() ? options.weights[sw.index] : options.default_weight;
  // ---- flight (issue 14): each swing's gait, Auto resolved by the gap.
  for (Swing& sw : swings) {
    sw.gait = sw.index < options.gaits.size() ? options.gaits[sw.index] : options.default_gait;
    if (sw.gait == Gait::Auto)
      sw.gait = glm::length(scene.handhold(sw.to).position - scene.handhold(sw.from).position) >
                        2.0 * scene.gibbon.arm_length * (1.0 + 1e-12)
                    ? Gait::Ricochetal
                    : Gait::Continuous;
  }
  // ---- end flight
  // --- frame room (issue 13): room at once for a course's frames at a swing and a half a second.
  // Grown by doubling, the frames were copied and freshly paged in several times over (about a
  // tenth of a physics course's time); room never written is never paged in.
  anim.frames.reserve(static_cast<std::size_t>(
      std::min((static_cast<double>(swings.size()) * 1.5 + options.settle) * options.fps + 2.0, 65536.0)));
  // --- end
  const Hand first_locked = other(options.first_leading);
  const Vec3 travel = scene.handhold(path.back()).position - scene.handhold(path.front()).position;
  SwingState state = hanging_state(scene, anim.rig, path.front(), first_locked, travel);
  anim.events.push_back({ContactEvent::Kind::Grasp, first_locked, path.front(), 0, 0.0, 0});

  double start = 0.0;
  std::size_t next_frame = 0;
  RigPose last;
  RigPose shown_last;  // the last frame of the last swing, and its time
  double shown_last_t = 0.0;
  bool have_shown = false;
  for (const Swing& sw : swings) {
    SwingInput in;
    in.scene = &scene;
    in.rig = &anim.rig;
    in.swing = sw;
    in.incoming = state;
    in.sample_rate = options.fps;
    in.first_sample = std::max(0.0, static_cast<double>(next_frame) / options.fps - start);
    if (have_shown) {
      in.previous_pose = &shown_last;
      in.previous_time = shown_last_t - start;
    }
    SwingResult r = solver.solve(in);
    // Every solver's output is checked: a non-finite pose or duration fails the swing, and no
    // such frame reaches an export.
    if (!finite_result(r)) {
      r.poses.clear();
      r.times.clear();
      r.duration = 0.0;
      r.outgoing = state;
      r.diagnostics.reached = false;
      r.diagnostics.message = "swing " + std::to_string(sw.index) + " (" + solver.name() +
                              "): the solver produced a non-finite pose; check the scene and settings for extreme values";
    }
    if (!finite_pose(r.end_pose)) r.end_pose = hold_pose(scene, anim.rig, state, sw);
    for (const RigPose& pose : r.poses) anim.frames.push_back(pose);
    next_frame += r.poses.size();
    const HandState& lead_in = state.hands[static_cast<std::size_t>(sw.leading)];
    if (lead_in.on_hold()) {
      const auto frame = static_cast<std::size_t>(std::ceil(start * options.fps - 1e-9));
      anim.events.push_back({ContactEvent::Kind::Release, sw.leading, lead_in.hold, frame, start, sw.index});
    }
    const double end = start + r.duration;
    // ---- flight (issue 14): the locked hand lets go mid-swing.
    if (r.diagnostics.release_time >= 0.0) {
      const double at = start + r.diagnostics.release_time;
      anim.events.push_back({ContactEvent::Kind::Release, other(sw.leading), sw.from,
                             static_cast<std::size_t>(std::ceil(at * options.fps - 1e-9)), at, sw.index});
    }
    // ---- end flight
    if (r.diagnostics.reached) {
      const auto frame = static_cast<std::size_t>(std::ceil(end * options.fps - 1e-9));
      anim.events.push_back({ContactEvent::Kind::Grasp, sw.leading, sw.to, frame, end, sw.index});
    }
    anim.swings.push_back({sw, solver.name(), start, r.duration, r.diagnostics, scene.handhold(sw.from).position,
                           scene.handhold(sw.to).position});
    state = r.outgoing;
    // The thorax's turn on the pelvis where the last frame shown left it (the next swing's first
    // frame follows that one; a blend's end pose may differ from it after a retry).
    const RigPose& shown = r.poses.empty() ? r.end_pose : r.poses.back();
    state.chest = glm::normalize(glm::inverse(shown.rotation[index(Joint::Hips)]) * shown.rotation[index(Joint::Spine)]);
    last = r.end_pose;
    if (!r.poses.empty()) {
      shown_last = r.poses.back();
      shown_last_t = start + r.times.back();
      have_shown = true;
    }
    start = end;
    if (!r.diagnostics.reached) break;  // the rest of the path cannot follow a missed grasp
  }
  anim.end_time = start;
  if (options.settle > 0.0 && !anim.swings.empty() && anim.swings.back().diagnostics.reached) {
    settle_at_goal(anim, scene, state, last, anim.swings.back().swing, options.settle);
    return anim;
  }
  // The final contact pose closes the animation on the next frame.
  anim.frames.push_back(last);
  return anim;
}

bool complete(const Animation& animation) {
  return std::all_of(animation.swings.begin(), animation.swings.end(),
                     [](const SwingRecord& s) { return s.diagnostics.reached; });
}

Animation animate(const Scene& scene, const Path& path, const SwingSolver& solver, const AnimateOptions& options) {
  // ---- flight (issue 14): the planner's gaits, unless the options name their own.
  if (options.gaits.empty() && !path.gaits.empty()) {
    AnimateOptions o = options;
    o.gaits = path.gaits;
    return animate(scene, path.handholds, solver, o);
  }
  // ---- end flight
  return animate(scene, path.handholds, solver, options);
}

}  // namespace brachiate
