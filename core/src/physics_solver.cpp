#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/physics_solver.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "compliance_lock.hpp"
#include "vector_math.hpp"

namespace brachiate {

namespace {

constexpr double kPi = std::numbers::pi;
// How far beyond one reach the free hand may stretch to take a hold: a grasp can be made 2 mm
// short of the contact pose (the rig's arm reaches one reach exactly, so the new locked arm
// starts at one reach: the body moves those 2 mm in one step).
constexpr double kReachSlack = 0.03;
// The key-based reference is sampled every this many physics steps (16 ms at the default 1 ms).
constexpr double kGuideStride = 16.0;
// The loop-around watch reads every this many steps (see the step loop).
constexpr std::size_t kWatchStride = 8;

using detail::any_perpendicular;
using detail::safe_normalize;
using detail::smoothstep;
constexpr auto wrap = detail::wrap_angle;

struct State {
  Vec3 xb, vb, xh, vh;
};

// The rod of length `len` (rate `len_rate`) from the pivot to the body, and the body-to-hand
// tether of at most `tether` (ignored when the hand has no mass).
struct Constraints {
  Vec3 pivot;
  double len, len_rate, tether;
  double inv_mb, inv_mh;  // inverse masses; inv_mh = 0 for a massless hand
};

// detail::sphere_root with one division (the root of smaller magnitude as c / q, which also
// spares it the cancellation of -b + sqrt(disc)), saying whether there was a root: then
// |r + lambda w| is len to rounding, and the step need not measure it.
double rod_root(const Vec3& r, const Vec3& w, double len, bool& rooted) {
  const double a = glm::dot(w, w), b = 2 * glm::dot(r, w), c = glm::dot(r, r) - len * len;
  const double disc = b * b - 4 * a * c;
  rooted = a >= 1e-300 && disc >= 0;
  if (!rooted) return 0.0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  return q != 0.0 ? c / q : 0.0;
}

// One RATTLE step. `accel(state, ab, ah)` gives accelerations; positions are corrected along the
// constraint gradients of the step's start (SHAKE) and velocities projected onto the constraint
// manifold at its end, which keeps a passive swing's energy bounded and its period exact to O(dt^2).
// Most steps leave the tether slack: one exact root puts the body on its rod, and the velocity
// needs one projection.
template <class Accel>
void rattle_step(State& s, double dt, const Constraints& c, const Constraints& c_next, const Accel& accel) {
  Vec3 ab, ah;
  accel(s, ab, ah);
  Vec3 vb = s.vb + 0.5 * dt * ab, vh = s.vh + 0.5 * dt * ah;
  Vec3 xb = s.xb + dt * vb, xh = s.xh + dt * vh;
  const Vec3 g1 = s.xb - c.pivot;
  const Vec3 g2 = s.xh - s.xb;
  const bool hand = c.inv_mh > 0;
  const double tether2 = c.tether * c.tether;
  bool on_rod = false;  // the last round ended on an exact root of the rod
  bool taut_round = false;  // the first round found the tether taut
  for (int it = 0; it < 50; ++it) {
    bool rooted = false;
    const double l1 = rod_root(xb - c_next.pivot, g1, c_next.len, rooted);
    xb += l1 * g1;
    vb += (l1 / dt) * g1;
    double err = rooted ? 0.0 : std::abs(glm::length(xb - c_next.pivot) - c_next.len);
    on_rod = rooted;
    if (hand && glm::dot(xh - xb, xh - xb) > tether2) {
      err = std::max(err, detail::tether_correction(xb, vb, xh, vh, g2, c.tether, c.inv_mb, c.inv_mh, dt));
      on_rod = false;
      taut_round = it == 0;
    }
    if (err < 1e-13 || taut_round) break;
  }
  if (taut_round) {
    // Rod and taut tether at once, by Newton's method on their two multipliers (lambda along g1 for
    // the body; mu along g2, shared by inverse mass): the same point the rounds above reach, in
    // two or three steps instead of five to seven (each round moved the body a tenth of the way,
    // the share its mass takes of the tether's correction).
    const double w = c.inv_mb + c.inv_mh;
    bool done = false;
    for (int it = 0; it < 8 && !done; ++it) {
      const Vec3 d1 = xb - c_next.pivot, q = xh - xb;
      const double c1 = glm::dot(d1, d1) - c_next.len * c_next.len, c2 = glm::dot(q, q) - tether2;
      if (std::abs(c1) < 2e-13 * c_next.len && std::abs(c2) < 2e-13 * c.tether) {
        done = true;
        break;
      }
      const double j11 = 2 * glm::dot(d1, g1), j12 = -2 * c.inv_mb * glm::dot(d1, g2);
      const double j21 = -2 * glm::dot(q, g1), j22 = 2 * w * glm::dot(q, g2);
      const double det = j11 * j22 - j12 * j21;
      if (!(std::abs(det) > 1e-300)) break;
      const double dl = (c2 * j12 - c1 * j22) / det, dm = (c1 * j21 - c2 * j11) / det;
      const Vec3 db = dl * g1 - (dm * c.inv_mb) * g2, dh = (dm * c.inv_mh) * g2;
      xb += db;
      vb += db / dt;
      xh += dh;
      vh += dh / dt;
    }
    on_rod = false;
    // Where Newton's method did not settle (a degenerate pair), the rounds go on from there.
    for (int it = 0; it < 50 && !done; ++it) {
      bool rooted = false;
      const double l1 = rod_root(xb - c_next.pivot, g1, c_next.len, rooted);
      xb += l1 * g1;
      vb += (l1 / dt) * g1;
      double err = rooted ? 0.0 : std::abs(glm::length(xb - c_next.pivot) - c_next.len);
      if (hand && glm::dot(xh - xb, xh - xb) > tether2)
        err = std::max(err, detail::tether_correction(xb, vb, xh, vh, g2, c.tether, c.inv_mb, c.inv_mh, dt));
      done = err < 1e-13;
    }
  }
  State n{xb, vb, xh, vh};
  accel(n, ab, ah);
  vb += 0.5 * dt * ab;
  vh += 0.5 * dt * ah;
  // The positions are final: the rod's and the tether's directions are the same in every round.
  const Vec3 r = on_rod && c_next.len > 0 ? (xb - c_next.pivot) / c_next.len : glm::normalize(xb - c_next.pivot);
  const Vec3 q = xh - xb;
  const double slack = std::max(0.0, c.tether - 1e-9);
  const bool taut = hand && glm::dot(q, q) >= slack * slack && glm::dot(q, q) > 0;
  if (!taut) {
    vb -= (glm::dot(vb, r) - c_next.len_rate) * r;
  } else {
    const Vec3 qn = q / glm::length(q);
    for (int it = 0; it < 4; ++it) {
      vb -= (glm::dot(vb, r) - c_next.len_rate) * r;
      const double sep = glm::dot(vh - vb, qn);
      if (sep > 0) {
        const double w = c.inv_mb + c.inv_mh;
        vh -= sep * (c.inv_mh / w) * qn;
        vb += sep * (c.inv_mb / w) * qn;
      }
    }
  }
  s = {xb, vb, xh, vh};
}

// --- physics grasp (S): how fast a new grasp's arm straightens
// The controller's pushes (guidance, pump, brake) ease in over this long after a grasp.
constexpr double kGraspEase = 0.2;  // s
// After a grasp the new locked arm goes from the body's distance to the hold, L + c1, at the
// body's speed along it, vr0, to one reach L, critically damped at rate w:
// len(t) = L + (c1 + c2 t) exp(-w t), c2 = vr0 + w c1. Its acceleration
// (alpha + beta t) exp(-w t), alpha = -w^2 c1 - 2 w vr0, beta = w^2 c2, is largest at the grasp
// or where beta / w exp(-w t) peaks.
double grasp_rod_accel_peak(double c1, double vr0, double w) {
  const double alpha = -w * w * c1 - 2.0 * w * vr0, beta = w * w * (vr0 + w * c1);
  double peak = std::abs(alpha);
  if (beta != 0.0) {
    const double ts = 1.0 / w - alpha / beta;
    if (ts > 0.0) peak = std::max(peak, std::abs(beta / w) * std::exp(-w * ts));
  }
  return peak;
}
// The arm's least and greatest length over the straightening, less L.
void grasp_rod_extremes(double c1, double vr0, double w, double& lo, double& hi) {
  lo = std::min(c1, 0.0);
  hi = std::max(c1, 0.0);
  const double c2 = vr0 + w * c1;
  if (c2 == 0.0) return;
  const double te = vr0 / (w * c2);  // where len' = (c2 - w c1 - w c2 t) exp(-w t) is 0
  if (te <= 0.0) return;
  const double g = (c1 + c2 * te) * std::exp(-w * te);
  lo = std::min(lo, g);
  hi = std::max(hi, g);
}
// The rate: the preset's (2 / arm_extension_time) where the arm's acceleration keeps under
// `accel_cap`, else the fastest under it, as long as the arm does not stretch past where the
// preset's rate would take it nor fold under 0.6 L (or where it starts or the preset takes it).
// A body caught 0.2 m inside one reach on a steep short descent straightened in 0.12 s at up
// to 5 g: a 30 fps frame showed it whole, 0.5-0.78 m/s of velocity change across the grasp.
// The rates are tried on a fixed ladder (3% apart), so the result is a function of the grasp.
double grasp_rod_rate(double c1, double vr0, double w_max, double L, double accel_cap) {
  if (grasp_rod_accel_peak(c1, vr0, w_max) <= accel_cap) return w_max;
  double lo_max, hi_max;
  grasp_rod_extremes(c1, vr0, w_max, lo_max, hi_max);
  const double lo_bound = std::min({c1, lo_max, -0.4 * L}), hi_bound = std::max(hi_max, 0.0);
  double w = w_max;
  for (int k = 1; k <= 120; ++k) {
    const double wk = w_max * std::pow(0.97, k);
    double lo, hi;
    grasp_rod_extremes(c1, vr0, wk, lo, hi);
    if (lo < lo_bound - 1e-12 || hi > hi_bound + 1e-12) break;
    w = wk;
    if (grasp_rod_accel_peak(c1, vr0, wk) <= accel_cap) break;
  }
  return w;
}
// --- end

struct Sample {
  double t;
  Vec3 xb, xh;
  double len;
  double lean;  // how far the torso leans towards the free arm, 0-1
};

}  // namespace

void validate(const PhysicsSettings& s) {
  auto in_range = [](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "PhysicsSettings.%s is %g; use a value in [%g, %g]", name, v, lo, hi);
      throw InvalidArgument(buf);
    }
  };
  in_range("time_step", s.time_step, 1e-5, 0.01);
  in_range("hand_mass_fraction", s.hand_mass_fraction, 0.0, 0.2);
  in_range("body_spring", s.body_spring, 0.0, 1000.0);
  in_range("near_radius", s.near_radius, 0.01, 1.0);
  in_range("grasp_time", s.grasp_time, 0.05, 10.0);
  in_range("hand_spring", s.hand_spring, 1.0, 10000.0);
  in_range("hand_damping", s.hand_damping, 0.0, 1000.0);
  in_range("bias", s.bias, 0.0, 5.0);
  in_range("lateral_damping", s.lateral_damping, 0.0, 100.0);
  in_range("arrival_speed", s.arrival_speed, 0.0, 5.0);
  in_range("capture_radius", s.capture_radius, 0.001, 0.1);
  in_range("max_retries", s.max_retries, 0, 20);
  in_range("retry_energy", s.retry_energy, 0.0, 2.0);
  in_range("arm_extension_time", s.arm_extension_time, 0.01, 2.0);
  in_range("guidance", s.guidance, 0.0, 200.0);
  in_range("tempo", s.tempo, 0.25, 4.0);
}

