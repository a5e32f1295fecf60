#include <brachiate/brachiate.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "courses.hpp"

using namespace brachiate;

namespace {
// The largest step of any joint between a frame and the one before, over frames [first, last].
struct JointStep {
  double metres = 0.0;
  std::string where;  // "LeftForeArm at frame 3633"
};
JointStep worst_joint_step(const Animation& a, std::size_t first, std::size_t last) {
  JointStep w;
  for (std::size_t f = std::max<std::size_t>(first, 1); f <= last && f < a.frames.size(); ++f)
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double step = glm::length(a.frames[f].position[j] - a.frames[f - 1].position[j]);
      if (step > w.metres) w = {step, std::string(joint_name(static_cast<Joint>(j))) + " at frame " + std::to_string(f)};
    }
  return w;
}
}  // namespace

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

TEST_CASE("the hang at the goal turns the torso smoothly after any solver", "[quality]") {
  // Sweep course 829 blended at 0.5 ends with its torso far from hanging under the goal; the
  // settle turned it by 47 degrees in one frame 0.8 s in (one turn from the last swing's torso,
  // flipped when the hold's direction passed opposite it).
  const Scene s = testing::sweep_course(829).scene;
  for (double w : {0.0, 0.5, 1.0}) {
    AnimateOptions opt;
    opt.fps = 120;
    opt.default_weight = w;
    const Animation a = animate(s, testing::all_ids(s), BlendSolver{}, opt);
    REQUIRE(complete(a));
    const double end = a.swings.back().start_time + a.swings.back().duration;
    double worst = 0.0;
    for (std::size_t f = 1; f < a.frames.size(); ++f) {
      if (a.time(f - 1) < end) continue;
      const Quat q0 = a.frames[f - 1].rotation[index(Joint::Hips)], q1 = a.frames[f].rotation[index(Joint::Hips)];
      worst = std::max(worst, 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(q0, q1)))) * 180.0 / 3.141592653589793);
    }
    INFO("weight " << w << ": the settle's largest torso turn " << worst << " degrees a frame");
    CHECK(worst <= 6.0);
  }
}

TEST_CASE("the hang at the goal starts from the last swing's elbows, with no pop at 1000 fps", "[quality]") {
  // Sweep course 7's hang began with the dropping arm posed afresh: its elbow jumped 4.1 cm in the
  // first 1 ms frame (and stood still after), a pop a 120 fps frame hid under the 5 cm step limit.
  // Now the elbow turns onto its pole from where the grasp left it, at most the rig's 5.4 m/s.
  const Scene s = testing::sweep_course(7).scene;
  for (double w : {0.0, 0.5, 1.0}) {
    AnimateOptions opt;
    opt.fps = 1000;
    opt.default_weight = w;
    const Animation a = animate(s, testing::all_ids(s), BlendSolver{}, opt);
    REQUIRE(complete(a));
    const double end = a.swings.back().start_time + a.swings.back().duration;
    // Frames from 10 ms before the hang's start to 100 ms into it.
    const JointStep step = worst_joint_step(a, static_cast<std::size_t>(std::ceil((end - 0.01) * opt.fps - 1e-9)),
                                            static_cast<std::size_t>(std::floor((end + 0.1) * opt.fps + 1e-9)));
    const double worst = step.metres;
    INFO("weight " << w << ": the largest joint step about the hang's start " << worst << " m (" << step.where << ")");
    // 5.4 mm (the rig's elbow speed cap) key-based and physics; the 0.5 blend 9.8 mm, its last
    // frame shown a few millimetres off its end pose, which the hang starts from (1.8 mm before
    // the physics grasp eased its controller in, 4.4 mm after: the physics' free hand comes within
    // the 4 mm capture radius and its end pose puts it on the hold).
    CHECK(worst < (w == 0.5 ? 0.011 : 0.0056));
  }
}

