// The passive coupled system of a compliant hold (issue 16): the gibbon's body, a point mass on a
// rod of one reach, hanging from a hold that is a spring-mass along gravity. The rod couples them:
// the body's pull sags the hold, the hold's give stores energy and returns it. RATTLE with the hold
// as a second body, one scalar constraint |x_body - x_hold| = L, solved exactly each step (it is
// quadratic in the multiplier), so the passive system keeps its energy to O(dt^2) with no drift.
#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>

#include "compliance_lock.hpp"
#include "compliance_swing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace brachiate {

double coupled_energy(const CoupledSystem& sys, const CoupledState& s) {
  const Compliance& c = sys.compliance;
  return 0.5 * sys.body_mass * glm::dot(s.body_velocity, s.body_velocity) + 0.5 * c.mass * s.hold.v * s.hold.v +
         0.5 * c.stiffness * s.hold.x * s.hold.x - sys.body_mass * glm::dot(sys.gravity, s.body);
}

CoupledState coupled_hang(const CoupledSystem& sys) {
  const double g = glm::length(sys.gravity);
  const Vec3 down = sys.gravity / g;
  CoupledState s;
  s.hold.x = static_sag(sys.compliance, sys.body_mass, g);
  s.body = sys.rest + (s.hold.x + sys.length) * down;
  return s;
}

CoupledRun simulate_coupled(const CoupledSystem& sys, const CoupledState& start, double seconds, double dt) {
  const double g = glm::length(sys.gravity);
  auto fail = [](const char* what, double v, const char* range) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "simulate_coupled: %s is %g; it must be %s", what, v, range);
    throw InvalidArgument(buf);
  };
  if (!(g > 0) || !std::isfinite(g)) fail("|gravity|", g, "positive and finite");
  if (!(sys.body_mass > 0) || !std::isfinite(sys.body_mass)) fail("body_mass", sys.body_mass, "positive (kg)");
  if (!(sys.length > 0) || !std::isfinite(sys.length)) fail("length", sys.length, "positive (m)");
  if (!(dt > 0 && dt <= 0.01)) fail("dt", dt, "in (0, 0.01] s");
  if (!(seconds >= 0 && seconds <= 3600)) fail("seconds", seconds, "in [0, 3600]");
  const Compliance& c = sys.compliance;
  if (!(c.stiffness > 0 && c.mass > 0 && c.damping_ratio >= 0)) fail("compliance.stiffness", c.stiffness, "positive, with a positive mass");
  const Vec3 d = sys.gravity / g;  // the hold moves along gravity
  const double M = sys.body_mass, m = c.mass, k = c.stiffness;
  const double damping = 2.0 * c.damping_ratio * std::sqrt(k * m);
  const Vec3 fb = M * sys.gravity;  // on the body; the hold's own weight is in its rest position
  auto hold_force = [&](double x, double v) { return -k * x - damping * v; };
  auto pivot = [&](double x) { return sys.rest + x * d; };

  CoupledRun run;
  const auto n = static_cast<std::size_t>(std::llround(seconds / dt));
  run.time.reserve(n + 1);
  run.states.reserve(n + 1);
  run.energy.reserve(n + 1);
  CoupledState s = start;
  // Start on the constraint: the body put one length from the hold along its direction, its
  // velocity relative to the hold's along the rod removed.
  {
    const Vec3 r0 = s.body - pivot(s.hold.x);
    const double len = glm::length(r0);
    const Vec3 u = len > 1e-12 ? r0 / len : d;
    s.body = pivot(s.hold.x) + sys.length * u;
    const Vec3 rel = s.body_velocity - s.hold.v * d;
    s.body_velocity -= glm::dot(rel, u) * u;
  }
  auto record = [&](double t) {
    run.time.push_back(t);
    run.states.push_back(s);
    run.energy.push_back(coupled_energy(sys, s));
  };
  record(0.0);
  for (std::size_t i = 1; i <= n; ++i) {
    const Vec3 r0 = s.body - pivot(s.hold.x);
    // Half kick with the forces at the start, drift, then the rod's impulse: along the constraint's
    // gradient (2 r0 on the body, -2 r0.d on the hold), by the inverse masses.
    Vec3 vb = s.body_velocity + (0.5 * dt / M) * fb;
    double vh = s.hold.v + (0.5 * dt / m) * hold_force(s.hold.x, s.hold.v);
    Vec3 xb = s.body + dt * vb;
    double xh = s.hold.x + dt * vh;
    const Vec3 w = r0 / M + (glm::dot(r0, d) / m) * d;  // how r moves per unit multiplier
    const double lambda = detail::sphere_root(xb - pivot(xh), w, sys.length);
    xb += (lambda / M) * r0;
    xh -= (lambda / m) * glm::dot(r0, d);
    vb += (lambda / (M * dt)) * r0;
    vh -= (lambda / (m * dt)) * glm::dot(r0, d);
    // Second half kick at the new positions, then the velocity projection: no relative velocity
    // along the rod.
    vb += (0.5 * dt / M) * fb;
    vh += (0.5 * dt / m) * hold_force(xh, vh);
    const Vec3 r1 = xb - pivot(xh);
    const Vec3 w1 = r1 / M + (glm::dot(r1, d) / m) * d;
    const double denom = glm::dot(r1, w1);
    if (denom > 1e-300) {
      const double mu = -glm::dot(r1, vb - vh * d) / denom;
      vb += (mu / M) * r1;
      vh -= (mu / m) * glm::dot(r1, d);
    }
    s.body = xb;
    s.body_velocity = vb;
    s.hold = {xh, vh};
    record(static_cast<double>(i) * dt);
  }
  return run;
}

