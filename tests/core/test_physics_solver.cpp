#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>

#include "courses.hpp"
#include <cmath>
#include <random>

using namespace brachiate;

namespace {

using testing::course;
inline std::vector<HandholdId> ids(const Scene& s) { return testing::all_ids(s); }

// Gaps up to two reaches, heading wandering, climbs and drops up to 24 degrees.
Scene random_course(std::mt19937_64& rng, int holds) { return testing::random_course(rng, holds, 0.4, 0.8); }

Scene level(int n, double spacing = 1.2) {
  std::vector<Vec3> h;
  for (int i = 0; i < n; ++i) h.push_back({spacing * i, 0, 5});
  return course(h);
}

}  // namespace

TEST_CASE("a passive pendulum keeps the exact large-amplitude period and its energy", "[physics]") {
  for (double deg : {10.0, 30.0, 60.0, 90.0, 120.0, 150.0}) {
    const double amp = deg * M_PI / 180;
    const PendulumRun r = run_pendulum(0.75, 9.81, amp, 60.0);
    const double exact = 2 * pendulum_half_period(0.75, 9.81, amp);
    CHECK(std::abs(r.period / exact - 1) < 0.005);
    double drift = 0;
    for (double e : r.energy) drift = std::max(drift, std::abs(e - r.energy.front()));
    // Relative to the swing's mechanical energy above the bottom, g L (1 - cos amplitude).
    CHECK(drift / (9.81 * 0.75 * (1 - std::cos(amp))) < 0.005);
  }
}

TEST_CASE("physics is deterministic and independent of the frame rate", "[physics]") {
  std::mt19937_64 rng(12);
  const Scene s = random_course(rng, 6);
  const PhysicsSolver solver;
  const Animation a = animate(s, ids(s), solver, {60});
  const Animation b = animate(s, ids(s), solver, {60});
  REQUIRE(a.frames.size() == b.frames.size());
  for (std::size_t f = 0; f < a.frames.size(); ++f)
    for (std::size_t j = 0; j < kJointCount; ++j) REQUIRE(a.frames[f].position[j] == b.frames[f].position[j]);
  const Animation c30 = animate(s, ids(s), solver, {30});
  const Animation c120 = animate(s, ids(s), solver, {120});
  CHECK(c30.end_time == c120.end_time);
  for (std::size_t f = 0; f + 1 < c30.frames.size(); ++f)
    REQUIRE(glm::length(c30.frames[f].body() - c120.frames[4 * f].body()) < 1e-9);
}

TEST_CASE("physics reaches every hold of 200 random 3D courses without loop-arounds", "[physics]") {
  std::mt19937_64 rng(2025);
  const PhysicsSolver solver;
  int swings = 0, retries = 0;
  for (int c = 0; c < 200; ++c) {
    const Scene s = random_course(rng, 6);
    const Animation a = animate(s, ids(s), solver, {30});
    REQUIRE(complete(a));
    REQUIRE(a.swings.size() == 5);
    for (const SwingRecord& sw : a.swings) {
      CHECK(sw.diagnostics.loop_arounds == 0);
      CHECK(sw.diagnostics.max_constraint_error <= 1e-3);
      retries += sw.diagnostics.retries;
      ++swings;
    }
    for (const RigPose& p : a.frames)
      for (const Vec3& x : p.position) REQUIRE(std::isfinite(x.x + x.y + x.z));
    // Each locked hand on its hold in every frame of its swing (beyond the span both arms hold,
    // about 1.2 m, until the handover before the catch).
    for (const SwingRecord& sw : a.swings) {
      const Vec3 hold = s.handhold(sw.swing.from).position;
      const auto f0 = static_cast<std::size_t>(std::ceil(sw.start_time * a.fps - 1e-9));
      const auto f1 = static_cast<std::size_t>(std::ceil((sw.start_time + sw.duration) * a.fps - 1e-9));
      const auto lk = static_cast<std::size_t>(other(sw.swing.leading));
      for (std::size_t f = f0; f < f1 && f < a.frames.size(); ++f) {
        if (a.time(f) > sw.start_time + sw.duration - kHandoverTime && !a.frames[f].contact[lk]) continue;
        REQUIRE(a.frames[f].contact[lk]);
        REQUIRE(glm::length(a.frames[f].at(hand_joint(other(sw.swing.leading))) - hold) <= 1e-3);
      }
    }
  }
  CHECK(swings == 1000);
  INFO("retries over 1000 swings: " << retries);
  CHECK(retries < 100);
}

TEST_CASE("a weak swing that hangs still short of its contact pose retries and reaches", "[physics]") {
  // A 1.5 m climb of 30 degrees (sweep course 23's first swing): the lethargic preset's body came
  // to rest short of the contact pose and hung there for the whole 15 s, never counting a miss,
  // so it never retried with more energy. A body hanging still for the grasp time is a miss now.
  const Scene s = testing::sweep_course(23).scene;
  const Animation a = animate(s, {s.handholds[0].id, s.handholds[1].id}, PhysicsSolver{physics_preset("lethargic")}, {60});
  REQUIRE(a.swings.size() == 1);
  INFO(a.swings[0].diagnostics.message);
  CHECK(a.swings[0].diagnostics.reached);
  CHECK(a.swings[0].diagnostics.retries >= 1);
  CHECK(a.swings[0].duration < 15.0);
}

