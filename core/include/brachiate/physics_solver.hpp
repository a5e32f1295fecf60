#pragma once
// The physics-based solver (the paper's section 4), made stable and deterministic: the body and
// the free hand are point masses (spheres); the arm to the locked hold is a rod, the free arm a
// tether of at most one reach. RATTLE (constrained velocity Verlet) at a fixed 1 kHz step keeps a
// passive swing's energy and period; springs towards the target and velocity biasing are the
// only intended sources and sinks of energy.
#include <brachiate/solver.hpp>

#include <string>
#include <vector>

namespace brachiate {

struct PhysicsSettings {
  double time_step = 1e-3;           // s; fixed, so results do not depend on the frame rate
  double hand_mass_fraction = 0.08;  // of total mass in each hand sphere (the arm's inertia)
  double body_spring = 40.0;         // 1/s^2 (per kg), critically damped: holds the body at its
                                     // contact pose once within near_radius of it
  double near_radius = 0.25;         // m
  double grasp_time = 0.8;           // s the body may wait at the contact pose for the hand
  double hand_spring = 400.0;        // 1/s^2: much stiffer, pulls the free hand onto the target
  double hand_damping = 30.0;        // 1/s: free hand relative to the body
  double bias = 0.6;                 // velocity bias towards the target, in g
  double lateral_damping = 3.0;      // 1/s: the velocity's part across the target direction
  double arrival_speed = 0.4;        // m/s the controller aims to have left at the contact pose
  double capture_radius = 0.004;     // m: a grasp when the free hand is this close to the hold, slow
  int max_retries = 3;               // backswings and new tries after a missed grasp
  double retry_energy = 0.2;         // extra energy per retry, as metres of height
  double arm_extension_time = 0.12;  // s: the new locked arm straightens to one reach after a grasp
  double guidance = 10.0;            // 1/s^2, critically damped: pulls the body towards the key-based
                                     // solver's path for the swing (0: the paper's controller alone);
                                     // doubled on each retry, so that a missed grasp is made good
  double tempo = 1.1;                // the guidance's path runs this much faster than the key-based swing
  bool controls = true;              // false: a passive double pendulum

  bool operator==(const PhysicsSettings&) const = default;
};

// Checks every setting against its range, throwing InvalidArgument that names the field and the
// range: time_step [1e-5, 0.01] s, hand_mass_fraction [0, 0.2], body_spring [0, 1000],
// near_radius [0.01, 1] m, grasp_time [0.05, 10] s, hand_spring [1, 10000], hand_damping [0, 1000],
// bias [0, 5] g, lateral_damping [0, 100], arrival_speed [0, 5] m/s, capture_radius [0.001, 0.1] m,
// max_retries [0, 20], retry_energy [0, 2] m, arm_extension_time [0.01, 2] s, guidance [0, 200],
// tempo [0.25, 4].
void validate(const PhysicsSettings& settings);

// "lethargic", "normal" (the defaults) or "vigorous" (the paper's section 5.3). Throws
// InvalidArgument for another name.
PhysicsSettings physics_preset(const std::string& name);

class PhysicsSolver final : public SwingSolver {
 public:
  // Throws InvalidArgument naming a setting that is NaN or outside its range (see
  // validate(const PhysicsSettings&)).
  explicit PhysicsSolver(PhysicsSettings settings = {});
  std::string name() const override { return "physics"; }
  SwingResult solve(const SwingInput& input) const override;
  const PhysicsSettings& settings() const { return settings_; }

 private:
  PhysicsSettings settings_;
};

// A passive rigid pendulum (rod of `length` from a fixed pivot) released from rest at
// `amplitude` radians, integrated with the solver's own RATTLE step for `seconds`.
struct PendulumRun {
  std::vector<double> time, angle, energy;  // every step; energy per unit mass
  double period = 0.0;  // mean time between successive release-side turning points
};
PendulumRun run_pendulum(double length, double gravity, double amplitude, double seconds,
                         double time_step = 1e-3);

}  // namespace brachiate
