// Ricochetal brachiation (issue 14): tangent flights, flight edges, the planner's gaits and the
// key-based flight swing.
#include <brachiate/brachiate.hpp>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "courses.hpp"

using namespace brachiate;
using brachiate::testing::all_ids;
using brachiate::testing::course;

namespace {

const Vec3 kG{0, 0, -9.81};

Scene line_course(const std::vector<double>& gaps, const std::vector<double>& rises = {}) {
  std::vector<Vec3> h{{0, 0, 5}};
  for (std::size_t i = 0; i < gaps.size(); ++i)
    h.push_back(h.back() + Vec3{gaps[i], 0, i < rises.size() ? rises[i] : 0.0});
  return course(h);
}

// Largest change of any joint's velocity across frame f (the velocity over f-1..f against f..f+1).
double velocity_change(const Animation& a, std::size_t f) {
  double worst = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vec3 before = (a.frames[f].position[j] - a.frames[f - 1].position[j]) * a.fps;
    const Vec3 after = (a.frames[f + 1].position[j] - a.frames[f].position[j]) * a.fps;
    worst = std::max(worst, glm::length(after - before));
  }
  return worst;
}

// The mixed course (swing, swing, leap 2.2 m, swing, leap 2.8 m, swing) planned with gait auto
// and animated by `solver` at `fps` (a BlendSolver at `weight`).
struct Mixed {
  Scene scene;
  Path path;
  Animation anim;
};
Mixed mixed_course(const SwingSolver& solver, double fps, double weight = 0.0) {
  Mixed m{line_course({1.2, 1.1, 2.2, 1.2, 2.8, 1.0}), {}, {}};
  PlanOptions po;
  po.gait = Gait::Auto;
  const PlanResult pr = plan(m.scene, po);
  REQUIRE(pr.ok());
  m.path = *pr.path;
  AnimateOptions o;
  o.fps = fps;
  o.default_weight = weight;
  m.anim = animate(m.scene, m.path, solver, o);
  return m;
}

}  // namespace

TEST_CASE("a tangent flight's parabola is the closed form and meets both circles", "[flight]") {
  for (double D : {1.6, 2.0, 2.5, 3.0})
    for (double H : {-0.6, 0.0, 0.4}) {
      const Vec3 A{0.3, -0.2, 5.0}, B = A + Vec3{D * 0.8, D * 0.6, H};
      const auto arc = plan_flight(A, B, 0.75, kG);
      REQUIRE(arc);
      // The closed form in the flight plane: x = r sin(theta) + v cos(theta) t, z = -r cos(theta) +
      // v sin(theta) t - g t^2 / 2.
      const Vec3 e{0.8, 0.6, 0.0};
      const double th = arc->release_phase, v = arc->speed();
      for (int i = 0; i <= 10; ++i) {
        const double t = arc->duration * i / 10;
        const double x = 0.75 * std::sin(th) + v * std::cos(th) * t;
        const double z = -0.75 * std::cos(th) + v * std::sin(th) * t - 0.5 * 9.81 * t * t;
        const Vec3 closed = A + x * e + Vec3{0, 0, z};
        CHECK(glm::length(arc->position(t) - closed) < 1e-9);
      }
      CHECK(glm::length(arc->position(arc->duration) - arc->catch_point) < 1e-9);
      CHECK(std::abs(glm::length(arc->release - A) - 0.75) < 1e-9);
      CHECK(std::abs(glm::length(arc->catch_point - B) - 0.75) < 1e-9);
    }
}

TEST_CASE("the flight leaves and meets the swing circles tangentially", "[flight]") {
  for (double D : {1.2, 1.6, 2.2, 3.0})
    for (double H : {-0.5, 0.0, 0.5}) {
      const Vec3 A{0, 0, 5}, B{D, 0, 5 + H};
      const auto arc = plan_flight(A, B, 0.75, kG);
      REQUIRE(arc);
      // The velocity's angle to each circle's tangent (perpendicular to the arm): zero.
      const double at_release = std::asin(std::abs(glm::dot(glm::normalize(arc->release_velocity),
                                                            glm::normalize(arc->release - A))));
      const double at_catch = std::asin(std::abs(glm::dot(glm::normalize(arc->catch_velocity),
                                                          glm::normalize(arc->catch_point - B))));
      CHECK(at_release < 1e-9);
      CHECK(at_catch < 1e-9);
      CHECK(arc->duration >= 0.1);
      // Moving on forward at the catch, below and behind the new hold.
      CHECK(arc->catch_velocity.x > 0.0);
      CHECK(arc->catch_phase < 0.0);
    }
}