PhysicsSolver::PhysicsSolver(PhysicsSettings settings) : settings_(settings) { validate(settings_); }

PhysicsSettings physics_preset(const std::string& name) {
  PhysicsSettings s;
  if (name == "normal") return s;
  if (name == "lethargic") {
    // Weak pumping, a slow reach and a slower tempo: the body often needs a second swing.
    s.tempo = 0.75;
    s.guidance = 5.0;
    s.bias = 0.35;
    s.arrival_speed = 0.1;
    s.body_spring = 20.0;
    s.hand_spring = 120.0;
    s.hand_damping = 20.0;
    s.lateral_damping = 2.0;
    s.grasp_time = 2.0;
    return s;
  }
  if (name == "vigorous") {
    // Strong pumping, a fast, stiff reach, caught closer to the contact pose, a quicker tempo.
    s.tempo = 1.7;
    s.guidance = 25.0;
    s.hand_spring = 600.0;
    s.bias = 1.0;
    s.arrival_speed = 0.9;
    s.near_radius = 0.15;
    return s;
  }
  throw InvalidArgument("physics preset \"" + name + "\" is unknown; use lethargic, normal or vigorous");
}

PendulumRun run_pendulum(double length, double gravity, double amplitude, double seconds, double dt) {
  if (!(length > 0 && length <= 100)) throw InvalidArgument("run_pendulum: length must be in (0, 100] m");
  if (!(gravity > 0 && gravity <= 1000)) throw InvalidArgument("run_pendulum: gravity must be in (0, 1000] m/s^2");
  if (!std::isfinite(amplitude)) throw InvalidArgument("run_pendulum: amplitude must be finite");
  if (!(dt >= 1e-6 && dt <= 0.1)) throw InvalidArgument("run_pendulum: time_step must be in [1e-6, 0.1] s");
  if (!(seconds >= 0 && seconds / dt <= 1e8))
    throw InvalidArgument("run_pendulum: seconds must be >= 0 and at most 1e8 time steps");
  PendulumRun r;
  const Vec3 pivot{0, 0, 0};
  State s{length * Vec3{std::sin(amplitude), 0, -std::cos(amplitude)}, Vec3{0.0}, Vec3{0.0}, Vec3{0.0}};
  const Constraints c{pivot, length, 0.0, length, 1.0, 0.0};
  const Vec3 g{0, 0, -gravity};
  auto accel = [&](const State&, Vec3& ab, Vec3& ah) {
    ab = g;
    ah = Vec3{0.0};
  };
  const auto steps = static_cast<std::size_t>(std::llround(seconds / dt));
  std::vector<double> turns;
  double prev_w = 0;
  for (std::size_t i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) * dt;
    const double angle = std::atan2(s.xb.x, -s.xb.z);
    r.time.push_back(t);
    r.angle.push_back(angle);
    r.energy.push_back(0.5 * glm::dot(s.vb, s.vb) + gravity * s.xb.z);
    const double w = s.vb.z * s.xb.x - s.vb.x * s.xb.z;  // angular velocity x L^2
    if (i > 1 && prev_w < 0 && w >= 0) {
      // Turning point on the release side: locate it between the steps by the sign change.
      turns.push_back(t - dt * w / (w - prev_w));
    }
    prev_w = w;
    if (i < steps) rattle_step(s, dt, c, c, accel);
  }
  if (turns.size() >= 2) r.period = (turns.back() - turns.front()) / static_cast<double>(turns.size() - 1);
  return r;
}

