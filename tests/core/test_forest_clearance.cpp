// The motion-quality report against the mesh: the body sphere and the rig's clearance of a mesh,
// and on the bundled forest, both solvers' swings.
#include <brachiate/blend_solver.hpp>
#include <brachiate/body_mesh.hpp>
#include <brachiate/clear_plan.hpp>
#include <brachiate/error.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/physics_solver.hpp>
#include <brachiate/quality_geometry.hpp>
#include <brachiate/reach_graph.hpp>
#include <brachiate/planner.hpp>
#include <brachiate/scene_io.hpp>
#include <brachiate/swing_clearance.hpp>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "test_geometry_meshes.hpp"

using namespace brachiate;
using namespace geometry_test;

namespace {

Geometry mesh_of(const Mesh& m) { return Geometry::from_triangles(m.v, m.t, {}, "test mesh"); }

// A still gibbon in its rest pose (a T-pose, arms out along x) with its body centre at `at`, for
// `frames` frames of one swing.
Animation still(const Vec3& at, std::size_t frames = 3) {
  Animation a;
  a.fps = 60;
  a.rig = make_rig(GibbonParams{});
  RigPose p = rest_pose(a.rig);
  for (auto& x : p.position) x += at;
  a.frames.assign(frames, p);
  SwingRecord s;
  s.start_time = 0.0;
  s.duration = static_cast<double>(frames) / a.fps;
  a.swings.push_back(s);
  a.end_time = s.duration;
  return a;
}

}  // namespace

TEST_CASE("mesh clearance measures the body sphere's distance to a wall to 1e-9 m and counts the frames inside") {
  // A wall facing the gibbon's chest (its +y) 0.4 m in front of the body centre: the T-pose's arms
  // run along x, and its tucked knees come nearest (0.17 m).
  const Geometry wall = mesh_of(box({-5, 0.4, -5}, {5, 0.6, 5}));
  const MeshClearanceReport far = mesh_clearance(still({0, 0, 0}), wall);
  REQUIRE(far.swings.size() == 1);
  CHECK(far.body_radius == Approx(0.15).margin(1e-12));
  CHECK(std::abs(far.total.body_distance - 0.4) < 1e-9);
  CHECK(far.total.body_penetrations == 0);
  CHECK(far.total.rig_gap > 0.1);
  CHECK(far.total.rig_gap < 0.4 - 0.076);  // the chest's front
  CHECK(far.total.rig_part.find("thigh") != std::string::npos);
  CHECK(far.total.rig_penetrations == 0);
  CHECK(far.ok());
  CHECK(far.swings[0].first_frame == 0);
  CHECK(far.swings[0].end_frame == 3);

  // 0.1 m away the body sphere (0.15 m) and the chest (0.076 m from its axis plus the belly) meet it.
  const MeshClearanceReport near = mesh_clearance(still({0, 0.3, 0}), wall);
  CHECK(std::abs(near.total.body_distance - 0.1) < 1e-9);
  CHECK(near.total.body_penetrations == 3);
  CHECK(near.total.rig_gap < 0.1);
  CHECK(!near.ok());
  CHECK(near.summary().find("3 frames inside") != std::string::npos);
  // A smaller body sphere clears it.
  MeshClearanceOptions small;
  small.body_radius = 0.05;
  CHECK(mesh_clearance(still({0, 0.3, 0}), wall, small).total.body_penetrations == 0);
}

TEST_CASE("mesh clearance leaves out the hands and the forearm beside them, and measures the rest of the arm") {
  // A post through the right hand (the T-pose's hand at x = +shoulder + arm) and nothing else.
  const Animation a = still({0, 0, 0});
  const Vec3 hand = a.frames[0].at(Joint::RightHand);
  const Vec3 elbow = a.frames[0].at(Joint::RightForeArm);
  const MeshClearanceReport held = mesh_clearance(a, mesh_of(cylinder(hand - Vec3{0, 0, 1}, hand + Vec3{0, 0, 1}, 0.03)));
  CHECK(held.total.rig_penetrations == 0);
  CHECK(held.total.arm_penetrations == 0);
  CHECK(held.ok());
  // The same post through the elbow: the arm meets it, the body does not (ok counts the body).
  const MeshClearanceReport elbowed = mesh_clearance(a, mesh_of(cylinder(elbow - Vec3{0, 0, 1}, elbow + Vec3{0, 0, 1}, 0.03)));
  CHECK(elbowed.total.arm_penetrations == 3);
  CHECK(elbowed.total.arm_part.find("right") == 0);
  CHECK(elbowed.total.rig_penetrations == 0);
  CHECK(elbowed.ok());
}

