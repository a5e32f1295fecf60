// Compliant handholds: branch stiffness from beam theory, the damped oscillator's closed forms, the
// key-based load model and the holds' tracks over an animation.
#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>

#include "centre_line.hpp"
#include "compliance_swing.hpp"
#include "vector_math.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <unordered_map>

namespace brachiate {

namespace {

constexpr double kPi = std::numbers::pi;

void require(bool ok, const char* what, double value, const char* range) {
  if (ok) return;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s is %g; it must be %s", what, value, range);
  throw InvalidArgument(buf);
}

void check_wood(const WoodParams& w) {
  require(std::isfinite(w.youngs_modulus) && w.youngs_modulus > 0 && w.youngs_modulus <= 1e12,
          "WoodParams.youngs_modulus", w.youngs_modulus, "in (0, 1e12] Pa (green wood: about 8e9)");
  require(std::isfinite(w.density) && w.density > 0 && w.density <= 1e4, "WoodParams.density", w.density,
          "in (0, 1e4] kg/m^3 (green wood: about 900)");
  require(w.damping_ratio >= 0 && w.damping_ratio <= kMaxDampingRatio, "WoodParams.damping_ratio", w.damping_ratio,
          "in [0, 10] (of critical)");
}

// A derived hold is always a valid scene value: its stiffness kept in the scene's range.
Compliance bounded(double k, double m, double zeta) {
  Compliance c;
  c.stiffness = std::clamp(k, kMinStiffness, kMaxStiffness);
  c.mass = std::clamp(m, kMinHoldMass, kMaxHoldMass);
  c.damping_ratio = zeta;
  return c;
}

double second_moment(double r) { return kPi * r * r * r * r / 4.0; }

}  // namespace

Compliance cantilever_compliance(double radius, double length, const WoodParams& wood) {
  require(std::isfinite(radius) && radius > 0 && radius <= 1.0, "cantilever_compliance: radius", radius, "in (0, 1] m");
  require(std::isfinite(length) && length > 0 && length <= 100.0, "cantilever_compliance: length", length,
          "in (0, 100] m (the hold's distance from the trunk)");
  check_wood(wood);
  const double k = 3.0 * wood.youngs_modulus * second_moment(radius) / (length * length * length);
  const double beam = wood.density * kPi * radius * radius * length;
  return bounded(k, 33.0 / 140.0 * beam, wood.damping_ratio);
}

Compliance branch_compliance(const Branch& branch, const Vec3& hold, const WoodParams& wood) {
  check_wood(wood);
  const auto& pts = branch.points;
  if (pts.size() < 2 || branch.radii.size() != pts.size())
    throw InvalidArgument("branch_compliance: branch " + std::to_string(branch.id) + " has " +
                          std::to_string(pts.size()) + " points and " + std::to_string(branch.radii.size()) +
                          " radii; it needs two or more points, a radius for each");
  // Arc length at each point, and the hold's closest point on the centre line.
  const std::vector<double> arc = detail::arc_lengths(pts);
  const double s_hold = detail::closest_on_line(pts, arc, hold).second;
  auto radius_at = [&](double s) { return detail::radius_along(arc, branch.radii, s); };
  if (s_hold < 1e-9) return bounded(kMaxStiffness, kMinHoldMass, wood.damping_ratio);  // held at the clamp
  // Euler-Bernoulli beam clamped at the base, a unit load at s_hold: curvature y'' = (s_hold - s) / (E I),
  // integrated twice (trapezoid on a fine grid); past the load the beam carries no moment and
  // follows the slope straight.
  const int n = 2000;
  const double h = s_hold / n;
  std::vector<double> y(n + 1, 0.0), curvature(n + 1);
  for (int i = 0; i <= n; ++i) curvature[i] = (s_hold - i * h) / (wood.youngs_modulus * second_moment(radius_at(i * h)));
  double slope = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double slope_next = slope + 0.5 * h * (curvature[i - 1] + curvature[i]);
    y[i] = y[i - 1] + 0.5 * h * (slope + slope_next);
    slope = slope_next;
  }
  const double tip = y[n];  // m per newton at the hold
  double m_eff = 0.0;
  auto area = [&](double s) { const double r = radius_at(s); return kPi * r * r; };
  for (int i = 0; i <= n; ++i) {
    const double wgt = (i == 0 || i == n) ? 0.5 : 1.0;
    const double shape = y[i] / tip;
    m_eff += wgt * h * wood.density * area(i * h) * shape * shape;
  }
  const double outer = arc.back() - s_hold;  // the branch beyond the hold, carried on the slope
  if (outer > 1e-9) {
    const int m = 200;
    const double ho = outer / m;
    for (int i = 0; i <= m; ++i) {
      const double wgt = (i == 0 || i == m) ? 0.5 : 1.0;
      const double shape = (tip + slope * i * ho) / tip;
      m_eff += wgt * ho * wood.density * area(s_hold + i * ho) * shape * shape;
    }
  }
  return bounded(1.0 / tip, m_eff, wood.damping_ratio);
}

