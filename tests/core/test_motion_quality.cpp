#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>

#include "courses.hpp"

using namespace brachiate;

TEST_CASE("the quality report catches a torso snap, a joint pop and a hand off its hold", "[quality]") {
  const Scene s = testing::course({{0, 0, 5}, {1.2, 0, 5}, {2.4, 0, 5}});
  const Animation clean = animate(s, testing::all_ids(s), KeyframeSolver{}, {120});
  const MotionQuality q0 = quality(clean);
  REQUIRE(q0.swings.size() == 2);
  CHECK(q0.total.max_torso_turn < 6.0);
  CHECK(q0.total.locked_hand_error < 1e-6);
  CHECK(q0.total.non_finite_frames == 0);

  Animation popped = clean;
  const std::size_t f = popped.frames.size() / 2;
  popped.frames[f].rotation[index(Joint::Hips)] =
      glm::angleAxis(0.5, Vec3{0, 0, 1}) * popped.frames[f].rotation[index(Joint::Hips)];
  for (Vec3& x : popped.frames[f].position) x += Vec3{0.1, 0, 0};
  const MotionQuality q1 = quality(popped);
  CHECK(q1.total.max_torso_turn > 25.0);
  CHECK(q1.total.max_joint_step > 0.09);
  CHECK(q1.total.locked_hand_error > 0.09);
  CHECK_FALSE(q1.ok());
  CHECK_THAT(q1.summary(), Catch::Contains("torso turn"));
}

TEST_CASE("holds exactly two reaches apart animate for each solver and blend weight", "[quality]") {
  const double g = 2 * GibbonParams{}.arm_length;
  const Scene two = testing::course({{0, 0, 5}, {g, 0, 5}});
  const Scene course = testing::course({{0, 0, 5}, {g, 0, 5}, {2 * g, 0, 5}, {2 * g, g, 5}});
  for (const Scene* s : {&two, &course}) {
    for (double w : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      AnimateOptions opt;
      opt.fps = 120;
      opt.default_weight = w;
      const Animation a = animate(*s, testing::all_ids(*s), BlendSolver{}, opt);
      INFO("weight " << w << " holds " << s->handholds.size());
      CHECK(complete(a));
      CHECK(a.swings.size() == s->handholds.size() - 1);
      const MotionQuality q = quality(a);
      CHECK(q.total.non_finite_frames == 0);
      CHECK(q.total.locked_hand_error <= 1e-3);
      CHECK(q.total.bone_length_error <= 1e-3);
    }
  }
}

TEST_CASE("settings out of range are refused by name", "[quality]") {
  KeyframeSettings k;
  k.lateral_corrective = std::nan("");
  CHECK_THROWS_WITH(KeyframeSolver{k}, Catch::Contains("KeyframeSettings.lateral_corrective"));
  k = {};
  k.arm_mass_fraction = 0.5;
  CHECK_THROWS_WITH(KeyframeSolver{k}, Catch::Contains("[0, 0.25]"));
}

TEST_CASE("the motion sweep: physics reaches 99.5% of swings, key-based turns smoothly", "[quality]") {
  int swings = 0, reached = 0, non_finite = 0;
  double key_turn = 0, key_lock = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    const auto c = testing::sweep_course(seed);
    AnimateOptions opt;
    opt.fps = 120;
    const Animation p = animate(c.scene, testing::all_ids(c.scene), PhysicsSolver{}, opt);
    swings += static_cast<int>(c.scene.handholds.size()) - 1;
    for (const SwingRecord& r : p.swings) reached += r.diagnostics.reached ? 1 : 0;
    non_finite += quality(p).total.non_finite_frames;
    const MotionQuality k = quality(animate(c.scene, testing::all_ids(c.scene), KeyframeSolver{}, opt));
    key_turn = std::max(key_turn, k.total.max_torso_turn);
    key_lock = std::max(key_lock, k.total.locked_hand_error);
  }
  INFO("physics reached " << reached << " of " << swings << " swings");
  CHECK(reached >= 0.995 * swings);
  CHECK(non_finite == 0);
  CHECK(key_turn <= 6.0);
  CHECK(key_lock <= 1e-3);
}