TEST_CASE("mesh clearance of an empty mesh is infinite and refuses a bad radius by name") {
  const MeshClearanceReport r = mesh_clearance(still({0, 0, 0}), Geometry{});
  CHECK(std::isinf(r.total.body_distance));
  CHECK(std::isinf(r.total.rig_gap));
  CHECK(r.ok());
  MeshClearanceOptions bad;
  bad.hold_zone = -1;
  CHECK_THROWS_WITH(mesh_clearance(still({0, 0, 0}), Geometry{}, bad),
                    Catch::Contains("hold_zone is -1 m; it must be a finite length >= 0"));
  bad.hold_zone = 0.1;
  bad.body_radius = NAN;
  CHECK_THROWS_WITH(mesh_clearance(still({0, 0, 0}), Geometry{}, bad), Catch::Contains("body_radius is nan m"));
}

// The graph's model path clears the forest, but the solvers' bodies did not: on the plain plan
// (9 swings) the rig met the mesh in swings 1 and 4 (key-based -0.040 m, physics -0.023 m, blend
// 0.5 -0.019 m) and the upper arms in 47-54 frames. The clear plan blocks the swings each solver's
// animation finds meeting the mesh and plans again, the arms included (all but the hands and the
// 0.18 m of forearm beside each).
TEST_CASE("on the bundled forest both solvers' swings and their blend keep the body outside the mesh at every frame",
          "[forest-clearance]") {
  const std::filesystem::path file = "examples/scenes/forest.json";
  const Scene scene = load_scene(file);
  const Geometry forest = load_scene_geometry(scene, file);
  REQUIRE(forest.closed());
  const KeyframeSolver keyframe;
  const PhysicsSolver physics;
  const BlendSolver blend;
  ClearPlanOptions half;
  half.animate.default_weight = 0.5;
  const std::pair<const char*, std::pair<const SwingSolver*, ClearPlanOptions>> runs[] = {
      {"key-based", {&keyframe, {}}}, {"physics", {&physics, {}}}, {"blend 0.5", {&blend, half}}};
  // The graph is built once; each solver plans on its own copy (a copy keeps no solver's blocks).
  const ReachGraph graph(scene, std::nullopt, {}, SwingObstacles::for_scene(scene, forest));
  const PlanResult plain = plan(graph, scene.start, scene.goal);
  REQUIRE(plain.ok());
  for (const auto& [name, run] : runs) {
    ReachGraph own = graph;
    const ClearPlanResult r = clear_plan(own, scene, scene.start, scene.goal, forest, *run.first, run.second);
    INFO(name << ":\n" << r.summary());
    REQUIRE(r.result.ok());
    REQUIRE(complete(r.animation));
    CHECK(r.ok());
    CHECK(r.arms);
    const MeshClearance& t = r.clearance.total;
    CHECK(t.body_penetrations == 0);
    CHECK(t.rig_penetrations == 0);
    CHECK(t.arm_penetrations == 0);
    // Clear by a margin at every frame: the body sphere its radius, the rig and the arms above 0.
    CHECK(t.body_distance >= r.clearance.body_radius);
    CHECK(t.rig_gap > 0.0);
    CHECK(t.arm_gap > 0.0);
    // The plain plan met the mesh, so the solver blocked swings; each names itself and a gap
    // inside the mesh, and none is on the clear path.
    CHECK(!r.blocked.empty());
    const auto& hs = r.result.path->handholds;
    for (const BlockedSwing& b : r.blocked) {
      CHECK(b.by_solver());
      CHECK(b.clearance < 0.0);
      CHECK(b.frame >= 0);
      CHECK(own.blocked(b.a, b.b) != nullptr);
      CHECK(!own.has_edge(b.a, b.b));
      CHECK(b.reason("forest.obj").find("solver's swing between handholds") != std::string::npos);
      for (std::size_t i = 0; i + 1 < hs.size(); ++i)
        CHECK(!(std::min(hs[i], hs[i + 1]) == b.a && std::max(hs[i], hs[i + 1]) == b.b));
    }
    // The path is longer than the plain one by a few swings, not a detour round the forest.
    CHECK(r.result.path->length >= plain.path->length - 1e-9);
    CHECK(r.result.path->swing_count() <= plain.path->swing_count() + 5);
  }
}

namespace {

// Two holds 1.2 m apart at 3 m and a detour hold 1 m to the side; a block whose top is 0.45 m
// below the span's middle, where the body hangs at the contact pose (0.45 m below it).
Scene detour_scene() {
  Scene s;
  s.handholds = {{0, {0, 0, 3}}, {1, {1.2, 0, 3}}, {2, {0.6, 1.0, 3}}};
  s.start = 0;
  s.goal = 1;
  return s;
}
const Geometry& detour_block() {
  static const Geometry g = mesh_of(box({0.45, -0.2, 1.5}, {0.75, 0.2, 2.5}));
  return g;
}

}  // namespace

