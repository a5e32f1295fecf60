#include <brachiate/blend_solver.hpp>
#include <brachiate/compliance.hpp>
#include <brachiate/flight.hpp>  // flight (issue 14)

#include "vector_math.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace brachiate {

namespace {

struct Key {
  Vec3 body;
  Quat orientation;
  Vec3 free_hand;
};

Key key_of(const RigPose& p, Hand lead) {
  return {p.body(), p.rotation[index(Joint::Hips)], p.at(hand_joint(lead))};
}

// The physics motion at any time from its poses sampled every millisecond.
Key physics_at(const SwingResult& r, double t, Hand lead) {
  if (r.poses.empty() || t >= r.duration) return key_of(r.end_pose, lead);
  if (t >= r.times.back()) {
    // Between the last sampled pose and the swing's end: towards the end pose (held at the last
    // pose instead, the blend jumped onto the end pose at the grasp, up to 4 m/s in a frame).
    const double span = r.duration - r.times.back();
    const double u = span > 1e-12 ? std::clamp((t - r.times.back()) / span, 0.0, 1.0) : 1.0;
    const Key a = key_of(r.poses.back(), lead), b = key_of(r.end_pose, lead);
    return {glm::mix(a.body, b.body, u), glm::slerp(a.orientation, b.orientation, u), glm::mix(a.free_hand, b.free_hand, u)};
  }
  const double step = r.times.size() > 1 ? r.times[1] - r.times[0] : r.duration;
  const double f = std::clamp(t / step, 0.0, static_cast<double>(r.poses.size() - 1));
  const auto i = static_cast<std::size_t>(f);
  const Key a = key_of(r.poses[i], lead);
  const Key b = i + 1 < r.poses.size() ? key_of(r.poses[i + 1], lead) : key_of(r.end_pose, lead);
  const double u = f - static_cast<double>(i);
  return {glm::mix(a.body, b.body, u), glm::slerp(a.orientation, b.orientation, u), glm::mix(a.free_hand, b.free_hand, u)};
}

// Spherical interpolation from a to b along the great arc through both as given (a and b with
// a negative dot product go the long way round, by design; exactly opposite, the nearer one).
Quat arc_blend(const Quat& a, const Quat& b, double w) {
  const double c = std::clamp(glm::dot(a, b), -1.0, 1.0);
  const double theta = std::acos(c);
  if (std::sin(theta) < 1e-6) return glm::normalize(c > 0 ? glm::mix(a, b, w) : w < 0.5 ? a : b);
  const double s = std::sin(theta);
  return glm::normalize(a * (std::sin((1 - w) * theta) / s) + b * (std::sin(w * theta) / s));
}

// Keeps q on the side of the quaternion sphere where the last one was (prev), and makes it the
// last one: a torso followed from frame to frame without sign flips.
void keep_side(Quat& q, Quat& prev) {
  if (glm::dot(q, prev) < 0) q = -q;
  prev = q;
}

// --- BEGIN compliance block (issue 16): a compliant locked hold in the blend ------------------
// The two solvers move a compliant locked hold differently (the key-based load model, the
// physics' coupled spring); each has it where its locked hand holds it. The blend mixes the two
// places by the weight and puts its locked hand and body on that place. A rigid hold is its rest
// place throughout: the blend is today's, bit for bit.
class MovingHold {
 public:
  MovingHold(const SwingInput& in, const SwingResult& key, const SwingResult& phys)
      : rest_(in.scene->handhold(in.swing.from).position),
        down_(detail::safe_normalize(in.scene->world.gravity, Vec3{0, 0, -1})),
        moving_(active_compliance(*in.scene, in.scene->handhold(in.swing.from)) != nullptr) {
    if (!moving_) return;
    const Hand locked = other(in.swing.leading);
    const double start = glm::dot(in.incoming.hands[static_cast<std::size_t>(locked)].position - rest_, down_);
    key_ = path(key, locked, in.swing.from, start);
    phys_ = path(phys, locked, in.swing.from, start);
  }
  bool moving() const { return moving_; }
  // The blended hold at key-based time tk and physics time tp (or the swings' ends), weight w.
  Vec3 at(const SwingResult& key, double tk, const SwingResult& phys, double tp, double w) const {
    if (!moving_) return rest_;
    return rest_ + ((1 - w) * x_at(key, key_, tk) + w * x_at(phys, phys_, tp)) * down_;
  }