TEST_CASE("a key-based swing starts with the thorax and elbows where the swing before left them", "[quality]") {
  // Sweep course 6 at 1000 fps: after each handover (a span both arms cannot hold) the next swing's
  // first frame turned the thorax less, posing the hand left short as a soft free hand: the neck
  // and shoulders jumped 1.6 cm and the locked elbow 3.8 cm in one 1 ms frame (swings 2, 3, 8 and
  // 17), a pop a 120 fps frame hid under the 5 cm step limit.
  const Scene s = testing::sweep_course(6).scene;
  AnimateOptions opt;
  opt.fps = 1000;
  const Animation a = animate(s, testing::all_ids(s), KeyframeSolver{}, opt);
  REQUIRE(complete(a));
  REQUIRE(a.swings.size() >= 18);
  JointStep worst;
  for (const SwingRecord& sw : a.swings) {
    if (sw.swing.index == 0) continue;
    const auto f0 = static_cast<std::size_t>(std::ceil(sw.start_time * opt.fps - 1e-9));
    const JointStep step = worst_joint_step(a, f0 - 3, f0 + 3);
    if (step.metres > worst.metres) worst = {step.metres, step.where + " (swing " + std::to_string(sw.swing.index) + ")"};
  }
  INFO("the largest joint step about a swing's start " << worst.metres << " m (" << worst.where << ")");
  CHECK(worst.metres < 0.006);  // 6 m/s at 1000 fps, the report's 5 cm per 1/120 s
}

TEST_CASE("per-frame measures are per 1/120 s at every frame rate", "[quality]") {
  // The same key-based motion exported at 30, 60 and 120 fps: a joint's step and the torso's turn
  // per 1/120 s agree (a 30 fps frame moves four times as far; it was counted 16 times over, and
  // every swing of the default scene at 30 fps was marked broken in the editor).
  const Scene s = testing::course({{0, 0, 5}, {1.2, 0, 5}, {2.4, 0.3, 5.2}, {3.5, 0, 5}});
  const MotionQuality q120 = quality(animate(s, testing::all_ids(s), KeyframeSolver{}, {120}));
  for (double fps : {30.0, 60.0}) {
    const MotionQuality q = quality(animate(s, testing::all_ids(s), KeyframeSolver{}, {fps}));
    INFO(fps << " fps: step " << q.total.max_joint_step << " m, turn " << q.total.max_torso_turn << " deg, at 120: "
              << q120.total.max_joint_step << ", " << q120.total.max_torso_turn);
    CHECK(q.total.max_joint_step == Approx(q120.total.max_joint_step).epsilon(0.15));
    CHECK(q.total.max_torso_turn == Approx(q120.total.max_torso_turn).epsilon(0.15));
    CHECK(q.ok());
  }
  // The hand's speed as it grasps, too: read over one 1/30 s frame, the default scene's hand
  // easing onto its hold showed 1.20 m/s (over the limit) where 120 fps reads 0.41 m/s. A
  // parabola through 1/15 s of frames cannot follow the last 1/60 s exactly: 0.2 m/s apart.
  const Scene d = load_scene("examples/scenes/default.json");
  const auto found = plan(d);
  REQUIRE(found.path);
  const std::vector<HandholdId> path = found.path->handholds;
  const MotionQuality d120 = quality(animate(d, path, KeyframeSolver{}, {120}));
  for (double fps : {30.0, 60.0}) {
    const MotionQuality q = quality(animate(d, path, KeyframeSolver{}, {fps}));
    INFO(fps << " fps: grasp speed " << q.total.grasp_speed << " m/s, at 120: " << d120.total.grasp_speed);
    CHECK(q.total.grasp_speed == Approx(d120.total.grasp_speed).margin(0.2));
    CHECK(q.ok());
  }
}