std::size_t derive_compliance(Scene& scene, const std::vector<Branch>& branches, const WoodParams& wood,
                              std::optional<double> point_length) {
  check_wood(wood);
  if (point_length)
    require(std::isfinite(*point_length) && *point_length > 0 && *point_length <= 100.0,
            "derive_compliance: point_length", *point_length, "in (0, 100] m");
  std::unordered_map<std::int64_t, const Branch*> by_id;
  for (const Branch& b : branches) by_id.emplace(b.id, &b);
  std::vector<Handhold> out = scene.handholds;  // all or nothing: a throw leaves the scene as it was
  std::size_t made = 0;
  for (Handhold& h : out) {
    const Branch* b = nullptr;
    if (h.branch)
      if (auto it = by_id.find(*h.branch); it != by_id.end()) b = it->second;
    if (b) h.compliance = branch_compliance(*b, h.position, wood);
    else if (point_length) h.compliance = cantilever_compliance(h.radius, *point_length, wood);
    else continue;
    ++made;
  }
  scene.handholds = std::move(out);
  return made;
}

double static_sag(const Compliance& c, double load_mass, double gravity) { return load_mass * gravity / c.stiffness; }

double natural_frequency(const Compliance& c) { return std::sqrt(c.stiffness / c.mass); }

double damped_period(const Compliance& c) {
  if (c.damping_ratio >= 1.0) return INFINITY;
  return 2.0 * kPi / (natural_frequency(c) * std::sqrt(1.0 - c.damping_ratio * c.damping_ratio));
}

HoldState free_sway(const Compliance& c, const HoldState& s0, double t) {
  const double w = natural_frequency(c), z = c.damping_ratio;
  const double x0 = s0.x, v0 = s0.v;
  if (std::abs(z - 1.0) < 1e-6) {  // critical (and within rounding of it)
    const double e = std::exp(-w * t), b = v0 + w * x0;
    return {e * (x0 + b * t), e * (v0 - w * b * t)};
  }
  if (z < 1.0) {
    const double wd = w * std::sqrt(1.0 - z * z);
    const double e = std::exp(-z * w * t), cs = std::cos(wd * t), sn = std::sin(wd * t);
    return {e * (x0 * cs + (v0 + z * w * x0) / wd * sn), e * (v0 * cs - (w * w * x0 + z * w * v0) / wd * sn)};
  }
  const double q = std::sqrt(z * z - 1.0);
  const double r1 = -w * (z - q), r2 = -w * (z + q);
  const double a = (v0 - r2 * x0) / (r1 - r2), b = x0 - a;
  const double e1 = std::exp(r1 * t), e2 = std::exp(r2 * t);
  return {a * e1 + b * e2, a * r1 * e1 + b * r2 * e2};
}

double load_time(const Compliance& c, double load_mass) { return kPi * std::sqrt((c.mass + load_mass) / c.stiffness); }

HoldState loaded(const Compliance& c, double load_mass, double gravity, const HoldState& at_grasp, double t) {
  t = std::max(0.0, t);
  const double tau = load_time(c, load_mass);
  const double sag = static_sag(c, load_mass, gravity);
  const double u = std::clamp(t / tau, 0.0, 1.0);
  if (u >= 1.0) return {sag, 0.0};
  const double s = detail::smoothstep(u), ds = 6.0 * u * (1.0 - u) / tau;
  const HoldState f = free_sway(c, at_grasp, t);
  return {(1.0 - s) * f.x + s * sag, (1.0 - s) * f.v + ds * (sag - f.x)};
}

const Compliance* active_compliance(const Scene& scene, const Handhold& hold) {
  return scene.world.branches && hold.compliance ? &*hold.compliance : nullptr;
}

