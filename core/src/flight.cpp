// Tangent flights between two swing circles (Bertram et al. 1999), in the vertical plane through
// both holds. With x along the holds' horizontal direction and z up, a body released at phase
// theta on the circle of A (radius r) with speed v flies x = r sin(theta) + v cos(theta) t,
// z = -r cos(theta) + v sin(theta) t - g t^2 / 2, and meets the circle of B = (D, H) at phase
// phi moving along it when, with k = (v cos(theta))^2 / g,
//   D + r (sin(phi) - sin(theta)) = k (tan(theta) - tan(phi))
//   H + r (cos(theta) - cos(phi)) = k (tan^2(theta) - tan^2(phi)) / 2.
// Their ratio gives phi for each theta (a root in one variable), then k, v and the time.
#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace brachiate {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kMaxPhase = 85.0 * kPi / 180.0;
constexpr double kMinFlight = 0.1;  // s: shorter is a swing with a hop, not a flight
}  // namespace

double FlightArc::speed() const { return glm::length(release_velocity); }
Vec3 FlightArc::position(double t) const { return release + release_velocity * t + 0.5 * t * t * gravity; }
Vec3 FlightArc::velocity(double t) const { return release_velocity + t * gravity; }

std::optional<FlightArc> tangent_flight(const Vec3& from, const Vec3& to, double reach, const Vec3& gravity,
                                        double theta) {
  const double g = glm::length(gravity);
  if (!(g > 0.0) || !(reach > 0.0) || !(theta > 0.0 && theta <= kMaxPhase)) return std::nullopt;
  const Vec3 down = gravity / g, up = -down;
  const Vec3 span = to - from;
  const double H = glm::dot(span, up);
  const Vec3 horizontal = span - H * up;
  const double D = glm::length(horizontal);
  if (!(D >= 1e-3) || !std::isfinite(D + H)) return std::nullopt;
  const Vec3 e = horizontal / D;
  const double r = reach, st = std::sin(theta), ct = std::cos(theta), tt = std::tan(theta);
  auto chord = [&](double phi) { return D + r * (std::sin(phi) - st); };
  auto F = [&](double phi) { return 2.0 * (H + r * (ct - std::cos(phi))) - (tt + std::tan(phi)) * chord(phi); };
  // Roots of F with the body moving forward (chord > 0) and falling less steeply at the catch
  // than it rose at the release (tan(phi) < tan(theta)); of those, the one nearest the mirror of
  // the release (-theta), which is exact on level holds.
  const double hi = std::min(kMaxPhase, theta - 1e-9);
  constexpr int kSteps = 160;
  double best = std::numeric_limits<double>::quiet_NaN();
  double f0 = F(-kMaxPhase), p0 = -kMaxPhase;
  for (int i = 1; i <= kSteps; ++i) {
    const double p1 = -kMaxPhase + (hi + kMaxPhase) * i / kSteps;
    const double f1 = F(p1);
    if ((f0 <= 0.0) != (f1 <= 0.0) && chord(p0) > 0.0 && chord(p1) > 0.0) {
      double a = p0, b = p1, fa = f0;
      for (int k = 0; k < 200 && b - a > 1e-16; ++k) {
        const double m = 0.5 * (a + b);
        const double fm = F(m);
        if ((fm <= 0.0) == (fa <= 0.0)) a = m, fa = fm;
        else b = m;
      }
      const double root = 0.5 * (a + b);
      if (std::isnan(best) || std::abs(root + theta) < std::abs(best + theta)) best = root;
    }
    f0 = f1, p0 = p1;
  }
  if (std::isnan(best)) return std::nullopt;
  const double phi = best;
  const double X = chord(phi), dtan = tt - std::tan(phi);
  if (!(X > 0.0) || !(dtan > 0.0)) return std::nullopt;
  const double k = X / dtan;
  const double vx = std::sqrt(g * k);
  FlightArc arc;
  arc.from = from, arc.to = to, arc.gravity = gravity, arc.reach = r;
  arc.release_phase = theta, arc.catch_phase = phi;
  arc.release = from + r * (st * e + ct * down);
  arc.release_velocity = (vx / ct) * (ct * e + st * up);
  arc.duration = X / vx;
  arc.catch_point = to + r * (std::sin(phi) * e + std::cos(phi) * down);
  arc.catch_velocity = arc.velocity(arc.duration);
  if (!std::isfinite(arc.duration) || !std::isfinite(glm::length(arc.release_velocity))) return std::nullopt;
  return arc;
}

