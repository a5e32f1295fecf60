#include <brachiate/animation.hpp>
#include <brachiate/error.hpp>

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
  Animation anim;
  anim.fps = options.fps;
  anim.rig = make_rig(scene.gibbon);
  std::vector<Swing> swings = plan_swings(path, options.first_leading);
  for (Swing& sw : swings)
    sw.weight = sw.index < options.weights.size() ? options.weights[sw.index] : options.default_weight;
  const Hand first_locked = other(options.first_leading);
  const Vec3 travel = scene.handhold(path.back()).position - scene.handhold(path.front()).position;
  SwingState state = hanging_state(scene, anim.rig, path.front(), first_locked, travel);
  anim.events.push_back({ContactEvent::Kind::Grasp, first_locked, path.front(), 0, 0.0, 0});

  double start = 0.0;
  std::size_t next_frame = 0;
  RigPose last;
  for (const Swing& sw : swings) {
    SwingInput in;
    in.scene = &scene;
    in.rig = &anim.rig;
    in.swing = sw;
    in.incoming = state;
    in.sample_rate = options.fps;
    in.first_sample = std::max(0.0, static_cast<double>(next_frame) / options.fps - start);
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
    if (r.diagnostics.reached) {
      const auto frame = static_cast<std::size_t>(std::ceil(end * options.fps - 1e-9));
      anim.events.push_back({ContactEvent::Kind::Grasp, sw.leading, sw.to, frame, end, sw.index});
    }
    anim.swings.push_back({sw, solver.name(), start, r.duration, r.diagnostics, scene.handhold(sw.from).position,
                           scene.handhold(sw.to).position});
    state = r.outgoing;
    last = r.end_pose;
    start = end;
    if (!r.diagnostics.reached) break;  // the rest of the path cannot follow a missed grasp
  }
  anim.end_time = start;
  // The final contact pose closes the animation on the next frame.
  anim.frames.push_back(last);
  return anim;
}

bool complete(const Animation& animation) {
  return std::all_of(animation.swings.begin(), animation.swings.end(),
                     [](const SwingRecord& s) { return s.diagnostics.reached; });
}

Animation animate(const Scene& scene, const Path& path, const SwingSolver& solver, const AnimateOptions& options) {
  return animate(scene, path.handholds, solver, options);
}

}  // namespace brachiate
