#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>

#include "courses.hpp"
#include <cmath>
#include <random>

using namespace brachiate;

namespace {

constexpr double kG = 9.81;

using testing::all_ids;
using testing::course;

// A random 3D course: each hold within [0.5, 1.0] x two reaches of the last, heights varying.
Scene random_course(std::mt19937_64& rng, int holds) { return testing::random_course(rng, holds, 0.5, 0.6); }

double bend_sign(const RigPose& p, const Rig& rig, Hand h) {
  const Vec3 s = p.at(shoulder_joint(h)), e = p.at(elbow_joint(h)), w = p.at(hand_joint(h));
  const Vec3 axis = glm::normalize(w - s);
  const Vec3 off = (e - s) - glm::dot(e - s, axis) * axis;
  const Vec3 pole = p.rotation[index(Joint::Hips)] * rig.pole_local(h);
  return glm::dot(off, pole);
}

}  // namespace

TEST_CASE("pendulum timing follows the exact large-amplitude period", "[keyframe]") {
  const double L = 0.75;
  CHECK(pendulum_half_period(L, kG, 1e-6) == Approx(M_PI * std::sqrt(L / kG)).epsilon(1e-9));
  // Elliptic-integral period against a fine RK4 integration of theta'' = -(g/L) sin(theta).
  for (double deg : {10.0, 53.13, 90.0, 150.0}) {
    const double amp = deg * M_PI / 180;
    const double T = pendulum_half_period(L, kG, amp);
    double th = -amp, om = 0, t = 0;
    const double dt = 1e-5;
    auto acc = [&](double x) { return -(kG / L) * std::sin(x); };
    while (om >= 0 || t < 0.1) {
      const double k1v = acc(th), k1x = om;
      const double k2v = acc(th + 0.5 * dt * k1x), k2x = om + 0.5 * dt * k1v;
      const double k3v = acc(th + 0.5 * dt * k2x), k3x = om + 0.5 * dt * k2v;
      const double k4v = acc(th + dt * k3x), k4x = om + dt * k3v;
      th += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      om += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      t += dt;
      if (std::abs(t - 0.5 * T) < 0.5 * dt) CHECK(pendulum_angle(L, kG, amp, t) == Approx(th).margin(1e-6));
    }
    CHECK(t == Approx(T).margin(2e-5));  // angular velocity turns at the half period
    CHECK(pendulum_angle(L, kG, amp, 0) == Approx(-amp).margin(1e-9));
    CHECK(pendulum_angle(L, kG, amp, T) == Approx(amp).margin(1e-9));
  }
  CHECK(pendulum_half_period(L, kG, 2.0) > pendulum_half_period(L, kG, 0.5));
}

TEST_CASE("contact pose keeps both arms one reach long, below the span", "[keyframe]") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  const GibbonParams gp;
  const Rig rig = make_rig(gp);
  const double L = gp.arm_length;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a{u(rng) * 3, u(rng) * 3, 5 + u(rng)};
    Vec3 dir = glm::normalize(Vec3{u(rng), u(rng), u(rng)});
    const Vec3 b = a + dir * (2 * L * (0.02 + 0.98 * (0.5 + 0.5 * u(rng))));
    const ContactPose c = contact_pose(a, b, L);
    REQUIRE(glm::length(c.body - a) == Approx(L).margin(1e-9));
    REQUIRE(glm::length(c.body - b) == Approx(L).margin(1e-9));
    CHECK(c.body.z < 0.5 * (a.z + b.z) + 1e-12);  // below the span
    CHECK(glm::dot(c.axis, b - a) == Approx(0).margin(1e-9));
    // The rig puts the pinned hand exactly on its hold, and both up to the 1.2 m spacing of
    // continuous-contact brachiation (wider, no gibbon's two arms span the triangle).
    const Quat o = body_orientation(glm::normalize(a - c.body) + glm::normalize(b - c.body), b - a);
    const RigPose p = pose_rig(rig, c.body, o, {a, b}, Hand::Left);
    CHECK(glm::length(p.at(Joint::LeftHand) - a) < 1e-9);
    if (glm::length(b - a) <= 1.2) CHECK(glm::length(p.at(Joint::RightHand) - b) < 1e-9);
  }
}

