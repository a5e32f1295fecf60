// The key-based ricochetal swing (issue 14). The body swings round the locked hold from where the
// last swing left it to the release point of the tangent flight (flight.cpp), lets go, flies the
// exact parabola and is caught one reach from the next hold, moving along that hold's circle. The
// swing after a catch starts with that velocity and swings on to its own release, or, when it is
// a continuous swing, to its contact pose, where it comes to rest as a key-based swing does.
//
// On the hold the body follows a curve on the sphere about it (a cubic Hermite projected onto
// the sphere, so its ends leave and arrive along the given velocities) at the speed its energy
// gives, the energy changing evenly along the way from the incoming to the one the release
// needs (a gibbon pumps with its legs). Velocity is continuous everywhere: at the release the
// swing hands its velocity to the parabola, at the catch the parabola hands its own to the
// next swing, and the free hand arrives on the hold at rest (the arm turns about the hold).
#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "vector_math.hpp"

namespace brachiate {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAirPace = 0.0;       // the reaching hand's pace in the air against on the hold, less one
constexpr double kCatchSlack = 0.005;  // m within reach a physics catch may take the body
// --- physics grasp (S): how far within reach a physics leap's flight may pass its hold and be
// caught at its closest approach (tangent to a circle that much inside the reach).
constexpr double kTangentSlack = 0.04;  // m
// --- end
constexpr double kTrailTime = 0.4;     // s of flight the released arm takes to swing through
constexpr double kMinFlightTime = 0.1;   // s: plan_flight's shortest flight
constexpr double kFullTurnFlight = 0.3;  // s: a flight this long turns the torso to hang from B
constexpr double kAirTurn = 3.5;         // rad/s of tilt a shorter one turns beyond its coasting
constexpr double kCarryFull = 0.15;      // s: a flight this short carries its arm on at kCarrySpeed
constexpr double kCarryNone = 0.3;       // s: a flight this long brings it to rest at the catch
constexpr double kCarrySpeed = 5.0;      // m/s against the torso: the released arm's pace at the catch
// The reach of a flight is done this share of the flight before the catch; the hand then keeps to
// its reach towards the next hold, which comes to rest on it at the tangent catch. Timed to end at
// the catch, the hand turned from the body's pace to rest in the last instants of the flight and
// stepped 5.0-5.6 cm a 1/120 s frame against the body (leaps just after a catch, 0.5 s swings).
constexpr double kReachEarly = 0.2;
using detail::safe_normalize;
using detail::smoothstep;

// The body's way round a hold: from p0 to p1 on the sphere of radius r about c, timed by energy.
class HoldPath {
 public:
  // v0 and v1: the velocities at each end (their parts along the sphere); zero: at rest there,
  // the curve then leaving (or arriving) along the great circle.
  HoldPath(const Vec3& c, double r, const Vec3& p0, const Vec3& v0, const Vec3& p1, const Vec3& v1, const Vec3& up,
           double g)
      : c_(c), r_(r), up_(up), g_(g) {
    p0_ = c + r * safe_normalize(p0 - c, -up);
    p1_ = c + r * safe_normalize(p1 - c, -up);
    const Vec3 n0 = glm::normalize(p0_ - c), n1 = glm::normalize(p1_ - c);
    const Vec3 u0 = v0 - glm::dot(v0, n0) * n0, u1 = v1 - glm::dot(v1, n1) * n1;
    const double angle = std::acos(std::clamp(glm::dot(n0, n1), -1.0, 1.0));
    const double len = std::max(angle * r, 1e-6);
    const Vec3 g0 = safe_normalize(n1 - glm::dot(n1, n0) * n0, detail::any_perpendicular(n0));
    const Vec3 g1 = safe_normalize(glm::dot(n0, n1) * n1 - n0, detail::any_perpendicular(n1));
    m0_ = len * safe_normalize(u0, g0);
    m1_ = len * safe_normalize(u1, g1);
    // Timing: N pieces of even parameter; in each the speed squared changes linearly with the
    // distance travelled (uniform acceleration), so time and position are exact in closed form.
    constexpr int N = 400;
    u_.resize(N + 1), s_.resize(N + 1), q_.resize(N + 1), t_.resize(N + 1);
    Vec3 prev = p0_;
    for (int i = 0; i <= N; ++i) {
      u_[i] = static_cast<double>(i) / N;
      const Vec3 x = at(u_[i]);
      s_[i] = i == 0 ? 0.0 : s_[i - 1] + glm::length(x - prev);
      prev = x;
    }
    const double S = s_[N];
    const double e0 = 0.5 * glm::dot(u0, u0) + g * glm::dot(p0_, up);
    const double e1 = 0.5 * glm::dot(u1, u1) + g * glm::dot(p1_, up);
    for (int i = 0; i <= N; ++i) {
      const double e = S > 0 ? e0 + (e1 - e0) * s_[i] / S : e0;
      double q = 2.0 * (e - g * glm::dot(at(u_[i]), up));
      if (i == 0) q = glm::dot(u0, u0);
      else if (i == N) q = glm::dot(u1, u1);
      else q = std::max(q, 0.04);  // at least 0.2 m/s where the path rises above the energy
      q_[i] = q;
    }
    t_[0] = 0.0;
    for (int i = 0; i < N; ++i) {
      const double ds = s_[i + 1] - s_[i];
      const double sum = std::sqrt(q_[i]) + std::sqrt(q_[i + 1]);
      t_[i + 1] = t_[i] + (ds > 0 ? 2.0 * ds / std::max(sum, 1e-6) : 0.0);
    }
  }
  // A path already timed: positions every `dt` s from the start (the physics solver's steps),
  // read between by linear interpolation.
  HoldPath(const Vec3& c, double r, std::vector<Vec3> samples, double dt) : c_(c), r_(r), up_(0.0), g_(0.0) {
    p0_ = samples.front();
    p1_ = samples.back();
    samples_ = std::move(samples);
    dt_ = dt;
    t_ = {0.0, dt * static_cast<double>(samples_.size() - 1)};
  }
  // --- wind-up (issue 14)
  // Paths joined end to end (the half swings of a wind-up), each timed by its own energies.
  explicit HoldPath(std::vector<HoldPath> pieces) : c_(pieces.front().c_), r_(pieces.front().r_), up_(0.0), g_(0.0) {
    p0_ = pieces.front().p0_;
    p1_ = pieces.back().p1_;
    t_ = {0.0};
    for (const HoldPath& h : pieces) t_.push_back(t_.back() + h.duration());
    pieces_ = std::move(pieces);
  }
  // The start of the last piece (the last half swing's turn), s; 0 for a single path.
  double last_piece_start() const { return pieces_.empty() ? 0.0 : t_[pieces_.size() - 1]; }
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  // --- end
  double duration() const { return t_.back(); }
  Vec3 start() const { return p0_; }
  Vec3 end() const { return p1_; }
  Vec3 position(double t) const {
    if (t <= 0.0) return p0_;
    if (t >= duration()) return p1_;
    // --- wind-up (issue 14)
    if (!pieces_.empty()) {
      const auto it = std::upper_bound(t_.begin(), t_.end(), t);
      const auto i = std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - t_.begin()) - 1)),
                              pieces_.size() - 1);
      return pieces_[i].position(t - t_[i]);
    }
    // --- end
    if (!samples_.empty()) {
      const double f = t / dt_;
      const auto i = std::min(static_cast<std::size_t>(f), samples_.size() - 2);
      return glm::mix(samples_[i], samples_[i + 1], f - static_cast<double>(i));
    }
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - t_.begin()) - 1));
    const double ds = s_[i + 1] - s_[i];
    if (ds <= 0.0) return at(u_[i]);
    const double tau = t - t_[i];
    const double v = std::sqrt(q_[i]), a = (q_[i + 1] - q_[i]) / (2.0 * ds);
    const double s = std::clamp(v * tau + 0.5 * a * tau * tau, 0.0, ds);
    return at(u_[i] + (u_[i + 1] - u_[i]) * s / ds);
  }

 private:
  Vec3 at(double u) const {
    const double u2 = u * u, u3 = u2 * u;
    const Vec3 h = (2 * u3 - 3 * u2 + 1) * p0_ + (u3 - 2 * u2 + u) * m0_ + (-2 * u3 + 3 * u2) * p1_ + (u3 - u2) * m1_;
    return c_ + r_ * safe_normalize(h - c_, glm::normalize(p0_ - c_));
  }
  Vec3 c_;
  double r_;
  Vec3 up_;
  double g_;
  Vec3 p0_, p1_, m0_, m1_;
  std::vector<double> u_, s_, q_, t_;
  std::vector<Vec3> samples_;
  double dt_ = 0.0;
  std::vector<HoldPath> pieces_;  // wind-up (issue 14): a chain; t_ holds their start times
};

// --- wind-up (issue 14)
// A gibbon whose legs cannot pump (or brake) the energy its release (or its contact pose) needs
// over the way there swings back and forth round the hold first: half swings between turning
// points in the holds' vertical plane, the legs pumping evenly along the whole way at the least
// rate that makes it in the fewest half swings (a hang at rest into a leap: back, then forward
// and off; a catch at flight speed into a short continuous swing: past the contact pose and
// back, the energy bled off). Each half swing is a HoldPath between rests, so the velocity is
// continuous at the turns and the push along the path is the same everywhere.
constexpr double kPump = 0.6;            // g: the most the legs pump or brake (PhysicsSettings::bias's default)
constexpr int kMaxHalfSwings = 4;        // turns before the release or the grasp
constexpr double kMaxTurn = 85.0 * kPi / 180.0;  // a turn higher hangs on a slack arm

struct WindUp {
  std::vector<double> turns;  // phases of the turning points, radians ahead of straight below the hold
  double push = 0.0;          // m/s^2 along the path (negative: braking)
};