TEST_CASE("the clear plan blocks the swing the solver's body takes through a block, and goes round it") {
  const Scene scene = detour_scene();
  // A graph that does not test the model path: the solver's animation alone finds the block.
  ReachGraph graph(scene);
  REQUIRE(plan(graph, 0, 1).path->handholds.size() == 2);
  const KeyframeSolver keyframe;
  const ClearPlanResult r = clear_plan(graph, scene, 0, 1, detour_block(), keyframe);
  INFO(r.summary());
  REQUIRE(r.ok());
  CHECK(r.rounds == 2);
  REQUIRE(r.blocked.size() == 1);
  const BlockedSwing& b = r.blocked[0];
  CHECK(b.a == 0);
  CHECK(b.b == 1);
  CHECK(b.solver == "keyframe");
  CHECK(b.clearance < 0.0);
  CHECK(b.reason("block.obj").find("the keyframe solver's swing between handholds 0 and 1 meets block.obj: least "
                                   "distance -") == 0);
  CHECK(std::vector<HandholdId>(r.result.path->handholds.begin(), r.result.path->handholds.end()) ==
        std::vector<HandholdId>{0, 2, 1});
  CHECK(!graph.has_edge(0, 1));
  CHECK(graph.blocked(0, 1) != nullptr);
  // A later plan on the graph keeps the block; moving a hold forgets it.
  CHECK(plan(graph, 0, 1).path->handholds.size() == 3);
  graph.move(1, {1.2, 0, 3.0 + 1e-6});
  CHECK(graph.has_edge(0, 1));
  CHECK(graph.blocked(0, 1) == nullptr);
}

TEST_CASE("the clear plan with every way blocked says the solver's swing meets the mesh") {
  Scene scene = detour_scene();
  scene.handholds.pop_back();  // no detour
  ReachGraph graph(scene);
  const PhysicsSolver physics;
  const ClearPlanResult r = clear_plan(graph, scene, 0, 1, detour_block(), physics);
  INFO(r.summary());
  CHECK(!r.ok());
  REQUIRE(!r.result.ok());
  CHECK(r.rounds == 2);
  CHECK(r.animation.frames.empty());
  const std::string m = r.result.no_path.message();
  CHECK(m.find("The geometry blocks the one swing out of the reachable set") != std::string::npos);
  CHECK(m.find("the physics solver's swing between handholds 0 and 1 meets test mesh: least distance -") != std::string::npos);
  CHECK(r.summary().find("no clear path after 2 plans (1 swing blocked by the solver)") == 0);
  // Refusals.
  ClearPlanOptions bad;
  bad.max_rounds = 0;
  CHECK_THROWS_WITH(clear_plan(graph, scene, 0, 1, detour_block(), physics, bad),
                    Catch::Contains("max_rounds is 0; it must be 1 to 10000"));
  CHECK_THROWS_WITH(clear_plan(graph, scene, 0, 7, detour_block(), physics), Catch::Contains("goal 7"));
}

TEST_CASE("a block of the reach graph drops the edge, survives a copy and goes when a hold moves or goes") {
  const std::vector<Handhold> holds{{0, {0, 0, 3}}, {1, {1.0, 0, 3}}, {2, {2.0, 0, 3}}};
  ReachGraph g(holds, 1.5);
  REQUIRE(g.has_edge(0, 1));
  const auto v = g.version();
  BlockedSwing b;
  b.a = 1, b.b = 0, b.solver = "physics", b.part = "head", b.frame = 12, b.clearance = -0.02;
  g.block(b);
  CHECK(g.version() == v + 1);
  CHECK(g.last_edited() == -1);
  CHECK(!g.has_edge(0, 1));
  CHECK(g.edge_count() == 1);
  REQUIRE(g.blocked(0, 1) != nullptr);
  CHECK(g.blocked(1, 0)->a == 0);
  CHECK(g.blocked(0, 1)->part == "head");
  CHECK(g.obstacles().has_value());
  const ReachGraph copy = g;
  CHECK(!copy.has_edge(0, 1));
  CHECK(copy.blocked_count() == 1);
  g.remove(0);
  g.add(Handhold{0, {0, 0, 3}});
  CHECK(g.has_edge(0, 1));
  CHECK(g.blocked_count() == 0);
  b.b = 1;
  CHECK_THROWS_WITH(g.block(b), Catch::Contains("with itself"));
  b.b = 9;
  CHECK_THROWS_WITH(g.block(b), Catch::Contains("no handhold has id 9"));
}