TEST_CASE("contact pose degenerate cases", "[keyframe]") {
  const double L = 0.75;
  SECTION("a vertical span puts the body on the hint's side, level with the midpoint") {
    const Vec3 a{0, 0, 6}, b{0, 0, 5};
    const ContactPose c = contact_pose(a, b, L, {0, 0, -1}, {0, 1, 0});
    CHECK(c.vertical);
    CHECK(glm::length(c.body - a) == Approx(L).margin(1e-9));
    CHECK(glm::length(c.body - b) == Approx(L).margin(1e-9));
    CHECK(c.body.z == Approx(5.5).margin(1e-9));
    CHECK(c.body.y == Approx(std::sqrt(L * L - 0.25)).margin(1e-9));
    CHECK(c.body.x == Approx(0).margin(1e-12));
  }
  SECTION("a span of exactly two reaches puts the body at its midpoint") {
    const Vec3 a{0, 0, 5}, b{1.5, 0, 5};
    const ContactPose c = contact_pose(a, b, L);
    CHECK(glm::length(c.body - Vec3{0.75, 0, 5}) < 1e-9);
  }
  SECTION("holds closer together than the shoulders") {
    const Vec3 a{0, 0, 5}, b{0.05, 0, 5};
    const ContactPose c = contact_pose(a, b, L);
    CHECK(glm::length(c.body - a) == Approx(L).margin(1e-9));
    CHECK(c.body.z == Approx(5 - std::sqrt(L * L - 0.025 * 0.025)).margin(1e-9));
    const Rig rig = make_rig({});
    const RigPose p = pose_rig(rig, c.body, body_orientation({0, 0, 1}, {1, 0, 0}), {a, b});
    CHECK(glm::length(p.at(Joint::LeftHand) - a) < 1e-9);
    CHECK(glm::length(p.at(Joint::RightHand) - b) < 1e-9);
  }
  SECTION("both hands on one hold hang straight below it") {
    const ContactPose c = contact_pose({1, 1, 5}, {1, 1, 5}, L);
    CHECK(glm::length(c.body - Vec3{1, 1, 5 - L}) < 1e-12);
  }
  SECTION("holds beyond two reaches are refused") {
    CHECK_THROWS_WITH(contact_pose({0, 0, 5}, {1.6, 0, 5}, L), Catch::Contains("more than two reaches"));
  }
}

TEST_CASE("every frame keeps the locked hand on its hold and the body one reach from it", "[keyframe]") {
  std::mt19937_64 rng(99);
  const KeyframeSolver solver;
  for (int trial = 0; trial < 25; ++trial) {
    const Scene s = trial == 0 ? load_scene("examples/scenes/default.json") : random_course(rng, 8);
    const std::vector<HandholdId> path = trial == 0 ? plan(s).path->handholds : all_ids(s);
    const Animation a = animate(s, path, solver, {60.0, trial % 2 ? Hand::Right : Hand::Left});
    const Rig& rig = a.rig;
    double first_sign[2] = {0, 0};
    for (const SwingRecord& sw : a.swings) {
      CHECK(sw.diagnostics.reached);
      const Hand locked = other(sw.swing.leading);
      const Vec3 hold = s.handhold(sw.swing.from).position;
      const auto f0 = static_cast<std::size_t>(std::ceil(sw.start_time * a.fps - 1e-9));
      const auto f1 = static_cast<std::size_t>(std::ceil((sw.start_time + sw.duration) * a.fps - 1e-9));
      for (std::size_t f = f0; f < f1 && f < a.frames.size(); ++f) {
        const RigPose& p = a.frames[f];
        REQUIRE(std::abs(glm::length(p.body() - hold) - s.gibbon.arm_length) < 1e-9);
        // Beyond the span both arms hold (about 1.2 m) the locked hand lets go in the handover.
        const bool handing_over = a.time(f) > sw.start_time + sw.duration - kHandoverTime;
        if (handing_over && !p.contact[static_cast<std::size_t>(locked)]) continue;
        REQUIRE(glm::length(p.at(hand_joint(locked)) - hold) < (handing_over ? kHoldTolerance : 1e-9));
        REQUIRE(p.contact[static_cast<std::size_t>(locked)]);
      }
    }
    for (std::size_t f = 0; f < a.frames.size(); ++f) {
      const RigPose& p = a.frames[f];
      for (std::size_t j = 1; j < kJointCount; ++j) {
        const double len = glm::length(p.position[j] - p.position[static_cast<std::size_t>(joint_parent(static_cast<Joint>(j)))]);
        REQUIRE(len == Approx(glm::length(rig.rest_offset[j])).margin(1e-9));
      }
      for (Hand h : {Hand::Left, Hand::Right}) {
        const double sign = bend_sign(p, rig, h);
        if (f == 0) first_sign[static_cast<int>(h)] = sign;
        REQUIRE(sign * first_sign[static_cast<int>(h)] > 0);  // elbows never flip
      }
    }
  }
}