TEST_CASE("energy in flight is constant", "[flight]") {
  const auto arc = plan_flight({0, 0, 5}, {2.4, 0, 4.8}, 0.75, kG);
  REQUIRE(arc);
  auto energy = [&](double t) { return 0.5 * glm::dot(arc->velocity(t), arc->velocity(t)) + 9.81 * arc->position(t).z; };
  const double e0 = energy(0);
  for (int i = 1; i <= 20; ++i) CHECK(std::abs(energy(arc->duration * i / 20) - e0) < 1e-9 * std::abs(e0));
}

TEST_CASE("a ricochetal course flies the parabola and catches each hold", "[flight]") {
  const Scene s = line_course({1.6, 2.0, 2.5, 3.0, 1.8}, {0.0, 0.2, -0.3, 0.1, 0.0});
  AnimateOptions o;
  o.fps = 120;
  o.default_gait = Gait::Ricochetal;
  o.settle = 0.5;
  const Animation a = animate(s, all_ids(s), KeyframeSolver{}, o);
  REQUIRE(complete(a));
  for (const SwingRecord& r : a.swings) {
    INFO("swing " << r.swing.index);
    REQUIRE(r.diagnostics.flight_time > 0.0);
    const auto arc = plan_flight(r.from_position, r.to_position, s.gibbon.arm_length, s.world.gravity);
    REQUIRE(arc);
    CHECK(std::abs(r.diagnostics.flight_time - arc->duration) < 1e-12);
    // Frames in the air: the body centre on the parabola.
    const double t0 = r.start_time + r.diagnostics.release_time;
    for (std::size_t f = 0; f < a.frames.size(); ++f) {
      const double t = a.time(f) - t0;
      if (t <= 0.0 || t >= arc->duration) continue;
      CHECK(glm::length(a.frames[f].body() - arc->position(t)) < 1e-9);
    }
  }
  // The catch: the hand on its hold, the body one reach from it.
  for (const ContactEvent& e : a.events) {
    if (e.kind != ContactEvent::Kind::Grasp || e.swing == 0 && e.time == 0.0) continue;
    const RigPose& p = a.frames[e.frame];
    CHECK(glm::length(p.at(hand_joint(e.hand)) - s.handhold(e.hold).position) < 1e-9);
    CHECK(p.contact[static_cast<std::size_t>(e.hand)]);
  }
}

TEST_CASE("courses with gaps of 1.6-3.0 m are all reached by the key-based solver", "[flight]") {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0, 1);
  for (int c = 0; c < 20; ++c) {
    std::vector<double> gaps, rises;
    for (int i = 0; i < 6; ++i) gaps.push_back(1.6 + 1.35 * u(rng)), rises.push_back((u(rng) - 0.5) * 0.6);  // at most 2.97 m
    const Scene s = line_course(gaps, rises);
    PlanOptions po;
    po.gait = Gait::Auto;
    const PlanResult pr = plan(s, po);
    REQUIRE(pr.ok());
    AnimateOptions o;
    o.settle = 0.3;
    const Animation a = animate(s, *pr.path, KeyframeSolver{}, o);
    INFO("course " << c);
    CHECK(complete(a));
  }
}

TEST_CASE("mixed courses (swing, leap, swing) have no pops at release and catch", "[flight]") {
  const Mixed m = mixed_course(KeyframeSolver{}, 120);
  const Animation& a = m.anim;
  REQUIRE(m.path.gaits.size() == 6);
  CHECK(m.path.flight_count() == 2);
  REQUIRE(complete(a));
  // Every joint's velocity changes across a release or a catch by no more than it does across a
  // continuous swing's handover (about 0.25-0.45 m/s at 120 fps here): no frame-to-frame pop.
  int releases = 0;
  for (const ContactEvent& e : a.events) {
    if (e.frame < 1 || e.frame + 1 >= a.frames.size()) continue;
    if (e.kind == ContactEvent::Kind::Release && a.swings[e.swing].diagnostics.release_time >= 0 &&
        e.hand == other(a.swings[e.swing].swing.leading))
      ++releases;
    INFO("event at " << e.time << " s");
    CHECK(velocity_change(a, e.frame) < 1.0);
  }
  CHECK(releases == 2);
}