namespace detail {

double LockedHold::loaded_x(double t) const {
  if (!compliance) return 0.0;
  if (preloaded) return static_sag(*compliance, load_mass, gravity);
  // --- soft hold (issue 16): a loading that outlasts the swing comes to rest at the swing's end
  // (a smoothstep from the grasp's free motion to where the load model has it then: position and
  // velocity continuous, still at both ends).
  if (lift_end > 0.0 && load_time(*compliance, load_mass) > lift_end) {
    const double end = loaded(*compliance, load_mass, gravity, at_grasp, lift_end).x;
    const double s = detail::smoothstep(std::clamp(t / lift_end, 0.0, 1.0));
    return (1.0 - s) * free_sway(*compliance, at_grasp, std::max(0.0, t)).x + s * end;
  }
  // --- end soft hold
  return loaded(*compliance, load_mass, gravity, at_grasp, t).x;
}

double LockedHold::x(double t) const {
  const double x = loaded_x(t);
  // --- sag reach (issue 16): lifted towards the cap over the swing's second half (position and
  // velocity continuous: the smoothstep's ends are flat)
  if (x <= lift_cap || !(lift_end > 0.0)) return x;  // no window yet: the plan's start is unlifted
  const double u = detail::smoothstep(std::clamp((t - 0.5 * lift_end) / (0.5 * lift_end), 0.0, 1.0));
  return x - u * (x - lift_cap);
  // --- end sag reach
}

double reach_cap(const Vec3& a, const Vec3& b, const Vec3& down, double reach) {
  // |b - a - x down| = 2 reach: x = q + sqrt(q^2 - |r|^2 + R^2), the larger root.
  const Vec3 r = b - a;
  const double q = glm::dot(r, down), R = 2.0 * reach;
  const double disc = q * q - glm::dot(r, r) + R * R;
  if (disc < 0.0) return 0.0;
  return std::max(0.0, q + std::sqrt(disc));
}

std::string lift_refusal(const LockedHold& hold, const SwingInput& in, double duration) {
  if (!hold.moving() || !(duration > 0.0)) return {};
  const double x = hold.loaded_x(duration);
  if (x <= hold.lift_cap) return {};
  const Compliance& c = *hold.compliance;
  const double lift = x - hold.lift_cap;
  // The lift's smoothstep over the swing's second half peaks at 3 lift / duration.
  const double most = kMaxLiftSpeed * duration / 3.0;
  if (lift <= most) return {};
  const Handhold& from = in.scene->handhold(in.swing.from);
  const Handhold& to = in.scene->handhold(in.swing.to);
  const double reach = in.rig->params.arm_length;
  // The stiffness whose static sag leaves the next hold in reach with the largest lift allowed.
  const double k_needed = hold.load_mass * hold.gravity / (hold.lift_cap + most);
  char buf[480];
  std::snprintf(buf, sizeof buf,
                "swing %zu: handhold %lld (stiffness %.4g N/m, %.2f m of static sag under the gibbon) has sagged "
                "%.2f m by the swing's end, which leaves handhold %lld (%.2f m away at rest) beyond two reaches "
                "(%.2f m) until the branch is lifted %.2f m, more than a swing can lift it (%.2f m at most in "
                "%.2f s); make handhold %lld stiffer (at least %.4g N/m) or move handhold %lld closer to it",
                in.swing.index, static_cast<long long>(from.id), c.stiffness,
                static_sag(c, hold.load_mass, hold.gravity), x, static_cast<long long>(to.id),
                glm::length(to.position - from.position), 2.0 * reach, lift, most, duration,
                static_cast<long long>(from.id), k_needed, static_cast<long long>(to.id));
  return buf;
}

LockedHold locked_hold(const SwingInput& in) {
  LockedHold h;
  const Handhold& from = in.scene->handhold(in.swing.from);
  h.rest = from.position;
  const double g = glm::length(in.scene->world.gravity);
  h.down = g > 0 ? in.scene->world.gravity / g : Vec3{0, 0, -1};
  h.compliance = active_compliance(*in.scene, from);
  if (!h.compliance) return h;
  h.gravity = g;
  h.load_mass = in.rig->params.mass;
  // The first swing starts hanging still from its hold: loaded since before the clip. Every later
  // locked hold was grasped as the last swing ended, where its hand left it.
  h.preloaded = in.swing.index == 0;
  const HandState& hand = in.incoming.hands[static_cast<std::size_t>(other(in.swing.leading))];
  h.at_grasp = HoldState{glm::dot(hand.position - h.rest, h.down), 0.0};
  return h;
}

double hold_energy(const Compliance& c, const HoldState& s) {
  return 0.5 * c.stiffness * s.x * s.x + 0.5 * c.mass * s.v * s.v;
}

HoldEnergy hold_energy(const LockedHold& hold, double duration) {
  HoldEnergy e;
  if (!hold.moving() || !(duration >= 0.0)) return e;
  const Compliance& c = *hold.compliance;
  constexpr double h = 1e-6;
  auto state = [&](double t) { return HoldState{hold.x(t), (hold.x(t + h) - hold.x(t - h)) / (2.0 * h)}; };
  e.start = hold_energy(c, state(0.0));
  e.end = hold_energy(c, state(duration));
  // The damping force's power c v^2 by the midpoint rule.
  const double damping = 2.0 * c.damping_ratio * std::sqrt(c.stiffness * c.mass);
  const auto n = static_cast<std::size_t>(std::ceil(duration / 1e-3));
  for (std::size_t i = 0; i < n; ++i) {
    const double a = duration * static_cast<double>(i) / static_cast<double>(n);
    const double b = duration * static_cast<double>(i + 1) / static_cast<double>(n);
    const double v = state(0.5 * (a + b)).v;
    e.damping_loss += damping * v * v * (b - a);
  }
  return e;
}

}  // namespace detail