struct WindUpProblem {
  Vec3 A, down, e;  // the hold, gravity's direction, the travel direction (horizontal)
  double r = 0.75, g = 9.81;
  double phi0 = 0.0, phi1 = 0.0;  // phases of the start and the end
  double e0 = 0.0, e1 = 0.0;      // energies per mass there, the hold's height as zero
  int dir0 = 1;                   // +1: the start moves forward (or is at rest)
  bool moving = false;            // the start has a velocity to keep
  bool forward_end = true;        // the end must be reached moving forward (a release)
  double phase(const Vec3& p) const {
    const Vec3 d = p - A;
    return std::atan2(glm::dot(d, e), glm::dot(d, down));
  }
  Vec3 point(double phi) const { return A + r * (std::sin(phi) * e + std::cos(phi) * down); }
};

// Whether n half swings end moving the way the end needs (a release: forward).
bool wind_up_parity(const WindUpProblem& w, int n) {
  const int d0 = w.moving ? w.dir0 : ((n % 2 == 0) ? 1 : -1);
  return !w.forward_end || ((n % 2 == 0) ? d0 : -d0) > 0;
}

// The turning points of n half swings pushed evenly at P (m/s^2 along the path, negative:
// braking) from the start, and the energy at the last; false where a braking half swing cannot
// turn below kMaxTurn, a half swing would be under 5 degrees, or the end lies behind the last
// turn. A pumped turn that would come above kMaxTurn turns there (the legs pump less).
bool wind_up_turns(const WindUpProblem& w, int n, double P, std::vector<double>& turns, double& E, double& a) {
  const int d0 = w.moving ? w.dir0 : ((n % 2 == 0) ? 1 : -1);
  a = w.phi0, E = w.e0;
  int dir = d0;
  turns.clear();
  auto kinetic = [&](double x) { return E + P * w.r * std::abs(x - a) + w.g * w.r * std::cos(x); };
  for (int k = 0; k < n; ++k) {
    constexpr double h = kPi / 180.0;
    double lo = a, hi = a;
    bool found = false;
    for (int j = 1; j <= 360; ++j) {
      const double x = a + dir * j * h;
      if (kinetic(x) <= 0.0) {
        lo = a + dir * (j - 1) * h, hi = x, found = true;
        break;
      }
      if (std::abs(x) > kMaxTurn) break;
    }
    if (!found && P <= 0.0) return false;
    if (!found) lo = hi = dir * kMaxTurn;
    for (int it = 0; it < 50; ++it) {
      const double m = 0.5 * (lo + hi);
      if (kinetic(m) > 0.0) lo = m;
      else hi = m;
    }
    const double t = std::clamp(0.5 * (lo + hi), -kMaxTurn, kMaxTurn);
    if (std::abs(t - a) < 5.0 * kPi / 180.0) return false;
    E = -w.g * w.r * std::cos(t);  // at rest there
    a = t;
    dir = -dir;
    turns.push_back(t);
  }
  return (w.phi1 - a) * dir > 0.0;
}

// The fewest half swings (1 to kMaxHalfSwings) whose pushes are at most `a_max`: the first n
// pushed evenly, the last (into the end) at what it needs, the larger of the two as small as a
// search over the even push finds. None when no wind-up within the cap makes it; `best` is the
// most energy the end could have (the last half swing pumping at a_max).
std::optional<WindUp> plan_wind_up(const WindUpProblem& w, double a_max, double& best, int samples = 48,
                                   int first = 1) {
  best = -std::numeric_limits<double>::infinity();
  std::vector<double> turns;
  for (int n = first; n <= kMaxHalfSwings; ++n) {
    if (!wind_up_parity(w, n)) continue;
    auto cost = [&](double P, std::vector<double>& t) {
      double E = 0.0, a = 0.0;
      if (!wind_up_turns(w, n, P, t, E, a)) return std::numeric_limits<double>::infinity();
      const double S = w.r * std::abs(w.phi1 - a);
      best = std::max(best, E + a_max * S);
      return std::max(std::abs(P), std::abs(w.e1 - E) / S);
    };
    double bc = std::numeric_limits<double>::infinity(), bp = 0.0;
    for (int i = 0; i <= samples; ++i) {
      const double P = a_max * (2.0 * i / samples - 1.0);
      const double c = cost(P, turns);
      if (c < bc) bc = c, bp = P;
    }
    if (!(bc <= a_max)) continue;
    // Refined about the best sample (golden section; the cost is a max of two monotone parts).
    double lo = std::max(-a_max, bp - 2.0 * a_max / samples), hi = std::min(a_max, bp + 2.0 * a_max / samples);
    for (int it = 0; it < 40; ++it) {
      const double m1 = lo + 0.382 * (hi - lo), m2 = hi - 0.382 * (hi - lo);
      if (cost(m1, turns) <= cost(m2, turns)) hi = m2;
      else lo = m1;
    }
    WindUp plan;
    const double pr = 0.5 * (lo + hi);
    const double c = cost(pr, plan.turns);
    if (c <= bc) plan.push = pr;
    else cost(bp, plan.turns), plan.push = bp;
    return plan;
  }
  return std::nullopt;
}
// --- end

// Unit vectors a to b by the fraction u along the great circle.
Vec3 arc(const Vec3& a, const Vec3& b, double u) {
  const double c = std::clamp(glm::dot(a, b), -1.0, 1.0);
  const double th = std::acos(c);
  if (th < 1e-9) return a;
  const double s = std::sin(th);
  if (s < 1e-9) return safe_normalize(glm::mix(a, b, u), a);
  return (std::sin((1 - u) * th) / s) * a + (std::sin(u * th) / s) * b;
}

// A hand in the body frame from l0 to l1 by the fraction u, round the shoulder `sh` through the
// direction of lm (spherical de Casteljau, as the key-based free hand): the arm swings out and
// round, never through the shoulder. `leave`, when not zero: the direction (across the arm) the
// hand leaves l0 along, the way turned to it about l0's direction (an arm already swinging).
Vec3 round_shoulder(const Vec3& sh, const Vec3& l0, const Vec3& lm, const Vec3& l1, double u,
                    const Vec3& leave = Vec3{0.0}) {
  const Vec3 v0 = l0 - sh, vm = lm - sh, v1 = l1 - sh;
  const double r0 = glm::length(v0), rm = glm::length(vm), r1 = glm::length(v1);
  if (r0 < 1e-6 || rm < 1e-6 || r1 < 1e-6) return glm::mix(l0, l1, u);
  const Vec3 d0 = v0 / r0, dm = vm / rm, d1 = v1 / r1;
  Vec3 c = safe_normalize(2.0 * dm - 0.5 * (d0 + d1), dm);
  if (leave != Vec3{0.0}) {
    const double angle = std::acos(std::clamp(glm::dot(d0, c), -1.0, 1.0));
    c = std::cos(angle) * d0 + std::sin(angle) * leave;
  }
  const Vec3 d = arc(safe_normalize(arc(d0, c, u), c), safe_normalize(arc(c, d1, u), c), u);
  const double rq = 2.0 * rm - 0.5 * (r0 + r1);
  const double r = (1 - u) * (1 - u) * r0 + 2 * u * (1 - u) * rq + u * u * r1;
  return sh + r * safe_normalize(d, dm);
}

Vec3 hermite(const Vec3& a, const Vec3& ma, const Vec3& b, const Vec3& mb, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * a + (u3 - 2 * u2 + u) * ma + (-2 * u3 + 3 * u2) * b + (u3 - u2) * mb;
}

double yaw_of(const Vec3& right, const Vec3& up, const Vec3& ref) {
  return std::atan2(glm::dot(right, glm::cross(up, ref)), glm::dot(right, ref));
}

struct Swing3 {
  const Scene* scene;
  const Rig* rig;
  Hand lead, locked;
  HandholdId from, to;
  Vec3 A, B, down, up;
  double g, reach;
  bool fly = false;                 // ricochetal: release and flight; else rest at the contact pose
  std::optional<HoldPath> hold;     // round A
  std::optional<FlightArc> flight;  // after the hold path
  double t_release = 0.0, duration = 0.0;
  bool handover = false;            // continuous end beyond the span both arms hold
  bool physics = false;             // the way round the hold was simulated (its arm eases to a reach)
  bool caught = false;              // begun by a catch, at flight speed
  int half_swings = 0;              // wind-up (issue 14): turns round the hold before the end
  double reach_start = 0.0;         // wind-up (issue 14): s, the last half swing's start
  Vec3 lead_hang{0.0};              // wind-up (issue 14): the reaching hand hanging, body frame
  // Orientation.
  Vec3 up0, up1, travel, travel_dir;
  Quat tilt0, tilt1;
  double psi0 = 0.0, dpsi = 0.0;
  Vec3 mean_axis, mean_ref;
  // Hands.
  Vec3 hand_start, lead_l0, lead_mid, trail_rest, trail_l0, trail_ready;
  double trail_reach0 = 0.0;  // the released hand's hold from its shoulder at release
  double trail_way = 0.0;     // how far round its way the released arm gets in the air, 0-1
  double trail_carry = 0.0;   // 0: it comes to rest against the torso at the catch; 1: swings on
  Vec3 trail_v1{0.0};         // its velocity against the torso at the catch, torso frame
  HandState lead_in;
  double lead_a = 0.0;        // the reach's opening pace, carried on from the flight before
  Vec3 lead_dv{0.0};          // and the part of that velocity across the reach's way
  Vec3 lead_leave{0.0};       // the way the reach leaves its start: along that velocity
  std::vector<double> lead_arc;  // such a reach's way by length: at u = i / (size - 1), 0-1
  double reach_end = 0.0;        // s: the reach is done, the hand on its reach towards B from here (kReachEarly)
};