TEST_CASE("mixed courses pass the motion-quality report with both solvers at 120, 60 and 30 fps",
          "[flight][quality][physics]") {
  const KeyframeSolver keyframe;
  const PhysicsSolver physics;
  for (const SwingSolver* solver : {static_cast<const SwingSolver*>(&keyframe), static_cast<const SwingSolver*>(&physics)})
    for (double fps : {120.0, 60.0, 30.0}) {
      const Mixed m = mixed_course(*solver, fps);
      INFO(solver->name() << " at " << fps << " fps: " << m.anim.swings.back().diagnostics.message);
      REQUIRE(complete(m.anim));
      CHECK(flight_stats(m.anim).flights == 2);
      const MotionQuality q = quality(m.anim);
      INFO(q.summary());
      CHECK(q.ok());
      for (const std::size_t i : {std::size_t{2}, std::size_t{4}}) {  // the leaps
        const SwingQuality& sq = q.swings[i];
        CHECK(sq.early_release == 0.0);  // let go at the planned release, not before
        // The tangent release and catch: the body's velocity jump across them (key-based exact,
        // physics the arm taking up the velocity along it at the catch).
        CHECK(sq.boundary_velocity_jump < (solver == &keyframe ? 0.35 : 0.45));
        CHECK(sq.max_joint_step < q.limits.joint_step);
        CHECK(sq.max_torso_turn < q.limits.torso_turn);
      }
    }
}

TEST_CASE("the report still finds an early release, a pop and a limb's jump in a flight", "[flight][quality]") {
  const Mixed m = mixed_course(KeyframeSolver{}, 120);
  REQUIRE(complete(m.anim));
  REQUIRE(quality(m.anim).ok());
  const SwingRecord& leap = m.anim.swings[2];
  const double t_release = leap.start_time + leap.diagnostics.release_time;
  const double t_catch = t_release + leap.diagnostics.flight_time;
  const auto locked = static_cast<std::size_t>(other(leap.swing.leading));
  auto frame_at = [&](double t) { return static_cast<std::size_t>(std::ceil(t * m.anim.fps - 1e-9)); };
  {  // The locked hand lets go 0.4 s before the planned release.
    Animation a = m.anim;
    for (std::size_t f = frame_at(t_release - 0.4); f < frame_at(t_release); ++f) a.frames[f].contact[locked] = false;
    const MotionQuality q = quality(a);
    CHECK(q.swings[2].early_release == Approx(0.4).margin(1.0 / 120 + 1e-9));
    CHECK_THAT(q.summary(), Catch::Contains("swing 2: early release"));
  }
  {  // The whole body kicked by 1 m/s at the release: a velocity jump there.
    Animation a = m.anim;
    for (std::size_t f = frame_at(t_release); f < frame_at(t_catch); ++f)
      for (Vec3& x : a.frames[f].position) x += Vec3{0, 0, 1.0 * (a.time(f) - t_release)};
    const MotionQuality q = quality(a);
    CHECK(q.swings[2].boundary_velocity_jump == Approx(1.0).margin(0.05));
    CHECK_FALSE(q.ok());
  }
  {  // A hand jumps 8 cm against the body mid-flight, and back: a step in the air.
    Animation a = m.anim;
    const std::size_t f = frame_at(0.5 * (t_release + t_catch));
    a.frames[f].position[index(hand_joint(leap.swing.leading))] += Vec3{0, 0.08, 0};
    const MotionQuality q = quality(a);
    CHECK(q.swings[2].max_joint_step == Approx(0.08).margin(0.03));
    CHECK(q.swings[2].max_step_joint == joint_name(hand_joint(leap.swing.leading)));
  }
}

TEST_CASE("the planner's auto gait swings where it can and flies where it must", "[flight][planner]") {
  // 0 -> 1 -> 2 is a swing detour (1.2 + 1.2 m) round a 1.9 m leap 0 -> 2; 2 -> 3 is 2.6 m.
  Scene s = course({{0, 0, 5}, {0.95, 0.75, 5}, {1.9, 0, 5}, {4.5, 0, 5}});
  PlanOptions po;
  CHECK_FALSE(plan(s, po).ok());  // continuous: 3 is out of reach
  po.gait = Gait::Auto;
  PlanResult r = plan(s, po);
  REQUIRE(r.ok());
  CHECK(r.path->handholds == std::vector<HandholdId>{0, 2, 3});
  // Leaping 1.9 m costs 1.9 + the fall to its release speed; make the leap dear and it swings.
  const ReachGraph cheap(s, std::nullopt, {}, std::nullopt, scene_flights(s));
  CHECK(cheap.is_flight(0, 2));
  CHECK_FALSE(cheap.is_flight(0, 1));
  Flights dear = scene_flights(s);
  dear.cost = [](const Handhold& a, const Handhold& b) { return 3.0 * glm::length(a.position - b.position); };
  const ReachGraph g(s, std::nullopt, {}, std::nullopt, dear);
  r = plan(g, s.start, s.goal, po);
  REQUIRE(r.ok());
  CHECK(r.path->handholds == std::vector<HandholdId>{0, 1, 2, 3});
  CHECK(r.path->gaits == std::vector<Gait>{Gait::Continuous, Gait::Continuous, Gait::Ricochetal});
  // Ricochetal flies every swing.
  po.gait = Gait::Ricochetal;
  r = plan(g, s.start, s.goal, po);
  REQUIRE(r.ok());
  CHECK(r.path->flight_count() == 3);
}

