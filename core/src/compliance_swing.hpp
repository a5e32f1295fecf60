#pragma once
// The locked hold of a key-based swing (compliance.cpp): where a compliant hold is at the swing's
// local time t. Internal to the solvers.
#include <brachiate/compliance.hpp>
#include <brachiate/solver.hpp>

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
  double loaded_x(double t) const;  // the load model alone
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
// --- end sag reach

}  // namespace brachiate::detail