Vec3 body_at(const Swing3& s, double t) {
  if (t <= s.t_release || !s.flight) return s.hold->position(std::min(t, s.t_release));
  return s.flight->position(std::min(t - s.t_release, s.flight->duration));
}
// The torso's up axis on a hold: halfway between the arm to the hold and the vertical. A torso
// along the arm pitches with it, 90 degrees between catch and release at 4-6 rad/s, and has to
// pitch back as far in the air (over 6 degrees a frame); a gibbon's shoulders let it swing less.
Vec3 hang_up(const Vec3& hold, const Vec3& x, const Vec3& up) {
  return safe_normalize(safe_normalize(hold - x, up) + up, up);
}
// Its rate along a velocity v of the body at x (numerically: the closed form is long).
Vec3 hang_up_rate(const Vec3& hold, const Vec3& x, const Vec3& v, const Vec3& up) {
  constexpr double h = 1e-6;
  return (hang_up(hold, x + h * v, up) - hang_up(hold, x - h * v, up)) / (2 * h);
}

// The torso's up axis at a catch: hanging from B. A short flight does not get there: the tilt
// from hanging behind A to hanging ahead of B is twice the release phase's half, 35-45 degrees,
// and turned in a 0.1 s hop it passed 6 degrees a 1/120 s frame and swung the released hand
// past 6 m/s. In the air the torso keeps turning as it turned at the release (its angular
// momentum); the shorter the flight, the more of the tilt is left to the next swing, whose first
// moments ease the incoming torso onto hanging from its hold (up_at's tilt0). Flights of
// kFullTurnFlight and more turn all the way.
Vec3 flight_end_up(const Swing3& s) {
  const FlightArc& f = *s.flight;
  const Vec3 uc = hang_up(s.B, f.catch_point, s.up);
  double full = smoothstep((f.duration - kMinFlightTime) / (kFullTurnFlight - kMinFlightTime));
  if (full >= 1.0) return uc;
  const Vec3 dr = hang_up_rate(s.A, f.release, f.release_velocity, s.up),
             dc = hang_up_rate(s.B, f.catch_point, f.catch_velocity, s.up);
  const Vec3 coast = safe_normalize(hang_up(s.A, f.release, s.up) + 0.5 * f.duration * (dr + dc), uc);
  // Some of the tilt is still turned in the air, at kAirTurn beyond the coasting turn: a torso
  // left hanging from A at the catch put B beyond the reaching arm's shoulder, and the hand took
  // its hold at 1 m/s.
  const double tilt = std::acos(std::clamp(glm::dot(coast, uc), -1.0, 1.0));
  if (tilt > 1e-9) full = std::max(full, std::min(1.0, kAirTurn * f.duration / tilt));
  return safe_normalize(arc(coast, uc, full), uc);
}

// The torso's up axis: hang_up on the hold, eased from the incoming torso over the first moments;
// in flight a Hermite from hang_up of A at the release to hang_up of B at the catch, each end
// turning as it does on its hold, so the torso's turn carries on through both.
Vec3 up_at(const Swing3& s, double t) {
  if (!s.flight || t <= s.t_release) {
    const Vec3 x = body_at(s, t);
    const Vec3 n = hang_up(s.A, x, s.up);
    const double ease0 = 1.0 - smoothstep(t / std::max(1e-6, std::min(0.35, 0.6 * s.t_release)));
    Quat q = glm::slerp(Quat(1, 0, 0, 0), s.tilt0, ease0);
    if (!s.fly) {
      const double tau = std::min(0.35, 0.6 * s.duration);
      q = glm::slerp(q, s.tilt1 * q, smoothstep((t - (s.duration - tau)) / std::max(tau, 1e-6)));
    }
    return safe_normalize(q * n, n);
  }
  const FlightArc& f = *s.flight;
  const Vec3 ur = hang_up(s.A, f.release, s.up);
  const Vec3 dr = hang_up_rate(s.A, f.release, f.release_velocity, s.up),
             dc = hang_up_rate(s.B, f.catch_point, f.catch_velocity, s.up);
  const double u = std::clamp((t - s.t_release) / f.duration, 0.0, 1.0);
  const Vec3 ue = flight_end_up(s);
  return safe_normalize(hermite(ur, f.duration * dr, ue, f.duration * dc, u), ue);
}

Quat orientation_at(const Swing3& s, double t) {
  const Vec3 up = up_at(s, t);
  const Vec3 ref = detail::carried_reference(s.mean_axis, s.mean_ref, up);
  const double psi = s.psi0 + s.dpsi * smoothstep(t / s.duration);
  const Vec3 right = std::cos(psi) * ref + std::sin(psi) * glm::cross(up, ref);
  return body_orientation(up, right);
}

// The leading hand's clock: time, and in a flight the time since the release once more, the
// change of pace eased over `a` either side of the release (the integral of a smoothstep), so
// the hand's speed has no kink there.
double reach_clock(const Swing3& s, double t) {
  if (!s.flight) return t;
  const double a = std::max(1e-6, std::min({0.15, 0.5 * s.flight->duration, 0.5 * s.t_release}));
  const double u = (t - s.t_release + a) / (2.0 * a);
  if (u <= 0.0) return t;
  if (u >= 1.0) return t + kAirPace * (t - s.t_release);
  return t + kAirPace * 2.0 * a * (u * u * u - 0.5 * u * u * u * u);
}

// The leading hand's target: from where it started round the shoulder to the reach for B: one
// reach from the body towards B, or B itself once within reach. At the catch it is on B at rest.
Vec3 lead_target(const Swing3& s, double t, const Vec3& x, const Quat& o) {
  if (t <= 0.0) return s.hand_start;
  const Vec3 toB = s.B - x;
  const double dist = glm::length(toB);
  const Vec3 reachB = glm::inverse(o) * (toB * (dist > s.reach ? s.reach / dist : 1.0));
  const Vec3 sh = s.rig->rest_position[index(shoulder_joint(s.lead))];
  // Eased at both ends: it leaves its hold at rest and arrives with the body's turn about B. A
  // flight's reach is timed as if the air took twice as long (reach_clock): on the hold the body
  // swings at its fastest, and a hand reaching at the same pace there went past 6 m/s.
  const double rc = reach_clock(s, s.reach_end), sigma = std::clamp(reach_clock(s, t) / rc, 0.0, 1.0);
  if (t >= s.duration) return s.B;
  // --- wind-up (issue 14): after a wind-up the hand reaches over the last half swing (reaching
  // for the hold through the half swings back and past it, its elbow flipped as the hold went by).
  // Before it the hand hangs by the side (held where it began, it went round over the hold at
  // the wind-up's high turns). An arm still swinging from a flight (lead_arc) reaches as below.
  if (s.reach_start > 0.0 && s.lead_arc.empty()) {
    if (t < s.reach_start) {
      const double h = smoothstep(t / std::min(s.reach_start, 0.8));
      return x + o * round_shoulder(sh, s.lead_l0, 0.5 * (s.lead_l0 + s.lead_hang), s.lead_hang, h);
    }
    const double c0 = reach_clock(s, s.reach_start);
    const double u = smoothstep((reach_clock(s, t) - c0) / (rc - c0));
    return x + o * round_shoulder(sh, s.lead_hang, s.lead_mid, reachB, u);
  }
  // --- end
  if (s.lead_arc.empty())
    return x + o * round_shoulder(sh, s.lead_l0, s.lead_mid, reachB, smoothstep(sigma));
  // An arm still swinging from the flight before (lead_arc set): the reach leaves along the arm's
  // velocity and starts at its pace (a cubic Hermite with that opening slope), timed by the
  // length along its way (at its start's geometry; by the curve's own parameter the hand slowed
  // to 1.8 m/s after the catch and went 4.4 m/s mid-swing). What is left of the velocity across
  // the way dies out over the reach (over its first half, the arm swung back at 7 m/s).
  auto h10 = [](double v) { return v * (1.0 - v) * (1.0 - v); };
  const double along = std::clamp(smoothstep(sigma) + s.lead_a * h10(sigma), 0.0, 1.0);
  const auto it = std::lower_bound(s.lead_arc.begin(), s.lead_arc.end(), along);
  const auto k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - s.lead_arc.begin(), 1,
                                                                     static_cast<std::ptrdiff_t>(s.lead_arc.size()) - 1));
  const double span = s.lead_arc[k] - s.lead_arc[k - 1];
  const double n = static_cast<double>(s.lead_arc.size() - 1);
  const double u = (static_cast<double>(k - 1) + (span > 0.0 ? (along - s.lead_arc[k - 1]) / span : 0.0)) / n;
  const Vec3 across = rc * h10(sigma) * s.lead_dv;
  return x + o * (round_shoulder(sh, s.lead_l0, s.lead_mid, reachB, u, s.lead_leave) + across);
}

Vec3 trail_target(const Swing3& s, double t, const Vec3& x, const Quat& o) {
  if (!s.flight || t <= s.t_release) return s.A;
  // From the hold, where it let go at rest, round the shoulder to hanging by the side, a little
  // ahead, where the next swing's reach begins (a swing begun at flight speed has half a swing's
  // time for its reach; from hanging back its hand passed 8 m/s). The world place and the body's
  // place mixed over the whole flight, so it leaves the hold at rest whatever the torso's turn:
  // mixed over its first third, the hand went from the hold's rest to the body's pace too fast
  // (6-7 m/s against the body over consecutive leaps).
  // Kept within the arm's reach of the shoulder: a target left behind pulls the shoulder and the
  // head after it (7.7 m/s).
  // A flight shorter than kTrailTime takes the arm only part of the way (the next swing's reach
  // goes on from there): all the way in 0.3 s its hand passed 6 m/s against the body.
  // A short flight (trail_carry) gets the arm under way only: its way eases in (quadratically) and
  // the arm swings on at kCarrySpeed into the next swing's reach, which starts at that pace.
  const double sf = std::clamp((t - s.t_release) / s.flight->duration, 0.0, 1.0);
  const double u = smoothstep(sf);
  const double along = s.trail_carry > 0.0 ? (1.0 - s.trail_carry) * u + s.trail_carry * sf * sf : u;
  const Vec3 sh = s.rig->rest_position[index(shoulder_joint(s.locked))];
  const Vec3 target =
      glm::mix(s.A, x + o * round_shoulder(sh, s.trail_l0, s.trail_rest, s.trail_ready, s.trail_way * along), u);
  const Vec3 shoulder = x + o * sh, d = target - shoulder;
  // The reach allowed eases from the hold's at release to the soft one.
  const double soft = s.rig->soft_reach_start * (s.rig->params.upper_arm_length + s.rig->params.forearm_length);
  const double arm = s.trail_reach0 + (soft - s.trail_reach0) * u;
  const double len = glm::length(d);
  return len > arm ? shoulder + d * (arm / len) : target;
}