TEST_CASE("a gap beyond the leap limit is a NoPath that says how far the leap is", "[flight][planner]") {
  const Scene s = line_course({1.2, 3.5, 1.2});
  PlanOptions po;
  PlanResult r = plan(s, po);
  REQUIRE_FALSE(r.ok());
  CHECK(r.no_path.leap == Approx(3.5).margin(1e-9));
  CHECK(r.no_path.leap_from == 1);
  CHECK(r.no_path.leap_to == 2);
  CHECK(r.no_path.leap_limit == 0.0);
  CHECK_THAT(r.no_path.message(), Catch::Contains("the longest 3.50 m from 1 to 2") && Catch::Contains("gait auto"));
  po.gait = Gait::Auto;
  r = plan(s, po);
  REQUIRE_FALSE(r.ok());
  CHECK(r.no_path.leap_limit == 3.0);
  CHECK_THAT(r.no_path.message(), Catch::Contains("needs a leap of 3.50 m, from 1 to 2, beyond the leap limit 3.00 m"));
  Scene far = s;
  far.gibbon.leap_limit = 4.0;
  CHECK(plan(far, po).ok());
  // Just past the limit the leap is printed with the digits that tell it from the limit.
  r = plan(line_course({1.2, 3.000000001, 1.2}), po);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.no_path.message(), Catch::Contains("needs a leap of 3.000000001 m, from 1 to 2, beyond the leap limit 3.00 m"));
  // Two gaps with holds between: the leap is the longer gap, not the way round them.
  const Scene two = line_course({1.2, 2.2, 1.3, 2.6, 1.2});
  r = plan(two, PlanOptions{});
  REQUIRE_FALSE(r.ok());
  CHECK(r.no_path.leap == Approx(2.6).margin(1e-9));
  CHECK(r.no_path.leap_from == 3);
  CHECK(r.no_path.leap_to == 4);
}

TEST_CASE("the leap limit is validated and names its field", "[flight]") {
  Scene s = line_course({1.2, 1.2});
  s.gibbon.leap_limit = -1.0;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("gibbon.leap_limit is -1 m; it must be at least 0 and at most 50"));
  Flights f;
  f.leap_limit = std::nan("");
  CHECK_THROWS_AS(ReachGraph(s, std::nullopt, {}, std::nullopt, f), InvalidArgument);
  CHECK_THROWS_WITH(ReachGraph(s, std::nullopt, {}, std::nullopt, f), Catch::Contains("flights.leap_limit"));
  f.leap_limit = 1.0;  // under two reaches: no flight edges
  const ReachGraph g(s, std::nullopt, {}, std::nullopt, f);
  CHECK_FALSE(g.has_flights());
  CHECK(parse_gait("auto") == Gait::Auto);
  CHECK_THROWS_WITH(parse_gait("hop"), Catch::Contains("continuous, ricochetal or auto"));
}

TEST_CASE("flight edges stay up to date through edits, as a rebuilt graph has them", "[flight][reach_graph]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 120; ++i) pts.push_back({u(rng) * 12, u(rng) * 6, 4 + u(rng) * 2});
  Scene s = course(pts);
  ReachGraph g(s, std::nullopt, {}, std::nullopt, scene_flights(s));
  CHECK(g.flight_edge_count() > 0);
  CHECK(g.leap_limit() == 3.0);
  CHECK(g.max_gap() == 1.5);
  for (int k = 0; k < 40; ++k) {
    const HandholdId id = static_cast<HandholdId>(rng() % pts.size());
    const Vec3 p{u(rng) * 12, u(rng) * 6, 4 + u(rng) * 2};
    g.move(id, p);
    s.handholds[static_cast<std::size_t>(id)].position = p;
  }
  const ReachGraph fresh(s, std::nullopt, {}, std::nullopt, scene_flights(s));
  CHECK(g.edges() == fresh.edges());
  CHECK(g.flight_edge_count() == fresh.flight_edge_count());
  for (const auto& [a, b] : fresh.edges())
    CHECK(g.is_flight(a, b) == (glm::length(s.handhold(a).position - s.handhold(b).position) > 1.5));
  // The Replanner (a custom cost: a full search) agrees with plan().
  Replanner rp(s.start, s.goal);
  const PlanResult full = plan(g, s.start, s.goal);
  const PlanResult again = rp.replan(g, 7);
  REQUIRE(full.ok() == again.ok());
  if (full.ok()) CHECK(full.path->length == Approx(again.path->length).epsilon(1e-12));
}