 private:
  // The hold's displacement at each pose and at the end pose: where the solver had it
  // (SwingResult::locked_hold), else the locked hand's along gravity while it holds and where it
  // last held after (a handover's hand has let go: read from the hand, the physics hold stood
  // still there while it bounced on under the body, whose reach from it then read 5 cm short and
  // put the blended body on the line between the holds, a pop at the grasp).
  std::vector<double> path(const SwingResult& r, Hand locked, HandholdId from, double start) const {
    if (r.locked_hold.size() == r.poses.size() + 1) return r.locked_hold;
    std::vector<double> x;
    x.reserve(r.poses.size() + 1);
    double last = start;
    const auto h = static_cast<std::size_t>(locked);
    auto add = [&](const RigPose& p) {
      if (p.contact[h] && p.hold[h] == from) last = glm::dot(p.at(hand_joint(locked)) - rest_, down_);
      x.push_back(last);
    };
    for (const RigPose& p : r.poses) add(p);
    add(r.end_pose);
    return x;
  }
  // Read at time t as physics_at reads the poses.
  static double x_at(const SwingResult& r, const std::vector<double>& x, double t) {
    const std::size_t n = r.poses.size();
    if (n == 0 || t >= r.duration) return x.back();
    if (t >= r.times.back()) {
      const double span = r.duration - r.times.back();
      const double u = span > 1e-12 ? std::clamp((t - r.times.back()) / span, 0.0, 1.0) : 1.0;
      return x[n - 1] + (x[n] - x[n - 1]) * u;
    }
    const double step = r.times.size() > 1 ? r.times[1] - r.times[0] : r.duration;
    const double f = std::clamp(t / step, 0.0, static_cast<double>(n - 1));
    const auto i = static_cast<std::size_t>(f);
    return x[i] + (x[i + 1] - x[i]) * (f - static_cast<double>(i));
  }
  Vec3 rest_, down_;
  bool moving_;
  std::vector<double> key_, phys_;
};
// --- END compliance block ---------------------------------------------------------------------

}  // namespace