TEST_CASE("the body moves without pops, also across swing boundaries", "[keyframe]") {
  std::mt19937_64 rng(5);
  const Scene s = random_course(rng, 12);
  for (double fps : {60.0, 120.0}) {
    const Animation a = animate(s, all_ids(s), KeyframeSolver{}, {fps});
    const double dt = 1.0 / fps;
    double max_acc = 0;
    for (std::size_t f = 1; f + 1 < a.frames.size() - 1; ++f) {
      const Vec3 acc = (a.frames[f + 1].body() - 2.0 * a.frames[f].body() + a.frames[f - 1].body()) / (dt * dt);
      max_acc = std::max(max_acc, glm::length(acc));
    }
    // A 0.75 m pendulum swinging up to 75 degrees accelerates at most about 1.5 g.
    CHECK(max_acc < 2.5 * kG);
    for (const SwingRecord& sw : a.swings) {
      // At each boundary the body is at the top of its swing: momentarily still.
      const double t = sw.start_time;
      const RigPose p0 = a.sample(std::max(0.0, t - dt)), p1 = a.sample(t + dt);
      CHECK(glm::length(p1.body() - p0.body()) / (2 * dt) < 0.05 + 2 * kG * dt);
    }
  }
}

TEST_CASE("a level course at 1.2 m swings in measured gibbon half-cycles", "[keyframe]") {
  std::vector<Vec3> holds;
  for (int i = 0; i < 8; ++i) holds.push_back({1.2 * i, 0, 5});
  const Scene s = course(holds);
  const Animation a = animate(s, all_ids(s), KeyframeSolver{});
  for (std::size_t i = 1; i < a.swings.size(); ++i) {
    CHECK(a.swings[i].duration > 0.8);
    CHECK(a.swings[i].duration < 1.0);
  }
  // Amplitude matters: a wider gap swings slower.
  std::vector<Vec3> wide;
  for (int i = 0; i < 4; ++i) wide.push_back({1.45 * i, 0, 5});
  const Animation w = animate(course(wide), {0, 1, 2, 3}, KeyframeSolver{});
  CHECK(w.swings[2].duration > a.swings[2].duration + 0.05);
}

TEST_CASE("frame rates agree at common times and events alternate hands", "[keyframe]") {
  std::mt19937_64 rng(8);
  const Scene s = random_course(rng, 7);
  const auto path = all_ids(s);
  const Animation a24 = animate(s, path, KeyframeSolver{}, {24});
  const Animation a120 = animate(s, path, KeyframeSolver{}, {120});
  CHECK(a24.end_time == Approx(a120.end_time).epsilon(1e-12));
  for (std::size_t f = 0; f + 1 < a24.frames.size(); ++f) {
    const RigPose& p = a24.frames[f];
    const RigPose& q = a120.frames[5 * f];
    // Body and hands are exact; the clavicle search leaves the shoulders to about 1e-9 m.
    for (std::size_t j = 0; j < kJointCount; ++j) REQUIRE(glm::length(p.position[j] - q.position[j]) < 1e-7);
  }
  std::vector<ContactEvent> grasps;
  for (const ContactEvent& e : a120.events)
    if (e.kind == ContactEvent::Kind::Grasp) grasps.push_back(e);
  REQUIRE(grasps.size() == path.size());
  CHECK(grasps[0].hold == path[0]);
  CHECK(grasps[0].hand == Hand::Right);
  for (std::size_t i = 1; i < grasps.size(); ++i) {
    CHECK(grasps[i].hold == path[i]);
    CHECK(grasps[i].hand == (i % 2 ? Hand::Left : Hand::Right));
    CHECK(a120.frames[grasps[i].frame].contact[static_cast<std::size_t>(grasps[i].hand)]);
    CHECK(std::abs(grasps[i].time - static_cast<double>(grasps[i].frame) / 120.0) < 1.0 / 120.0 + 1e-12);
  }
  // Sampling at a frame time returns that frame.
  const RigPose mid = a120.sample(a120.time(77));
  CHECK(glm::length(mid.body() - a120.frames[77].body()) < 1e-12);
}

TEST_CASE("bad animation input is refused", "[keyframe]") {
  const Scene s = course({{0, 0, 5}, {1.2, 0, 5}, {3.0, 0, 5}});
  CHECK_THROWS_WITH(animate(s, std::vector<HandholdId>{0, 1}, KeyframeSolver{}, {0.0}), Catch::Contains("fps is 0"));
  const Animation a = animate(s, std::vector<HandholdId>{0, 1, 2}, KeyframeSolver{});
  CHECK_FALSE(complete(a));
  CHECK_THAT(a.swings.back().diagnostics.message,
             Catch::Contains("handholds 1 and 2 are 1.80 m apart") && Catch::Contains("more than two reaches"));
  CHECK_THROWS_WITH(animate(s, std::vector<HandholdId>{0, 9}, KeyframeSolver{}), Catch::Contains("path[1] 9 is not a handhold"));
}