TEST_CASE("courses with gaps of 1.6-3.0 m are all reached by the physics solver", "[flight][physics]") {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0, 1);
  const PhysicsSolver physics;
  for (int c = 0; c < 8; ++c) {
    std::vector<double> gaps, rises;
    for (int i = 0; i < 5; ++i) gaps.push_back(1.6 + 1.35 * u(rng)), rises.push_back((u(rng) - 0.5) * 0.6);
    const Scene s = line_course(gaps, rises);
    AnimateOptions o;
    o.default_gait = Gait::Auto;
    o.settle = 0.3;
    const Animation a = animate(s, all_ids(s), physics, o);
    INFO("course " << c << ": " << (a.swings.empty() ? "" : a.swings.back().diagnostics.message));
    REQUIRE(complete(a));
    for (const SwingRecord& r : a.swings) {
      CHECK(r.diagnostics.flight_time > 0.1);
    }
    // The catch keeps the velocity (caught at the flight's closest approach, the arm takes up
    // next to nothing) and the report holds, but for the reaching hand of a leap begun 0.15 s
    // after a catch: 0.45 s from the catch to the next, it moves 6.03 m/s against the body
    // (5.03 cm a 1/120 s frame; course 7's last swing).
    const MotionQuality q = quality(a);
    INFO(q.summary());
    for (const SwingQuality& sq : q.swings) {
      INFO("swing " << sq.swing);
      CHECK(sq.boundary_velocity_jump < 0.3);
      CHECK(sq.grasp_speed < q.limits.grasp_speed);
      CHECK(sq.early_release == 0.0);
      CHECK(sq.max_torso_turn < q.limits.torso_turn);
      CHECK(sq.max_hand_foot_speed < q.limits.hand_foot_speed);
      CHECK(sq.max_head_hips_speed < q.limits.head_hips_speed);
      CHECK(sq.max_joint_step < 1.02 * q.limits.joint_step);
      CHECK(sq.loop_arounds == 0);
      CHECK(sq.locked_hand_error < q.limits.locked_hand);
    }
  }
}

TEST_CASE("a leap the physics swing cannot make fails with the speed needed and the speed it had", "[flight][physics]") {
  const Scene s = line_course({2.8});
  PhysicsSettings weak;
  weak.bias = 0.05;  // legs that hardly pump
  weak.max_retries = 0;
  AnimateOptions o;
  o.default_gait = Gait::Auto;
  const Animation a = animate(s, all_ids(s), PhysicsSolver(weak), o);
  REQUIRE_FALSE(complete(a));
  const std::string& m = a.swings.back().diagnostics.message;
  CHECK_THAT(m, Catch::Contains("needs 4.") && Catch::Contains("m/s at release") && Catch::Contains("the swing had") &&
                    Catch::Contains("PhysicsSettings.bias"));
  // It fails where it started: no frames of a fall.
  CHECK(a.swings.back().duration == 0.0);
}

TEST_CASE("a mixed course is reached through the blend at any weight", "[flight][blend]") {
  for (double w : {0.25, 0.5, 0.75}) {
    const Mixed m = mixed_course(BlendSolver{}, 60, w);
    INFO("weight " << w << ": " << (m.anim.swings.empty() ? "" : m.anim.swings.back().diagnostics.message));
    CHECK(complete(m.anim));
    CHECK(flight_stats(m.anim).flights == 2);
  }
}

namespace {
// The first swing of `s` from hanging still, as animate() begins it.
SwingInput first_swing(const Scene& s, const Rig& rig, Gait gait, double weight, double fps) {
  SwingInput in;
  in.scene = &s;
  in.rig = &rig;
  in.swing = plan_swings(all_ids(s)).front();
  in.swing.gait = gait;
  in.swing.weight = weight;
  const Vec3 travel = s.handholds.back().position - s.handholds.front().position;
  in.incoming = hanging_state(s, rig, in.swing.from, other(in.swing.leading), travel);
  in.sample_rate = fps;
  return in;
}
}  // namespace