RigPose pose_of(const Swing3& s, double t, const SwingInput& in) {
  const Vec3 x = body_at(s, t);
  const Quat o = orientation_at(s, t);
  std::array<Vec3, 2> targets;
  targets[static_cast<std::size_t>(s.lead)] = lead_target(s, t, x, o);
  targets[static_cast<std::size_t>(s.locked)] = trail_target(s, t, x, o);
  double w = 0.0;
  if (s.flight) {
    w = t <= s.t_release ? 0.0 : smoothstep((t - s.t_release) / s.flight->duration);
  } else {
    w = handover_weight(t, s.duration, s.handover);
  }
  RigPose pose = pose_rig(*s.rig, x, o, targets, s.locked, w, free_reach_exact(t, s.duration, s.lead_in.exact));
  const auto L = static_cast<std::size_t>(s.locked);
  if (!s.flight || t <= s.t_release) {
    grip(pose, s.locked, s.from, s.A);
  } else {
    pose.contact[L] = false;
    pose.hold[L] = -1;
  }
  if (t <= 0.0 && s.lead_in.on_hold()) grip(pose, s.lead, s.lead_in.hold, s.lead_in.position);
  else if (t >= s.duration) grip(pose, s.lead, in.swing.to, s.B);
  return pose;
}

std::string fmt2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

void simulate_leap(Swing3& s, const SwingInput& in, const PhysicsSettings& ps);
void finish_swing(Swing3& s, const SwingInput& in);

// --- wind-up (issue 14)
// The wind-up problem from (p0, v0) to (p1, v1) round the swing's hold.
WindUpProblem wind_up_problem(const Swing3& s, const Vec3& p0, const Vec3& v0, const Vec3& p1, const Vec3& v1) {
  WindUpProblem w;
  w.A = s.A, w.down = s.down, w.e = s.travel_dir, w.r = s.reach, w.g = s.g;
  const Vec3 n0 = safe_normalize(p0 - s.A, s.down), n1 = safe_normalize(p1 - s.A, s.down);
  const Vec3 u0 = v0 - glm::dot(v0, n0) * n0, u1 = v1 - glm::dot(v1, n1) * n1;
  w.e0 = 0.5 * glm::dot(u0, u0) - s.g * s.reach * glm::dot(n0, s.down);
  w.e1 = 0.5 * glm::dot(u1, u1) - s.g * s.reach * glm::dot(n1, s.down);
  w.moving = glm::length(u0) > 1e-3;
  // A swing begun at speed swings on in the plane it came in (a turn out of it at the catch
  // was a lateral pop): forward is the way it moves.
  if (w.moving) w.e = safe_normalize(u0 - glm::dot(u0, s.down) * s.down, s.travel_dir);
  w.phi0 = w.phase(s.A + s.reach * n0), w.phi1 = w.phase(s.A + s.reach * n1);
  w.dir0 = glm::dot(u0, w.e) >= 0.0 ? 1 : -1;
  w.forward_end = s.fly;
  return w;
}

// Whether the way from (p0, v0) can reach the release of `f` with the legs pumping at most
// a_max: straight there, or in a wind-up within the cap.
bool release_reachable(const Swing3& s, const Vec3& p0, const Vec3& v0, const FlightArc& f, double a_max) {
  WindUpProblem w = wind_up_problem(s, p0, v0, f.release, f.release_velocity);
  const HoldPath direct(s.A, s.reach, p0, v0, f.release, f.release_velocity, s.up, s.g);
  if (std::abs(w.e1 - w.e0) <= a_max * direct.length()) return true;
  double best = 0.0;
  return plan_wind_up(w, a_max, best, 12).has_value();
}

// The leap a swing from (p0, v0) flies: the planned one (released nearest 45 degrees) when its
// release can be reached, else the tangent flight released nearest 45 degrees whose release
// can (a steep climb from a hang: 1.5 m at +40 degrees needs 7.8 m/s released at 45 degrees,
// 3.0 m/s at 75), else the planned one (and the way round fails with the numbers).
FlightArc reachable_flight(const Swing3& s, const Vec3& p0, const Vec3& v0, const FlightArc& planned, double a_max) {
  if (release_reachable(s, p0, v0, planned, a_max)) return planned;
  const double step = 0.5 * kPi / 180.0;
  for (int i = 1; i <= 160; ++i) {
    const double theta = planned.release_phase + (i % 2 == 1 ? 1.0 : -1.0) * ((i + 1) / 2) * step;
    if (!(theta > 5.0 * kPi / 180.0) || theta > kMaxTurn) continue;
    auto arc = tangent_flight(s.A, s.B, s.reach, s.g * s.down, theta);
    if (arc && arc->duration >= 0.1 && release_reachable(s, p0, v0, *arc, a_max)) return *arc;
  }
  return planned;
}

// The key-based way round the hold: straight to the end when the legs can pump (or brake) the
// energy it needs over the way at kPump g, else a wind-up (plan_wind_up); a wind-up beyond
// kMaxHalfSwings is a failure that names the numbers.
void key_way_round(Swing3& s, const SwingInput& in, const Vec3& p0, const Vec3& v0, const Vec3& p1, const Vec3& v1) {
  HoldPath direct(s.A, s.reach, p0, v0, p1, v1, s.up, s.g);
  const WindUpProblem w = wind_up_problem(s, p0, v0, p1, v1);
  const double a_max = kPump * s.g;
  // A continuous swing caught at flight speed whose way straight to its contact pose is over
  // sooner than a key-based swing may be (QualityLimits::min_swing_fraction of the pendulum's
  // half period) swings through: its reaching hand had under half a second to the hold.
  const double least = 0.75 * kPi * std::sqrt(s.reach / s.g);
  const bool hurried = !s.fly && s.caught && direct.duration() < least;
  // One whose hold lies off the plane it came in (15 degrees or more) swings on in that plane
  // first: straight to its end the way bent out of the plane at once, a pop at the catch.
  const bool turned = s.caught && w.moving && glm::dot(w.e, s.travel_dir) < std::cos(15.0 * kPi / 180.0);
  auto build = [&](const WindUp& wu) {
    std::vector<HoldPath> pieces;
    Vec3 from = p0, vel = v0;
    for (const double t : wu.turns) {
      const Vec3 turn = w.point(t);
      pieces.emplace_back(s.A, s.reach, from, vel, turn, Vec3{0.0}, s.up, s.g);
      from = turn, vel = Vec3{0.0};
    }
    // A last half swing over more than half a turn (to a contact pose above the hold, two reaches
    // up a climb) goes by way of the bottom, not the short way over the top: split there, at the
    // speed its energy gives.
    const double a = wu.turns.empty() ? w.phi0 : wu.turns.back();
    if ((!wu.turns.empty() || !w.moving) && std::abs(w.phi1 - a) > 0.9 * kPi) {
      const double mid = (a < 0.0) != (w.phi1 < 0.0) ? 0.0 : 0.5 * (a + w.phi1);
      const double E = wu.turns.empty() ? w.e0 : -s.g * s.reach * std::cos(a);
      const double P = (w.e1 - E) / (s.reach * std::abs(w.phi1 - a));
      const double kin = E + P * s.reach * std::abs(mid - a) + s.g * s.reach * std::cos(mid);
      const Vec3 tangent = (w.phi1 > a ? 1.0 : -1.0) * (std::cos(mid) * w.e - std::sin(mid) * w.down);
      const Vec3 vm = std::sqrt(std::max(2.0 * kin, 0.04)) * tangent;
      pieces.emplace_back(s.A, s.reach, from, vel, w.point(mid), vm, s.up, s.g);
      from = w.point(mid), vel = vm;
    }
    pieces.emplace_back(s.A, s.reach, from, vel, p1, v1, s.up, s.g);
    return HoldPath(std::move(pieces));
  };
  const bool direct_ok = std::abs(w.e1 - w.e0) <= a_max * direct.length();
  // From rest more than half a turn round (a start above the hold, where a climbing contact
  // pose of two reaches left it): by way of the bottom, not the short way over the top.
  const bool over_top = !w.moving && std::abs(w.phi1 - w.phi0) > 0.9 * kPi;
  if (direct_ok && !hurried && !turned) {
    if (over_top) s.hold.emplace(build(WindUp{}));
    else s.hold.emplace(std::move(direct));
    return;
  }
  const Vec3 n0 = safe_normalize(p0 - s.A, s.down), n1 = safe_normalize(p1 - s.A, s.down);
  const Vec3 u0 = v0 - glm::dot(v0, n0) * n0, u1 = v1 - glm::dot(v1, n1) * n1;
  double best = 0.0;
  std::optional<WindUp> plan = plan_wind_up(w, a_max, best);
  // A swing-through still over too soon swings through once more, within the cap.
  while (plan && hurried && build(*plan).duration() < least &&
         static_cast<int>(plan->turns.size()) < kMaxHalfSwings) {
    double b = 0.0;
    std::optional<WindUp> more = plan_wind_up(w, a_max, b, 48, static_cast<int>(plan->turns.size()) + 1);
    if (!more) break;
    plan = more;
  }
  if (!plan && direct_ok) {  // a swing-through that cannot be made: straight there after all
    s.hold.emplace(std::move(direct));
    return;
  }
  if (!plan) {
    const double gap = glm::length(s.B - s.A);
    const double climb = std::asin(std::clamp(glm::dot(s.B - s.A, s.up) / std::max(gap, 1e-9), -1.0, 1.0)) * 180.0 / kPi;
    char buf[600];
    if (s.fly) {
      const double need = glm::length(u1);
      const double had = std::isfinite(best) ? std::sqrt(std::max(0.0, 2.0 * (best - (w.e1 - 0.5 * need * need)))) : 0.0;
      std::snprintf(buf, sizeof buf,
                    "swing %zu: the leap from handhold %lld to %lld (%.2f m, %+.0f degrees) needs %.2f m/s at release "
                    "(%.0f degrees ahead of the hold); coming in at %.2f m/s, a wind-up of up to %d half swings round "
                    "the hold with the legs pumping at most %.1f g gives %.2f m/s there, and no release from 5 to "
                    "85 degrees does better; put a hold between them, move them closer or less steep, or come into "
                    "the leap at speed",
                    in.swing.index, static_cast<long long>(s.from), static_cast<long long>(s.to), gap, climb, need,
                    w.phi1 * 180.0 / kPi, glm::length(u0), kMaxHalfSwings, kPump, had);
    } else {
      std::snprintf(buf, sizeof buf,
                    "swing %zu: caught at %.2f m/s, the body cannot come to rest at its contact pose between "
                    "handholds %lld and %lld (%.2f m apart) within %d half swings braking at most %.1f g; make the "
                    "swing ricochetal, or move the next hold",
                    in.swing.index, glm::length(u0), static_cast<long long>(s.from), static_cast<long long>(s.to), gap,
                    kMaxHalfSwings, kPump);
    }
    throw InvalidArgument(buf);
  }
  s.hold.emplace(build(*plan));
  s.half_swings = static_cast<int>(plan->turns.size());
}
// --- end

