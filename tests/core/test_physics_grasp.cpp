// The physics solver's motion at the grasp, as the motion-quality report reads it: a body caught
// with its new arm bent straightens it gently (the 30 fps sweep's steep short descents broke the
// 0.5 m/s velocity-jump limit when it straightened in 0.12 s at up to 5 g), and a leap is caught
// tangentially, the flight's closest approach on the arm's circle, so the arm takes up no velocity
// along it (caught at the first moment within reach, the arm took 0.6-1.9 m/s along it).
#include <brachiate/brachiate.hpp>
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "courses.hpp"

using namespace brachiate;
using namespace brachiate::testing;

namespace {

Animation physics_course(const Scene& s, double fps, Gait gait = Gait::Continuous) {
  AnimateOptions o;
  o.fps = fps;
  o.default_weight = 1.0;
  o.default_gait = gait;
  return animate(s, all_ids(s), PhysicsSolver{}, o);
}

// The body's largest acceleration within `window` s either side of time `t`, read from frames at
// 1 kHz (the solver's own step: the frames are its samples).
double peak_accel_near(const Animation& a, double t, double window) {
  double peak = 0.0;
  const double h = 1.0 / a.fps;
  for (std::size_t f = 1; f + 1 < a.frames.size(); ++f) {
    if (std::abs(a.time(f) - t) > window) continue;
    const Vec3 acc = (a.frames[f + 1].body() - 2.0 * a.frames[f].body() + a.frames[f - 1].body()) / (h * h);
    peak = std::max(peak, glm::length(acc));
  }
  return peak;
}

}  // namespace

TEST_CASE("physics at 30 fps: the steep short descents' grasps keep the velocity-jump limit", "[physics][grasp]") {
  // The 8 courses of the 1,000-course sweep that broke it (gaps 0.58-0.87 m, 28-40 degrees down;
  // seed 441's swing 8 read 0.78 m/s at 30 fps, 0.54 at 60 and 0.30 at 120).
  for (const std::uint64_t seed : {19, 441, 468, 840, 890, 945, 954, 992}) {
    const SweepCourse c = sweep_course(seed);
    const Animation a = physics_course(c.scene, 30.0);
    const MotionQuality q = quality(a);
    INFO("seed " << seed << "\n" << q.summary());
    CHECK(complete(a));
    CHECK(q.ok());
    // With a margin: the sweep's worst at 30 fps after the fix is 0.37 m/s.
    CHECK(q.total.boundary_velocity_jump < 0.45);
  }
}

TEST_CASE("physics: seed 441's grasp with a bent arm straightens it at under 1.5 g at every frame rate",
          "[physics][grasp]") {
  const SweepCourse c = sweep_course(441);
  // Its swing 8 (0.84 m, 39 degrees down) is caught with the body 0.54 m from the new hold.
  const Animation fine = physics_course(c.scene, 1000.0);
  REQUIRE(fine.swings.size() > 9);
  const SwingRecord& s8 = fine.swings[8];
  REQUIRE(s8.diagnostics.reached);
  const double grasp = s8.start_time + s8.duration;
  const Vec3 B = c.scene.handholds[9].position;
  const std::size_t at = static_cast<std::size_t>(std::llround(grasp * fine.fps));
  REQUIRE(at < fine.frames.size());
  CHECK(glm::length(fine.frames[at].body() - B) < 0.6);  // caught with the arm bent
  // Gravity's pull along the swing (up to 9.8 m/s^2) plus the arm's straightening, at most half
  // a g; it was 48 m/s^2 as the arm straightened in 0.12 s.
  CHECK(peak_accel_near(fine, grasp, 0.1) < 15.0);
  for (const double fps : {30.0, 60.0, 120.0}) {
    const Animation a = physics_course(c.scene, fps);
    const MotionQuality q = quality(a);
    INFO(fps << " fps\n" << q.summary());
    CHECK(q.ok());
    REQUIRE(q.swings.size() > 8);
    CHECK(q.swings[8].boundary_velocity_jump < 0.4);
  }
}