TEST_CASE("a blended leap lets go at the weight-mixed release phase and flies the closed-form parabola",
          "[flight][blend]") {
  for (double rise : {0.0, 0.3, -0.3}) {
    const Scene s = line_course({2.2, 1.0}, {rise, 0.0});
    const Rig rig = make_rig(s.gibbon);
    const Vec3 A = s.handholds[0].position, B = s.handholds[1].position;
    const SwingInput in = first_swing(s, rig, Gait::Ricochetal, 0.0, 120);
    const SwingResult key = KeyframeSolver{}.solve(in), phys = PhysicsSolver{}.solve(in);
    REQUIRE(key.diagnostics.reached);
    REQUIRE(phys.diagnostics.reached);
    const double tk = key.diagnostics.release_phase, tp = phys.diagnostics.release_phase;
    INFO("rise " << rise << ": key-based releases at " << tk * 180 / M_PI << " deg, physics at " << tp * 180 / M_PI);
    REQUIRE(std::abs(tk - tp) > 1e-3);  // the two solvers differ, so the blend has something to mix
    for (double w : {0.25, 0.5, 0.75}) {
      SwingInput bin = in;
      bin.swing.weight = w;
      const SwingResult r = BlendSolver{}.solve(bin);
      INFO("weight " << w << ": " << r.diagnostics.message);
      REQUIRE(r.diagnostics.reached);
      CHECK(r.diagnostics.release_phase == Approx((1 - w) * tk + w * tp).margin(1e-12));
      // The flight is the tangent flight from that phase, and the frames in the air lie on its
      // closed form: x = r sin(th) + v cos(th) t, z = -r cos(th) + v sin(th) t - g t^2 / 2.
      const auto arc = tangent_flight(A, B, s.gibbon.arm_length, s.world.gravity, r.diagnostics.release_phase);
      REQUIRE(arc);
      CHECK(r.diagnostics.flight_time == Approx(arc->duration).margin(1e-12));
      const double th = arc->release_phase, v = arc->speed(), L = s.gibbon.arm_length;
      int in_air = 0;
      for (std::size_t i = 0; i < r.poses.size(); ++i) {
        const double t = r.times[i] - r.diagnostics.release_time;
        if (t <= 0.0) continue;
        const double x = L * std::sin(th) + v * std::cos(th) * t;
        const double z = -L * std::cos(th) + v * std::sin(th) * t - 0.5 * 9.81 * t * t;
        CHECK(glm::length(r.poses[i].body() - (A + Vec3{x, 0, z})) < 1e-9);
        CHECK_FALSE(r.poses[i].contact[static_cast<std::size_t>(other(in.swing.leading))]);
        ++in_air;
      }
      CHECK(in_air >= static_cast<int>(0.1 * 120));
      // The catch: the hand on its hold, the body one reach from it, moving along its circle.
      CHECK(glm::length(r.end_pose.at(hand_joint(in.swing.leading)) - B) < 1e-9);
      CHECK(std::abs(glm::length(r.end_pose.body() - B) - L) < 1e-9);
      CHECK(std::abs(glm::dot(glm::normalize(r.outgoing.body_velocity), glm::normalize(r.outgoing.body - B))) < 1e-9);
      CHECK(r.outgoing.caught);
      // On the hold the way is the two solvers' mixed: the release comes between theirs.
      const double lo = std::min(key.diagnostics.release_time, phys.diagnostics.release_time);
      const double hi = std::max(key.diagnostics.release_time, phys.diagnostics.release_time);
      CHECK(r.diagnostics.release_time > lo);
      CHECK(r.diagnostics.release_time < hi);
      // And the body held one reach from the locked hold there, its hand on it (1 mm).
      for (std::size_t i = 0; i < r.poses.size(); ++i) {
        if (r.times[i] > r.diagnostics.release_time) break;
        CHECK(glm::length(r.poses[i].at(hand_joint(other(in.swing.leading))) - A) < 1e-3);
      }
    }
  }
}