TEST_CASE("an unreachable gap mid-course fails with a diagnostic, not a hang", "[physics]") {
  Scene s = level(6);
  s.handholds[3].position.x += 1.2;  // 2.4 m from hold 2: beyond two reaches
  for (std::size_t i = 4; i < 6; ++i) s.handholds[i].position.x += 1.2;
  const Animation a = animate(s, ids(s), PhysicsSolver{}, {30});
  CHECK_FALSE(complete(a));
  REQUIRE(a.swings.size() == 3);
  const SwingRecord& bad = a.swings.back();
  CHECK(bad.swing.to == 3);
  CHECK_FALSE(bad.diagnostics.reached);
  CHECK(bad.diagnostics.retries == PhysicsSettings{}.max_retries);
  CHECK_THAT(bad.diagnostics.message, Catch::Contains("swing 2: missed handhold 3 after 3 retries"));
  CHECK(std::isfinite(bad.duration));
  CHECK(bad.duration < 20.0);
  for (const RigPose& p : a.frames) REQUIRE(std::isfinite(p.body().x + p.body().y + p.body().z));
  // The key-based solver refuses the same gap by name, also without a throw.
  const Animation k = animate(s, ids(s), KeyframeSolver{}, {30});
  CHECK_FALSE(complete(k));
  CHECK_THAT(k.swings.back().diagnostics.message, Catch::Contains("handholds 2 and 3 are 2.40 m apart"));
}

TEST_CASE("character presets change the swing measurably", "[physics]") {
  const Scene s = level(6);
  auto measure = [&](const char* name, double& mean_duration, double& peak_speed) {
    const Animation a = animate(s, ids(s), PhysicsSolver{physics_preset(name)}, {120});
    REQUIRE(complete(a));
    mean_duration = 0;
    for (std::size_t i = 1; i < a.swings.size(); ++i) mean_duration += a.swings[i].duration / static_cast<double>(a.swings.size() - 1);
    peak_speed = 0;
    for (std::size_t f = 1; f < a.frames.size(); ++f)
      peak_speed = std::max(peak_speed, glm::length(a.frames[f].body() - a.frames[f - 1].body()) * a.fps);
  };
  double dl, dn, dv, sl, sn, sv;
  measure("lethargic", dl, sl);
  measure("normal", dn, sn);
  measure("vigorous", dv, sv);
  INFO("durations " << dl << " " << dn << " " << dv << " peak speeds " << sl << " " << sn << " " << sv);
  CHECK(dl > dn * 1.05);  // a lethargic gibbon swings slower
  CHECK(dv <= dn);
  CHECK(sv > sn * 1.1);   // and a vigorous one harder
  CHECK(sn > sl * 1.1);
  CHECK_THROWS_WITH(physics_preset("sleepy"), Catch::Contains("use lethargic, normal or vigorous"));
}

TEST_CASE("blend weights 0 and 1 reproduce each solver, and between them the constraints hold", "[blend]") {
  std::mt19937_64 rng(3);
  const Scene s = random_course(rng, 5);
  const BlendSolver blend;
  const Animation k = animate(s, ids(s), KeyframeSolver{}, {60});
  const Animation p = animate(s, ids(s), PhysicsSolver{}, {60});
  const Animation b0 = animate(s, ids(s), blend, {60, Hand::Left, {}, 0.0});
  const Animation b1 = animate(s, ids(s), blend, {60, Hand::Left, {}, 1.0});
  REQUIRE(b0.frames.size() == k.frames.size());
  REQUIRE(b1.frames.size() == p.frames.size());
  for (std::size_t f = 0; f < k.frames.size(); ++f) REQUIRE(b0.frames[f].position == k.frames[f].position);
  for (std::size_t f = 0; f < p.frames.size(); ++f) REQUIRE(b1.frames[f].position == p.frames[f].position);

  const Animation h = animate(s, ids(s), blend, {60, Hand::Left, {}, 0.5});
  REQUIRE(complete(h));
  for (std::size_t i = 0; i < h.swings.size(); ++i) {
    const SwingRecord& sw = h.swings[i];
    CHECK(sw.duration > std::min(k.swings[i].duration, p.swings[i].duration) - 1e-9);
    CHECK(sw.duration < std::max(k.swings[i].duration, p.swings[i].duration) + 1e-9);
    const Vec3 hold = s.handhold(sw.swing.from).position;
    const auto f0 = static_cast<std::size_t>(std::ceil(sw.start_time * 60 - 1e-9));
    const auto f1 = static_cast<std::size_t>(std::ceil((sw.start_time + sw.duration) * 60 - 1e-9));
    for (std::size_t f = f0; f < f1; ++f) {
      const RigPose& q = h.frames[f];
      REQUIRE(glm::length(q.at(hand_joint(other(sw.swing.leading))) - hold) < 1e-9);
      for (std::size_t j = 1; j < kJointCount; ++j) {
        const double len = glm::length(q.position[j] - q.position[static_cast<std::size_t>(joint_parent(static_cast<Joint>(j)))]);
        REQUIRE(len == Approx(glm::length(h.rig.rest_offset[j])).margin(1e-9));
      }
    }
    const RigPose& grasp = h.frames[f1 < h.frames.size() ? f1 : h.frames.size() - 1];
    (void)grasp;
  }
  CHECK(glm::length(h.frames.back().at(hand_joint(h.swings.back().swing.leading)) - s.handhold(s.goal).position) < 1e-9);

  // One swing's weight changes that swing and the ones after it, not the ones before.
  std::vector<double> w(4, 0.0);
  w[2] = 0.7;
  const Animation one = animate(s, ids(s), blend, {60, Hand::Left, w, 0.0});
  const auto changed_from = static_cast<std::size_t>(std::ceil(one.swings[2].start_time * 60 - 1e-9));
  for (std::size_t f = 0; f < changed_from; ++f) REQUIRE(one.frames[f].position == k.frames[f].position);
  CHECK(one.swings[2].duration != k.swings[2].duration);
  CHECK_THROWS_WITH(animate(s, ids(s), blend, {60, Hand::Left, {0.0, 1.5}}), Catch::Contains("weights[1] is 1.5"));
}