// The plan of a flight swing; throws InvalidArgument with the reason when it cannot be flown.
// With `physics`, the way round the hold and the release come from simulate_leap.
Swing3 make_swing(const SwingInput& in, const PhysicsSettings* physics = nullptr) {
  const Scene& scene = *in.scene;
  Swing3 s;
  s.scene = &scene;
  s.rig = in.rig;
  s.lead = in.swing.leading;
  s.locked = other(s.lead);
  s.from = in.swing.from;
  s.to = in.swing.to;
  s.A = scene.handhold(s.from).position;
  s.B = scene.handhold(s.to).position;
  s.reach = in.rig->params.arm_length;
  s.g = glm::length(scene.world.gravity);
  s.down = s.g > 0 ? scene.world.gravity / s.g : Vec3{0, 0, -1};
  s.up = -s.down;
  s.fly = in.swing.gait != Gait::Continuous;
  s.caught = in.incoming.caught;
  {
    Vec3 h = s.B - s.A;
    h -= glm::dot(h, s.up) * s.up;
    s.travel_dir = safe_normalize(h, detail::any_perpendicular(s.up));
  }
  const double gap = glm::length(s.B - s.A);
  const Vec3 p0 = in.incoming.body;
  const Vec3 v0 = in.incoming.caught || physics ? in.incoming.body_velocity : Vec3{0.0};
  Vec3 p1, v1{0.0};
  if (s.fly) {
    s.flight = plan_flight(s.A, s.B, s.reach, scene.world.gravity);
    // continuous fallback (issue 14): within two reaches the solvers swing it continuously
    // instead (continuous_fallback); beyond them nothing can.
    if (!s.flight)
      throw InvalidArgument("swing " + std::to_string(in.swing.index) + ": " +
                            no_flight_reason(scene, s.from, s.to, s.reach) +
                            (within_two_reaches(gap, s.reach)
                                 ? std::string("; swing it continuously or move a hold")
                                 : "; and they are more than two reaches (" + fmt2(2.0 * s.reach) +
                                       " m) apart to swing continuously: move a hold or put one between them"));
    // --- wind-up (issue 14): a leap whose planned release no wind-up reaches flies the one nearest it that can.
    s.flight = reachable_flight(s, p0, v0, *s.flight, (physics ? std::max(physics->bias, 0.05) : kPump) * s.g);
    // --- end
    p1 = s.flight->release;
    v1 = s.flight->release_velocity;
  } else {
    if (gap > 2.0 * s.reach * (1.0 + 1e-12))
      throw InvalidArgument("swing " + std::to_string(in.swing.index) + ": handholds " + std::to_string(s.from) +
                            " and " + std::to_string(s.to) + " are " + fmt2(gap) + " m apart, more than two reaches (" +
                            fmt2(2.0 * s.reach) + " m); make the swing ricochetal or re-plan");
    p1 = contact_pose(s.A, s.B, s.reach, s.down, p0 - s.A).body;
  }
  s.physics = physics && s.fly;
  if (s.physics) simulate_leap(s, in, *physics);
  else key_way_round(s, in, p0, v0, p1, v1);  // wind-up (issue 14)
  finish_swing(s, in);
  return s;
}

// The timing, the torso's turn and the hands of a swing whose way round the hold and flight are
// set (make_swing, or the blend of two: blend_flight).
void finish_swing(Swing3& s, const SwingInput& in) {
  s.t_release = s.hold->duration();
  s.duration = s.t_release + (s.flight ? s.flight->duration : 0.0);
  // wind-up (issue 14): the reach over the last half swing, and over at least the least time a
  // key-based swing may take (QualityLimits::min_swing_fraction of the half period).
  s.reach_start = std::max(0.0, std::min(s.hold->last_piece_start(),
                                         s.duration - 0.75 * kPi * std::sqrt(s.reach / std::max(s.g, 1e-9))));
  if (!std::isfinite(s.duration) || !(s.duration > 0.0))
    throw InvalidArgument("swing " + std::to_string(in.swing.index) + " has no finite timing");
  s.reach_end = s.flight ? s.duration - kReachEarly * s.flight->duration : s.duration;

  // Orientation: from the incoming torso to, at the end, hanging from B by the leading hand
  // (flight) or between the two arms (continuous), the shoulder line across the holds.
  s.up0 = safe_normalize(in.incoming.orientation * Vec3{0, 0, 1}, s.up);
  const Vec3 n0 = hang_up(s.A, s.hold->start(), s.up);
  s.tilt0 = detail::rotation_between(n0, s.up0);
  Vec3 end_body = s.flight ? s.flight->catch_point : s.hold->end();
  if (s.flight) {
    s.up1 = hang_up(s.B, end_body, s.up);
  } else {
    const Vec3 arm1 = safe_normalize(s.A - end_body, s.up);
    const Vec3 sum = arm1 + safe_normalize(s.B - end_body, s.up);
    s.up1 = safe_normalize(sum, arm1);
    s.tilt1 = detail::rotation_between(hang_up(s.A, end_body, s.up), s.up1);
  }
  Vec3 travel = s.B - s.A;
  travel -= glm::dot(travel, s.up) * s.up;
  s.travel = safe_normalize(travel, detail::any_perpendicular(s.up));
  const Vec3 w = glm::cross(s.down, s.travel);
  s.mean_axis = safe_normalize(s.up0 + s.up1, s.up0);
  s.mean_ref = safe_normalize(w - glm::dot(w, s.mean_axis) * s.mean_axis, detail::any_perpendicular(s.mean_axis));
  const Vec3 right0 = in.incoming.orientation * Vec3{1, 0, 0};
  Vec3 across = s.lead == Hand::Left ? s.A - s.B : s.B - s.A;
  across -= glm::dot(across, s.up1) * s.up1;
  s.psi0 = yaw_of(right0, s.up0, detail::carried_reference(s.mean_axis, s.mean_ref, s.up0));
  const double psi1 =
      glm::length(across) > 1e-6
          ? yaw_of(glm::normalize(across), s.up1, detail::carried_reference(s.mean_axis, s.mean_ref, s.up1))
          : s.psi0 + kPi;
  const double short_way = detail::wrap_angle(psi1 - s.psi0);
  s.dpsi = short_way;
  if (std::abs(short_way) > 0.75 * kPi) {
    // A half turn: the way that has the chest face the travel mid-swing.
    const double long_way = short_way > 0 ? short_way - 2 * kPi : short_way + 2 * kPi;
    auto chest_forward = [&](double d) {
      Swing3 q = s;
      q.dpsi = d;
      return glm::dot(orientation_at(q, 0.5 * s.duration) * Vec3{0, 1, 0}, s.travel);
    };
    s.dpsi = chest_forward(short_way) >= chest_forward(long_way) ? short_way : long_way;
  }

  // Hands.
  s.lead_in = in.incoming.hands[static_cast<std::size_t>(s.lead)];
  s.hand_start = s.lead_in.position;
  const Quat o0 = orientation_at(s, 0.0);
  s.lead_l0 = glm::inverse(o0) * (s.hand_start - s.hold->start());
  const double side = s.lead == Hand::Left ? -1.0 : 1.0, tside = -side;
  s.lead_mid = s.reach * Vec3{side * 0.16, 0.47, -0.2};
  s.lead_hang = in.rig->rest_position[index(shoulder_joint(s.lead))] +  // wind-up (issue 14)
                0.85 * (in.rig->params.upper_arm_length + in.rig->params.forearm_length) *
                    glm::normalize(Vec3{side * 0.3, -0.25, -1.0});
  const double arm = in.rig->params.upper_arm_length + in.rig->params.forearm_length;
  const Vec3 trail_sh = in.rig->rest_position[index(shoulder_joint(s.locked))];
  s.trail_rest = trail_sh + 0.85 * arm * glm::normalize(Vec3{tside * 0.3, -0.25, -1.0});
  // Nearly straight but short of the soft reach (Rig::soft_reach_start): the rig poses a
  // folded arm's elbow, and an arm near full reach, differently for a released arm (the flight)
  // and a reaching one (the next swing), and the shoulder stepped at the catch.
  s.trail_ready = trail_sh + 0.85 * arm * glm::normalize(Vec3{tside * 0.25, 0.6, -0.8});
  if (s.flight) {
    s.trail_l0 = glm::inverse(orientation_at(s, s.t_release)) * (s.A - s.flight->release);
    s.trail_reach0 = glm::length(s.trail_l0 - trail_sh);
    // The released arm. A flight of kTrailTime or more swings it all the way, to rest against the
    // torso at the catch; a shorter one part of the way (all of it in 0.3 s passed 6 m/s). Under
    // kCarryNone it comes to rest less and less, and under kCarryFull it swings on at kCarrySpeed
    // into the next swing's reach: brought to rest at the catch of a 0.1 s flight, the reach after
    // it had the whole way round the shoulder to make in one swing (8 m/s against the torso; at
    // 4 m/s carried, 6 m/s mid-reach; at 6 m/s the released hand itself passed 6 m/s).
    const double Tf = s.flight->duration;
    auto way_at = [&](double part) { return round_shoulder(trail_sh, s.trail_l0, s.trail_rest, s.trail_ready, part); };
    constexpr double dw = 1e-4;
    s.trail_carry = 1.0 - smoothstep((Tf - kCarryFull) / (kCarryNone - kCarryFull));
    const double rest_way = std::min(1.0, Tf / kTrailTime);
    s.trail_way = rest_way;
    if (s.trail_carry > 0.0) {
      const double pace = glm::length(way_at(dw) - way_at(0.0)) / dw;  // m per unit of way
      const double carry_way = std::min(rest_way, kCarrySpeed * Tf / (2.0 * std::max(pace, 1e-6)));
      s.trail_way = (1.0 - s.trail_carry) * rest_way + s.trail_carry * carry_way;
      const Vec3 tangent = (way_at(s.trail_way) - way_at(s.trail_way - dw)) / dw;
      s.trail_v1 = tangent * (s.trail_way * s.trail_carry * 2.0 / Tf);
    }
  }
  // The reach after a short flight starts at the released arm's pace (trail_v1 of that flight).
  const Vec3 v_in = s.caught ? s.lead_in.swing_velocity : Vec3{0.0};
  if (v_in != Vec3{0.0}) {
    const double rc = reach_clock(s, s.reach_end);
    const Vec3 toB = s.B - s.hold->start();  // lead_target's end of the way at the start
    const double dist = glm::length(toB);
    const Vec3 reachB = glm::inverse(o0) * (toB * (dist > s.reach ? s.reach / dist : 1.0));
    const Vec3 lead_sh = in.rig->rest_position[index(shoulder_joint(s.lead))];
    const Vec3 arm0 = safe_normalize(s.lead_l0 - lead_sh, Vec3{0, 0, 1});
    const Vec3 sideways = v_in - glm::dot(v_in, arm0) * arm0;
    if (glm::length(sideways) > 1e-6) s.lead_leave = glm::normalize(sideways);
    constexpr int kArc = 64;
    s.lead_arc.assign(kArc + 1, 0.0);
    // The way as the hand goes it: within the arm's length of the shoulder.
    auto reached = [&](double part) {
      const Vec3 d = round_shoulder(lead_sh, s.lead_l0, s.lead_mid, reachB, part, s.lead_leave) - lead_sh;
      const double len = glm::length(d);
      return len > arm ? lead_sh + d * (arm / len) : lead_sh + d;
    };
    Vec3 prev = reached(0.0);
    for (int i = 1; i <= kArc; ++i) {
      const Vec3 p = reached(static_cast<double>(i) / kArc);
      s.lead_arc[i] = s.lead_arc[i - 1] + glm::length(p - prev);
      prev = p;
    }
    const double length = s.lead_arc.back();
    if (length > 1e-9) {
      for (double& a : s.lead_arc) a /= length;
      const Vec3 d0 = safe_normalize(reached(1e-4) - reached(0.0), s.lead_leave);
      s.lead_a = std::clamp(rc * glm::dot(v_in, d0) / length, 0.0, 3.0);
      s.lead_dv = v_in - d0 * (s.lead_a * length / rc);
    } else {
      s.lead_arc.clear();
    }
  }
  if (!s.flight) {
    std::array<Vec3, 2> holds;
    holds[static_cast<std::size_t>(s.locked)] = s.A;
    holds[static_cast<std::size_t>(s.lead)] = s.B;
    s.handover = !holds_both(*s.rig, s.hold->end(), orientation_at(s, s.duration), holds, s.locked);
  }
}