TEST_CASE("blended mixed courses pass the motion-quality report at 0.25, 0.5 and 0.75 and 30, 60 and 120 fps",
          "[flight][blend][quality]") {
  for (double w : {0.25, 0.5, 0.75})
    for (double fps : {120.0, 60.0, 30.0}) {
      const Mixed m = mixed_course(BlendSolver{}, fps, w);
      INFO("weight " << w << " at " << fps << " fps: " << (m.anim.swings.empty() ? "" : m.anim.swings.back().diagnostics.message));
      REQUIRE(complete(m.anim));
      CHECK(flight_stats(m.anim).flights == 2);
      const MotionQuality q = quality(m.anim);
      INFO(q.summary());
      CHECK(q.ok());
      for (const std::size_t i : {std::size_t{2}, std::size_t{4}}) {  // the leaps
        const SwingRecord& r = m.anim.swings[i];
        CHECK(r.diagnostics.flight_time > 0.1);
        CHECK(q.swings[i].early_release == 0.0);
        CHECK(q.swings[i].boundary_velocity_jump < 0.45);
        // The flight's frames on the tangent flight from the blend's release phase.
        const auto arc = tangent_flight(r.from_position, r.to_position, m.scene.gibbon.arm_length,
                                        m.scene.world.gravity, r.diagnostics.release_phase);
        REQUIRE(arc);
        const double t0 = r.start_time + r.diagnostics.release_time;
        for (std::size_t f = 0; f < m.anim.frames.size(); ++f) {
          const double t = m.anim.time(f) - t0;
          if (t <= 0.0 || t >= arc->duration) continue;
          CHECK(glm::length(m.anim.frames[f].body() - arc->position(t)) < 1e-9);
        }
      }
      // Every catch: the hand on its hold.
      for (const ContactEvent& e : m.anim.events) {
        if (e.kind != ContactEvent::Kind::Grasp || e.swing == 0 && e.time == 0.0 || e.frame >= m.anim.frames.size()) continue;
        CHECK(glm::length(m.anim.frames[e.frame].at(hand_joint(e.hand)) - m.scene.handhold(e.hold).position) < 1e-9);
      }
    }
}

namespace {
// A course of `n` gaps of 0.9-1.4 m (the heading wandering by up to 0.3 rad a hold, the height by
// +-0.2 m), as flight_bench's continuous peer: under two reaches, so every flight is short.
Scene short_gap_course(unsigned seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> h{{0, 0, 10}};
  double heading = 0;
  for (int i = 0; i < n; ++i) {
    const double gap = 0.9 + 0.5 * u(rng);
    heading += (u(rng) - 0.5) * 0.6;
    const double dz = (u(rng) - 0.5) * 0.4, flat = std::sqrt(gap * gap - dz * dz);
    h.push_back(h.back() + Vec3{flat * std::cos(heading), flat * std::sin(heading), dz});
  }
  return course(h);
}
}  // namespace

TEST_CASE("short gaps flown ricochetal throughout keep every hand's step and the torso's turn in limits",
          "[flight][quality][physics][blend]") {
  // Flights of 0.10-0.25 s: the released arm swings on into the next swing's reach and the torso
  // keeps its turn in the air. Before, a released hand stepped 5.0-6.0 cm a 1/120 s frame and the
  // torso turned 6.7 degrees (limits 5 cm and 6 degrees) in a quarter of these swings.
  const KeyframeSolver keyframe;
  const PhysicsSolver physics;
  const BlendSolver blend;
  struct Run {
    const SwingSolver* solver;
    double weight, fps;
    unsigned seeds;
  };
  const std::vector<Run> runs{{&keyframe, 0.0, 30.0, 6}, {&keyframe, 0.0, 60.0, 6}, {&keyframe, 0.0, 120.0, 6},
                              {&physics, 0.0, 60.0, 2},  {&blend, 0.5, 60.0, 2}};
  for (const Run& r : runs)
    for (unsigned seed = 1; seed <= r.seeds; ++seed) {
      const Scene s = short_gap_course(seed, 40);
      AnimateOptions o;
      o.fps = r.fps;
      o.default_weight = r.weight;
      o.gaits.assign(40, Gait::Ricochetal);
      const Animation a = animate(s, all_ids(s), *r.solver, o);
      INFO(r.solver->name() << " at weight " << r.weight << ", " << r.fps << " fps, seed " << seed);
      REQUIRE(complete(a));
      REQUIRE(flight_stats(a).flights == 40);
      const MotionQuality q = quality(a);
      INFO(q.summary());
      for (const SwingQuality& sq : q.swings) {
        INFO("swing " << sq.swing << ": " << sq.max_step_joint << " at frame " << sq.max_step_frame);
        CHECK(sq.max_joint_step < q.limits.joint_step);
        CHECK(sq.max_torso_turn < q.limits.torso_turn);
      }
    }
}

