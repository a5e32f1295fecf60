// Flights from low energy and catches into short swings (issue 14), on courses of the wide motion
// sweep (gaps up to the 3 m leap limit, climbs to 40 degrees, gait auto): a leap from a hang at rest
// winds up round its hold before it lets go, a continuous swing caught at flight speed swings
// through its contact pose before the grasp, and a leap no wind-up within the cap can make fails
// with the speed it needs and the speed it had. Before the wind-up the key-based solver reached
// every swing of these courses with pops the report found (13 m/s velocity jumps, 23 m/s hands).
#include <brachiate/brachiate.hpp>
#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <vector>

#include "courses.hpp"

using namespace brachiate;

namespace {

Animation sweep_animation(std::uint64_t seed, const SwingSolver& solver, double weight) {
  const auto c = testing::sweep_course(seed, testing::SweepOptions{3.0, false});
  AnimateOptions o;
  o.fps = 60;
  o.default_weight = weight;
  o.default_gait = Gait::Auto;
  return animate(c.scene, testing::all_ids(c.scene), solver, o);
}

// Every swing reached but the last, which may fail only with a diagnostic naming the speeds.
void check_reached_or_diagnosed(const Animation& a) {
  REQUIRE_FALSE(a.swings.empty());
  for (std::size_t i = 0; i + 1 < a.swings.size(); ++i) {
    INFO("swing " << i << ": " << a.swings[i].diagnostics.message);
    CHECK(a.swings[i].diagnostics.reached);
  }
  const SwingDiagnostics& last = a.swings.back().diagnostics;
  if (!last.reached) {
    INFO(last.message);
    CHECK(last.message.find("needs") != std::string::npos);
    CHECK(last.message.find("m/s") != std::string::npos);
  }
}

}  // namespace

TEST_CASE("a leap from a hang at rest winds up round its hold, and the swing after its catch swings through",
          "[flight]") {
  // Seed 3: swing 0 leaps 1.50 m up 40 degrees from rest, swing 1 is 0.37 m on from the catch.
  const KeyframeSolver key;
  const Animation a = sweep_animation(3, key, 0.0);
  REQUIRE(a.swings.size() >= 3);
  const SwingDiagnostics& leap = a.swings[0].diagnostics, &next = a.swings[1].diagnostics;
  CHECK(leap.reached);
  CHECK(leap.flight_time > 0.1);
  CHECK(leap.half_swings >= 1);  // back round the hold first, then forward and off
  // The pendulum's least swing time holds for the leap (it took 0.335 s from rest).
  CHECK(a.swings[0].duration > 0.75 * M_PI * std::sqrt(0.75 / 9.81));
  CHECK(next.reached);
  CHECK(next.flight_time == 0.0);
  CHECK(next.half_swings >= 1);  // past the contact pose and back, the energy bled off
  const MotionQuality q = quality(a);
  INFO(q.summary());
  CHECK(q.ok());
  // Its swing 5 (3.0 m up 37 degrees from rest) needs more than a wind-up within the cap gives.
  check_reached_or_diagnosed(a);
  CHECK_FALSE(complete(a));
  CHECK(a.swings.back().diagnostics.message.find("wind-up") != std::string::npos);
}

TEST_CASE("wide-sweep courses of leaps and short swings pass the motion-quality report", "[flight][blend][physics]") {
  const KeyframeSolver key;
  const BlendSolver blend;
  const PhysicsSolver physics;
  for (const std::uint64_t seed : {3, 29, 33}) {
    for (const double w : {0.0, 0.5, 1.0}) {
      const SwingSolver& s = w == 0.0 ? static_cast<const SwingSolver&>(key)
                             : w == 1.0 ? static_cast<const SwingSolver&>(physics)
                                        : static_cast<const SwingSolver&>(blend);
      const Animation a = sweep_animation(seed, s, w);
      INFO("seed " << seed << ", weight " << w);
      check_reached_or_diagnosed(a);
      if (seed != 3) CHECK(complete(a));
      const MotionQuality q = quality(a);
      INFO(q.summary());
      // (The physics' catch on seed 29, its swing 10, took 0.81 m/s along the arm before the
      // physics leap was caught tangentially.)
      CHECK(q.ok());
    }
  }
}

// --- reach done before the catch (issue 14)
TEST_CASE("a leap just after a catch keeps its reaching hand's step in limits", "[flight]") {
  // Leaps of 0.5-0.6 s whose reaching arm is the one the flight before released (courses of the
  // wide sweep, gait auto): with the reach timed to end at the catch, the hand turned from the
  // body's pace to rest in the flight's last instants, 5.0-5.8 cm a 1/120 s frame against the body.
  const KeyframeSolver key;
  for (const auto& [seed, swing] : std::vector<std::pair<std::uint64_t, std::size_t>>{{19, 1}, {131, 4}, {162, 2}, {169, 2}})
    for (const double fps : {30.0, 60.0, 120.0}) {
      const auto c = testing::sweep_course(seed, testing::SweepOptions{3.0, false});
      AnimateOptions o;
      o.fps = fps;
      o.default_gait = Gait::Auto;
      const Animation a = animate(c.scene, testing::all_ids(c.scene), key, o);
      INFO("seed " << seed << ", swing " << swing << ", " << fps << " fps");
      REQUIRE(a.swings.size() > swing);
      REQUIRE(a.swings[swing].diagnostics.reached);
      CHECK(a.swings[swing - 1].diagnostics.flight_time > 0.0);  // begun by a catch
      CHECK(a.swings[swing].diagnostics.flight_time > 0.25);
      CHECK(a.swings[swing].duration < 1.0);
      const MotionQuality q = quality(a);
      const SwingQuality& sq = q.swings[swing];
      INFO(sq.max_step_joint << " at frame " << sq.max_step_frame);
      CHECK(sq.max_joint_step < q.limits.joint_step);
      CHECK(sq.max_torso_turn < q.limits.torso_turn);
    }
}
// --- end
