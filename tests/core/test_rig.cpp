#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "courses.hpp"

using namespace brachiate;

namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    if (glm::length(v) > 1e-6) return glm::normalize(v);
  }
}

Quat random_orientation(std::mt19937_64& rng) { return body_orientation(random_unit(rng), random_unit(rng)); }

double bone_error(const Rig& rig, const RigPose& p) {
  double e = 0;
  for (std::size_t j = 1; j < kJointCount; ++j) {
    const auto parent = static_cast<std::size_t>(joint_parent(static_cast<Joint>(j)));
    e = std::max(e, std::abs(glm::length(p.position[j] - p.position[parent]) - glm::length(rig.rest_offset[j])));
  }
  return e;
}

// The shoulder joint in the thorax's rest frame (the frame the torso's surface is built in).
Vec3 in_thorax(const Rig& rig, const RigPose& p, Joint j) {
  return glm::inverse(p.rotation[index(Joint::Spine)]) * (p.at(j) - p.at(Joint::Spine)) +
         rig.rest_position[index(Joint::Spine)];
}

}  // namespace

TEST_CASE("the shoulders stay on the torso, the bones keep their lengths, in random poses", "[rig]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const Rig rig = make_rig({});
  for (int i = 0; i < 20000; ++i) {
    const Vec3 body{u(rng), u(rng), 5 + u(rng)};
    const Quat o = random_orientation(rng);
    const std::array<Vec3, 2> t{body + 1.2 * u(rng) * random_unit(rng), body + 1.2 * u(rng) * random_unit(rng)};
    const std::optional<Hand> pin = i % 3 == 0 ? std::nullopt : std::optional<Hand>(i % 3 == 1 ? Hand::Left : Hand::Right);
    const RigPose p = pose_rig(rig, body, o, t, pin);
    REQUIRE(bone_error(rig, p) < 1e-9);
    for (Hand h : {Hand::Left, Hand::Right}) {
      REQUIRE(shoulder_detachment(rig, p, h) == 0.0);
      // Independently of shoulder_detachment: within the shoulder zone's radius of the rest
      // shoulder, in the thorax frame.
      REQUIRE(glm::length(in_thorax(rig, p, shoulder_joint(h)) - rig.rest_position[index(shoulder_joint(h))]) <
              rig.shoulder_zone_radius);
    }
    // The pelvis keeps the body's orientation; legs follow it.
    REQUIRE(glm::length(p.body() - body) < 1e-12);
  }
}

TEST_CASE("a pinned hand within reach lands exactly on its target, in any direction", "[rig]") {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  for (const GibbonParams& gp : {GibbonParams{}, GibbonParams{11.0, 0.9, 0.32, 0.34, 0.2, 0.38, 0.5}}) {
    const Rig rig = make_rig(gp);
    REQUIRE(rig.max_reach() >= gp.arm_length);
    for (int i = 0; i < 5000; ++i) {
      const Vec3 body{0, 0, 5};
      const Quat o = random_orientation(rng);
      const Hand pin = i % 2 ? Hand::Left : Hand::Right;
      std::array<Vec3, 2> t{body + 0.8 * random_unit(rng), body + 0.8 * random_unit(rng)};
      // The planner's reach (the solvers' locked hand) and anything from beyond the shoulders to max_reach.
      const double d = i % 4 == 0 ? gp.arm_length : rig.max_reach() * (0.5 + 0.5 * u(rng));
      t[static_cast<std::size_t>(pin)] = body + d * random_unit(rng);
      const RigPose p = pose_rig(rig, body, o, t, pin);
      REQUIRE(glm::length(p.at(hand_joint(pin)) - t[static_cast<std::size_t>(pin)]) < 1e-9);
      REQUIRE(bone_error(rig, p) < 1e-9);
    }
  }
}