SwingResult BlendSolver::solve(const SwingInput& in) const {
  const double w = std::clamp(in.swing.weight, 0.0, 1.0);
  if (w <= 0.0) return keyframe_.solve(in);
  if (w >= 1.0) return physics_.solve(in);
  // ---- flight (issue 14): a ricochetal swing flies the exact tangent flight from the
  // weight-mixed release phase, its way round the hold the two ways mixed (flight_swing.cpp). A
  // continuous swing caught from a flight is blended below like any other: both solvers start
  // it from the same caught state.
  // A ricochetal swing no tangent flight joins, within two reaches, swings continuously: both
  // sides blended as any continuous swing (the physics side sees the continuous gait too).
  if (auto r = solve_continuous_fallback(*this, in)) return std::move(*r);
  if (in.swing.gait == Gait::Ricochetal) return solve_flight_blend(in, physics_.settings(), w);
  // ---- end flight

  SwingInput dense = in;
  dense.sample_rate = std::max(240.0, 2.0 * in.sample_rate);
  dense.first_sample = 0.0;
  const SwingResult phys = physics_.solve(dense);
  if (!phys.diagnostics.reached) return physics_.solve(in);
  // Both motions sampled densely once (the key-based one as cheaply as the physics), then read
  // at each frame's phase.
  const SwingResult key = keyframe_.solve(dense);
  if (!key.diagnostics.reached) return keyframe_.solve(in);

  const Scene& scene = *in.scene;
  const Hand lead = in.swing.leading, locked = other(lead);
  const Vec3 A = scene.handhold(in.swing.from).position;
  const Vec3 B = scene.handhold(in.swing.to).position;
  const Vec3 down = detail::safe_normalize(scene.world.gravity, Vec3{0, 0, -1});
  const double Tk = key.duration, Tp = phys.duration;
  // A physics swing that caught only after retrying pumps to and fro first: the key-based swing
  // is blended with its last attempt (from the turning point where the body last starts towards
  // the hold), and before that the pumping is blended with the key-based start pose. Phase by
  // phase over the whole, the body jumped across its hold (up to 1.5 m in a frame).
  double T0 = 0.0;
  if (phys.diagnostics.retries > 0 && phys.poses.size() > 2) {
    const Vec3 e = detail::safe_normalize(B - A - glm::dot(B - A, down) * down, B - A);
    // Only a turn after a real backswing (the body back by a tenth of a reach from the farthest
    // it had come): a reach-over's body hardly moves, and a turn found in its jitter restarted
    // the key-based swing there, its free hand going back to the old hold and forwards again
    // (round the hold, by the report's winding test).
    std::vector<double> ahead(phys.poses.size());
    for (std::size_t i = 0; i < phys.poses.size(); ++i)
      ahead[i] = std::max(i > 0 ? ahead[i - 1] : -1e300, glm::dot(phys.poses[i].body(), e));
    // And only after the body had come forwards that far from its start: a body that starts
    // over its hold (a steep climb's contact pose) first falls back, and that fall's turn at the
    // bottom restarted the key-based swing from its start pose, the blend easing back up to it.
    const double back = 0.1 * glm::length(scene.handhold(in.swing.from).position - in.incoming.body);
    const double start = glm::dot(phys.poses.front().body(), e);
    // --- compliance (issue 16): on a springy hold the body ahead of it bobs with the hold's
    // bounce (15 cm to and fro along the swing at 400 N/m while the physics waits to catch); a
    // backswing turns behind the hold. Rigid holds: as before.
    const bool springy = active_compliance(scene, scene.handhold(in.swing.from)) != nullptr;
    auto behind = [&](std::size_t i) { return !springy || glm::dot(phys.poses[i].body() - A, e) < 0.0; };
    // --- end compliance
    for (std::size_t i = phys.poses.size() - 1; i >= 2; --i) {
      const double v1 = glm::dot(phys.poses[i].body() - phys.poses[i - 1].body(), e);
      const double v0 = glm::dot(phys.poses[i - 1].body() - phys.poses[i - 2].body(), e);
      if (v0 <= 0.0 && v1 > 0.0 && ahead[i - 1] - glm::dot(phys.poses[i - 1].body(), e) >= back && ahead[i - 1] - start >= back &&
          behind(i - 1)) {
        T0 = phys.times[i - 1];
        break;
      }
    }
  }
  SwingResult out;
  out.duration = T0 + (1 - w) * Tk + w * (Tp - T0);

  // Where each solver has the body at blend time t (u: the phase after the physics' last turn).
  auto phase = [&](double t) {
    const double span = out.duration - T0;
    return t <= T0 ? 0.0 : span > 0 ? std::clamp((t - T0) / span, 0.0, 1.0) : 1.0;
  };
  // The physics' time at blend time t (phase u).
  // --- compliance (issue 16): a physics swing that retried on a springy hold without a backswing
  // (it swung out, then bobbed ahead of the hold on its bounce until it caught) is read from real
  // time at the start, speeding up after (a quadratic in the phase): read at the phase's rate,
  // 1.5 times fast, its fall from the start and the just-grasped hold's loading added a quarter
  // to the blend's first acceleration (0.51 m/s across a grasp at 30 fps).
  const bool warp = T0 == 0.0 && phys.diagnostics.retries > 0 && Tp > out.duration &&
                    active_compliance(scene, scene.handhold(in.swing.from)) != nullptr;
  // --- end compliance
  auto phys_time = [&](double t, double u) {
    if (warp) return out.duration * u + (Tp - out.duration) * u * u;
    return t <= T0 ? t : T0 + u * (Tp - T0);
  };
  // While the physics pumps (before T0) the key-based side's body and torso are the physics
  // ones, easing over the last ramp before T0 to the key-based start pose: a pumping body blended
  // with a pose standing still moved at the weight's share of its speed (at 0.5 a body falling
  // from over its hold after a steep climb fell at half speed, 0.36 s held up there). The free
  // hand stays blended with the key-based start's, as before: eased back to it, a hand that had
  // reached out with the physics went back under the hold to the old one and out again.
  const double pump_ramp = std::min(0.4, T0);
  auto sources = [&](double t, bool end) {
    const double u = phase(t);
    Key k = end ? key_of(key.end_pose, lead) : physics_at(key, u * Tk, lead);
    const Key p = end ? key_of(phys.end_pose, lead) : physics_at(phys, phys_time(t, u), lead);
    if (!end && t < T0) {
      const double r = pump_ramp > 0.0 ? detail::smoothstep((t - (T0 - pump_ramp)) / pump_ramp) : 1.0;
      Quat kq = k.orientation;
      if (glm::dot(kq, p.orientation) < 0) kq = -kq;
      k = {glm::mix(p.body, k.body, r), glm::normalize(glm::slerp(p.orientation, kq, r)), k.free_hand};
    }
    return std::make_pair(k, p);
  };
  // The blended body: the two bodies mixed by weight w, put back at the mixed distance from the
  // locked hold (a straight mix cuts the chord between two points on the swing's sphere).
  auto body_blend = [&](const Key& k, const Key& p, double weight) {
    const double reach = (1 - weight) * glm::length(k.body - A) + weight * glm::length(p.body - A);
    return std::make_pair(A + reach * detail::safe_normalize(glm::mix(k.body, p.body, weight) - A, down), reach);
  };
  Quat prev_k = key.poses.empty() ? key.end_pose.rotation[index(Joint::Hips)] : key.poses.front().rotation[index(Joint::Hips)];
  Quat prev_p = phys.poses.empty() ? phys.end_pose.rotation[index(Joint::Hips)] : phys.poses.front().rotation[index(Joint::Hips)];
  if (glm::dot(prev_k, prev_p) < 0) prev_p = -prev_p;
  // Each torso's rotation is kept on one side of the quaternion sphere from frame to frame and
  // the two are interpolated along the great arc between them as they are (not the shorter way
  // round, which flips by a half turn when the two torsos face apart). That arc is undefined
  // where the two have come a whole turn apart the long way (a physics torso that turned round
  // one way while retrying, the key-based one the other way: the same facing again), and near
  // it the blend spun through a half turn at up to 24 deg a frame and ended facing backwards.
  // Likewise the bodies: while the physics pumps they can hang on opposite sides of the hold, and
  // the blended body, put back at a reach from the hold, jumped across it (0.37 m in a frame).
  // Two motions that far apart have no meaningful blend, so there the weight moves to the solver
  // nearer by weight and back: a disagreement (bodies 60-100 deg apart round the hold, torsos
  // 150-200 deg) probed every 1/240 s, widened and smoothed over half a second each side so the
  // weight changes gently, and zero at the start where both begin from the incoming state.
  // Taking such a swing whole from one solver instead broke the velocity at its grasps (1.8 m/s).
  constexpr double kProbe = 1.0 / 240.0;
  std::vector<double> apart;
  {
    Quat pk = prev_k, pp = prev_p;
    for (double t = 0.0;; t += kProbe) {
      const bool end = t >= out.duration;
      auto [k, p] = sources(end ? out.duration : t, end);
      keep_side(k.orientation, pk);
      keep_side(p.orientation, pp);
      const double torsos = 2.0 * std::acos(std::clamp(glm::dot(pk, pp), -1.0, 1.0));
      const Vec3 dk = detail::safe_normalize(k.body - A, down), dp = detail::safe_normalize(p.body - A, down);
      const double bodies = std::acos(std::clamp(glm::dot(dk, dp), -1.0, 1.0));
      constexpr double deg = M_PI / 180.0;
      // The free hands mixed where each solver keeps its own clear of its shoulders can pass
      // through the blended ones (within 2 cm: the folded elbow swung 19 cm in a frame). Near
      // the blended top of the thorax (8-18 cm) the weight moves too.
      const Vec3 body = body_blend(k, p, w).first;
      const Vec3 neck = body + in.rig->shoulder_height * (arc_blend(pk, pp, w) * Vec3{0, 0, 1});
      const double hand = glm::length(glm::mix(k.free_hand, p.free_hand, w) - neck);
      // And near its own shoulder (within 12-22 cm: an arm folded that tight turns its elbow
      // round fast, 5-7 cm a frame at weight 0.5).
      const Vec3 shoulder = body + arc_blend(pk, pp, w) * in.rig->rest_position[index(shoulder_joint(lead))];
      const double near_shoulder = glm::length(glm::mix(k.free_hand, p.free_hand, w) - shoulder);
      apart.push_back(std::max({detail::smoothstep(std::clamp((bodies - 60 * deg) / (40 * deg), 0.0, 1.0)),
                                detail::smoothstep(std::clamp((torsos - 150 * deg) / (50 * deg), 0.0, 1.0)),
                                end ? 0.0 : 1.0 - detail::smoothstep(std::clamp((hand - 0.08) / 0.1, 0.0, 1.0)),
                                end ? 0.0 : 1.0 - detail::smoothstep(std::clamp((near_shoulder - 0.12) / 0.1, 0.0, 1.0))}));
      if (end) break;
    }
  }
  std::vector<double> shift(apart.size(), 0.0);
  if (*std::max_element(apart.begin(), apart.end()) > 0.0) {
    const auto n = static_cast<std::ptrdiff_t>(apart.size()), half = static_cast<std::ptrdiff_t>(0.25 / kProbe);
    std::vector<double> wide(apart.size());
    for (std::ptrdiff_t i = 0; i < n; ++i)
      wide[i] = *std::max_element(apart.begin() + std::max<std::ptrdiff_t>(0, i - half), apart.begin() + std::min(n, i + half + 1));
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      double sum = 0.0;
      const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, i - half), hi = std::min(n, i + half + 1);
      for (std::ptrdiff_t j = lo; j < hi; ++j) sum += wide[j];
      shift[i] = sum / static_cast<double>(hi - lo) * detail::smoothstep(std::clamp(static_cast<double>(i) * kProbe / 0.3, 0.0, 1.0));
    }
  }
  auto weight_at = [&](double t) {
    const double f = std::clamp(t / kProbe, 0.0, static_cast<double>(shift.size() - 1));
    const auto i = static_cast<std::size_t>(f);
    const double g = i + 1 < shift.size() ? glm::mix(shift[i], shift[i + 1], f - static_cast<double>(i)) : shift[i];
    return w >= 0.5 ? w + (1.0 - w) * g : w * (1.0 - g);
  };
  // The blended torso on the probe's grid, turning no faster than 11.5 rad/s (5.5 degrees a
  // 1/120 s frame), a step behind where it would turn faster: two torsos far apart (but short of
  // the 150 degrees where the weight moves) blend along their great arc to a point that swings
  // further than either (8 degrees a frame while a retried physics swing pumped at 0.5).
  // The blended free hand likewise, no faster than 5.6 m/s: the key-based hand read faster where
  // the physics swing is shorter (its phase compressed), mixed with the physics hand, stepped
  // 5.0-5.3 cm a frame at weight 0.25.
  std::vector<double> grid_t;
  std::vector<Quat> grid_o;
  std::vector<Vec3> grid_h;
  {
    Quat pk = prev_k, pp = prev_p;
    Vec3 last_body{0.0};
    for (double t = 0.0;; t += kProbe) {
      const bool end = t >= out.duration;
      const double at = end ? out.duration : t;
      auto [k, p] = sources(at, end);
      keep_side(k.orientation, pk);
      keep_side(p.orientation, pp);
      const double wa = weight_at(at);
      Quat o = arc_blend(k.orientation, p.orientation, wa);
      Vec3 h = glm::mix(k.free_hand, p.free_hand, wa);
      const Vec3 body = body_blend(k, p, wa).first;
      if (!grid_o.empty()) {
        const double h_t = at - grid_t.back();
        // Slower with the body fast: the tucked feet add the torso's turn to the body's speed.
        // --- torso cap from 2 m/s (issue 13, helper P): easing from 11.5 rad/s at 2 m/s to 6 at
        // 4 (it began at 3): at 3 m/s a torso turning 11.5 rad/s, the head 0.33 m from the body
        // centre, stepped 5.2 cm a 1/120 s frame where the key-based torso it mixed in turned 29
        // degrees in 1/240 s (a torso arriving upside down to its locked arm, over its hold).
        const double speed = glm::length(body - last_body) / std::max(h_t, 1e-12);
        const double rate = 11.5 - 5.5 * detail::smoothstep(std::clamp(0.5 * (speed - 2.0), 0.0, 1.0));
        // --- end torso cap
        o = detail::turn_at_most(grid_o.back(), o, rate * h_t);
        const Vec3 step = h - grid_h.back();
        if (glm::length(step) > 5.6 * h_t) h = grid_h.back() + 5.6 * h_t * glm::normalize(step);
      }
      last_body = body;
      grid_t.push_back(at);
      grid_o.push_back(o);
      grid_h.push_back(h);
      if (end) break;
    }
  }
  auto grid_at = [&](double t) {  // the grid interval holding t, and how far into it
    const auto i = std::min(static_cast<std::size_t>(std::max(0.0, t) / kProbe), grid_t.size() - 2);
    const double span = grid_t[i + 1] - grid_t[i];
    return std::make_pair(i, span > 1e-12 ? std::clamp((t - grid_t[i]) / span, 0.0, 1.0) : 1.0);
  };
  auto torso_at = [&](double t) {
    if (t >= grid_t.back() || grid_t.size() < 2) return grid_o.back();
    const auto [i, u] = grid_at(t);
    return glm::normalize(glm::slerp(grid_o[i], grid_o[i + 1], u));
  };
  auto hand_at = [&](double t) {
    if (t >= grid_t.back() || grid_t.size() < 2) return grid_h.back();
    const auto [i, u] = grid_at(t);
    return glm::mix(grid_h[i], grid_h[i + 1], u);
  };
  bool handover = false;
  const HandState& lead_in = in.incoming.hands[static_cast<std::size_t>(lead)];  // where the free hand starts
  const RigPose* previous = in.previous_pose;  // the frame before, for the free elbow's memory
  double previous_t = in.previous_time;
  const MovingHold hold(in, key, phys);  // compliance: where the locked hold is (A if rigid),
  auto hold_at = [&](double t, bool end, double wt) {  // in each solver and blended by wt
    const double u = phase(t);
    const double tk = end ? Tk : u * Tk, tp = end ? Tp : phys_time(t, u);
    // While the physics pumps the key-based side is the physics body easing to the key-based
    // start (sources()): its hold likewise.
    const double r = !end && t < T0 ? (pump_ramp > 0.0 ? detail::smoothstep((t - (T0 - pump_ramp)) / pump_ramp) : 1.0) : 1.0;
    return hold.at(key, tk, phys, tp, 1.0 - (1.0 - wt) * r);
  };
  // --- compliance (issue 16): once a handover begins the locked hand lets go of a moving hold,
  // and the body stops following the hold's bounce: the place it is put about (Ab) moves with
  // the blended hold at (1 - the handover's weight) of the hold's speed. Followed to the end, a
  // bouncing physics hold (up to 3 m/s at 400 N/m) carried the blended body, one reach from it
  // and from the target nearly two reaches away, at half its speed into the grasp (0.75 m/s
  // jumps). Off table (rigid holds, no handover): the hold itself.
  double letgo_from = INFINITY;
  std::vector<Vec3> letgo;  // Ab - Ah on the probe's step from letgo_from, the last at the end
  auto hang_at = [&](double t, bool end, const Vec3& Ah) {
    if (letgo.empty() || (!end && t <= letgo_from)) return Ah;
    if (end) return Ah + letgo.back();
    const auto i = std::min(static_cast<std::size_t>((t - letgo_from) / kProbe), letgo.size() - 2);
    const double t0 = letgo_from + static_cast<double>(i) * kProbe;
    const double t1 = i + 2 == letgo.size() ? out.duration : t0 + kProbe;
    return Ah + glm::mix(letgo[i], letgo[i + 1], std::clamp((t - t0) / std::max(t1 - t0, 1e-12), 0.0, 1.0));
  };
  // --- end compliance
  auto blended = [&](double t, bool end) {
    const double u = phase(t);
    auto [k, p] = sources(t, end);
    // Blend, then put the body back at the blended distance from the locked hold.
    const double wt = weight_at(end ? out.duration : t);  // this moment's weight
    auto [body, reach] = body_blend(k, p, wt);
    const Vec3 Ah = hold_at(t, end, wt);  // compliance: the blended hold (A if rigid)
    const Vec3 Ab = hang_at(t, end, Ah);  // compliance: where the body hangs from (Ah but in a handover)
    if (hold.moving()) {  // each solver's reach from its own hold, the body put back about the blended one
      const Vec3 Ak = hold_at(t, end, 0.0), Ap = hold_at(t, end, 1.0);
      reach = (1 - wt) * glm::length(k.body - Ak) + wt * glm::length(p.body - Ap);
      body = Ab + reach * detail::safe_normalize(glm::mix(k.body, p.body, wt) - Ab, down);
    }
    // Over the last fifth the body eases onto a point one reach from the target, where the next
    // swing (of either solver) starts: nearer, it started by jumping out to a reach from its hold
    // (velocity jumps of up to 4 m/s at the grasp). Alternating projections onto the two spheres.
    const double ramp = std::clamp((u - 0.8) / 0.2, 0.0, 1.0);
    if (ramp > 0) {
      const double L = in.rig->params.arm_length;
      const bool meet = reach + L >= glm::length(B - Ab) && std::abs(reach - L) <= glm::length(B - Ab);
      Vec3 fixed = body;
      for (int it = 0; it < 50; ++it) {
        if (meet || glm::length(fixed - B) > L) fixed = B + L * detail::safe_normalize(fixed - B, down);
        fixed = Ab + reach * detail::safe_normalize(fixed - Ab, down);
      }
      body = Ab + reach * glm::normalize(glm::mix(body, fixed, detail::smoothstep(ramp)) - Ab);
    }
    const Quat o = torso_at(end ? out.duration : t);
    std::array<Vec3, 2> targets;
    targets[static_cast<std::size_t>(locked)] = Ah;
    targets[static_cast<std::size_t>(lead)] = end ? B : hand_at(t);
    const double hw = handover_weight(end ? out.duration : t, out.duration, handover);
    const ElbowMemory memory = end ? ElbowMemory{} : swing_elbow_memory(previous, previous_t, t, out.duration);
    const double release = lead_in.on_hold() && !end ? release_weight(t) : 0.0;
    RigPose pose = pose_rig(*in.rig, body, o, targets, locked, hw, end ? 1.0 : free_reach_exact(t, out.duration, lead_in.exact), memory, release, in.incoming.chest);
    pose.contact = {false, false};
    pose.hold = {-1, -1};
    grip(pose, locked, in.swing.from, Ah);
    if (end)
      grip(pose, lead, in.swing.to, B);
    else if (t <= 0 && lead_in.on_hold())
      grip(pose, lead, lead_in.hold, lead_in.position);
    return pose;
  };
  {
    // Beyond the span both arms can hold at once the blend hands over before the catch, as both
    // solvers do.
    const RigPose probe = blended(out.duration, true);
    handover = glm::length(probe.at(hand_joint(lead)) - B) > kHoldTolerance;
  }
  if (hold.moving() && handover) {  // compliance: the body lets go of the hold's bounce (hang_at)
    letgo_from = out.duration - std::min(kHandoverTime, 0.5 * out.duration);
    Vec3 last = hold_at(letgo_from, false, weight_at(letgo_from)), offset{0.0};
    letgo.push_back(offset);
    for (std::size_t j = 1;; ++j) {
      const double t = letgo_from + static_cast<double>(j - 1) * kProbe;
      const double next = std::min(letgo_from + static_cast<double>(j) * kProbe, out.duration);
      const bool end = next >= out.duration;
      const Vec3 now = hold_at(next, end, weight_at(next));
      offset -= (now - last) * handover_weight(0.5 * (t + next), out.duration, true);
      letgo.push_back(offset);
      last = now;
      if (end) break;
    }
  }

  double max_err = 0.0;
  for (std::size_t i = 0;; ++i) {
    const double t = in.first_sample + static_cast<double>(i) / in.sample_rate;
    if (t >= out.duration - 1e-12) break;
    out.times.push_back(t);
    out.poses.push_back(blended(t, false));
    previous = &out.poses.back();  // stable until the next push_back, which reads it first
    previous_t = t;
    if (handover_weight(t, out.duration, handover) <= 0.0)  // held exactly until a handover begins
      max_err = std::max(max_err, glm::length(out.poses.back().at(hand_joint(locked)) - hold_at(t, false, weight_at(t))));
  }
  out.end_pose = blended(out.duration, true);
  max_err = std::max(max_err, glm::length(out.end_pose.at(hand_joint(lead)) - B));

  SwingState& o = out.outgoing;
  o.body = out.end_pose.body();
  const double w_end = weight_at(out.duration);
  o.body_velocity = (1 - w_end) * key.outgoing.body_velocity + w_end * phys.outgoing.body_velocity;
  if (hold.moving()) {
    // --- compliance (issue 16): the body leaves as the blend moved it. About a moving hold the
    // body's last motion is not the two solvers' mixed: the physics catches 2-3 cm short of a
    // reach from the target, moving at up to 1 m/s along its rod, and the blend, on the target's
    // sphere, arrives all but still; passed on mixed, the next swing started at 0.76 m/s.
    const double h = std::min(kProbe, out.duration);
    if (h > 0.0) o.body_velocity = (out.end_pose.body() - blended(out.duration - h, false).body()) / h;
    // --- end compliance
  }
  o.orientation = out.end_pose.rotation[index(Joint::Hips)];
  o.hands = key.outgoing.hands;
  o.hands[static_cast<std::size_t>(locked)].position = hold_at(out.duration, true, w_end);  // compliance: the blended hold
  o.hands[static_cast<std::size_t>(locked)].exact = handover ? 0.0 : 1.0;
  o.torso_lean = (1 - w_end) * key.outgoing.torso_lean + w_end * phys.outgoing.torso_lean;
  o.angular_velocity = w_end * phys.outgoing.angular_velocity;

  SwingDiagnostics& d = out.diagnostics;
  d = phys.diagnostics;
  d.max_constraint_error = std::max(max_err, std::max(key.diagnostics.max_constraint_error, phys.diagnostics.max_constraint_error));
  d.energy_start = (1 - w) * key.diagnostics.energy_start + w * phys.diagnostics.energy_start;
  d.energy_end = (1 - w) * key.diagnostics.energy_end + w * phys.diagnostics.energy_end;
  // compliance: the hold's energies mixed as the body's
  d.hold_energy_start = (1 - w) * key.diagnostics.hold_energy_start + w * phys.diagnostics.hold_energy_start;
  d.hold_energy_end = (1 - w) * key.diagnostics.hold_energy_end + w * phys.diagnostics.hold_energy_end;
  d.hold_damping_loss = (1 - w) * key.diagnostics.hold_damping_loss + w * phys.diagnostics.hold_damping_loss;
  d.reached = true;
  return out;
}

}  // namespace brachiate
