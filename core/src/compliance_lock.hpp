#pragma once
// The physics solver's compliant locked hold (issue 16): the hold is a spring-mass along gravity
// and a second body of the solver's RATTLE step. The locked arm (the rod) moves body and hold by
// their inverse masses, so the body's pull sags the hold, the spring stores energy and gives it
// back, and the hold sways on after the hand lets go. The locked hand rides on the hold: its mass
// moves with the hold's and its weight loads it. Internal to the physics solver; the passive
// system alone is simulate_coupled() (compliance_physics.cpp), the same step without the controls
// or the free hand.
#include <brachiate/compliance.hpp>
#include <brachiate/solver.hpp>

#include "compliance_swing.hpp"
#include "vector_math.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace brachiate::detail {

struct CompliantLock {
  const Compliance* compliance = nullptr;  // null: a rigid hold, which never moves
  Vec3 rest{0.0};
  Vec3 down{0.0, 0.0, -1.0};
  double inv_mass = 0.0;   // 1 / (the hold's effective mass + the locked hand's), 1/kg
  double stiffness = 0.0;  // N/m
  double damping = 0.0;    // N s/m
  double load = 0.0;       // N along `down`: the locked hand's weight
  HoldState state;         // now
  HoldState start;         // at the swing's start
  double damping_loss = 0.0;  // J the damper has taken so far (c v^2 over the steps)
  std::vector<double> track;  // the displacement at every step (track[0] at the swing's start)
  // A hold too stiff for the step (sqrt(k / m) dt over kMaxStiffStep) does not move: its sag is
  // under 0.2 mm, and the explicit kicks of such a spring blew the step up (every 1e9 N/m hold
  // of the compliant sweep: a non-finite pose). Its damper is taken implicitly where c dt / m is
  // over kMaxDampStep (an explicit kick of a heavily damped hold overshoots); else both are the
  // explicit kicks, as before.
  bool frozen = false;
  bool implicit_damping = false;

  bool moving() const { return compliance != nullptr; }
  Vec3 pivot(double x) const { return rest + x * down; }
  Vec3 at() const { return pivot(state.x); }
  // Where the hold was at fractional step fk (linear between the recorded steps).
  Vec3 at_step(double fk) const { return pivot(x_at_step(fk)); }
  double x_at_step(double fk) const;  // its displacement there
  double force(double x, double v) const { return load - stiffness * x - damping * v; }
  // The velocity after a half kick of dt / 2 from v at x (the damper implicit where it must be).
  double kicked(double x, double v, double dt) const {
    if (!implicit_damping) return v + 0.5 * dt * inv_mass * force(x, v);
    return (v + 0.5 * dt * inv_mass * (load - stiffness * x)) / (1.0 + 0.5 * dt * inv_mass * damping);
  }
};

inline constexpr double kMaxStiffStep = 0.5;  // sqrt(k / m) dt: about 12 steps a period
inline constexpr double kMaxDampStep = 0.2;   // c dt / m

// The swing's locked hold: rigid, or at the start the first swing hangs still from its hold (at
// its static sag under the whole gibbon, at rest) and every later one has just grasped it where
// its hand is (at rest: a planned path visits no hold twice). `hand_mass` is the locked hand's.
CompliantLock compliant_lock(const SwingInput& in, double hand_mass, double dt);

// --- compliant (R): why a missed swing from a compliant hold could not be made, for its message:
// empty unless the hold sank so far under the body (its deepest over the swing, `lock.track`)
// that the next hold lay beyond two reaches; else "; handhold A (stiffness, static sag) sank ...,
// which left handhold B ... beyond two reaches: ... make handhold A stiffer (at least K N/m) ...".
std::string soft_hold_miss(const CompliantLock& lock, const SwingInput& in);
// Empty unless the hold sags more than a reach under the gibbon's weight alone (m g / k over the
// arm's length: under about 72 N/m for the 5.5 kg gibbon) and that sag leaves the next hold beyond
// two reaches: no gibbon swings from such a branch (it sinks metres under the body, the next hold
// out of reach for nearly all the swing), and the swing stops where it starts with this message.
std::string soft_hold_refusal(const CompliantLock& lock, const SwingInput& in);
// --- end