TEST_CASE("a loop-around is a free hand winding a full turn round its hold, not passing by it", "[quality]") {
  // The first swing's free hand is moved onto a path round the locked hold, in the swing plane:
  // two full turns count as loop-arounds; forty passes to and fro within 5 cm of the hold, and a
  // hand swinging over the top and back, count none.
  const Scene s = testing::course({{0, 0, 5}, {1.2, 0, 5}, {2.4, 0, 5}});
  const Animation clean = animate(s, testing::all_ids(s), KeyframeSolver{}, {120});
  const SwingRecord& sw = clean.swings[0];
  const std::size_t f0 = static_cast<std::size_t>(std::ceil(sw.start_time * 120)) + 2;
  const std::size_t f1 = static_cast<std::size_t>(std::floor((sw.start_time + sw.duration) * 120)) - 2;
  REQUIRE(f1 > f0 + 50);
  const Joint hand = hand_joint(sw.swing.leading);
  auto with_path = [&](auto&& at) {
    Animation a = clean;
    for (std::size_t f = f0; f <= f1; ++f) a.frames[f].position[index(hand)] = sw.from_position + at(double(f - f0) / double(f1 - f0));
    return quality(a).swings[0].loop_arounds;
  };
  const double pi = 3.141592653589793;
  CHECK(with_path([&](double u) { return 0.4 * Vec3{std::sin(4 * pi * u), 0, -std::cos(4 * pi * u)}; }) == 2);
  CHECK(with_path([&](double u) { return Vec3{0.3 * std::sin(40 * pi * u), 0, 0.04 * std::cos(40 * pi * u)}; }) == 0);
  CHECK(with_path([&](double u) { const double a = 0.9 * pi * std::sin(6 * pi * u); return 0.4 * Vec3{std::sin(a), 0, -std::cos(a)}; }) == 0);
  // A reach-over's hand (course 572 at weight 0.75): under the hold forwards 0.5 m down, back
  // 13 cm under it and forwards again 16 cm under it is no turn round the hold (with a band of a
  // fifth of a reach the middle pass went uncounted and the two forward ones made a full turn).
  CHECK(with_path([&](double u) {
          const Vec3 p[4] = {{-0.3, 0, -0.5}, {0.3, 0, -0.5}, {-0.1, 0, -0.13}, {0.2, 0, -0.16}};
          const double f = std::min(u * 3.0, 2.999999);
          const int i = static_cast<int>(f);
          return glm::mix(p[i], p[i + 1], f - i);
        }) == 0);
  // A zig-zag's hand a metre to the side of the swing plane, 0.2 m over the hold's height, passes
  // beside the hold, not over it: going on to pass back under it is no turn round it (read in the
  // plane alone, its shadow crossed over the hold and the two made a full turn).
  CHECK(with_path([&](double u) {
          const Vec3 p[4] = {{-0.3, 1.0, 0.2}, {0.3, 1.0, 0.2}, {0.3, 0, -0.4}, {-0.3, 0, -0.4}};
          const double f = std::min(u * 3.0, 2.999999);
          const int i = static_cast<int>(f);
          return glm::mix(p[i], p[i + 1], f - i);
        }) == 0);
}

TEST_CASE("hovering is a body held up over its hold, not one falling from up there", "[quality]") {
  // The first swing's whole body is moved onto a path above its locked hold (every joint by the
  // same offset): held still 0.3 m above it for the swing counts its whole time; let go from
  // there and falling round the arm (a pendulum from 0.3 m up, as after a steep descent) counts
  // none; falling at half a free fall's speed (braked) counts as held up.
  const Scene s = testing::course({{0, 0, 5}, {1.2, 0, 5}, {2.4, 0, 5}});
  const Animation clean = animate(s, testing::all_ids(s), KeyframeSolver{}, {120});
  const SwingRecord& sw = clean.swings[0];
  const std::size_t f0 = static_cast<std::size_t>(std::ceil(sw.start_time * 120));
  const std::size_t f1 = static_cast<std::size_t>(std::floor((sw.start_time + sw.duration) * 120)) - 1;
  REQUIRE(f1 > f0 + 60);
  auto hover = [&](auto&& height) {  // height above the hold at time t after the swing starts
    Animation a = clean;
    for (std::size_t f = f0; f <= f1; ++f) {
      const Vec3 want = sw.from_position + Vec3{0.2, 0, height(double(f - f0) / 120.0)};
      const Vec3 shift = want - a.frames[f].body();
      for (Vec3& x : a.frames[f].position) x += shift;
    }
    return quality(a).swings[0].hover_time;
  };
  const double g = 9.81;
  const double held = hover([](double) { return 0.3; });
  CHECK(held == Approx(double(f1 - f0) / 120.0).margin(2.0 / 120.0));
  CHECK(hover([&](double t) { return 0.3 - 0.5 * g * t * t; }) <= 5.0 / 120.0);  // only its first 30 ms, near still
  CHECK(hover([&](double t) { return 0.3 - 0.125 * g * t * t; }) >= 0.2);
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
      INFO(q.summary());
      CHECK(q.total.non_finite_frames == 0);
      CHECK(q.total.locked_hand_error <= 1e-3);
      CHECK(q.total.bone_length_error <= 1e-3);
      // 1.5 m is wider than two arms and the shoulders span (1.23 m): the old hold's hand lets
      // go in the handover before each catch, no earlier, and the new hand lands on its hold.
      CHECK(q.total.early_release > 0.1);
      CHECK(q.total.early_release <= kHandoverTime + 1e-9);
      CHECK(q.total.grasp_speed <= q.limits.grasp_speed);
      CHECK(q.total.max_hand_foot_speed <= q.limits.hand_foot_speed);  // the handing-over arm too
      for (std::size_t i = 0; i + 1 < a.frames.size(); ++i)
        for (const SwingRecord& sw : a.swings)
          if (a.time(i) >= sw.start_time + sw.duration - 1e-9 && a.time(i) < sw.start_time + sw.duration + 1.0 / opt.fps) {
            CHECK(a.frames[i].contact[static_cast<std::size_t>(sw.swing.leading)]);
            CHECK(a.frames[i].hold[static_cast<std::size_t>(sw.swing.leading)] == sw.swing.to);
          }
    }
  }
}

