#pragma once
// The locked hold of a key-based swing (compliance.cpp): where a compliant hold is at the swing's
// local time t. Internal to the solvers.
#include <brachiate/compliance.hpp>
#include <brachiate/solver.hpp>

#include <string>

namespace brachiate::detail {

struct LockedHold {
  const Compliance* compliance = nullptr;  // null: rigid, never moves
  Vec3 rest{0.0};
  Vec3 down{0.0, 0.0, -1.0};
  double load_mass = 0.0, gravity = 0.0;
  bool preloaded = false;  // hanging from it since before the swing: at its static sag throughout
  HoldState at_grasp;      // grasped at the swing's start in this state, then loaded()
  // --- sag reach (issue 16): a sag that takes the next hold beyond two reaches is lifted off at
  // the swing's apex to `lift_cap` (the arm's pull on the branch falls to nearly nothing there),
  // eased in over the second half of the swing, [lift_end / 2, lift_end]. INFINITY: never lifted;
  // lift_end 0: not yet (the window is the plan's duration, known once it is planned).
  double lift_cap = INFINITY;
  double lift_end = 0.0;
  // --- soft hold (issue 16): on a branch whose loading outlasts the swing (load_time() beyond
  // lift_end, the swing's duration) the load model's motion is eased to rest by the swing's end,
  // where the load model has it then: the swing's end is the body's turning point, and a hold
  // still sagging at a metre a second there carried the body into the next grasp at that speed.
  double loaded_x(double t) const;  // the load model alone (eased to rest by lift_end)
  // --- end sag reach
  double x(double t) const;  // displacement along `down` from rest, m
  Vec3 at(double t) const { return rest + x(t) * down; }
  bool moving() const { return compliance != nullptr; }
};

LockedHold locked_hold(const SwingInput& in);

// --- hold energy (issue 16): a hold's spring and kinetic energy in state s (J), and the
// key-based hold's over a swing of `duration` (its motion by the load model: the velocity by
// central differences, the damping's loss integrated on a 1 ms grid).
double hold_energy(const Compliance& c, const HoldState& s);
struct HoldEnergy {
  double start = 0.0, end = 0.0, damping_loss = 0.0;
};
HoldEnergy hold_energy(const LockedHold& hold, double duration);
// --- end hold energy

// --- sag reach (issue 16): the largest displacement along `down` (>= 0) of the hold at `a` that
// leaves `b` within two reaches (0 when b is beyond them already at rest).
double reach_cap(const Vec3& a, const Vec3& b, const Vec3& down, double reach);
// The fastest the key-based lift moves the hold (its smoothstep's peak, 3 lift / duration, m/s):
// a lift that would be faster (more than about 0.6 m in a swing, on branches that sag a metre or
// more) is none a gibbon makes: the body shot up at 4 m/s, and on the compliant sweep the free
// hand broke the report's 5 cm step at 4 m/s. The swing stops with lift_refusal()'s message.
constexpr double kMaxLiftSpeed = 2.0;
// Empty when the lift of the swing's locked hold over a swing of `duration` is one to make; else
// the message that names the hold, its stiffness and sag, and what to do.
std::string lift_refusal(const LockedHold& hold, const SwingInput& in, double duration);
// --- end sag reach

}  // namespace brachiate::detail