SwingResult PhysicsSolver::solve(const SwingInput& in) const {
  if (!in.scene || !in.rig) throw InvalidArgument("physics solver: the swing input has no scene or rig");
  // ---- flight (issue 14): ricochetal swings (flight_swing.cpp); a continuous swing after a
  // catch starts here from the caught velocity.
  // A ricochetal swing no tangent flight joins, within two reaches, swings continuously.
  if (auto r = solve_continuous_fallback(*this, in)) return std::move(*r);
  if (in.swing.gait == Gait::Ricochetal) return solve_flight_physics(in, settings_);
  // ---- end flight
  const PhysicsSettings& ps = settings_;
  const Scene& scene = *in.scene;
  const Rig& rig = *in.rig;
  const Hand lead = in.swing.leading, locked = other(lead);
  const auto F = static_cast<std::size_t>(lead), Lk = static_cast<std::size_t>(locked);
  Vec3 A = scene.handhold(in.swing.from).position;  // the locked hold where it is now (it may move)
  const Vec3 B = scene.handhold(in.swing.to).position;
  const double L = rig.params.arm_length;
  const double gmag = glm::length(scene.world.gravity);
  const Vec3 down = gmag > 0 ? scene.world.gravity / gmag : Vec3{0, 0, -1};
  const Vec3 up = -down;
  const double dt = ps.time_step;
  const double M = rig.params.mass;
  const double mh = ps.hand_mass_fraction * M;
  const double mb = M - 2 * mh;
  // --- BEGIN compliance block (issue 16): a compliant locked hold moves with the swing --------
  // The hold is a spring-mass along gravity coupled to the body through the locked arm
  // (compliance_lock.hpp): each step moves both, A follows it, and the contact pose the controls
  // aim for and the capture tests is the one about where the hold is now. Rigid holds take none of
  // this: today's step, bit for bit.
  detail::CompliantLock lock = detail::compliant_lock(in, mh, dt);
  if (lock.moving()) A = lock.at();
  // --- compliant (R): a branch sagging more than a reach that takes the next hold out of reach
  // is none to swing from: the swing stops where it starts, naming the hold and what to do.
  if (const std::string why = detail::soft_hold_refusal(lock, in); !why.empty()) return failed_at_start(in, why);
  // --- end
  // (A hold sagging or bouncing away from the next one can leave it beyond two reaches for a
  // while: the body then aims at the point of its sphere nearest the next hold, as for a gap
  // beyond reach.)
  auto contact_about_hold = [&](const Vec3& hint) {
    return glm::length(B - A) <= 2.0 * L * (1.0 + 1e-12) ? contact_pose(A, B, L, down, hint).body
                                                         : A + L * safe_normalize(B - A, down);
  };
  // --- END compliance block ---------------------------------------------------------------------

  // The body's goal: the contact pose, or for an impossible span the point of the rod's sphere
  // nearest the hold (the swing will then fail after its retries).
  Vec3 p0 = in.incoming.body;
  const double d_span = glm::length(B - A);
  // Within two reaches as contact_pose() reads it: a gap of exactly two reaches that rounds a
  // hair over (1.5000000000000002 m) swung without the key-based guidance.
  const bool spannable = within_two_reaches(d_span, L);
  // No grasp sooner than the arm's own pendulum allows (three quarters of its small-swing half
  // period, with a margin), except on a reach-over (a gap under 0.5 m at a 0.75 m reach): the
  // springs drew a body pumped from rest to an exact two-reach contact pose in 0.46 s.
  const double min_swing = d_span >= 0.5 * L / 0.75 ? 0.76 * kPi * std::sqrt(L / gmag) : 0.0;
  Vec3 p1 = spannable ? contact_pose(A, B, L, down, p0 - A).body
                            : A + L * safe_normalize(B - A, down);
  const Vec3 p1_hint = p0 - A;  // compliance: p1 follows a moving hold (contact_about_hold)
  Vec3 e = (p1 - p0) - glm::dot(p1 - p0, down) * down;
  if (glm::length(e) < 1e-6) e = (B - A) - glm::dot(B - A, down) * down;
  if (glm::length(e) < 1e-6) e = any_perpendicular(down);
  e = glm::normalize(e);
  // The free hand's wedge over the locked hold (see the hand's accelerations), along the holds'
  // horizontal direction, as the quality report's winding test reads it; none where the next hold
  // lies under it (a climb steeper than 45 degrees).
  constexpr double kWedgeTop = 0.1;  // m
  const Vec3 e_flat = detail::swing_heading(A, B, down, e);
  const bool keep_low_over_A = glm::dot(B - A, up) < kWedgeTop + std::abs(glm::dot(B - A, e_flat)) - 0.05;

  // A new grasp: the arm to the locked hold takes the body where it is, at the speed it has along
  // the arm, and straightens to one reach critically damped, so the body's velocity is
  // continuous across the grasp.
  const double len0 = std::clamp(glm::length(p0 - A), 0.3 * L, L + kReachSlack);
  const Vec3 r0 = safe_normalize(p0 - A, down);
  const double vr0 = std::clamp(glm::dot(in.incoming.body_velocity, r0), -3.0, 3.0);
  // --- physics grasp (S): the straightening's rate, its acceleration at most half a g
  const double wr = grasp_rod_rate(len0 - L, vr0, 2.0 / ps.arm_extension_time, L, std::max(0.5 * gmag, 1.0));
  // --- end
  // Its decay exp(-wr t) is carried from step to step by the factor of one step (an exp at every
  // step was a twentieth of the loop), down to where it no longer moves the rod.
  const double rod_c1 = len0 - L, rod_c2 = vr0 + wr * rod_c1, rod_factor = std::exp(-wr * dt);
  double rod_decay = 1.0;  // exp(-wr t) at the time of the last rod() call
  auto rod = [&](double t, double& len, double& rate) {
    const double k = rod_decay;
    len = L + (rod_c1 + rod_c2 * t) * k;
    rate = (rod_c2 - wr * (rod_c1 + rod_c2 * t)) * k;
  };
  auto rod_next = [&] { rod_decay = rod_decay > 1e-200 ? rod_decay * rod_factor : 0.0; };

  State s;
  s.xb = A + len0 * r0;
  s.vb = in.incoming.body_velocity - (glm::dot(in.incoming.body_velocity, r0) - vr0) * r0;
  const HandState& free_in = in.incoming.hands[F];
  s.xh = free_in.position;
  s.vh = free_in.on_hold() ? Vec3{0.0} : s.vb;
  if (glm::length(s.xh - s.xb) > L) s.xh = s.xb + L * glm::normalize(s.xh - s.xb);

  // The guidance: the key-based body path, sampled at the step, held at its contact pose after.
  // The reference runs at the preset's tempo: its step is dt x tempo of key-based time.
  KeyframeSolver::Path guide_path;
  if (ps.controls && ps.guidance > 0 && spannable) {
    try {
      guide_path = KeyframeSolver{}.reference_path(in, dt * kGuideStride * ps.tempo);
    } catch (const InvalidArgument&) {
      guide_path = {};
    }
  }
  const std::vector<Vec3>& guide = guide_path.body;
  // The reference is sampled every kGuideStride steps and read between its samples by a cubic
  // Hermite curve through them with their central differences as tangents (Catmull-Rom), whose
  // derivative is the velocity: evaluating the key-based swing at every step was three quarters
  // of a physics course's time, and a sample every 8 ms, read linearly, still a fifth.
  const double guide_step = dt * kGuideStride, per_step = 1.0 / guide_step;
  // Both paths at once: they share their sample times, so the curve's weights.
  auto guides_at = [&](double time, Vec3& xg, Vec3& vg, Vec3& xr, Vec3& vr) {
    const std::vector<Vec3>& body = guide_path.body;
    const std::vector<Vec3>& hand = guide_path.hand;
    const std::size_t n = body.size();
    const double f = std::max(0.0, time * per_step);
    if (n < 2 || f >= static_cast<double>(n - 1)) {
      xg = body[n - 1];
      vg = Vec3{0.0};
      xr = hand[n - 1];
      vr = Vec3{0.0};
      return;
    }
    const auto i = static_cast<std::size_t>(f);
    const double u = f - static_cast<double>(i);
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = 3 * u2 - 2 * u3, h11 = u3 - u2;
    const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d11 = 3 * u2 - 2 * u;
    auto read = [&](const std::vector<Vec3>& path, Vec3& x, Vec3& v) {
      auto tangent = [&](std::size_t j) {
        if (j + 1 >= n) return Vec3{0.0};
        return j == 0 ? path[1] - path[0] : 0.5 * (path[j + 1] - path[j - 1]);
      };
      const Vec3 x0 = path[i], x1 = path[i + 1], m0 = tangent(i), m1 = tangent(i + 1);
      x = h00 * x0 + h10 * m0 + h01 * x1 + h11 * m1;
      v = per_step * (d00 * (x0 - x1) + d10 * m0 + d11 * m1);
    };
    read(body, xg, vg);
    read(hand, xr, vr);
  };
  // The key-based hand path carried with the simulated body in mid-swing: it leaves its old hold
  // and takes the new one in the world, but in between it moves round the key-based body, which
  // the simulated one is not (a world path followed from a body elsewhere folded and straightened
  // the arm in a tenth of a second).
  const double guide_end = guide_path.hand.size() > 1 ? static_cast<double>(guide_path.hand.size() - 1) * guide_step : 0.0;
  // What the accelerations read of the references at a step's time, found once a step (both of
  // a step's accelerations are taken at its start time): the body's reference, the free hand's,
  // how far the hand's is carried with the body, and the guidance's gains.
  struct StepReference {
    Vec3 xg{0.0}, vg{0.0};  // the key-based body
    Vec3 xr{0.0}, vr{0.0};  // the key-based free hand
    double on = 0.0;        // how far the hand's path is carried with the simulated body
    double k = 0.0, k_damp = 0.0;
  } step_ref;
  auto hand_ref_on_body = [&](const State& st, Vec3& xr, Vec3& vr) {
    const double on = step_ref.on;
    if (on <= 0.0) return;
    xr += on * (st.xb - step_ref.xg);
    vr += on * (st.vb - step_ref.vg);
    if (keep_low_over_A) {
      // Nor does it pass high over its own locked hold: a hand carried with a body hanging back
      // on a steep climb went forwards over the top of the hold, then back under it on the
      // retry's backswing, round the hold (a loop-around by the quality report's winding test,
      // which counts crossings of the vertical through the hold more than a fifth of a reach from
      // it). The path keeps under a wedge over the hold, kWedgeTop over it and rising 1:1 either
      // side along the swing.
      const Vec3 dh = xr - A;
      const double he = glm::dot(dh, e_flat), dz = glm::dot(dh, up);
      if (dz > kWedgeTop + std::abs(he)) {  // under that it is under the ceiling
        const double ceiling = kWedgeTop + std::sqrt(he * he + 1e-4);
        if (dz > ceiling) xr -= on * (dz - ceiling) * up;
      }
    }
  };

  double since_miss = 1e9;
  double still_time = 0.0;  // how long an active body has hung still
  double approach = 0.0;    // the fastest approach to the contact pose since the body last turned

  bool active = false, captured = false, failed = false;
  double near_time = 0.0;
  int retries = 0;
  // Progress is the body's speed towards its contact pose, which also holds for steep climbs
  // where the body rises almost straight up.
  auto toward = [&](const State& st) { return glm::dot(st.vb, safe_normalize(p1 - st.xb, e)); };
  double prev_s = toward(s), prev_vz = glm::dot(s.vb, up);
  const double bottom_z = glm::dot(A + L * down, up);
  if (glm::length(s.vb) < 0.05 && glm::dot(s.xb, up) < bottom_z + 0.05 * L) active = true;  // start from a hang
  double t = 0.0;
  const double t_max = (ps.max_retries + 2) * 3.0;
  std::vector<Sample> samples;
  double closest2 = glm::dot(s.xh - B, s.xh - B);  // the hand's least squared distance to the next hold
  std::string why;

  // Loop-around watch: the body's angle about the hold in the swing plane, the free hand's
  // azimuth about the vertical through the hold, both unwrapped.
  auto swing_angle = [&](const Vec3& xb) { const Vec3 d = xb - A; return std::atan2(glm::dot(d, e), glm::dot(d, down)); };
  // The free hand's angle round the hold in the swing plane (a gymnast's giant circle).
  auto hand_azimuth = [&](const Vec3& xh) {
    const Vec3 d = xh - A;
    return std::atan2(glm::dot(d, e), glm::dot(d, down));
  };
  double az_prev = hand_azimuth(s.xh), az_acc = 0, az_min = 0, az_max = 0;
  int loop_arounds = 0;
  bool over_top = false;

  const double energy_in = 0.5 * glm::dot(s.vb, s.vb) + gmag * glm::dot(s.xb, up);
  double energy_ceiling = 0.0;  // see the accelerations' first block; set each step (A and p1 may move)
  // The references at a step's start time (see StepReference).
  int gains_for = -1;  // the retries the guidance's gains were found for
  auto reference_at = [&](double time) {
    if (!guide.empty()) {  // (the hand's path has the body's samples)
      guides_at(time, step_ref.xg, step_ref.vg, step_ref.xr, step_ref.vr);
      if (retries != gains_for) {  // the gains change only with a retry
        gains_for = retries;
        step_ref.k = ps.guidance * std::pow(2.0, retries);
        step_ref.k_damp = 2.0 * std::sqrt(step_ref.k);
      }
    }
    step_ref.on = 0.0;
    if (!guide.empty() && guide_end > 0.0) {
      const double window = std::min(kHandoverTime, 0.5 * guide_end);
      step_ref.on = smoothstep(time / window) * (1.0 - smoothstep((time - (guide_end - window)) / window));
    }
  };
  // The energy ceiling moves only with the hold (found again where a compliant hold moves A and p1).
  auto find_energy_ceiling = [&] {
    energy_ceiling = std::max(energy_in, gmag * (glm::dot(A, up) + std::max(0.25 * L, glm::dot(p1 - A, up) + 0.25 * L)));
  };
  find_energy_ceiling();
  // A brake of at most `magnitude` against velocity v of length `speed`, falling to zero with the
  // speed (20 1/s).
  auto brake_of = [](double magnitude, const Vec3& v, double speed) {
    return speed > 1e-12 ? std::min(magnitude, 20.0 * speed) * (v / speed) : Vec3{0.0};
  };
  const double speed_cap = 4.2 * std::sqrt(L / 0.75);
  const double hand_gain = std::sqrt(ps.hand_spring), body_damp = 2.0 * std::sqrt(ps.body_spring);
  const double hand_effort = 3.0 * gmag + 10.0;
  auto accel = [&](const State& st, Vec3& ab, Vec3& ah) {
    ab = scene.world.gravity;
    ah = scene.world.gravity;
    if (!ps.controls) return;
    // --- physics grasp (S): the controller's pushes ease in over the swing's first kGraspEase
    // (the guidance towards a key-based reference that starts at rest braked a body grasping at
    // 1.4 m/s at 9 m/s^2 from the first step; the pump of a body hanging still at a two-reach
    // contact pose came on at 0.6 g at once): whatever the arm took at the grasp, the change of
    // effort is spread over a fifth of a second, not over whatever a frame shows of it.
    const double ease = t < kGraspEase ? smoothstep(t / kGraspEase) : 1.0;
    // --- end
    // (Square roots only where a limit is passed: most evaluations pass none.)
    const double speed2 = glm::dot(st.vb, st.vb);
    const double energy = 0.5 * speed2 + gmag * glm::dot(st.xb, up);
    const Vec3 r = safe_normalize(st.xb - A, down);  // along the locked arm, from the hold
    {
      // No loop-arounds: never more energy than reaches a quarter reach above the hold (going
      // over it takes a full reach); the excess is braked along the velocity.
      // The brake is viscous at low speed: it takes out kinetic energy and never holds a body
      // still against gravity (which would let it hover above its hold). A body that starts
      // higher (after a steep climb) keeps the energy it came with.
      const double ceiling = energy_ceiling;
      if (energy > ceiling)
        ab -= brake_of(2.0 * gmag * std::clamp((energy - ceiling) / (gmag * 0.05), 0.0, 1.0), st.vb, std::sqrt(speed2));
      // Nor faster than 4.2 m/s at a 0.75 m reach (scaled by the square root of the reach, as a
      // pendulum's speeds are): the tucked feet, a quarter reach beyond the body from the hold,
      // then keep under 6 m/s (5 cm a 1/120 s frame). Bodies falling from a steep two-reach
      // climb's contact pose, 0.4 m above the hold, reached 4.8 m/s at the bottom.
      if (speed2 > speed_cap * speed_cap) {
        const double speed = std::sqrt(speed2);
        ab -= brake_of(3.0 * gmag * std::clamp((speed - speed_cap) / 0.2, 0.0, 1.0), st.vb, speed);
      }
    }
    if (!guide.empty()) {
      // Towards the key-based path, across the rod only (the rod holds the distance).
      Vec3 f = step_ref.k * (step_ref.xg - st.xb) + step_ref.k_damp * (step_ref.vg - st.vb);
      ab += ease * (f - glm::dot(f, r) * r);  // physics grasp (S): eased in
    }
    if (!active && !guide_path.hand.empty()) {
      // The free arm reaches along the reference from the start, as the key-based arm does.
      Vec3 xr = step_ref.xr, vr = step_ref.vr;
      hand_ref_on_body(st, xr, vr);
      Vec3 servo = ps.hand_damping * (vr + hand_gain * (xr - st.xh) - st.vh);
      const double effort2 = glm::dot(servo, servo);
      if (effort2 > hand_effort * hand_effort) servo *= hand_effort / std::sqrt(effort2);
      ah += servo - scene.world.gravity;
    }
    {
      // The free hand keeps out of a sphere of 0.45 m about the top of the thorax (the shoulders
      // are 0.08 m either side of it): a hand servoed along the key-based path, with the simulated
      // body elsewhere than the key-based one, could pass through its own shoulder, and the elbow
      // of an arm folded that tight flips round (0.34 m in a frame). A stiff, critically damped
      // push out along the radius, acting only inside the sphere. At 0.3 m the arm still folded
      // to a quarter metre and straightened again within 0.15 s after leaving a two-reach hold,
      // its elbow over 5 cm a frame (on 1% of sweep swings; 0.6% at 0.45 m).
      // (Towards the hold is exactly -r: A - xb is -(xb - A) to the bit, and up is -down.)
      const Vec3 neck = st.xb - rig.shoulder_height * r;
      const Vec3 out = st.xh - neck;
      const double radius = 0.45;
      const double dist2 = glm::dot(out, out);
      const double dist = dist2 < radius * radius ? std::sqrt(dist2) : radius;
      if (dist < radius && dist > 1e-9) {
        const Vec3 n = out / dist;
        const double k = 2000.0;
        const double inward = std::min(0.0, glm::dot(st.vh - st.vb, n));
        ah += (k * (radius - dist) - 2.0 * std::sqrt(k) * inward) * n;
      }
    }
    if (active) {
      // Energy shaping: pump along the way to the contact pose while the body lacks the energy
      // to get there (arriving at arrival_speed), brake along its velocity when it has more.
      const double z_goal = glm::dot(p1, up);
      const double target = gmag * z_goal + 0.5 * ps.arrival_speed * ps.arrival_speed + gmag * ps.retry_energy * retries;
      // Both fade out at the contact pose, where the body spring takes over (a push along the
      // way there would otherwise hold the body past it).
      const double dist = glm::length(p1 - st.xb);
      const double fade = std::clamp(dist / ps.near_radius, 0.0, 1.0);
      const double pump = fade * std::clamp((target - energy) / (gmag * 0.05), 0.0, 1.0);
      // Above its hold the brake acts only while the body rises (a gibbon checks its swing on
      // the way up): braking a fall from up there (a steep descent's contact pose leaves the
      // body above the next hold) held the body in slow motion.
      const double below = std::clamp((glm::dot(A - st.xb, up) - 0.05 * L) / (0.1 * L), 0.0, 1.0);
      const double rising = std::max(below, std::clamp(glm::dot(st.vb, up) / 0.2, 0.0, 1.0));
      const double brake = fade * rising * std::clamp((energy - target) / (gmag * 0.05), 0.0, 1.0);
      Vec3 to_goal = p1 - st.xb;
      to_goal -= glm::dot(to_goal, r) * r;
      const Vec3 dir = safe_normalize(to_goal, e);
      const Vec3 vt = st.vb - glm::dot(st.vb, r) * r;
      const Vec3 across = vt - glm::dot(vt, dir) * dir;
      // The velocity's part across the way is damped only where the brake may act too: a body
      // falling from above its hold towards a goal below on the other side has a way (the goal's
      // direction across the rod) that is short and mostly sideways, so its whole fall read as
      // "across" and was damped, held up there in slow motion (0.28 s over the hold).
      const double vt_speed = glm::length(vt);
      ab += ease * (ps.bias * gmag * pump * dir - brake_of(ps.bias * gmag * brake, vt, vt_speed) -
                    rising * ps.lateral_damping * across);  // physics grasp (S): eased in
      // Near the contact pose the body spring, critically damped, holds it there for the grasp.
      if (dist < ps.near_radius) {
        const double w = 1.0 - dist / ps.near_radius;
        const Vec3 g_t = scene.world.gravity - glm::dot(scene.world.gravity, r) * r;
        // The locked arm holds the body up against gravity while the spring settles it.
        // Only a slow body is held: a fast one must not coast uphill for free (over the hold).
        const double hold = std::min(1.0, 2.0 * w) * std::clamp(1.0 - vt_speed / 0.5, 0.0, 1.0);
        ab += w * (ps.body_spring * (p1 - st.xb) - body_damp * vt) - hold * g_t;
      }
      // The reaching arm carries its own weight (muscle, not a free mass on a string) and moves
      // the hand towards the hold at a speed that falls to zero on it: a velocity servo whose
      // gain comes from hand_spring, its speed capped at a gibbon hand's and its effort at 3 g.
      const double k = hand_gain;
      Vec3 v_goal;
      if (!guide_path.hand.empty()) {
        // Along the key-based hand path, which reaches the hold when that swing ends.
        Vec3 xr = step_ref.xr, vr = step_ref.vr;
        hand_ref_on_body(st, xr, vr);
        v_goal = vr + k * (xr - st.xh);
      } else {
        v_goal = k * (B - st.xh);
      }
      const double vmax = 5.0;
      const double hand_speed2 = glm::dot(v_goal, v_goal);
      if (hand_speed2 > vmax * vmax) v_goal *= vmax / std::sqrt(hand_speed2);
      Vec3 servo = ps.hand_damping * (v_goal - st.vh);
      const double effort2 = glm::dot(servo, servo);
      if (effort2 > hand_effort * hand_effort) servo *= hand_effort / std::sqrt(effort2);
      ah += servo - scene.world.gravity;
    } else {
      ah += -ps.hand_damping * (st.vh - st.vb);
    }
  };

  // The torso leans towards the free arm as its hand nears a hold (the one it leaves, the one it
  // takes), at a capped rate, so the torso tilts over a few tenths of a second however fast the
  // hand arrives; a grasp waits until the lean is complete.
  auto lean_goal = [&](const Vec3& xh) {
    const double reach = ps.capture_radius + 0.7 * L;  // no lean from a hold farther than this
    auto near = [&](const Vec3& hold) {
      const double d2 = glm::dot(xh - hold, xh - hold);
      return d2 >= reach * reach ? 0.0 : smoothstep(1.0 - (std::sqrt(d2) - ps.capture_radius) / (0.7 * L));
    };
    return std::max(near(B), free_in.on_hold() ? near(free_in.position) : 0.0);
  };
  double lean = free_in.on_hold() ? std::clamp(in.incoming.torso_lean, 0.0, 1.0) : lean_goal(s.xh);
  // The lean's pull towards the free hand shrinks with the hand's distance inside 0.35 m: a free
  // hand swinging past close by the body turned the direction to it round in a frame or two, and
  // the leaning torso with it (16 degrees in a frame).
  auto torso_axis = [&](const Vec3& xb, const Vec3& xh, double amount) {
    const Vec3 to_hold = safe_normalize(A - xb, up);
    return detail::torso_up(to_hold, (xh - xb) / std::max(glm::length(xh - xb), 0.35), amount, up);
  };
  // cos(0.02 x 4/3) + 1e-12: a dot of the two axes over this turns them under 4/3 rad per unit of lean.
  static const double kLeanCapFree = std::cos(0.02 * (8.0 / 6.0)) + 1e-12;
  double len, rate;
  rod(0.0, len, rate);
  samples.push_back({0.0, s.xb, s.xh, len, lean});
  {
    // Room for the swing a first try takes (the reference's length, or a second), grown only by
    // retries: each growth copied every sample so far.
    const auto expected = static_cast<std::size_t>(1.3 * std::max(guide_end, 1.0) / dt) + 16;
    samples.reserve(expected);
  }
  // The accelerations at the end of the last step, and the controller's mode they were found in.
  struct CarriedAccel {
    bool valid = false, active = false;
    int retries = 0;
    Vec3 ab{0.0}, ah{0.0};
  } carried;
  while (true) {
    double len_next, rate_next;
    rod_next();
    rod(t + dt, len_next, rate_next);
    const Constraints c{A, len, rate, L + kReachSlack, 1.0 / mb, mh > 0 ? 1.0 / mh : 0.0};
    const Constraints cn{A, len_next, rate_next, L, c.inv_mb, c.inv_mh};
    reference_at(t);
    // The controller is found once a step: the accelerations at a step's end (its second half
    // kick) open the next step too, as velocity Verlet's forces do (first same as last), unless
    // the controller changed its mode in between (a swing became active, or retried). Found
    // again at each step's start as well, it was a third of a course's time.
    bool opening = true;
    auto held = [&](const State& st, Vec3& ab, Vec3& ah) {
      if (opening) {
        opening = false;
        if (carried.valid && carried.active == active && carried.retries == retries) {
          ab = carried.ab;
          ah = carried.ah;
          return;
        }
        accel(st, ab, ah);
        return;
      }
      accel(st, ab, ah);
      carried = {true, active, retries, ab, ah};
    };
    if (lock.moving()) {  // compliance: the hold moves with the body, the contact pose with it
      detail::coupled_rattle_step(s, lock, dt, c, cn, held);
      A = lock.at();
      p1 = contact_about_hold(p1_hint);
      find_energy_ceiling();
      lock.track.push_back(lock.state.x);
    } else {
      rattle_step(s, dt, c, cn, held);
    }
    t += dt;
    since_miss += dt;
    len = len_next;
    rate = rate_next;
    if (!std::isfinite(s.xb.x + s.xb.y + s.xb.z + s.xh.x + s.xh.y + s.xh.z)) {
      failed = true;
      why = "the simulation became unstable";
      break;
    }
    {
      // Rate-limited, so the lean reaches its goal exactly (a grasp needs it complete: the two
      // arms' roles swap there, which only leaves the torso still at a lean of 1).
      // It rises at up to 6 per second (a grasp waits for it) and falls at up to 3 (after a
      // release nothing does, and the torso turns more gently).
      // Both rates are capped further so the torso's axis turns no faster than 8 rad/s (about 4
      // degrees a frame at 120 fps): where the two holds pull the axis opposite ways (a gap near
      // two reaches), a small change of lean swings it through a right angle.
      // (The axis's turn is probed only while the lean has somewhere to go.)
      // The cap takes part only where it is under 6 per second, where the axis turns over 4/3
      // rad per unit of lean: below that (with a margin far above the rounding of acos and cos)
      // the angle is not needed, and most steps skip its acos.
      const double goal = lean_goal(s.xh);
      if (goal != lean) {
        const double step = 0.02;
        // (torso_axis at both leans, its two directions found once.)
        const Vec3 to_hold = safe_normalize(A - s.xb, up);
        const Vec3 to_hand = (s.xh - s.xb) / std::max(glm::length(s.xh - s.xb), 0.35);
        const double dot = std::clamp(glm::dot(detail::torso_up(to_hold, to_hand, lean, up),
                                               detail::torso_up(to_hold, to_hand, std::min(1.0, lean + step), up)),
                                      -1.0, 1.0);
        double cap = 1e9;
        if (!(dot > kLeanCapFree)) {
          const double turn = std::acos(dot) / step;
          cap = turn > 1e-9 ? 8.0 / turn : 1e9;
        }
        lean = std::clamp(lean + std::clamp(goal - lean, -std::min(3.0, cap) * dt, std::min(6.0, cap) * dt), 0.0, 1.0);
      }
    }
    samples.push_back({t, s.xb, s.xh, len, lean});
    // The loop-around watch reads every kWatchStride-th step: a hand or body turns at most a
    // tenth of a radian about the hold in that time, far under the half turn its unwrapping needs.
    if (samples.size() % kWatchStride == 0) {
      if (glm::length(s.xh - A) > 0.2 * L) {  // near the hold its angle means nothing
        const double az = hand_azimuth(s.xh);
        az_acc += wrap(az - az_prev);
        az_prev = az;
        az_min = std::min(az_min, az_acc);
        az_max = std::max(az_max, az_acc);
        if (az_max - az_min > 2 * kPi) {
          ++loop_arounds;
          az_min = az_max = az_acc;
        }
      }
      const bool top = std::abs(swing_angle(s.xb)) > 0.9 * kPi;
      if (top && !over_top) ++loop_arounds;
      over_top = top;
    }
    closest2 = std::min(closest2, glm::dot(s.xh - B, s.xh - B));

    // toward(s), with the distance to the contact pose kept for the gap below.
    const Vec3 to_p1 = p1 - s.xb;
    const double gap = glm::length(to_p1);
    const double sp = glm::dot(s.vb, gap > 1e-12 ? to_p1 / gap : e), vz = glm::dot(s.vb, up);
    if (ps.controls) {
      // Past the bottom and rising, or hanging nearly still (a reach-over needs no swing).
      // (Lengths against their limits squared: no square roots.)
      const bool slow = glm::dot(s.vb, s.vb) < 0.15 * 0.15;
      if (!active && ((sp > 0 && prev_vz < 0 && vz >= 0) || (slow && since_miss > 0.3)))
        active = true;
      if (glm::dot(s.xh - B, s.xh - B) <= ps.capture_radius * ps.capture_radius && glm::dot(s.vh, s.vh) <= 0.5 * 0.5 &&
          glm::dot(s.xb - B, s.xb - B) <= (L + kReachSlack) * (L + kReachSlack) && lean >= 1.0 && t >= min_swing) {
        captured = true;
        break;
      }
      if (active && gap < ps.near_radius) near_time += dt;
      still_time = slow ? still_time + dt : 0.0;
      // A miss: the frontswing turned short of the contact pose, or the body spent too long
      // near it without the hand getting there, or it hung still short of the pose (a weak
      // preset's body hung there until the 15 s ran out, never counting a miss, so never
      // retrying with more energy).
      // The turn is judged against the fastest approach since the last one: the step before a
      // smooth turn approaches at about nothing, so a test of that step alone (over 0.05 m/s)
      // missed every gentle turn short of the pose, and a body rocking gently short of it never
      // retried: it rocked until the 15 s ran out (37 of the 10,000 sweep courses).
      const bool stalled = active && still_time > ps.grasp_time && gap > ps.near_radius;
      approach = sp > 0 ? std::max(approach, sp) : approach;
      const bool turned = approach > 0.05 && prev_s > 0 && sp <= 0;
      if (sp <= 0) approach = 0.0;
      if (active && since_miss > 0.3 &&
          ((turned && gap > ps.near_radius) || near_time > ps.grasp_time || stalled)) {
        near_time = 0.0;
        since_miss = 0.0;
        still_time = 0.0;
        // The frontswing ended, or the body waited at the contact pose, without a grasp.
        active = false;
        if (++retries > ps.max_retries) {
          failed = true;
          break;
        }
      }
    }
    prev_s = sp;
    prev_vz = vz;
    if (t >= t_max) {
      failed = true;
      why = "no grasp within " + std::to_string(static_cast<int>(t_max)) + " s";
      break;
    }
  }

  // The torso is built on nodes every kTurnStride steps (8 ms; its frame is costly to build at
  // every step) and read between them: its axis, its yaw and the rate caps on their turns are
  // taken node to node.
  constexpr std::size_t kTurnStride = 8;
  std::vector<std::size_t> turn_at;  // the step of each node
  for (std::size_t i = 0; i + 1 < samples.size(); i += kTurnStride) turn_at.push_back(i);
  turn_at.push_back(samples.size() - 1);
  const std::size_t nodes = turn_at.size();
  // The torso's axis at every node, turning no faster than 7 rad/s (3.3 degrees a 1/120 s frame):
  // the lean is capped so its own change turns the axis at most 8 rad/s, but the direction to a
  // free hand passing close by the body turns too (the lean's pull shrinking inside 0.35 m), and
  // with the torso's yaw the frame's turn reached 6.7 degrees, just after the release on steep
  // two-reach descents. Beyond the rate the axis follows a node behind, catching up where it may.
  std::vector<Vec3> axes(nodes);
  {
    const double axis_rate = 7.0;
    axes[0] = torso_axis(samples[0].xb, samples[0].xh, samples[0].lean);
    for (std::size_t j = 1; j < nodes; ++j) {
      const Sample& now = samples[turn_at[j]];
      const Sample& was = samples[turn_at[j - 1]];
      const Vec3 raw = torso_axis(now.xb, now.xh, now.lean);
      const Vec3 prev = axes[j - 1];
      const double c = std::clamp(glm::dot(prev, raw), -1.0, 1.0);
      const double h = now.t - was.t;
      const double speed = h > 0.0 ? glm::length(now.xb - was.xb) / h : 0.0;
      const double most = (axis_rate - 3.0 * smoothstep(speed - 3.0)) * h;
      // Most nodes turn the axis well under `most`: 1 - c = 2 sin^2(angle / 2), and sin x is at
      // least x - x^3 / 6, so below this bound (with a margin far above the rounding of acos) the
      // angle is under `most` without its acos.
      const double half = 0.5 * most, sin_low = half - half * half * half / 6.0;
      if (most > 0.0 && most < 1.0 && 1.0 - c < 2.0 * sin_low * sin_low * (1.0 - 1e-6)) {
        axes[j] = raw;
        continue;
      }
      const double angle = std::acos(c);
      axes[j] = angle > most ? glm::normalize(glm::slerp(Quat(1, 0, 0, 0), detail::rotation_between(prev, raw), most / angle) * prev) : raw;
    }
  }

  // Body orientation: the torso between the arms, its shoulder line turning a half circle as the
  // body swings from its start towards the contact pose (as the key-based solver does).
  const double a0 = swing_angle(samples.front().xb), a1 = swing_angle(p1);
  const Vec3 right0 = in.incoming.orientation * Vec3{1, 0, 0};
  Vec3 across1 = lead == Hand::Left ? A - B : B - A;
  // Yaw is measured from the swing plane's normal, which the torso axis (in or near that plane:
  // towards the hold, at worst along the span for holds two reaches apart) is never parallel to.
  const Vec3 side_ref = glm::normalize(glm::cross(e, up));
  Vec3 mean_axis{0.0}, mean_ref{0.0};
  auto ref = [&](const Vec3& u) { return detail::carried_reference(mean_axis, mean_ref, u); };
  auto yaw = [&](const Vec3& right, const Vec3& u) {
    const Vec3 r = ref(u);
    return std::atan2(glm::dot(right, glm::cross(u, r)), glm::dot(right, r));
  };
  const Vec3 up_start = in.incoming.orientation * Vec3{0, 0, 1};
  const Vec3 up_end = detail::torso_up(safe_normalize(A - p1, up), safe_normalize(B - p1, up), 1.0, up);
  across1 -= glm::dot(across1, up_end) * up_end;
  mean_axis = safe_normalize(up_start + up_end, up_start);
  mean_ref = safe_normalize(side_ref - glm::dot(side_ref, mean_axis) * mean_axis, any_perpendicular(mean_axis));
  const double psi0 = yaw(right0, up_start);
  const double psi1 = glm::length(across1) > 1e-6 ? yaw(glm::normalize(across1), up_end) : psi0 + kPi;
  double dpsi = wrap(psi1 - psi0);
  if (std::abs(dpsi) > 0.75 * kPi) {
    // Of the two ways round, the one with the chest facing the travel half way.
    const double alt = dpsi > 0 ? dpsi - 2 * kPi : dpsi + 2 * kPi;
    auto chest = [&](double d) {
      const Vec3 r = ref(up);
      const double p = psi0 + 0.5 * d;
      const Vec3 right = std::cos(p) * r + std::sin(p) * glm::cross(up, r);
      return glm::dot(glm::cross(up, right), e);
    };
    if (chest(alt) > chest(dpsi)) dpsi = alt;
  }
  // The torso: its axis towards the locked hold, leaning towards the free hand as that nears a
  // hold (the one it leaves, the one it takes), both continuous in the simulated positions. Its
  // shoulder line turns a half circle with the swing's progress; that turn follows its target
  // through a critically damped spring with a capped rate, from the incoming turn rate, so that
  // short swings and retries never spin the torso faster than a gibbon turns (12 rad/s).
  // The spring steps every physics step; the swing angle it reads is found at the nodes and
  // read linearly between them (its atan2 at every step was a tenth of a course's time).
  std::vector<double> yaws(nodes);
  double yaw_rate_out = 0.0;
  {
    const double span = std::abs(a1 - a0) > 1e-6 ? a1 - a0 : 1.0;
    double psi = psi0, turn_rate = glm::dot(in.incoming.angular_velocity, up_start);
    const double wn = 14.0, rate_max = 12.0;
    yaws[0] = psi;
    double angle_was = swing_angle(samples[0].xb);
    for (std::size_t j = 1; j < nodes; ++j) {
      const std::size_t i0 = turn_at[j - 1], i1 = turn_at[j];
      const double angle_now = swing_angle(samples[i1].xb);
      const double turn = wrap(angle_now - angle_was) / static_cast<double>(std::max<std::size_t>(i1 - i0, 1));
      for (std::size_t i = i0 + 1; i <= i1; ++i) {
        const double h = samples[i].t - samples[i - 1].t;
        const double angle = angle_was + turn * static_cast<double>(i - i0);
        const double goal = psi0 + dpsi * smoothstep((angle - a0) / span);
        turn_rate = std::clamp(turn_rate + h * (wn * wn * (goal - psi) - 2.0 * wn * turn_rate), -rate_max, rate_max);
        psi += h * turn_rate;
      }
      yaws[j] = psi;
      angle_was = angle_now;
    }
    yaw_rate_out = turn_rate;
  }
  // The first 0.15 s ease the axis from the incoming torso's (whichever solver or blend made it).
  auto orientation = [&](double time, const Vec3& axis, double psi) {
    Vec3 u_axis = axis;
    const double ease = smoothstep(time / 0.15);
    if (ease < 1.0) u_axis = glm::normalize(glm::slerp(Quat(1, 0, 0, 0), detail::rotation_between(up_start, u_axis), ease) * up_start);
    const Vec3 r = ref(u_axis);
    return body_orientation(u_axis, std::cos(psi) * r + std::sin(psi) * glm::cross(u_axis, r));
  };
  // The torso at every node, turning no faster than 11.5 rad/s in all (5.5 degrees a 1/120 s
  // frame) however its axis and its yaw add up (each capped alone: a body swinging fast round
  // its hold turned its torso 6.1 degrees a frame for a tenth of a second on a retried swing).
  std::vector<Quat> turns(nodes);
  // detail::turn_at_most, without its acos where the turn is clearly under `most` (1 - c is
  // 2 sin^2(angle / 4) for the rotation angle, and sin x is at least x - x^3 / 6; the margin is far
  // above the rounding of acos): most nodes turn well under it.
  auto turn_towards = [](const Quat& prev, Quat q, double most) {
    if (glm::dot(prev, q) < 0.0) q = -q;
    const double c = std::clamp(glm::dot(prev, q), -1.0, 1.0);
    const double quarter = 0.25 * most, sin_low = quarter - quarter * quarter * quarter / 6.0;
    if (most > 0.0 && most < 1.0 && 1.0 - c < 2.0 * sin_low * sin_low * (1.0 - 1e-6)) return q;
    return detail::turn_at_most(prev, q, most);
  };
  for (std::size_t j = 0; j < nodes; ++j) {
    const std::size_t i = turn_at[j];
    const Quat q = orientation(samples[i].t, axes[j], yaws[j]);
    turns[j] = j > 0 ? turn_towards(turns[j - 1], q, 11.5 * (samples[i].t - samples[turn_at[j - 1]].t)) : q;
  }
  auto turn_of = [&](double fk) {  // the torso at fractional step fk
    const std::size_t j = std::min(static_cast<std::size_t>(std::max(0.0, fk)) / kTurnStride, turn_at.size() - 2);
    const double span = static_cast<double>(turn_at[j + 1] - turn_at[j]);
    const double u = span > 0 ? std::clamp((fk - static_cast<double>(turn_at[j])) / span, 0.0, 1.0) : 1.0;
    return glm::normalize(glm::slerp(turns[j], turns[j + 1], u));
  };

  SwingResult out;
  out.duration = t;
  {
    // Room for every frame at once (a pose is a kilobyte; growing by doubling copied them).
    const double frames = std::ceil(std::max(0.0, t - in.first_sample) * in.sample_rate) + 1.0;
    if (frames > 0.0 && frames < 1e7) {
      out.poses.reserve(static_cast<std::size_t>(frames));
      out.times.reserve(static_cast<std::size_t>(frames));
    }
  }
  // Beyond the span both arms can hold at once (about 1.2 m) the thorax hands the body over to the
  // grasping hand over the swing's last moment (see pose_rig); the old hold's hand lets go.
  bool handover = false;
  const RigPose* previous = in.previous_pose;  // the frame before, for the free elbow's memory
  double previous_t = in.previous_time;
  auto pose_at_sample = [&](const Sample& sm, const Quat& o, bool free_on_hold, HandholdId free_hold, bool end) {
    const Vec3 xh = end && captured ? B : sm.xh;
    std::array<Vec3, 2> targets;
    targets[Lk] = A;
    targets[F] = xh;
    const double w = handover_weight(end ? t : sm.t, t, handover);
    const ElbowMemory memory = swing_elbow_memory(previous, previous_t, sm.t, t);
    const double release = free_in.on_hold() && !end ? release_weight(sm.t) : 0.0;
    RigPose p = pose_rig(rig, sm.xb, o, targets, locked, w, end ? 1.0 : free_reach_exact(sm.t, t, free_in.exact), memory, release, in.incoming.chest);
    grip(p, locked, in.swing.from, A);
    if (free_on_hold) grip(p, in.swing.leading, free_hold, end ? B : free_in.position);
    return p;
  };
  if (captured) {
    const Sample& last = samples.back();
    std::array<Vec3, 2> holds;
    holds[Lk] = A;
    holds[F] = B;
    handover = !holds_both(rig, last.xb, turns.back(), holds, locked);
  }
  double max_err = 0.0;
  for (std::size_t i = 0;; ++i) {
    const double ts = in.first_sample + static_cast<double>(i) / in.sample_rate;
    if (ts >= t - 1e-12) break;
    const double fk = ts / dt;
    const auto k = std::min(static_cast<std::size_t>(fk), samples.size() - 2);
    const double u = fk - static_cast<double>(k);
    if (lock.moving()) {  // compliance: the hold at this frame
      const double x = lock.x_at_step(fk);
      A = lock.pivot(x);
      out.locked_hold.push_back(x);
    }
    Sample sm{ts, glm::mix(samples[k].xb, samples[k + 1].xb, u), glm::mix(samples[k].xh, samples[k + 1].xh, u),
              samples[k].len + (samples[k + 1].len - samples[k].len) * u,
              samples[k].lean + (samples[k + 1].lean - samples[k].lean) * u};
    sm.xb = A + sm.len * safe_normalize(sm.xb - A, down);  // back onto the rod
    const bool start = ts <= 0.0 && free_in.on_hold();
    out.times.push_back(ts);
    out.poses.push_back(pose_at_sample(sm, turn_of(std::min(fk, static_cast<double>(samples.size() - 1))), start, free_in.hold, false));
    previous = &out.poses.back();  // stable until the next push_back, which reads it first
    previous_t = ts;
    if (handover_weight(ts, t, handover) <= 0.0)  // held exactly until a handover begins
      max_err = std::max(max_err, glm::length(out.poses.back().at(hand_joint(locked)) - A));
    max_err = std::max(max_err, std::abs(glm::length(sm.xb - A) - sm.len));
  }
  if (lock.moving()) {  // compliance: the hold at the swing's end
    A = lock.at();
    out.locked_hold.push_back(lock.state.x);
  }
  out.end_pose = pose_at_sample(samples.back(), turns.back(), captured, in.swing.to, true);
  if (!handover) max_err = std::max(max_err, glm::length(out.end_pose.at(hand_joint(locked)) - A));

  SwingState& o = out.outgoing;
  o.body = s.xb;
  o.body_velocity = s.vb;
  o.orientation = out.end_pose.rotation[index(Joint::Hips)];
  o.torso_lean = samples.back().lean;
  o.angular_velocity = yaw_rate_out * (out.end_pose.rotation[index(Joint::Hips)] * Vec3{0, 0, 1});
  o.hands[Lk] = HandState{A, in.swing.from, handover ? 0.0 : 1.0};
  o.hands[F] = captured ? HandState{B, in.swing.to} : HandState{s.xh, -1};

  SwingDiagnostics& d = out.diagnostics;
  d.reached = captured && !failed;
  d.retries = std::min(retries, ps.max_retries);
  d.loop_arounds = loop_arounds;
  d.max_constraint_error = max_err;
  d.energy_start = M * (0.5 * glm::dot(in.incoming.body_velocity, in.incoming.body_velocity) - glm::dot(scene.world.gravity, in.incoming.body));
  d.energy_end = M * (0.5 * glm::dot(s.vb, s.vb) - glm::dot(scene.world.gravity, s.xb));
  if (lock.moving()) {  // compliance: the hold's energy and its damper's take
    d.hold_energy_start = detail::hold_energy(*lock.compliance, lock.start);
    d.hold_energy_end = detail::hold_energy(*lock.compliance, lock.state);
    d.hold_damping_loss = lock.damping_loss;
  }
  if (!d.reached) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "swing %zu: missed handhold %lld after %d retries (the hand came within %.2f m)%s%s",
                  in.swing.index, static_cast<long long>(in.swing.to), d.retries, std::sqrt(closest2),
                  why.empty() ? "" : "; ", why.c_str());
    d.message = buf;
    // --- compliant (R): a hold that sank the next one out of reach says so, and what to do.
    if (lock.moving()) d.message += detail::soft_hold_miss(lock, in);
    // --- end
  }
  return out;
}

}  // namespace brachiate
