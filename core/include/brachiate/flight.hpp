#pragma once
// Ricochetal flight (issue 14): the body lets go of one hold on its swing circle, flies a
// ballistic parabola, and meets the swing circle of the next hold as the hand there catches it.
// The parabola leaves the first circle and meets the second tangentially (Bertram, Ruina, Cannon,
// Chang & Coleman 1999, J Exp Biol 202:2609): the velocity at release is the swing's own, and at
// the catch it is all along the new circle, so the catch costs no energy and nothing pops.
#include <brachiate/gait.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/physics_solver.hpp>
#include <brachiate/planner.hpp>
#include <brachiate/scene.hpp>

#include <optional>
#include <string>
#include <vector>

namespace brachiate {

// One tangent flight from hold `from` to hold `to` in the vertical plane through both.
struct FlightArc {
  Vec3 from{0.0}, to{0.0};     // the holds
  Vec3 gravity{0.0, 0.0, -9.81};
  double reach = 0.75;         // body centre to hand, m
  Vec3 release{0.0};           // body centre as the hand lets go: one reach from `from`
  Vec3 release_velocity{0.0};  // perpendicular to the arm (the circle's tangent)
  Vec3 catch_point{0.0};       // body centre as the other hand takes `to`: one reach from it
  Vec3 catch_velocity{0.0};    // perpendicular to the arm to `to`
  double release_phase = 0.0;  // radians from straight below `from`, positive ahead (towards `to`)
  double catch_phase = 0.0;    // radians from straight below `to`, negative behind it
  double duration = 0.0;       // s in the air
  double speed() const;        // release speed, m/s
  // The exact parabola: release + v t + g t^2 / 2, and its velocity, at t in [0, duration].
  Vec3 position(double t) const;
  Vec3 velocity(double t) const;
};

// The tangent flight that releases at `release_phase` (radians ahead of straight below `from`),
// or none when no parabola from there meets the circle of `to` tangentially, moving on forward,
// at a phase within 85 degrees of straight below it. Holds less than 1 mm apart horizontally
// have no flight plane: none.
std::optional<FlightArc> tangent_flight(const Vec3& from, const Vec3& to, double reach, const Vec3& gravity,
                                        double release_phase);

// The flight a ricochetal swing flies: of the tangent flights at least 0.1 s long, the one whose
// release phase is nearest 45 degrees (on level holds the catch then mirrors it, and a course of
// even spacing swings from -45 to 45 degrees without gaining or losing energy). None: no tangent
// flight joins the holds.
std::optional<FlightArc> plan_flight(const Vec3& from, const Vec3& to, double reach, const Vec3& gravity);

// The flight edges' default cost, metres: the gap plus the height a fall takes to reach the
// release speed (v^2 / 2 g), with v the least launch speed of a projectile over the gap less two
// arms held at 45 degrees. A cheap bound of the flight's energy per weight; flights that swinging
// can replace cost more than the swings.
double flight_cost(const Handhold& a, const Handhold& b, double reach, double gravity);

// --- continuous fallback (issue 14)
// A ricochetal swing that no tangent flight joins (plan_flight finds none: a gap too short for a
// flight of 0.1 s, or too steep for a parabola to meet the next circle moving on forward) but
// whose holds are within two reaches swings continuously instead. For such a swing: the note its
// diagnostics carry (the swing, why, and that it swung continuously); empty for every other swing
// (one beyond two reaches with no flight still fails with the reason). Every solver falls back
// so (KeyframeSolver, PhysicsSolver, and BlendSolver, whose two sides both see the continuous swing).
std::string continuous_fallback(const SwingInput& input);
// The fallback run: for such a swing, `solver`'s continuous swing with the note in its
// diagnostics; nullopt for every other swing (the solver solves it as it is).
std::optional<SwingResult> solve_continuous_fallback(const SwingSolver& solver, const SwingInput& input);
// Why no tangent flight joins two holds: the gap too short (its longest tangent flight under
// 0.1 s) or too steep (none at all), with the gap and the climb.
std::string no_flight_reason(const Scene& scene, HandholdId from, HandholdId to, double reach);
// --- end

// The ricochetal and caught swings of the key-based solver (KeyframeSolver::solve hands them
// here): a swing with gait Ricochetal, or whose incoming state is a catch from a flight.
bool flight_swing_applies(const SwingInput& input);
SwingResult solve_flight_swing(const SwingInput& input, const KeyframeSettings& settings);
// A swing that cannot begin (no flight or no contact pose joins its holds): the pose it starts
// in, the locked hand on its hold and the free one where the last swing left it, the incoming
// state handed on unchanged and `message` saying why. The key-based and flight swings fail so.
SwingResult failed_at_start(const SwingInput& input, std::string message);
// The physics solver's ricochetal swings (PhysicsSolver::solve hands them here): the swing round
// the hold simulated at the solver's step, the legs pumping towards the planned flight's energy
// (at most PhysicsSettings::bias g), the release found by shooting the free flight from every
// step, the catch where the body first comes within reach of the next hold. A leap the swing
// cannot make fails with the speed it needs and the speed it had.
SwingResult solve_flight_physics(const SwingInput& input, const PhysicsSettings& settings);
// The BlendSolver's ricochetal swings at weight w in (0, 1): released at the weight-mixed release
// phase of the two solvers on the exact tangent flight from there (so the blend flies a
// ballistic parabola and its hand takes the hold), the way round the hold before it the two
// solvers' ways mixed frame by frame and eased onto that release. A leap either solver cannot
// make fails the blend with that solver's message.
SwingResult solve_flight_blend(const SwingInput& input, const PhysicsSettings& physics, double w);

// How an animation spends its time: the share in the air, its flights and its speed.
struct FlightStats {
  std::size_t swings = 0, flights = 0;
  double duration = 0.0;     // s, the swings (the settle at the goal left out)
  double flight_time = 0.0;  // s in the air
  double distance = 0.0;     // m from the first hold to the last, along the holds
  double flight_fraction() const { return duration > 0 ? flight_time / duration : 0.0; }
  double speed() const { return duration > 0 ? distance / duration : 0.0; }  // m/s
};
struct Animation;
FlightStats flight_stats(const Animation& animation);
// The parabola swing `swing` of `animation` flew, recovered from its frames in the air (which lie
// on it exactly, whichever solver made them): the release and velocity, the catch, the time in
// the air. None for a swing without a flight or with fewer than two frames in the air. The view
// draws these arcs.
std::optional<FlightArc> flown_flight(const Scene& scene, const Animation& animation, std::size_t swing);

// The NoPath's leap (planner.cpp calls it when a search runs dry): the shortest gap between the
// reachable slots and those the goal is reachable from. `reached` is by slot.
void explain_leap(const ReachGraph& graph, std::uint32_t goal_slot, const std::vector<char>& reached, NoPath& out);

}  // namespace brachiate