std::vector<HoldTrack> hold_tracks(const Scene& scene, const Animation& anim) {
  std::vector<HoldTrack> out;
  const double g = glm::length(scene.world.gravity);
  const Vec3 down = g > 0 ? scene.world.gravity / g : Vec3{0, 0, -1};
  const std::size_t n = anim.frames.size();
  for (const Handhold& h : scene.handholds) {
    const Compliance* c = active_compliance(scene, h);
    if (!c) continue;
    HoldTrack tr;
    tr.hold = h.id;
    tr.rest = h.position;
    tr.displacement.assign(n, 0.0);
    tr.position.assign(n, h.position);
    tr.velocity.assign(n, 0.0);  // hold energy (below)
    std::vector<bool> free(n, false);  // swaying free after a release
    std::ptrdiff_t last = -1;   // the last frame a hand held it
    bool held_before = false;   // the frame before `last` was held too
    HoldState release;
    for (std::size_t f = 0; f < n; ++f) {
      const RigPose& p = anim.frames[f];
      int hand = -1;
      for (int k = 0; k < 2; ++k)
        if (p.contact[static_cast<std::size_t>(k)] && p.hold[static_cast<std::size_t>(k)] == h.id) hand = k;
      double x = 0.0;
      if (hand >= 0) {
        x = glm::dot(p.at(hand_joint(static_cast<Hand>(hand))) - h.position, down);
        held_before = last >= 0 && static_cast<std::size_t>(last) + 1 == f;
        const double prev = f > 0 ? tr.displacement[f - 1] : x;
        release = HoldState{x, held_before ? (x - prev) * anim.fps : 0.0};
        last = static_cast<std::ptrdiff_t>(f);
      } else if (last >= 0) {
        const HoldState now = free_sway(*c, release, anim.time(f) - anim.time(static_cast<std::size_t>(last)));
        x = now.x;
        tr.velocity[f] = now.v;
      }
      tr.displacement[f] = x;
      tr.position[f] = h.position + x * down;
      free[f] = hand < 0 && last >= 0;
    }
    // --- hold energy (issue 16): held (or at rest before the first grasp) the velocity is the
    // track's own; free, the closed form's (a stiff branch sways faster than the frames).
    for (std::size_t f = 0; f < n; ++f) {
      if (free[f]) continue;
      const std::size_t a = f > 0 ? f - 1 : f, b = f + 1 < n ? f + 1 : f;
      tr.velocity[f] = b > a ? (tr.displacement[b] - tr.displacement[a]) / (anim.time(b) - anim.time(a)) : 0.0;
    }
    const double damping = 2.0 * c->damping_ratio * std::sqrt(c->stiffness * c->mass);
    tr.spring_energy.resize(n);
    tr.kinetic_energy.resize(n);
    tr.damping_loss.assign(n, 0.0);
    for (std::size_t f = 0; f < n; ++f) {
      tr.spring_energy[f] = 0.5 * c->stiffness * tr.displacement[f] * tr.displacement[f];
      tr.kinetic_energy[f] = 0.5 * c->mass * tr.velocity[f] * tr.velocity[f];
      if (f == 0) continue;
      const double dt = anim.time(f) - anim.time(f - 1);
      const double vm2 = 0.5 * (tr.velocity[f - 1] * tr.velocity[f - 1] + tr.velocity[f] * tr.velocity[f]);
      const double step = free[f] && free[f - 1]
                              ? (tr.spring_energy[f - 1] + tr.kinetic_energy[f - 1]) - (tr.spring_energy[f] + tr.kinetic_energy[f])
                              : damping * vm2 * dt;
      tr.damping_loss[f] = tr.damping_loss[f - 1] + std::max(0.0, step);
    }
    // --- end hold energy
    out.push_back(std::move(tr));
  }
  return out;
}

}  // namespace brachiate