std::optional<FlightArc> plan_flight(const Vec3& from, const Vec3& to, double reach, const Vec3& gravity) {
  const double step = 0.5 * kPi / 180.0;
  for (int i = 0; i <= 160; ++i) {  // 45, 45.5, 44.5, 46, ... degrees
    const double theta = 0.25 * kPi + (i % 2 == 1 ? 1.0 : -1.0) * ((i + 1) / 2) * step;
    if (!(theta > 0.0) || theta > kMaxPhase) continue;
    auto arc = tangent_flight(from, to, reach, gravity, theta);
    if (arc && arc->duration >= kMinFlight) return arc;
  }
  return std::nullopt;
}

// --- continuous fallback (issue 14)
std::optional<SwingResult> solve_continuous_fallback(const SwingSolver& solver, const SwingInput& in) {
  std::string note = continuous_fallback(in);
  if (note.empty()) return std::nullopt;
  SwingInput continuous = in;
  continuous.swing.gait = Gait::Continuous;
  SwingResult r = solver.solve(continuous);
  r.diagnostics.note = std::move(note);
  return r;
}

std::string continuous_fallback(const SwingInput& in) {
  if (!in.scene || !in.rig || in.swing.gait != Gait::Ricochetal) return {};
  const Scene& scene = *in.scene;
  const Vec3 a = scene.handhold(in.swing.from).position, b = scene.handhold(in.swing.to).position;
  const double reach = in.rig->params.arm_length, gap = glm::length(b - a);
  if (!within_two_reaches(gap, reach) || plan_flight(a, b, reach, scene.world.gravity)) return {};
  return "swing " + std::to_string(in.swing.index) + ": " + no_flight_reason(scene, in.swing.from, in.swing.to, reach) +
         "; swung continuously instead (gait continuous: both hands hold until the grasp)";
}

std::string no_flight_reason(const Scene& scene, HandholdId from, HandholdId to, double reach) {
  const Vec3 a = scene.handhold(from).position, b = scene.handhold(to).position;
  const Vec3 g = scene.world.gravity;
  const double gl = glm::length(g);
  const Vec3 up = gl > 0.0 ? -g / gl : Vec3{0, 0, 1};
  const double gap = glm::length(b - a);
  const double climb = gap > 0.0 ? std::asin(std::clamp(glm::dot(b - a, up) / gap, -1.0, 1.0)) * 180.0 / kPi : 0.0;
  // The longest tangent flight any release phase has: under kMinFlight, the gap is too short for
  // a flight; none at all, too steep (no parabola meets the next circle moving on forward).
  double longest = 0.0;
  for (int i = 1; i <= 170; ++i) {
    const auto arc = tangent_flight(a, b, reach, g, 0.5 * i * kPi / 180.0);
    if (arc) longest = std::max(longest, arc->duration);
  }
  char buf[300];
  if (longest > 0.0)
    std::snprintf(buf, sizeof buf,
                  "no tangent flight joins handholds %lld and %lld (%.2f m apart, %+.0f degrees): the longest is "
                  "%.3f s in the air, under the %.1f s a flight takes",
                  static_cast<long long>(from), static_cast<long long>(to), gap, climb, longest, kMinFlight);
  else
    std::snprintf(buf, sizeof buf,
                  "no tangent flight joins handholds %lld and %lld (%.2f m apart, %+.0f degrees): no parabola from "
                  "the swing circle round %lld meets the circle round %lld moving on along it",
                  static_cast<long long>(from), static_cast<long long>(to), gap, climb, static_cast<long long>(from),
                  static_cast<long long>(to));
  return buf;
}
// --- end

double flight_cost(const Handhold& a, const Handhold& b, double reach, double gravity) {
  const Vec3 d = b.position - a.position;
  const double H = d.z, D = std::hypot(d.x, d.y);
  const double s = std::max(D - 2.0 * reach * std::sin(0.25 * kPi), 0.0);
  const double v2 = gravity * (H + std::hypot(H, s));
  return glm::length(d) + std::max(v2, 0.0) / (2.0 * gravity);
}

}  // namespace brachiate