namespace detail {

double CompliantLock::x_at_step(double fk) const {
  if (track.empty()) return state.x;
  if (track.size() < 2 || fk >= static_cast<double>(track.size() - 1)) return track.back();
  const double f = std::max(0.0, fk);
  const auto k = static_cast<std::size_t>(f);
  const double u = f - static_cast<double>(k);
  return track[k] + (track[k + 1] - track[k]) * u;
}

CompliantLock compliant_lock(const SwingInput& in, double hand_mass, double dt) {
  const LockedHold held = locked_hold(in);  // the key-based solver's reading of the same hold
  CompliantLock h;
  h.rest = held.rest;
  h.down = held.down;
  if (!held.moving()) return h;
  h.compliance = held.compliance;
  const Compliance& c = *held.compliance;
  h.inv_mass = 1.0 / (c.mass + hand_mass);
  h.stiffness = c.stiffness;
  h.damping = 2.0 * c.damping_ratio * std::sqrt(c.stiffness * c.mass);  // the branch's, as free_sway()'s
  h.load = hand_mass * held.gravity;
  h.state = HoldState{held.preloaded ? static_sag(c, held.load_mass, held.gravity) : held.at_grasp.x, 0.0};
  h.start = h.state;
  // --- compliant (R): a spring the step cannot resolve holds still where it starts (an infinitely
  // heavy hold: the coupled step is then the rigid one); a damper it cannot is taken implicitly.
  if (std::sqrt(h.stiffness * h.inv_mass) * dt > kMaxStiffStep) {
    h.frozen = true;
    h.inv_mass = h.stiffness = h.damping = h.load = 0.0;
  } else {
    h.implicit_damping = h.damping * h.inv_mass * dt > kMaxDampStep;
  }
  // --- end
  h.track.push_back(h.state.x);
  return h;
}

namespace {

// "; handhold A (...) <what>, which left handhold B ...: ...; make handhold A stiffer (...) ...".
std::string soft_hold_words(const CompliantLock& lock, const SwingInput& in, double deepest, double share,
                            const char* verb) {
  const Handhold& from = in.scene->handhold(in.swing.from);
  const Handhold& to = in.scene->handhold(in.swing.to);
  const double reach = in.rig->params.arm_length;
  const double cap = reach_cap(from.position, to.position, lock.down, reach);
  const Compliance& c = *lock.compliance;
  const double g = glm::length(in.scene->world.gravity), m = in.rig->params.mass;
  // The physics hold bounces to about twice its static sag under the swinging body: the stiffness
  // whose bounce stays within the cap.
  const double k_needed = cap > 1e-3 ? 2.0 * m * g / cap : INFINITY;
  char when[64] = "";
  if (share >= 0.0) std::snprintf(when, sizeof when, " for %.0f%% of the swing", 100.0 * share);
  char buf[560];
  std::snprintf(buf, sizeof buf,
                "handhold %lld (stiffness %.4g N/m, %.2f m of static sag under the gibbon) %s %.2f m below its "
                "rest, which %s handhold %lld (%.2f m away at rest) beyond two reaches (%.2f m)%s: no swing "
                "reaches from a branch that gives this much; make handhold %lld stiffer (at least %.4g N/m) or "
                "move handhold %lld closer to it",
                static_cast<long long>(from.id), c.stiffness, static_sag(c, m, g), verb, deepest,
                share >= 0.0 ? "left" : "leaves", static_cast<long long>(to.id),
                glm::length(to.position - from.position), 2.0 * reach, when, static_cast<long long>(from.id),
                k_needed, static_cast<long long>(to.id));
  return buf;
}

}  // namespace

std::string soft_hold_refusal(const CompliantLock& lock, const SwingInput& in) {
  if (!lock.moving() || lock.frozen) return {};
  const Handhold& from = in.scene->handhold(in.swing.from);
  const Handhold& to = in.scene->handhold(in.swing.to);
  const double reach = in.rig->params.arm_length;
  const double g = glm::length(in.scene->world.gravity);
  const double sag = static_sag(*lock.compliance, in.rig->params.mass, g);
  if (sag <= reach || sag <= reach_cap(from.position, to.position, lock.down, reach)) return {};
  return "swing " + std::to_string(in.swing.index) + ": " + soft_hold_words(lock, in, sag, -1.0, "sags");
}

std::string soft_hold_miss(const CompliantLock& lock, const SwingInput& in) {
  if (!lock.moving() || lock.track.empty()) return {};
  const Handhold& from = in.scene->handhold(in.swing.from);
  const Handhold& to = in.scene->handhold(in.swing.to);
  const double reach = in.rig->params.arm_length;
  const double deepest = *std::max_element(lock.track.begin(), lock.track.end());
  const double cap = reach_cap(from.position, to.position, lock.down, reach);  // the deepest that leaves it in reach
  if (deepest <= cap) return {};
  std::size_t out_of_reach = 0;
  for (double x : lock.track) out_of_reach += x > cap ? 1 : 0;
  return "; " + soft_hold_words(lock, in, deepest,
                                static_cast<double>(out_of_reach) / static_cast<double>(lock.track.size()), "sank to");
}

}  // namespace detail

}  // namespace brachiate
