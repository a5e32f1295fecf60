#pragma once
// The common solver interface. Both solvers implement SwingSolver; the blend, the editor and the
// bindings use only this.
#include <brachiate/gait.hpp>
#include <brachiate/rig.hpp>
#include <brachiate/scene.hpp>

#include <array>
#include <string>
#include <vector>

namespace brachiate {

// One swing of a path: the leading hand leaves its hold and grasps `to` while the other hand
// stays locked on `from`.
struct Swing {
  std::size_t index = 0;
  HandholdId from = 0;
  HandholdId to = 0;
  Hand leading = Hand::Left;
  double weight = 0.0;  // solver blend: 0 key-based, 1 physics
  // ---- flight (issue 14): Ricochetal lets the locked hand go and flies to `to` (flight.hpp);
  // Auto is ricochetal beyond two reaches, continuous within them.
  Gait gait = Gait::Continuous;
  // ---- end flight
};

// One swing per consecutive pair of path handholds, hands alternating; the first swing is led
// by `first_leading`, so the other hand starts on path[0].
std::vector<Swing> plan_swings(const std::vector<HandholdId>& path, Hand first_leading = Hand::Left);

struct HandState {
  Vec3 position{0.0};
  HandholdId hold = -1;  // -1: not on a hold
  // How exactly the last swing's rig put the hand on `position`, 0-1: 0 where a handover let it
  // go out of reach of its hold (it hangs at a softened full reach); the next swing starts there.
  double exact = 1.0;
  // --- released arm carried on (issue 14)
  // A free hand's velocity against the torso at the swing's start, in the torso's frame, m/s:
  // the arm a short flight released still swinging round the shoulder, carried on into the next
  // swing's reach. Zero otherwise.
  Vec3 swing_velocity{0.0};
  // --- end
  bool on_hold() const { return hold >= 0; }
};

// The state passed from one swing to the next, whichever solver made it.
struct SwingState {
  Vec3 body{0.0};
  Vec3 body_velocity{0.0};
  Quat orientation{1.0, 0.0, 0.0, 0.0};  // body frame -> world
  Vec3 angular_velocity{0.0};            // rad/s, world; the torso's turn carried into the next swing
  double torso_lean = 1.0;               // 0-1: how far the torso leans from the locked arm towards
                                         // the other (1: between the two arms, both holding)
  std::array<HandState, 2> hands{};      // left, right
  Quat chest{1.0, 0.0, 0.0, 0.0};        // the thorax's turn on the pelvis (hips frame) at the end
                                         // of the last swing: the next one turns it on from there
  // ---- flight (issue 14): the last swing ended on a catch from a flight, the body moving on
  // round the new hold (the next swing starts with that velocity, whatever its gait).
  bool caught = false;
  // ---- end flight
};

// Hanging still from `hold` by the `locked` hand, one reach below it, the shoulder line along
// `travel` with the other hand hanging relaxed. The starting state of a path.
SwingState hanging_state(const Scene& scene, const Rig& rig, HandholdId hold, Hand locked,
                         const Vec3& travel);

struct SwingInput {
  const Scene* scene = nullptr;
  const Rig* rig = nullptr;
  Swing swing;
  SwingState incoming;
  // Poses are returned at local times first_sample + i / sample_rate that fall before the end.
  double sample_rate = 60.0;
  double first_sample = 0.0;
  // The last frame shown before this swing (the last swing's last pose) and its local time
  // (negative), or none: the free elbow's memory carries across the boundary from it.
  const RigPose* previous_pose = nullptr;
  double previous_time = 0.0;
};

struct SwingDiagnostics {
  bool reached = false;
  int retries = 0;
  int loop_arounds = 0;               // times the body went over the hold or the free hand round it
  double max_constraint_error = 0.0;  // metres: locked hand off its hold, arm off one reach
  double energy_start = 0.0;          // body's mechanical energy, joules
  double energy_end = 0.0;
  // ---- compliance (issue 16): the locked hold's energy, joules (0 on a rigid hold): its spring's,
  // k x^2 / 2, plus its kinetic, m v^2 / 2 (m the branch's effective mass; a hand on it is the
  // gibbon's), at the swing's start and end, and what the branch's damping took over the swing.
  // Passive and undamped, energy + hold energy keeps.
  double hold_energy_start = 0.0;
  double hold_energy_end = 0.0;
  double hold_damping_loss = 0.0;
  // ---- end compliance
  std::string message;  // why a swing failed; empty when reached
  // ---- flight (issue 14): a ricochetal swing's release of the locked hand (local time, s; -1:
  // none) and its time in the air, s.
  double release_time = -1.0;
  double flight_time = 0.0;
  double release_phase = 0.0;  // radians ahead of straight below the locked hold at the release
  // ---- end flight
  // --- wind-up (issue 14): half swings round the hold before the release (or, after a catch at
  // flight speed, before the grasp): the legs pumping the energy up, or bleeding it off.
  int half_swings = 0;
  // --- end
  // --- continuous fallback (issue 14): the gait the swing was animated with, and why it differs
  // from the swing's own. A ricochetal swing that no tangent flight joins (a short or steep gap)
  // but whose holds are within two reaches swings continuously instead; `note` says so, naming
  // the swing, why and the gait it used. Empty when the swing took its own gait.
  Gait gait = Gait::Continuous;
  std::string note;
  // --- end
};

struct SwingResult {
  double duration = 0.0;
  std::vector<double> times;  // local times of `poses`
  std::vector<RigPose> poses;
  RigPose end_pose;
  SwingState outgoing;
  SwingDiagnostics diagnostics;
  // ---- compliance (issue 16): where the solver had a compliant locked hold: its displacement
  // along gravity from rest (m) at each pose and, last, at the end pose. Empty for a rigid hold.
  // A handover lets the locked hand go before the catch, so the hand no longer shows the hold.
  std::vector<double> locked_hold;
  // ---- end compliance
};

class SwingSolver {
 public:
  virtual ~SwingSolver() = default;
  virtual std::string name() const = 0;
  virtual SwingResult solve(const SwingInput& input) const = 0;
};

}  // namespace brachiate