// The physics solver's RATTLE step (rattle_step in physics_solver.cpp) with the rod's pivot on the
// compliant hold: the same kicks, drift, rod and tether solve and velocity projection, the rod's
// impulse shared between body and hold. State: xb, vb, xh, vh (body, free hand); Constraints: len,
// len_rate, tether, inv_mb, inv_mh (the pivot is the hold's). With an infinitely heavy hold it is
// rattle_step exactly.
template <class State, class Constraints, class Accel>
void coupled_rattle_step(State& s, CompliantLock& h, double dt, const Constraints& c, const Constraints& c_next,
                         const Accel& accel) {
  Vec3 ab, ah;
  accel(s, ab, ah);
  Vec3 vb = s.vb + 0.5 * dt * ab, vh = s.vh + 0.5 * dt * ah;
  double v_hold = h.kicked(h.state.x, h.state.v, dt);
  Vec3 xb = s.xb + dt * vb, xh = s.xh + dt * vh;
  double x_hold = h.state.x + dt * v_hold;
  // The rod's gradient at the step's start; a multiplier l moving the body by l g1 moves the hold
  // by -l (m_body / m_hold) (g1 . down) along `down`.
  const Vec3 g1 = s.xb - h.pivot(h.state.x);
  const double share = h.inv_mass / c.inv_mb * glm::dot(g1, h.down);
  const Vec3 w = g1 + share * h.down;
  const Vec3 g2 = s.xh - s.xb;
  const bool hand = c.inv_mh > 0;
  for (int it = 0; it < 50; ++it) {
    const double l1 = detail::sphere_root(xb - h.pivot(x_hold), w, c_next.len);
    xb += l1 * g1;
    vb += (l1 / dt) * g1;
    x_hold -= l1 * share;
    v_hold -= (l1 / dt) * share;
    double err = std::abs(glm::length(xb - h.pivot(x_hold)) - c_next.len);
    if (hand) err = std::max(err, detail::tether_correction(xb, vb, xh, vh, g2, c.tether, c.inv_mb, c.inv_mh, dt));
    if (err < 1e-13) break;
  }
  State n{xb, vb, xh, vh};
  accel(n, ab, ah);
  vb += 0.5 * dt * ab;
  vh += 0.5 * dt * ah;
  v_hold = h.kicked(x_hold, v_hold, dt);
  for (int it = 0; it < 4; ++it) {
    // No velocity of the body relative to the hold along the rod but the rod's own rate.
    const Vec3 r = glm::normalize(xb - h.pivot(x_hold));
    const double rd = glm::dot(r, h.down);
    const double mu = -(glm::dot(vb - v_hold * h.down, r) - c_next.len_rate) / (c.inv_mb + h.inv_mass * rd * rd);
    vb += (mu * c.inv_mb) * r;
    v_hold -= mu * h.inv_mass * rd;
    if (hand) {
      const Vec3 q = xh - xb;
      const double ql = glm::length(q);
      if (ql >= c.tether - 1e-9 && ql > 0) {
        const Vec3 qn = q / ql;
        const double sep = glm::dot(vh - vb, qn);
        if (sep > 0) {
          const double wsum = c.inv_mb + c.inv_mh;
          vh -= sep * (c.inv_mh / wsum) * qn;
          vb += sep * (c.inv_mb / wsum) * qn;
        }
      }
    }
  }
  s = State{xb, vb, xh, vh};
  const double v_mid = 0.5 * (h.state.v + v_hold);
  h.damping_loss += h.damping * v_mid * v_mid * dt;
  h.state = HoldState{x_hold, v_hold};
}

}  // namespace brachiate::detail