TEST_CASE("hanging, the girdle rises with the arms and the head sits between them", "[rig]") {
  const Rig rig = make_rig({});
  const double L = rig.params.arm_length;
  // Both hands on one branch 0.3 m apart, the body hanging one reach below.
  const Vec3 a{-0.15, 0, 5}, b{0.15, 0, 5};
  const Vec3 body{0, 0, 5 - std::sqrt(L * L - 0.15 * 0.15)};
  const RigPose p = pose_rig(rig, body, Quat(1, 0, 0, 0), {a, b}, Hand::Left);
  CHECK(glm::length(p.at(Joint::LeftHand) - a) < 1e-9);
  CHECK(glm::length(p.at(Joint::RightHand) - b) < 1e-9);
  for (Hand h : {Hand::Left, Hand::Right}) {
    const Vec3 rest = body + rig.rest_position[index(shoulder_joint(h))];
    CHECK(p.at(shoulder_joint(h)).z > rest.z + 0.005);  // shrugged
  }
  const Vec3 head = p.at(Joint::Head);
  CHECK(head.x > p.at(Joint::LeftArm).x);
  CHECK(head.x < p.at(Joint::RightArm).x);
  CHECK(head.z < a.z);
  // Legs tucked: knees forward of the hips and above the feet.
  CHECK(p.at(Joint::LeftLeg).y > p.at(Joint::LeftUpLeg).y + 0.1);
  CHECK(p.at(Joint::LeftFoot).z < p.at(Joint::LeftLeg).z - 0.1);
  // Arms about twice the trunk, intermembral index about 130 (gibbon-facts.md).
  const GibbonParams& g = rig.params;
  CHECK((g.upper_arm_length + g.forearm_length) / g.torso_length == Approx(2.0).epsilon(0.15));
  CHECK(100 * (g.upper_arm_length + g.forearm_length) / g.leg_length == Approx(130).epsilon(0.05));
}

TEST_CASE("poses change continuously with the hand targets", "[rig]") {
  // A hand sweeping round the body in small steps moves every joint by small steps.
  const Rig rig = make_rig({});
  const Vec3 body{0, 0, 5};
  const Vec3 hold = body + Vec3{0, 0, rig.params.arm_length};
  RigPose prev;
  for (int i = 0; i <= 3600; ++i) {
    const double ang = 2 * 3.141592653589793 * i / 3600;
    const Vec3 free = body + 0.6 * Vec3{std::sin(ang), 0.3 * std::sin(2 * ang), -std::cos(ang)};
    const RigPose p = pose_rig(rig, body, Quat(1, 0, 0, 0), {hold, free}, Hand::Left);
    if (i > 0)
      for (std::size_t j = 0; j < kJointCount; ++j) REQUIRE(glm::length(p.position[j] - prev.position[j]) < 0.01);
    prev = p;
  }
}

TEST_CASE("a free hand in mid-swing eases into full reach: its elbow never whips straight", "[rig]") {
  // The free hand's target runs out from 0.8 to 1.2 x the arm's length, in 1 mm steps. Stopped
  // dead at full reach (a grasp, free_exact 1), the elbow moves over three times as far as the
  // target near the end; eased (mid-swing, free_exact 0), at most about as far.
  const Rig rig = make_rig({});
  const double arm = rig.params.upper_arm_length + rig.params.forearm_length;
  const Vec3 body{0, 0, 5};
  const Vec3 hold = body + Vec3{-0.2, 0, rig.params.arm_length};
  auto worst_ratio = [&](double free_exact) {
    const RigPose p0 = pose_rig(rig, body, Quat(1, 0, 0, 0), {hold, body}, Hand::Left, 0.0, free_exact);
    const Vec3 shoulder = p0.at(Joint::RightArm);
    const Vec3 dir = glm::normalize(Vec3{1, 0.3, -0.2});
    double worst = 0.0;
    Vec3 prev_elbow{0.0};
    for (int i = 0; i <= 400; ++i) {
      const Vec3 target = shoulder + (0.8 + 0.001 * i) * arm * dir;
      const RigPose p = pose_rig(rig, body, Quat(1, 0, 0, 0), {hold, target}, Hand::Left, 0.0, free_exact);
      REQUIRE(glm::length(p.at(Joint::LeftHand) - hold) < 1e-9);  // the locked hand stays put
      if (i > 0) worst = std::max(worst, glm::length(p.at(Joint::RightForeArm) - prev_elbow) / (0.001 * arm));
      prev_elbow = p.at(Joint::RightForeArm);
    }
    return worst;
  };
  CHECK(worst_ratio(1.0) > 3.0);
  CHECK(worst_ratio(0.0) < 1.3);
  // The ease is exact at both ends of a swing and soft in between, continuously.
  CHECK(free_reach_exact(0.0, 1.0) == 1.0);
  CHECK(free_reach_exact(1.0, 1.0) == 1.0);
  CHECK(free_reach_exact(0.5, 1.0) == 0.0);
  for (int i = 1; i <= 1000; ++i)
    REQUIRE(std::abs(free_reach_exact(i * 1e-3, 1.0) - free_reach_exact((i - 1) * 1e-3, 1.0)) < 0.01);
}