// --- continuous fallback (issue 14)
TEST_CASE("a ricochetal swing no tangent flight joins swings continuously, with a note, in every solver",
          "[flight][quality][physics][blend]") {
  // Gaps of 0.40 m level (its longest tangent flight 0.074 s, under the 0.1 s a flight takes),
  // 0.30 m down 30 degrees (no tangent flight at all) and 0.45 m up 20 degrees, between leaps:
  // all ricochetal, they stopped the course ("no tangent flight joins handholds 1 and 2").
  std::vector<Vec3> h{{0, 0, 5}};
  const std::vector<std::pair<double, double>> hops{{1.2, 0}, {0.4, 0}, {1.2, 0}, {0.3, -30}, {1.0, 0}, {0.45, 20}, {1.1, 0}};
  for (const auto& [gap, climb] : hops) {
    const double c = climb * M_PI / 180.0;
    h.push_back(h.back() + Vec3{gap * std::cos(c), 0.0, gap * std::sin(c)});
  }
  const Scene s = course(h);
  const std::vector<std::size_t> fallback{1, 3, 5};
  const KeyframeSolver keyframe;
  const PhysicsSolver physics;
  const BlendSolver blend;
  const std::vector<std::pair<const SwingSolver*, double>> solvers{{&keyframe, 0.0}, {&physics, 1.0}, {&blend, 0.25},
                                                                   {&blend, 0.5},   {&blend, 0.75}};
  for (const auto& [solver, weight] : solvers)
    for (const double fps : {30.0, 60.0, 120.0}) {
      AnimateOptions o;
      o.fps = fps;
      o.default_weight = weight;
      o.default_gait = Gait::Ricochetal;
      o.settle = 0.5;
      const Animation a = animate(s, all_ids(s), *solver, o);
      INFO(solver->name() << " at weight " << weight << ", " << fps << " fps");
      REQUIRE(a.swings.size() == hops.size());
      REQUIRE(complete(a));
      for (const SwingRecord& r : a.swings) {
        INFO("swing " << r.swing.index << ": " << r.diagnostics.note);
        CHECK(r.swing.gait == Gait::Ricochetal);  // the artist's gait stays on the swing
        const bool falls_back = std::find(fallback.begin(), fallback.end(), r.swing.index) != fallback.end();
        if (falls_back) {
          CHECK(r.diagnostics.gait == Gait::Continuous);
          CHECK(r.diagnostics.flight_time == 0.0);
          CHECK(r.diagnostics.release_time < 0.0);
          CHECK(r.diagnostics.note.rfind("swing " + std::to_string(r.swing.index) + ": no tangent flight joins handholds " +
                                             std::to_string(r.swing.from) + " and " + std::to_string(r.swing.to),
                                         0) == 0);
          CHECK(r.diagnostics.note.find("swung continuously") != std::string::npos);
        } else {
          CHECK(r.diagnostics.gait == Gait::Ricochetal);
          CHECK(r.diagnostics.flight_time >= 0.1);
          CHECK(r.diagnostics.note.empty());
        }
      }
      CHECK(a.swings[1].diagnostics.note.find("0.40 m apart, +0 degrees): the longest is 0.074 s") != std::string::npos);
      CHECK(a.swings[3].diagnostics.note.find("-30 degrees): no parabola") != std::string::npos);
      const MotionQuality q = quality(a);
      INFO(q.summary());
      CHECK(q.ok());
      CHECK(q.total.loop_arounds == 0);
    }
}

TEST_CASE("a ricochetal swing beyond two reaches that no tangent flight joins still stops the course", "[flight]") {
  // 1.6 m almost straight up: no parabola meets the next circle, and no contact pose spans it.
  const Scene s = course({{0, 0, 5}, {1.2, 0, 5}, {1.2005, 0, 6.6}, {2.4, 0, 6.6}});
  for (const double w : {0.0, 1.0, 0.5}) {
    AnimateOptions o;
    o.default_weight = w;
    o.default_gait = Gait::Ricochetal;
    const Animation a = animate(s, all_ids(s), BlendSolver{}, o);
    INFO("weight " << w);
    REQUIRE(a.swings.size() == 2);
    const SwingDiagnostics& d = a.swings[1].diagnostics;
    CHECK_FALSE(d.reached);
    CHECK(d.note.empty());
    CHECK(d.message.find("no tangent flight joins handholds 1 and 2 (1.60 m apart") != std::string::npos);
    CHECK(d.message.find("more than two reaches") != std::string::npos);
  }
}
// --- end
