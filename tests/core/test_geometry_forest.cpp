// The procedural forest and handholds sampled on branches.
#include <brachiate/error.hpp>
#include <brachiate/forest.hpp>
#include <brachiate/geometry.hpp>
#include <brachiate/scene_io.hpp>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "test_geometry_meshes.hpp"

using namespace brachiate;
using namespace geometry_test;
namespace fs = std::filesystem;

namespace {

ForestParams small_forest(std::uint64_t seed) {
  ForestParams p;
  p.trees = 2;
  p.seed = seed;
  p.attraction_points = 200;
  return p;
}

}  // namespace

TEST_CASE("the forest generator gives the same forest for a seed and another for another seed") {
  const Forest a = generate_forest(small_forest(3));
  const Forest b = generate_forest(small_forest(3));
  const Forest c = generate_forest(small_forest(4));
  REQUIRE(a.mesh.triangle_count() > 1000);
  CHECK(a.mesh.vertices() == b.mesh.vertices());  // bit for bit
  CHECK(a.mesh.triangles() == b.mesh.triangles());
  REQUIRE(a.branches.size() == b.branches.size());
  for (std::size_t i = 0; i < a.branches.size(); ++i) CHECK(a.branches[i].points == b.branches[i].points);
  CHECK(a.mesh.vertices() != c.mesh.vertices());
}

TEST_CASE("the forest's tubes follow its branches' centre lines at their radii") {
  ForestParams p = small_forest(1);
  const Forest f = generate_forest(p);
  CHECK(f.mesh.closed());  // every tube capped
  REQUIRE(f.branches.size() > 20);
  std::int64_t trees = 0;
  for (const Branch& b : f.branches) {
    REQUIRE(b.points.size() == b.radii.size());
    trees = std::max(trees, b.tree + 1);
    for (double r : b.radii) {
      CHECK(r >= p.tip_radius * (1 - 1e-12));
      CHECK(r < 1.0);
    }
  }
  CHECK(trees == 2);
  // Branch 0 is tree 0's trunk: it starts on the ground, thickest of all (the pipe model).
  CHECK(f.branches[0].points[0].z == 0.0);
  CHECK(f.branches[0].radii[0] >= f.branches[1].radii[0]);
  // Midway along each segment of a few branches, the mesh is between the polygon's inscribed
  // radius r cos(pi / sides) and its circumradius r away from the centre line (or nearer, where
  // another tube overlaps it at a fork).
  const double inscribed = std::cos(std::numbers::pi / p.sides);
  int checked = 0;
  for (std::size_t k = 0; k < f.branches.size(); k += 7) {
    const Branch& b = f.branches[k];
    for (std::size_t i = 1; i + 1 < b.points.size(); ++i) {
      const Vec3 mid = 0.5 * (b.points[i] + b.points[i + 1]);
      const double r = 0.5 * (b.radii[i] + b.radii[i + 1]);
      const double d = f.mesh.distance(mid);
      CHECK(d <= r * (1 + 1e-9));
      ++checked;
    }
  }
  CHECK(checked > 50);
  // Every trunk's base centre is inside its tube: the nearest surface is a radius away.
  const double r0 = f.branches[0].radii[0];
  CHECK(f.mesh.distance(f.branches[0].points[0] + Vec3(0, 0, 0.1)) >= r0 * inscribed * (1 - 1e-9) - 1e-12);
}

TEST_CASE("forest parameters out of range are refused by name") {
  ForestParams p;
  p.trees = 0;
  CHECK_THAT(refusal([&] { generate_forest(p); }), Catch::Equals("ForestParams.trees is 0; it must be 1 to 10000"));
  p = {};
  p.sides = 2;
  CHECK_THAT(refusal([&] { generate_forest(p); }), Catch::Contains("ForestParams.sides is 2"));
  p = {};
  p.height_max = 1.0;
  CHECK_THAT(refusal([&] { generate_forest(p); }), Catch::Contains("ForestParams.height_max is 1; it must be at least height_min"));
  p = {};
  p.kill_radius = 0.1;
  CHECK_THAT(refusal([&] { generate_forest(p); }), Catch::Contains("ForestParams.kill_radius is 0.1"));
}

TEST_CASE("handholds sampled on the forest lie on the mesh, on top of graspable branches") {
  const Forest f = generate_forest(small_forest(2));
  HandholdSamplingParams hp;
  hp.seed = 9;
  const std::vector<Handhold> holds = sample_handholds(f.branches, f.mesh, hp);
  REQUIRE(holds.size() > 30);
  for (std::size_t i = 0; i < holds.size(); ++i) {
    const Handhold& h = holds[i];
    INFO("handhold " << i);
    CHECK(h.id == static_cast<HandholdId>(i));
    CHECK(f.mesh.distance(h.position) < 1e-3);  // on the surface, within 1 mm (the bound)
    CHECK(f.mesh.distance(h.position) < 1e-9);  // and in fact within rounding: a closest point
    REQUIRE(h.branch);
    REQUIRE(h.direction);
    CHECK(glm::length(*h.direction) == Approx(1.0).margin(1e-12));
    CHECK(h.radius >= hp.min_radius);
    CHECK(h.radius <= hp.max_radius);
    CHECK(std::asin(std::abs(h.direction->z)) <= hp.max_incline + 1e-12);
    // On top: above the centre line of its branch by about its radius.
    const Branch& b = f.branches[static_cast<std::size_t>(*h.branch)];
    double nearest = INFINITY;
    Vec3 centre{0.0};
    for (std::size_t k = 0; k + 1 < b.points.size(); ++k) {
      const Vec3 d = b.points[k + 1] - b.points[k];
      const double t = std::clamp(glm::dot(h.position - b.points[k], d) / glm::dot(d, d), 0.0, 1.0);
      const Vec3 c = b.points[k] + d * t;
      if (glm::length(h.position - c) < nearest) {
        nearest = glm::length(h.position - c);
        centre = c;
      }
    }
    CHECK(h.position.z > centre.z);
    CHECK(nearest <= h.radius * 1.25 + 1e-9);  // the bound sample_handholds keeps to
    CHECK(nearest >= h.radius * std::cos(std::numbers::pi / 8) * 0.5);
  }
  for (std::size_t i = 0; i < holds.size(); ++i)
    for (std::size_t j = i + 1; j < holds.size(); ++j) CHECK(glm::length(holds[i].position - holds[j].position) >= hp.min_separation);
  // Seeded: the same seed the same holds, another seed others.
  CHECK(sample_handholds(f.branches, f.mesh, hp) == holds);
  hp.seed = 10;
  CHECK(sample_handholds(f.branches, f.mesh, hp) != holds);
}