TEST_CASE("through a handover the locked hand slides off its hold, the clavicle turning smoothly", "[rig]") {
  // An exact two-reach gap: over the swing's last quarter second the body swings on its arc round
  // the locked hold towards the midpoint, the thorax handing it over to the grasping hand. The
  // locked shoulder moves in even steps (its clavicle once swept its range in one frame, chasing a
  // centimetre of reach) and the grasping hand lands exactly.
  const Rig rig = make_rig({});
  const double L = rig.params.arm_length;
  const Vec3 a{0, 0, 5}, b{2 * L, 0, 5};
  const double duration = 1.0;
  RigPose prev;
  double worst = 0.0, path = 0.0;
  const int steps = 300;  // the last 0.3 s at 1,000 steps a second
  for (int i = 0; i <= steps; ++i) {
    const double t = duration - 0.3 + 0.3 * i / steps;
    const double u = t / duration, ang = 0.5 * 3.141592653589793 * (0.55 + 0.45 * u * u * (3 - 2 * u));  // from below
    const Vec3 body = a + L * Vec3{std::sin(ang), 0, -std::cos(ang)};
    const Quat o = body_orientation(glm::normalize(0.5 * (a + b) + Vec3{0, 0, 0.3} - body), Vec3{1, 0, 0});
    const RigPose p = pose_rig(rig, body, o, {a, b}, Hand::Left, handover_weight(t, duration, true), 1.0);
    if (i > 0) {
      const double step = glm::length(p.at(Joint::LeftArm) - prev.at(Joint::LeftArm));
      worst = std::max(worst, step);
      path += step;
    }
    prev = p;
  }
  INFO("locked shoulder: largest step " << worst << " m, mean " << path / steps);
  CHECK(worst < 3.0 * path / steps);
  CHECK(glm::length(prev.at(Joint::RightHand) - b) < 1e-9);
}

TEST_CASE("a free elbow remembers its last frame where no pole is smooth", "[rig]") {
  // The left hand's target passes, 0.25 m from its shoulder, through the direction where the
  // elbow pole turns round (down and across into the belly), 1 mm a frame. Posed from the pole
  // alone the elbow jumps round; carried on from the frame before it moves in small steps.
  const Rig rig = make_rig({});
  const Vec3 body{0, 0, 5};
  const Vec3 hold = body + Vec3{0.2, 0, rig.params.arm_length};
  const RigPose rest = pose_rig(rig, body, Quat(1, 0, 0, 0), {body, hold}, Hand::Right, 0.0, 0.0);
  const Vec3 shoulder = rest.at(Joint::LeftArm);
  const Vec3 singular = glm::normalize(Vec3{1, 0, -1});
  auto worst_step = [&](bool remember) {
    RigPose prev;
    double worst = 0.0;
    for (int i = 0; i <= 200; ++i) {
      const Vec3 target = shoulder + 0.25 * singular + Vec3{0, 0.001 * (i - 100), 0};
      const ElbowMemory memory{remember && i > 0 ? &prev : nullptr, elbow_keep(1.0 / 120)};
      const RigPose p = pose_rig(rig, body, Quat(1, 0, 0, 0), {target, hold}, Hand::Right, 0.0, 0.0, memory);
      if (i > 0) worst = std::max(worst, glm::length(p.at(Joint::LeftForeArm) - prev.at(Joint::LeftForeArm)));
      prev = p;
    }
    return worst;
  };
  CHECK(worst_step(false) > 0.05);
  CHECK(worst_step(true) < 0.03);
  CHECK(elbow_keep(0.0) == 0.0);
  CHECK(elbow_keep(0.1) == Approx(std::exp(-1.0)));
}

TEST_CASE("bad gibbon parameters are refused by name and range", "[rig]") {
  GibbonParams g;
  g.arm_length = -1;
  CHECK_THROWS_MATCHES(make_rig(g), InvalidArgument, Catch::Message("rig: gibbon.arm_length is -1; it must be in (0, 5] m"));
  g = {};
  g.forearm_length = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(make_rig(g), Catch::Contains("gibbon.forearm_length is nan") && Catch::Contains("(0, 5] m"));
  g = {};
  g.arm_length = 1.2;  // farther than the shoulder girdle and arm reach
  CHECK_THROWS_WITH(make_rig(g), Catch::Contains("gibbon.arm_length is 1.2 m; it must be in (0, 0.8") &&
                                     Catch::Contains("lengthen the arm segments"));
  g = {};
  g.torso_length = 0;
  CHECK_THROWS_WITH(make_rig(g), Catch::Contains("gibbon.torso_length is 0"));
}