// The physics solver's leap. The body swings on a rod round A at the solver's fixed step, a
// tangential push (the legs' pumping, at most `bias` g) drawing its energy towards the one the
// planned tangent flight releases with, and the part of its motion out of the holds' vertical
// plane damped. At every step the free flight from the body's state is shot forward (the exact
// parabola of the three masses' centre, the hands light beside the body) and the body lets go
// at the first step whose flight comes within one reach of B: the flight touches B's circle,
// the tangent flight found on the simulation itself. The catch is the first moment within reach;
// the arm takes up any velocity along it. A swing that turns back short of it swings back and
// forward again (max_retries + 1 backswings, the release no later than 85 degrees ahead); one
// that runs out of backswings is a failure naming the speed the leap needs and the speed it had.
void simulate_leap(Swing3& s, const SwingInput& in, const PhysicsSettings& ps) {
  const double dt = ps.time_step, r = s.reach, g = s.g;
  const Vec3 gravity = s.g * s.down;
  const FlightArc& plan = *s.flight;
  // A little over the tangent flight's energy (5% of its kinetic part): with exactly that much the
  // flight would touch B's circle at one instant only, between two steps.
  const double e_target = 0.525 * glm::dot(plan.release_velocity, plan.release_velocity) + g * glm::dot(plan.release, s.up);
  const Vec3 w = glm::normalize(glm::cross(s.down, s.travel_dir));
  const double a_max = std::max(ps.bias, 0.05) * g;
  // The arm eases to one reach over arm_extension_time from where the last grasp left it (a
  // physics grasp catches the body short of or beyond a reach), as the physics solver's does.
  Vec3 x = in.incoming.body;
  const double l0 = glm::length(x - s.A);
  // --- physics grasp (S): and no harder than half a g (a smoothstep over T peaks at 6 d / T^2):
  // a catch at the flight's closest approach leaves the arm up to kTangentSlack short.
  const double rod_time = std::max(ps.arm_extension_time, std::sqrt(6.0 * std::abs(l0 - r) / std::max(0.5 * g, 1.0)));
  auto rod = [&](double t) { return r + (l0 - r) * (1.0 - smoothstep(t / rod_time)); };
  // --- end
  Vec3 v = in.incoming.body_velocity;
  auto tangential = [&](const Vec3& u) {
    const Vec3 n = glm::normalize(x - s.A);
    return u - glm::dot(u, n) * n;
  };
  v = tangential(v);
  auto phase = [&](const Vec3& p) {
    const Vec3 d = p - s.A;
    return std::atan2(glm::dot(d, s.travel_dir), glm::dot(d, s.down));
  };
  // Closest approach of the flight from (p, u) to B: coarse samples, then refined.
  auto flight_to = [&](const Vec3& p, const Vec3& u, double& t_at) {
    auto dist = [&](double t) { return glm::length(p + u * t + 0.5 * t * t * gravity - s.B); };
    const double t_end = 2.0 * (std::max(glm::dot(u, s.up), 0.0) / g) + 2.0;
    double best = dist(0.0), bt = 0.0;
    for (int i = 1; i <= 80; ++i) {
      const double t = t_end * i / 80;
      const double d = dist(t);
      if (d < best) best = d, bt = t;
    }
    double lo = std::max(0.0, bt - t_end / 80), hi = bt + t_end / 80;
    for (int k = 0; k < 60; ++k) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      if (dist(m1) < dist(m2)) hi = m2;
      else lo = m1;
    }
    t_at = 0.5 * (lo + hi);
    return dist(t_at);
  };
  std::vector<Vec3> path{x};
  double speed_at_plan = -1.0, best_speed = 0.0;
  // --- physics grasp (S): releases whose flight passes deeper within reach than kTangentSlack
  // (no tangent catch: the arm would take up the velocity along it) are let by; the one nearest
  // a tangent one and the speed along the arm it would have been caught at, for the diagnostic.
  double deep_closest = -1.0, deep_radial = 0.0, deep_phase_lo = 0.0, deep_phase_hi = 0.0;
  // A forward pass that had the energy it aimed for and still flew past the reach (or only
  // deeper than kTangentSlack within it) aims that much higher (lower) on the next: the planned
  // flight is the centre's, the swing's is the rod's, and they part by centimetres. Each pass
  // moves the aim by at most a tenth of the flight's kinetic energy.
  double aim = 0.0, pass_closest = -1.0, pass_energy = -1e300;
  const double aim_step = 0.05 * glm::dot(plan.release_velocity, plan.release_velocity);
  // --- end
  bool was_forward = false;
  int turns = 0;
  const double max_time = 12.0;
  for (double t = 0.0; t < max_time; t += dt) {
    const double ph = phase(x);
    const double speed = glm::length(v);
    if (ph >= plan.release_phase && speed_at_plan < 0.0) speed_at_plan = speed;
    if (ph > 0.0) best_speed = std::max(best_speed, speed);
    const double forward = glm::dot(v, s.travel_dir);
    if (ph > 5.0 * kPi / 180.0 && ph <= 85.0 * kPi / 180.0 && forward > 0.0) {
      double t_min = 0.0;
      // --- physics grasp (S): a tangent catch. The body lets go where its flight's closest
      // approach to B is within reach by at most kTangentSlack (the step's discreteness: from one
      // step to the next a fast body's closest approach moves by a centimetre or more) and is
      // caught there, moving across the arm: the arm takes up nothing and straightens from there.
      // Caught at the first moment within reach instead, the arm took up 0.6-0.75 m/s along it on
      // climbing leaps (the first step within reach passed 1-2 cm inside) and 1.5-1.9 m/s on steep
      // descents (their first release at 5 degrees already flew 0.1-0.3 m inside): velocity jumps
      // across the catch of that size.
      const double closest = flight_to(x, v, t_min);
      if (t_min > 0.05) {  // physics grasp (S): the pass's closest flight and highest energy
        if (pass_closest < 0.0 || std::abs(closest - (r - 0.5 * kTangentSlack)) < std::abs(pass_closest - (r - 0.5 * kTangentSlack)))
          pass_closest = closest;
        pass_energy = std::max(pass_energy, 0.5 * speed * speed + g * glm::dot(x, s.up));
      }
      if (closest <= r && t_min > 0.05 && closest < r - kTangentSlack) {
        if (deep_closest < 0.0) deep_phase_lo = ph;
        deep_phase_hi = ph;
        if (deep_closest < 0.0 || closest > deep_closest) {
          deep_closest = closest;
          // The flight's speed along the arm where it first comes within reach.
          auto dist = [&](double tt) { return glm::length(x + v * tt + 0.5 * tt * tt * gravity - s.B); };
          double lo = 0.0, hi = t_min;
          for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) {
            const double m = 0.5 * (lo + hi);
            if (dist(m) > r) lo = m;
            else hi = m;
          }
          const Vec3 pc = x + v * hi + 0.5 * hi * hi * gravity, vc = v + hi * gravity;
          deep_radial = -glm::dot(vc, safe_normalize(pc - s.B, s.up));
        }
      }
      if (closest <= r && t_min > 0.05 && closest >= r - kTangentSlack) {
        const double hi = t_min;
        // --- end
        FlightArc f = plan;
        f.release = x;
        f.release_velocity = v;
        f.release_phase = ph;
        f.duration = hi;
        f.catch_point = f.position(hi);
        f.catch_velocity = f.velocity(hi);
        const Vec3 dc = f.catch_point - s.B;
        f.catch_phase = std::atan2(glm::dot(dc, s.travel_dir), glm::dot(dc, s.down));
        s.flight = f;
        s.hold.emplace(s.A, r, std::move(path), dt);
        return;
      }
    }
    // A forward swing that turns back short of the flight: back and forward again, pumping both
    // ways (a gibbon from rest swings up over a backswing or two), at most max_retries + 1 times.
    if (forward <= 0.0 && was_forward) {
      // --- physics grasp (S): the aim of the next pass
      if (pass_closest >= 0.0 && pass_energy >= e_target + aim - aim_step) {
        if (pass_closest > r) aim += std::min(aim_step, g * (pass_closest - r));
        else if (pass_closest < r - kTangentSlack) aim -= std::min(aim_step, g * (r - kTangentSlack - pass_closest));
      }
      pass_closest = -1.0;
      pass_energy = -1e300;
      // --- end
      if (++turns > ps.max_retries + 1) break;
      speed_at_plan = -1.0;
    }
    if (t > 0.05 && (forward > 0.0) != was_forward) ++s.half_swings;  // wind-up (issue 14)
    was_forward = forward > 0.0;
    // One step: gravity and the push along the motion, the motion out of the plane damped.
    const double e = 0.5 * glm::dot(v, v) + g * glm::dot(x, s.up);
    Vec3 dir = speed > 0.05 ? v / speed : safe_normalize(tangential(s.travel_dir), s.travel_dir);
    // --- wind-up (issue 14): swinging back, no more energy than turns below kMaxTurn (more took
    // the body over the hold behind it: loop-arounds in a third of the wide sweep's leaps).
    const double e_back = g * (glm::dot(s.A, s.up) - r * std::cos(kMaxTurn));
    const double goal = forward > 0.0 ? e_target + aim : std::min(e_target + aim, e_back);  // aim: physics grasp (S)
    const double push = std::clamp(8.0 * (goal - e) / std::max(speed, 0.5), -a_max, a_max);
    // --- end
    const double off = glm::dot(x - s.A, w), off_v = glm::dot(v, w);
    Vec3 a = gravity + push * dir - (ps.lateral_damping * off_v + 20.0 * off) * w;
    v = tangential(v + dt * a);
    const Vec3 next = s.A + rod(t + dt) * safe_normalize(x + dt * v - s.A, s.down);
    v = (next - x) / dt;  // the rod's own lengthening included, so the path's velocity is the body's
    x = next;
    path.push_back(x);
  }
  // --- physics grasp (S): a leap that came within reach only on flights too deep for a tangent
  // catch says so, with the numbers.
  if (deep_closest >= 0.0) {
    char deep[600];
    std::snprintf(deep, sizeof deep,
                  "swing %zu (physics): the leap from handhold %lld to %lld (%.2f m, %+.0f degrees) comes in too "
                  "fast for a tangent catch: released from %.0f to %.0f degrees ahead of the hold its flight passes "
                  "at best %.2f m from handhold %lld (a tangent catch needs %.2f-%.2f m), and a catch there would "
                  "take up %.2f m/s along the arm; the swing came in at %.2f m/s and braking at most %.2f g (PhysicsSettings.bias) did not "
                  "bring it down to a flight that touches the reach; move the holds, or use the key-based solver",
                  in.swing.index, static_cast<long long>(s.from), static_cast<long long>(s.to),
                  glm::length(s.B - s.A),
                  std::asin(std::clamp(glm::dot(s.B - s.A, s.up) / std::max(glm::length(s.B - s.A), 1e-12), -1.0, 1.0)) * 180.0 / kPi,
                  deep_phase_lo * 180.0 / kPi, deep_phase_hi * 180.0 / kPi, deep_closest,
                  static_cast<long long>(s.to), r - kTangentSlack, r, deep_radial, glm::length(in.incoming.body_velocity), a_max / g);
    throw InvalidArgument(deep);
  }
  // --- end
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "swing %zu (physics): the leap from handhold %lld to %lld (%.2f m) needs %.2f m/s at release "
                "(%.0f degrees ahead of the hold); the swing had %.2f m/s there (%.2f m/s at most) with the legs "
                "pumping at most %.2f g (PhysicsSettings.bias); raise bias, move the holds closer, or use the "
                "key-based solver",
                in.swing.index, static_cast<long long>(s.from), static_cast<long long>(s.to),
                glm::length(s.B - s.A), plan.speed(), plan.release_phase * 180.0 / kPi,
                std::max(speed_at_plan, 0.0), best_speed, a_max / g);
  throw InvalidArgument(buf);
}