TEST_CASE("physics: a leap is caught tangentially, the arm taking up no velocity along it", "[physics][grasp][flight]") {
  // Wide-sweep courses (gaps to 3 m, gait auto) whose catches took 0.54-1.83 m/s along the arm:
  // seed 108's swing 4 (2.57 m up 25 degrees) and swing 13 (2.68 m down 30, after a catch),
  // seed 124's swing 20 (2.02 m down 39), seed 130's swing 2 (2.29 m down 36).
  struct Leap {
    std::uint64_t seed;
    std::size_t swing;
  };
  for (const Leap& l : {Leap{108, 4}, Leap{108, 13}, Leap{124, 20}, Leap{130, 2}}) {
    const SweepCourse c = sweep_course(l.seed, SweepOptions{3.0, false});
    const Animation a = physics_course(c.scene, 60.0, Gait::Auto);
    INFO("seed " << l.seed << " swing " << l.swing);
    REQUIRE(a.swings.size() > l.swing + 1);
    const SwingRecord& leap = a.swings[l.swing];
    REQUIRE(leap.diagnostics.reached);
    REQUIRE(leap.diagnostics.flight_time > 0.0);
    // Caught on the arm's circle or within 4 cm of it, moving across the arm.
    const Vec3 B = c.scene.handholds[l.swing + 1].position;
    const double t_catch = leap.start_time + leap.duration, h = 1e-3;
    const Vec3 at = a.sample(t_catch).body();
    const double L = c.scene.gibbon.arm_length, d = glm::length(at - B);
    CHECK(d <= L + 1e-9);
    CHECK(d >= L - 0.04 - 1e-9);
    // Moving across the arm as the hand takes the hold: the body's velocity just before the
    // catch (the flight's) has next to nothing along it.
    const Animation fine = physics_course(c.scene, 1000.0, Gait::Auto);  // the solver's own samples
    const Vec3 v_in = (fine.sample(t_catch).body() - fine.sample(t_catch - h).body()) / h;
    CHECK(glm::length(v_in) > 1.0);  // at flight speed
    CHECK(std::abs(glm::dot(v_in, (at - B) / d)) < 0.05);
    CHECK(a.swings[l.swing + 1].diagnostics.reached);
    // The report's velocity change across release and catch, and the hand's speed at the catch.
    const MotionQuality q = quality(a);
    INFO(q.summary());
    REQUIRE(q.swings.size() > l.swing + 1);
    CHECK(q.swings[l.swing].boundary_velocity_jump < 0.1);
    CHECK(q.swings[l.swing].grasp_speed < 1.0);
    CHECK(q.swings[l.swing].ok());
    CHECK(q.swings[l.swing + 1].ok());
  }
}

TEST_CASE("physics: a leap that comes in too fast for a tangent catch fails naming the numbers", "[physics][grasp][flight]") {
  // 1.8 m down 39 degrees, the body coming in under its hold at 4 m/s with no legs to brake it
  // (bias 0) and no backswing to bleed it off: every release within reach flies deep inside it.
  const double drop = 1.8 * std::sin(39.0 * M_PI / 180.0), run = 1.8 * std::cos(39.0 * M_PI / 180.0);
  const Scene s = course({{0, 0, 5}, {run, 0, 5 - drop}});
  const Rig rig = make_rig(s.gibbon);
  SwingInput in = first_swing_input(s, rig, 60.0);
  in.swing.gait = Gait::Ricochetal;
  in.swing.weight = 1.0;
  in.incoming.body_velocity = Vec3{4.0, 0, 0};
  in.incoming.caught = true;
  PhysicsSettings ps;
  ps.bias = 0.0;
  ps.max_retries = 0;
  const SwingResult r = PhysicsSolver{ps}.solve(in);
  INFO(r.diagnostics.message);
  CHECK_FALSE(r.diagnostics.reached);
  CHECK(r.diagnostics.message.find("too fast for a tangent catch") != std::string::npos);
  CHECK(r.diagnostics.message.find("along the arm") != std::string::npos);
  CHECK(r.diagnostics.message.find("came in at 4.00 m/s") != std::string::npos);
  CHECK(r.diagnostics.message.find("(1.80 m, -39 degrees)") != std::string::npos);
}
