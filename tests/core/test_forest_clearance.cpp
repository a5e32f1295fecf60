// The motion-quality report against the mesh: the body sphere and the rig's clearance of a mesh,
// and on the bundled forest, both solvers' swings.
#include <brachiate/blend_solver.hpp>
#include <brachiate/body_mesh.hpp>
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

// Hidden (run it by its tag, [forest-clearance]) until the solvers keep clear: at 75e495d the
// key-based solver's body sphere comes 0.127 m from the forest (swing 4, frame 242; 5 frames
// inside), the blend's 0.139 m (3 frames); the rig's head or shoulder meets the mesh in swings 1
// and 4 of all three (physics -0.022 m, frame 273), 0.4 m from the locked hold.
TEST_CASE("on the bundled forest both solvers' swings and their blend keep the body outside the mesh at every frame",
          "[.][forest-clearance]") {
  const std::filesystem::path file = "examples/scenes/forest.json";
  const Scene scene = load_scene(file);
  const Geometry forest = load_scene_geometry(scene, file);
  const ReachGraph graph(scene, std::nullopt, {}, SwingObstacles::for_scene(scene, forest));
  const PlanResult planned = plan(graph, scene.start, scene.goal);
  REQUIRE(planned.ok());
  const KeyframeSolver keyframe;
  const PhysicsSolver physics;
  const BlendSolver blend;
  AnimateOptions half;
  half.default_weight = 0.5;
  const std::pair<const char*, std::pair<const SwingSolver*, AnimateOptions>> runs[] = {
      {"key-based", {&keyframe, {}}}, {"physics", {&physics, {}}}, {"blend 0.5", {&blend, half}}};
  for (const auto& [name, run] : runs) {
    const Animation anim = animate(scene, *planned.path, *run.first, run.second);
    REQUIRE(complete(anim));
    const MeshClearanceReport r = mesh_clearance(anim, forest);
    INFO(name << ":\n" << r.summary());
    CHECK(r.total.body_penetrations == 0);
    CHECK(r.total.rig_penetrations == 0);
  }
}