double body_energy(const Scene& sc, double mass, const Vec3& pos, const Vec3& vel) {
  return 0.5 * mass * glm::dot(vel, vel) - mass * glm::dot(sc.world.gravity, pos);
}

}  // namespace

SwingResult failed_at_start(const SwingInput& in, std::string message) {
  SwingResult r;
  std::array<Vec3, 2> targets;
  const auto L = static_cast<std::size_t>(other(in.swing.leading)), F = static_cast<std::size_t>(in.swing.leading);
  targets[L] = in.scene->handhold(in.swing.from).position;
  targets[F] = in.incoming.hands[F].position;
  r.end_pose = pose_rig(*in.rig, in.incoming.body, in.incoming.orientation, targets, other(in.swing.leading));
  grip(r.end_pose, other(in.swing.leading), in.swing.from, targets[L]);
  r.outgoing = in.incoming;
  r.diagnostics.message = std::move(message);
  r.diagnostics.gait = in.swing.gait == Gait::Ricochetal ? Gait::Ricochetal : Gait::Continuous;  // issue 14
  return r;
}

bool flight_swing_applies(const SwingInput& in) {
  return in.scene && in.rig && (in.swing.gait == Gait::Ricochetal || in.incoming.caught);
}

namespace {
SwingResult solve_swing(const SwingInput& in, const PhysicsSettings* physics);
SwingResult run_swing(const Swing3& s, const SwingInput& in);
}  // namespace

SwingResult solve_flight_swing(const SwingInput& in, const KeyframeSettings& /*settings*/) {
  return solve_swing(in, nullptr);
}

SwingResult solve_flight_physics(const SwingInput& in, const PhysicsSettings& settings) {
  return solve_swing(in, &settings);
}