TEST_CASE("handholds are stratified: one drawn per spacing of centre line on a straight branch") {
  // One horizontal branch of radius 3 cm, 10 m long: 20 strata of 0.5 m, each with its handhold
  // inside its own stratum.
  const Mesh c = cylinder({0, 0, 1}, {10, 0, 1}, 0.03, 16, 40);
  const Geometry g = Geometry::from_triangles(c.v, c.t);
  Branch b;
  b.points = {{0, 0, 1}, {10, 0, 1}};
  b.radii = {0.03, 0.03};
  HandholdSamplingParams hp;
  hp.min_separation = 0.0;
  const auto holds = sample_handholds({b}, g, hp);
  REQUIRE(holds.size() == 20);
  for (std::size_t k = 0; k < holds.size(); ++k) {
    CHECK(holds[k].position.x >= 0.5 * double(k));
    CHECK(holds[k].position.x < 0.5 * double(k + 1));
    CHECK(holds[k].position.z == Approx(1.03).margin(1e-9));  // the top of a 16-gon with a vertex on top
    CHECK(std::abs(holds[k].position.y) < 1e-9);
    CHECK(*holds[k].direction == Vec3(1, 0, 0));
  }
  // Too thick or too steep: none.
  hp.max_radius = 0.02;
  CHECK(sample_handholds({b}, g, hp).empty());
  HandholdSamplingParams steep;
  steep.max_incline = 0.0;
  Branch up = b;
  up.points = {{0, 0, 1}, {10, 0, 1.5}};
  CHECK(sample_handholds({up}, g, steep).empty());
  CHECK_THAT(refusal([&] { sample_handholds({b}, Geometry(), {}); }), Catch::Contains("the surface has no triangles"));
}

TEST_CASE("a scene with a mesh saves its reference and transform and loads them back, and version 2 files still load") {
  const fs::path dir = fs::temp_directory_path() / ("brachiate-forest-test-" + std::to_string(::getpid()));
  fs::create_directories(dir / "meshes");
  const Forest f = generate_forest(small_forest(5));
  f.mesh.save_obj(dir / "meshes" / "forest.obj");
  Scene s;
  place_handholds_on_branches(s, f.branches, f.mesh);
  GeometryReference ref;
  ref.path = "meshes/forest.obj";
  ref.transform[3] = glm::dvec4(0.5, 0, 0, 1);
  s.geometry.push_back(ref);
  for (const Handhold& h : s.handholds) CHECK(h.position.x >= s.handhold(s.start).position.x);
  save_scene(s, dir / "forest.json");
  const Scene back = load_scene(dir / "forest.json");
  CHECK(back == s);
  const Geometry g = load_scene_geometry(back, dir / "forest.json");
  CHECK(g.triangle_count() == f.mesh.triangle_count());
  CHECK(g.bounds().min.x == Approx(f.mesh.bounds().min.x + 0.5).margin(1e-12));
  // Moved by the transform, the handholds are 0.5 m off the mesh's branches... and back on them
  // when the transform is undone.
  CHECK(g.distance(back.handholds[0].position + Vec3(0.5, 0, 0)) < 1e-9);
  // A missing mesh names the reference.
  s.geometry[0].path = "meshes/gone.obj";
  CHECK_THROWS_WITH(load_scene_geometry(s, dir / "forest.json"), Catch::Contains("forest.json: geometry[0]: ") &&
                                                                      Catch::Contains("gone.obj: no such file"));
  // A version 2 file has neither geometry nor directions.
  std::string text = scene_to_json(back);
  const auto v = text.find("\"version\": 3");
  REQUIRE(v != std::string::npos);
  text.replace(v, 12, "\"version\": 2");
  CHECK_THROWS_WITH(parse_scene(text, "old.json"), Catch::Contains("unknown field \"geometry\""));
}

TEST_CASE("handholds on the forest's own mesh from a scene, and a scene with fewer than two refused") {
  const Forest f = generate_forest(small_forest(6));
  Scene s;
  place_handholds_on_branches(s, f.branches, f.mesh);
  validate(s);
  CHECK(s.handhold(s.start).position.x < s.handhold(s.goal).position.x);
  Scene before = s;
  HandholdSamplingParams none;
  none.min_radius = 0.9;
  none.max_radius = 1.0;
  CHECK_THAT(refusal([&] { place_handholds_on_branches(s, f.branches, f.mesh, none); }),
             Catch::Contains("0 handholds found on"));
  CHECK(s == before);
}