// Two arms and the shoulders span 1.23 m at most with the body placed just so; 1.1 m leaves room.
TEST_CASE("within the span both arms hold, the locked hand never lets go before the catch", "[quality]") {
  for (double g : {0.6, 0.9, 1.1}) {
    // Every gap exactly g: along x, turning in the plane, then climbing.
    const Scene s = testing::course({{0, 0, 5}, {g, 0, 5}, {1.8 * g, 0.6 * g, 5}, {2.4 * g, 0.6 * g, 5 + 0.8 * g}});
    for (double w : {0.0, 0.5, 1.0}) {
      AnimateOptions opt;
      opt.fps = 60;
      opt.default_weight = w;
      const Animation a = animate(s, testing::all_ids(s), BlendSolver{}, opt);
      INFO("gap " << g << " weight " << w);
      REQUIRE(complete(a));
      const MotionQuality q = quality(a);
      CHECK(q.total.early_release == 0.0);
      CHECK(q.total.locked_hand_error <= 1e-3);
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

TEST_CASE("the motion sweep: 1,000 random courses through both solvers and blends", "[quality][sweep]") {
  // Courses 1-1000 of the sweep generator (odd ones with exact two-reach gaps and gaps under
  // 0.5 m): 450 key-based, 450 physics, 100 blends at 0.25, 0.5 and 0.75.
  struct Tally {
    int swings = 0, reached = 0, non_finite = 0, core = 0, core_reached = 0, turn_broken = 0;
    int shoulder_steps = 0, elbow_steps = 0, hand_steps = 0;  // swings whose largest step over the limit is a shoulder's, an elbow's
    int foot_steps = 0, hovering = 0;                         // ... a foot's; swings with the body held up over the hold
    int courses = 0, courses_broken = 0;                      // courses breaking any limit of the report
    int loops = 0;                                            // loop-arounds by the report's winding test
    double turn = 0, lock = 0, bone = 0, hand_speed = 0, step = 0;
  };
  Tally key, phys, blend;
  const BlendSolver blender;
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    const auto c = testing::sweep_course(seed);
    AnimateOptions opt;
    opt.fps = 120;
    // Every tenth course a blend (weights 0.25, 0.5, 0.75 in turn); of the rest, even seeds
    // key-based and odd ones physics (odd seeds are the edge courses, so both solvers get them).
    const double blends[3] = {0.25, 0.5, 0.75};
    const bool is_blend = seed % 10 == 4, is_key = !is_blend && seed % 4 < 2;
    opt.default_weight = is_blend ? blends[(seed / 10) % 3] : is_key ? 0.0 : 1.0;
    Tally& t = is_blend ? blend : is_key ? key : phys;
    const Animation a = animate(c.scene, testing::all_ids(c.scene), blender, opt);
    const MotionQuality q = quality(a);
    const int planned = static_cast<int>(c.scene.handholds.size()) - 1;
    t.swings += planned;
    for (const SwingRecord& r : a.swings) t.reached += r.diagnostics.reached ? 1 : 0;
    for (int i = 0; i < planned; ++i) {
      const Vec3 d = c.scene.handholds[i + 1].position - c.scene.handholds[i].position;
      const double gap = glm::length(d), climb = std::asin(std::abs(d.z) / gap) * 180 / M_PI;
      if (climb <= 30 && gap >= 0.5 && gap <= 1.5) {
        ++t.core;
        if (i < static_cast<int>(a.swings.size()) && a.swings[i].diagnostics.reached) ++t.core_reached;
      }
    }
    t.non_finite += q.total.non_finite_frames;
    ++t.courses;
    t.courses_broken += q.ok() ? 0 : 1;
    t.loops += q.total.loop_arounds;
    t.turn = std::max(t.turn, q.total.max_torso_turn);
    for (const SwingQuality& sq : q.swings) {
      t.turn_broken += sq.max_torso_turn > q.limits.torso_turn ? 1 : 0;
      if (sq.max_joint_step > q.limits.joint_step) {
        const bool elbow = sq.max_step_joint.find("ForeArm") != std::string::npos;
        const bool shoulder = !elbow && sq.max_step_joint.find("Arm") != std::string::npos;
        t.shoulder_steps += shoulder ? 1 : 0;
        t.elbow_steps += elbow ? 1 : 0;
        t.hand_steps += sq.max_step_joint.find("Hand") != std::string::npos ? 1 : 0;
        t.foot_steps += sq.max_step_joint.find("Foot") != std::string::npos ? 1 : 0;
      }
      t.hovering += sq.hover_time > 0.25 ? 1 : 0;
    }
    t.lock = std::max(t.lock, q.total.locked_hand_error);
    t.bone = std::max(t.bone, q.total.bone_length_error);
    t.hand_speed = std::max(t.hand_speed, q.total.max_hand_foot_speed);
    t.step = std::max(t.step, q.total.max_joint_step);
  }
  for (const Tally* t : {&key, &phys, &blend}) {
    INFO((t == &key ? "key-based" : t == &phys ? "physics" : "blends") << ": reached " << t->reached << " of "
         << t->swings << ", core " << t->core_reached << " of " << t->core << ", torso turn " << t->turn
         << " deg/frame, locked hand " << t->lock << " m, bone " << t->bone << " m, hand speed " << t->hand_speed);
    CHECK(t->reached >= 0.995 * t->swings);
    // Climbs to 30 degrees, gaps 0.5-1.5 m (a swing after a missed one counts as missed too).
    CHECK(t->core_reached >= 0.995 * t->core);
    CHECK(t->non_finite == 0);
    CHECK(t->lock <= 1e-3);
    CHECK(t->bone <= 1e-3);
    // Shoulders no longer jump when an arm straightens or a handover lets the old hold go (the
    // clavicle swept its range in a frame: 2.4% of key-based swings, 3% of physics ones).
    INFO("swings whose shoulder steps over 5 cm a frame: " << t->shoulder_steps << ", elbow: " << t->elbow_steps);
    CHECK(t->shoulder_steps <= 0.005 * t->swings);
    // The feet, tucked, no longer sweep 6-7 m/s through the bottom of a two-reach swing (they
    // stepped over 5 cm a frame on 4% of physics swings); no body is held up over its hold (a
    // braked fall from a steep descent's contact pose hovered on 4% of swings).
    INFO("swings whose feet step over 5 cm a frame: " << t->foot_steps << "; hovering: " << t->hovering);
    CHECK(t->foot_steps <= 0.002 * t->swings);
    CHECK(t->hovering == 0);
  }
  // Every key-based course keeps every limit of the report. The last to break were elbow steps
  // of 5.0-5.3 cm in the first frame after a handover (7% of courses), where the released arm
  // snapped from its softened reach back to full reach.
  INFO("key-based courses breaking a limit: " << key.courses_broken << " of " << key.courses);
  CHECK(key.courses_broken == 0);
  // Physics reaches every hold of its 450 courses, retrying where it must (6,992 of 7,026 swings
  // before a frontswing turning gently short of its contact pose counted as a miss: a body rocking
  // short of it never retried, and its swing timed out at 15 s).
  CHECK(phys.reached == phys.swings);
  CHECK(phys.core_reached == phys.core);
  // And keeps every limit of the report on every course, the hang at the goal included: no
  // loop-around, no joint over 5 cm a frame. The last to break (25 of 1,000 courses) were
  // exact two-reach gaps that rounded a hair over two reaches and swung without the key-based
  // guidance (loop-arounds on steep climbs after retries, elbows whipping straight), and the hang
  // at the goal's first frame, which turned the chest round.
  INFO("physics courses breaking a limit: " << phys.courses_broken << " of " << phys.courses << "; loop-arounds " << phys.loops);
  CHECK(phys.loops == 0);
  CHECK(phys.courses_broken == 0);
  CHECK(key.loops == 0);
  CHECK(blend.loops == 0);
  CHECK(key.elbow_steps == 0);
  // The key-based free hand goes ahead of the swing and a swing it would still cross too fast
  // is slowed: no hand over 5 cm a frame (it was on 23% of swings, at up to 7.8 m/s).
  INFO("key-based swings whose hand steps over 5 cm a frame: " << key.hand_steps << "; hand speed " << key.hand_speed);
  CHECK(key.hand_steps == 0);
  CHECK(key.hand_speed <= 6.6);
  // Physics elbows step over it on under 0.2% of swings (was 9%: the free hand passed through its
  // own shoulder, and 1.4%: arms whipped straight at full reach; they now ease into it).
  CHECK(phys.elbow_steps <= 0.002 * phys.swings);
  // Where the free hand crosses the elbow pole's singular direction the physics elbow flipped
  // round (0.47 m in a frame); it now turns over a few frames from where it was.
  INFO("worst joint step per frame: key-based " << key.step << " m, physics " << phys.step << " m, blends " << blend.step << " m");
  CHECK(phys.step <= 0.12);  // 0.081 m measured (was 0.33: an elbow flipping where the hand crossed the shoulder)
  CHECK(key.turn <= 6.0);
  // The physics torso no longer snaps at a grasp (it turned up to 88 degrees in a frame, at every
  // grasp), nor where the lean swung its axis through a right angle at a two-reach gap (1.4% of
  // swings, up to 16 degrees a frame), nor where axis and yaw added up past the limit (0.14% of
  // swings): no physics or blended torso turns over 6 degrees a frame.
  INFO("physics swings over the torso-turn limit: " << phys.turn_broken << " of " << phys.swings << "; blends " << blend.turn_broken
       << ", worst " << phys.turn << " and " << blend.turn);
  CHECK(phys.turn_broken == 0);
  CHECK(blend.turn_broken == 0);
  CHECK(phys.turn <= 6.0);
  CHECK(blend.turn <= 6.0);
}

TEST_CASE("the courses that broke the 10,000-course sweep keep every limit", "[quality]") {
  // Seeds of the sweep generator (bench/motion_sweep, docs/benchmarks.md section 9) that broke a
  // limit in the run before these fixes, each with the solver weight it broke at:
  // - physics 6956, 3363, 5439, 8014: the hang at the goal's dropping elbow spun round its pole's
  //   singular direction (0.07-0.19 m in a frame); it now keeps its direction from the pose before;
  // - physics 9975 (swing 13): a body falling from over its hold was damped as "across" its way,
  //   held up 0.28 s;
  // - blend 0.5, 67 (swing 13): the same fall blended with the key-based start pose standing still;
  // - blend 0.75, 317 (swing 1): an elbow turning onto its pole as the hand began to land, 5.15 cm
  //   in a frame;
  // - blend 0.75, 572 (swing 11): a reach-over's hand counted a loop-around (see the winding test);
  // - blend 0.25, 52 (swing 4): the free hand eased back to the key-based start's old hold before
  //   a retried physics swing's last attempt, back under the hold and out again (a first fix);
  // - physics 2707, 5101 (a zig-zag's free hand far out of the swing plane read as passing over
  //   the hold) and 6189, 7403 (a body starting beside its hold, high after a steep zig-zag
  //   descent, read in the plane as over the top): loop-arounds by the report, none in 3D.
  const BlendSolver blender;
  const std::pair<std::uint64_t, double> cases[] = {{6956, 1.0}, {3363, 1.0}, {5439, 1.0}, {8014, 1.0}, {9975, 1.0},
                                                    {67, 0.5},   {317, 0.75}, {572, 0.75}, {52, 0.25},
                                                    {2707, 1.0}, {5101, 1.0}, {6189, 1.0}, {7403, 1.0}};
  for (const auto& [seed, weight] : cases) {
    const auto c = testing::sweep_course(seed);
    AnimateOptions opt;
    opt.fps = 120;
    opt.default_weight = weight;
    const Animation a = animate(c.scene, testing::all_ids(c.scene), blender, opt);
    const MotionQuality q = quality(a);
    INFO("course " << seed << " at weight " << weight << ": worst step " << q.total.max_joint_step << " m ("
                   << q.total.max_step_joint << "), loop-arounds " << q.total.loop_arounds << ", torso "
                   << q.total.max_torso_turn << " deg/frame");
    for (const SwingRecord& r : a.swings) CHECK(r.diagnostics.reached);
    double hover = 0.0;
    for (const SwingQuality& sq : q.swings) hover = std::max(hover, sq.hover_time);
    CHECK(hover <= 0.25);  // s: the report's hover limit
    CHECK(q.total.max_joint_step <= q.limits.joint_step);
    CHECK(q.total.loop_arounds == 0);
    CHECK(q.ok());
  }
}

TEST_CASE("physics settings out of range are refused by name, and the pendulum's too", "[quality]") {
  PhysicsSettings s;
  s.time_step = std::nan("");
  CHECK_THROWS_WITH(PhysicsSolver{s}, Catch::Contains("PhysicsSettings.time_step is nan; use a value in [1e-05, 0.01]"));
  s = {};
  s.time_step = -0.001;
  CHECK_THROWS_AS(PhysicsSolver{s}, InvalidArgument);
  s = {};
  s.bias = 1e9;
  CHECK_THROWS_WITH(PhysicsSolver{s}, Catch::Contains("PhysicsSettings.bias"));
  s = {};
  s.max_retries = -1;
  CHECK_THROWS_WITH(PhysicsSolver{s}, Catch::Contains("max_retries"));
  for (const char* name : {"lethargic", "normal", "vigorous"}) CHECK_NOTHROW(PhysicsSolver{physics_preset(name)});
  CHECK_THROWS_WITH(run_pendulum(0.75, 9.81, 0.5, 1.0, 0.0), Catch::Contains("time_step"));
  CHECK_THROWS_AS(run_pendulum(-1, 9.81, 0.5, 1.0), InvalidArgument);
}

TEST_CASE("a path with the same hold twice in a row is refused clearly", "[quality]") {
  const Scene s = testing::course({{0, 0, 5}, {1.0, 0, 5}});
  CHECK_THROWS_WITH(animate(s, std::vector<HandholdId>{0, 1, 1}, KeyframeSolver{}),
                    Catch::Contains("path[2] is handhold 1 again"));
}

TEST_CASE("sampling an animation at a NaN time is refused", "[quality]") {
  const Scene s = testing::course({{0, 0, 5}, {1.0, 0, 5}});
  const Animation a = animate(s, testing::all_ids(s), KeyframeSolver{});
  CHECK_THROWS_AS(a.sample(std::nan("")), InvalidArgument);
  CHECK(std::isfinite(a.sample(0.3).body().x));
}

TEST_CASE("at 1.2 m spacing every preset's half cycle is a gibbon's or slower by design", "[quality]") {
  std::vector<Vec3> h;
  for (int i = 0; i < 6; ++i) h.push_back({1.2 * i, 0, 5});
  const Scene s = testing::course(h);
  auto half_cycle = [&](const SwingSolver& solver) {
    const Animation a = animate(s, testing::all_ids(s), solver, {120});
    REQUIRE(complete(a));
    double mean = 0;  // the swings after the first, which starts from a still hang
    for (std::size_t i = 1; i < a.swings.size(); ++i) mean += a.swings[i].duration / double(a.swings.size() - 1);
    return mean;
  };
  // Measured gibbon half cycles: 0.83-0.95 s (gibbon-facts.md).
  const double key = half_cycle(KeyframeSolver{});
  CHECK(key >= 0.83);
  CHECK(key <= 0.95);
  const double normal = half_cycle(PhysicsSolver{physics_preset("normal")});
  const double vigorous = half_cycle(PhysicsSolver{physics_preset("vigorous")});
  const double lethargic = half_cycle(PhysicsSolver{physics_preset("lethargic")});
  INFO("key " << key << " normal " << normal << " vigorous " << vigorous << " lethargic " << lethargic);
  CHECK(normal >= 0.83);
  CHECK(normal <= 0.95);
  CHECK(vigorous >= 0.75);  // a faster, higher swing
  CHECK(vigorous < normal);
  CHECK(lethargic > normal);  // slower by design
}