namespace {
SwingResult solve_swing(const SwingInput& in, const PhysicsSettings* physics) {
  Swing3 s;
  try {
    s = make_swing(in, physics);
  } catch (const InvalidArgument& e) {
    return failed_at_start(in, e.what());
  }
  return run_swing(s, in);
}

SwingResult run_swing(const Swing3& s, const SwingInput& in) {
  SwingResult r;
  r.duration = s.duration;
  const double dt = 1.0 / in.sample_rate;
  double err = 0.0;
  auto track = [&](const RigPose& p, double t) {
    if (t <= s.t_release && (s.flight || handover_weight(t, s.duration, s.handover) <= 0.0))
      err = std::max(err, glm::length(p.position[index(hand_joint(s.locked))] - s.A));
    if (t <= s.t_release && !s.physics) err = std::max(err, std::abs(glm::length(p.body() - s.A) - s.reach));
  };
  for (std::size_t i = 0;; ++i) {
    const double t = in.first_sample + static_cast<double>(i) * dt;
    if (t >= s.duration - 1e-12) break;
    r.times.push_back(t);
    r.poses.push_back(pose_of(s, t, in));
    track(r.poses.back(), t);
  }
  r.end_pose = pose_of(s, s.duration, in);
  err = std::max(err, glm::length(r.end_pose.position[index(hand_joint(s.lead))] - s.B));
  const double arm_end = glm::length(r.end_pose.body() - (s.flight ? s.B : s.A)) - s.reach;
  // A physics catch may take the body a hair within reach (kCatchSlack); the next swing's arm
  // eases to a reach from there.
  err = std::max(err, s.physics ? std::max(0.0, arm_end) : std::abs(arm_end));

  SwingState& out = r.outgoing;
  out.body = r.end_pose.body();
  out.orientation = orientation_at(s, s.duration);
  {
    const double h = 1e-4;
    const Quat qa = orientation_at(s, s.duration - h), qb = out.orientation;
    Quat d = qb * glm::inverse(qa);
    if (d.w < 0) d = -d;
    const double angle = 2.0 * std::acos(std::clamp(d.w, -1.0, 1.0));
    const Vec3 axis = safe_normalize(Vec3{d.x, d.y, d.z}, Vec3{0, 0, 1});
    out.angular_velocity = angle / h * axis;
  }
  const auto L = static_cast<std::size_t>(s.locked), F = static_cast<std::size_t>(s.lead);
  if (s.flight) {
    // The arm to B takes up the velocity's part along it (none for a tangent catch).
    const Vec3 n = glm::normalize(out.body - s.B);
    out.body_velocity = s.flight->catch_velocity - glm::dot(s.flight->catch_velocity, n) * n;
    out.caught = true;
    out.hands[L] = HandState{r.end_pose.position[index(hand_joint(s.locked))], -1, 1.0};
    out.hands[L].swing_velocity = s.trail_v1;
    r.diagnostics.release_time = s.t_release;
    r.diagnostics.flight_time = s.flight->duration;
    r.diagnostics.release_phase = s.flight->release_phase;
  } else {
    out.body_velocity = Vec3{0.0};
    out.caught = false;
    out.hands[L] = HandState{s.A, s.from, s.handover ? 0.0 : 1.0};
  }
  out.hands[F] = HandState{s.B, s.to};
  SwingDiagnostics& d = r.diagnostics;
  d.half_swings = s.half_swings;  // wind-up (issue 14)
  d.gait = s.fly ? Gait::Ricochetal : Gait::Continuous;  // continuous fallback (issue 14)
  d.reached = err < 1e-6;
  d.max_constraint_error = err;
  const double m = in.rig->params.mass;
  d.energy_start = body_energy(*in.scene, m, in.incoming.body, in.incoming.caught ? in.incoming.body_velocity : Vec3{0.0});
  d.energy_end = body_energy(*in.scene, m, out.body, out.body_velocity);
  if (!d.reached) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "swing %zu (ricochetal): constraint error %.3g m", in.swing.index, err);
    d.message = buf;
  }
  return r;
}

}  // namespace

// ---- The blend of a ricochetal swing (BlendSolver's flight block) --------------------------
// The two solvers let go at different phases (key-based at the planned 45 degrees, physics where
// its shooting found a flight to B) and fly different parabolas. A blend of two parabolas is no
// parabola, and its hand would miss the hold: so the blend lets go at the weight-mixed release
// phase and flies the exact tangent flight from there (tangent_flight), itself ballistic, caught
// on B's circle with the hand on the hold. Before the release the way round the hold is the two
// solvers' ways mixed frame by frame (each read at the same phase of its own, the blend lasting
// the weight-mixed time), eased over its last part onto that flight's release point and velocity.
namespace {

// The quintic Hermite pair with zero first and second derivatives at both ends but the velocity
// basis' slope of 1 at s = 1: a correction that starts without a jerk and ends on a velocity.
double ease_position(double s) { return s * s * s * (10.0 + s * (-15.0 + 6.0 * s)); }
double ease_velocity(double s) { return s * s * s * (-4.0 + s * (7.0 - 3.0 * s)); }

// The tangent flight nearest `theta` (within 20 degrees) at least kMinFlight long.
std::optional<FlightArc> flight_near(const Swing3& s, const Vec3& gravity, double theta) {
  constexpr double kMinFlight = 0.1, step = 0.1 * kPi / 180.0;
  for (int i = 0; i <= 400; ++i) {
    const double t = theta + (i % 2 == 1 ? 1.0 : -1.0) * ((i + 1) / 2) * step;
    auto arc = tangent_flight(s.A, s.B, s.reach, gravity, t);
    if (arc && arc->duration >= kMinFlight) return arc;
  }
  return std::nullopt;
}

// The physics way's last turn from backwards to forwards after a real backswing (the body back
// a tenth of a reach from the farthest it had come, and that far ahead of its start), s; 0: none.
// Before it the physics pumps, and the key-based way (which swings straight to its release) is
// blended with the physics from there on; before, the blend is the physics' pumping.
double last_turn(const Swing3& p, double dt) {
  const double T = p.hold->duration();
  const auto n = static_cast<std::size_t>(std::floor(T / dt));
  if (n < 3) return 0.0;
  std::vector<double> f(n + 1);
  for (std::size_t i = 0; i <= n; ++i) f[i] = glm::dot(p.hold->position(static_cast<double>(i) * dt), p.travel_dir);
  const double back = 0.1 * p.reach;
  std::vector<double> ahead(n + 1);
  for (std::size_t i = 0; i <= n; ++i) ahead[i] = std::max(i > 0 ? ahead[i - 1] : -1e300, f[i]);
  for (std::size_t i = n; i >= 2; --i)
    if (f[i - 1] - f[i - 2] <= 0.0 && f[i] - f[i - 1] > 0.0 && ahead[i - 1] - f[i - 1] >= back &&
        ahead[i - 1] - f[0] >= back)
      return static_cast<double>(i - 1) * dt;
  return 0.0;
}

}  // namespace

SwingResult solve_flight_blend(const SwingInput& in, const PhysicsSettings& physics, double w) {
  Swing3 k, p;
  try {
    k = make_swing(in, nullptr);
  } catch (const InvalidArgument& e) {
    return failed_at_start(in, e.what());
  }
  try {
    p = make_swing(in, &physics);
  } catch (const InvalidArgument& e) {
    return failed_at_start(in, e.what());  // a leap the physics cannot make fails every blend
  }
  if (!k.flight || !p.flight) return run_swing(w < 0.5 ? k : p, in);
  const Vec3 gravity = k.g * k.down;
  const std::optional<FlightArc> fw =
      flight_near(k, gravity, (1.0 - w) * k.flight->release_phase + w * p.flight->release_phase);
  if (!fw) return run_swing(w < 0.5 ? k : p, in);

  const double Tk = k.hold->duration(), Tp = p.hold->duration();
  const double T0 = last_turn(p, physics.time_step);
  // --- wind-up (issue 14): a key-based way that winds up (its last half swing from Tk0 on)
  // mixes its half swings with the physics' pumping before both last turns, each read at the
  // same fraction of its own, and its last half swing with the physics' after them.
  const double Tk0 = k.hold->last_piece_start();
  const double Tpre = Tk0 > 0.0 ? (1.0 - w) * Tk0 + w * T0 : T0;
  const double T = Tk0 > 0.0 ? Tpre + (1.0 - w) * (Tk - Tk0) + w * (Tp - T0) : T0 + (1.0 - w) * Tk + w * (Tp - T0);
  // --- end
  const Vec3 A = k.A;
  const double pump_ramp = std::min(0.4, T0);
  // The two ways mixed at blend time t: each read at the same phase of its own after the
  // physics' last turn; before it the physics' pumping (the key-based side easing from it to its
  // start over the last pump_ramp), the body put back at the mixed distance from the hold.
  auto mixed = [&](double t, double& radius) {
    const double u = t <= Tpre ? 0.0 : T > Tpre ? std::clamp((t - Tpre) / (T - Tpre), 0.0, 1.0) : 1.0;
    Vec3 xp, xk;
    if (Tk0 > 0.0) {  // wind-up (issue 14)
      const double f = t < Tpre ? t / Tpre : 1.0;
      xp = p.hold->position(t < Tpre ? f * T0 : T0 + u * (Tp - T0));
      xk = k.hold->position(t < Tpre ? f * Tk0 : Tk0 + u * (Tk - Tk0));
    } else {
      xp = p.hold->position(t <= T0 ? t : T0 + u * (Tp - T0));
      xk = k.hold->position(u * Tk);
      if (t < T0) xk = glm::mix(xp, xk, pump_ramp > 0.0 ? smoothstep((t - (T0 - pump_ramp)) / pump_ramp) : 1.0);
    }
    radius = (1.0 - w) * glm::length(xk - A) + w * glm::length(xp - A);
    return A + radius * safe_normalize(glm::mix(xk, xp, w) - A, k.down);
  };
  // Eased onto the blended flight's release point and velocity over the last part before it.
  double r_end = 0.0, r_before = 0.0;
  constexpr double h = 1e-5;
  const Vec3 m_end = mixed(T, r_end);
  const Vec3 v_end = (m_end - mixed(T - h, r_before)) / h;
  const Vec3 dp = fw->release - m_end, dv = fw->release_velocity - v_end;
  const double ramp = std::min(0.4, 0.6 * (T - Tpre));
  auto body = [&](double t) {
    double radius = 0.0;
    Vec3 x = mixed(t, radius);
    const double sr = ramp > 0.0 ? std::clamp((t - (T - ramp)) / ramp, 0.0, 1.0) : 1.0;
    if (sr > 0.0) {
      x += ease_position(sr) * dp + ramp * ease_velocity(sr) * dv;
      radius += ease_position(sr) * (k.reach - radius);
    }
    return A + radius * safe_normalize(x - A, k.down);
  };
  const auto n = static_cast<std::size_t>(std::max(2.0, std::ceil(T / 1e-3)));
  const double dt = T / static_cast<double>(n);
  std::vector<Vec3> samples(n + 1);
  for (std::size_t i = 0; i <= n; ++i) samples[i] = i == n ? fw->release : body(static_cast<double>(i) * dt);

  Swing3 s = k;
  s.flight = fw;
  s.hold.emplace(A, k.reach, std::move(samples), dt);
  s.physics = true;  // the mixed way keeps the physics arm's easing to a reach
  finish_swing(s, in);
  return run_swing(s, in);
}
// ---- end blend

}  // namespace brachiate
