// Geometry: import of each mesh format, refusals and repairs of bad meshes, clearance queries.
#include <brachiate/error.hpp>
#include <brachiate/geometry.hpp>
#include <brachiate/swing_clearance.hpp>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <random>

#include "geometry_closest.hpp"
#include "test_geometry_meshes.hpp"

using namespace brachiate;
using namespace geometry_test;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  auto d = fs::temp_directory_path() / ("brachiate-geometry-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// The least distance from segment a-b to any triangle, trying every triangle in turn: the
// reference the tree's traversal must match.
double every_triangle(const Geometry& g, const Vec3& a, const Vec3& b) {
  double best = INFINITY;
  const auto& v = g.vertices();
  for (const Triangle& t : g.triangles()) {
    Vec3 s, m;
    best = std::min(best, std::sqrt(detail::segment_triangle(a, b, v[t[0]], v[t[1]], v[t[2]], s, m)));
  }
  return best;
}

// The same by dense samples of the segment and of each triangle: an upper bound of the truth
// within the sampling steps, which checks the closed-form closest points themselves.
double sampled(const Geometry& g, const Vec3& a, const Vec3& b) {
  double best = INFINITY;
  const auto& v = g.vertices();
  constexpr int n = 40;
  for (const Triangle& t : g.triangles()) {
    const Vec3 e0 = v[t[1]] - v[t[0]], e1 = v[t[2]] - v[t[0]];
    for (int i = 0; i <= 200; ++i) {
      const Vec3 p = a + (b - a) * (i / 200.0);
      for (int k = 0; k <= n; ++k)
        for (int l = 0; l + k <= n; ++l) best = std::min(best, glm::length(p - (v[t[0]] + e0 * (double(k) / n) + e1 * (double(l) / n))));
    }
  }
  return best;
}

}  // namespace

TEST_CASE("a closed box loads from each mesh format with its size, area and transform") {
  const fs::path dir = temp_dir();
  const Mesh cube = box({0, 0, 0}, {1, 2, 3});
  struct Case {
    const char* name;
    void (*write)(const fs::path&, const Mesh&);
  };
  const Case cases[] = {{"cube.obj", write_obj},
                        {"cube.off", write_off},
                        {"cube.ply", write_ply},
                        {"cube.STL", write_stl},
                        {"cube.gltf", [](const fs::path& p, const Mesh& m) { write_gltf(p, m); }},
                        {"cube.glb", [](const fs::path& p, const Mesh& m) { write_glb(p, m); }}};
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path file = dir / c.name;
    c.write(file, cube);
    const Geometry g = Geometry::load(file);
    CHECK(g.triangle_count() == 12);
    CHECK(g.vertex_count() == 8);  // STL's 36 corners merged without a warning: STL has no shared vertices
    CHECK(g.closed());
    CHECK(g.area() == Approx(2 * (1 * 2 + 2 * 3 + 1 * 3)).margin(1e-9));
    CHECK(glm::length(g.bounds().min - Vec3(0, 0, 0)) < 1e-9);
    CHECK(glm::length(g.bounds().max - Vec3(1, 2, 3)) < 1e-9);
    // Inside the box, the distance is to the nearest wall: 0.5 from x = 0.5.
    CHECK(g.distance({0.5, 1.0, 1.5}) == Approx(0.5).margin(1e-9));

    // A transform: scaled by 2 and moved by (10, 0, 0).
    Mat4 t(1.0);
    t[0][0] = t[1][1] = t[2][2] = 2.0;
    t[3] = glm::dvec4(10, 0, 0, 1);
    const Geometry moved = Geometry::load(file, t);
    CHECK(glm::length(moved.bounds().min - Vec3(10, 0, 0)) < 1e-9);
    CHECK(glm::length(moved.bounds().max - Vec3(12, 4, 6)) < 1e-9);
    CHECK(moved.area() == Approx(4 * 22.0).margin(1e-9));
  }
}

TEST_CASE("a glTF node's translation is applied in glTF's Y-up axes, then turned to Z up") {
  const fs::path file = temp_dir() / "moved.glb";
  write_glb(file, box({0, 0, 0}, {1, 1, 1}), {0, 5, 0});  // glTF +Y is brachiate's +Z
  const Geometry g = Geometry::load(file);
  CHECK(glm::length(g.bounds().min - Vec3(0, 0, 5)) < 1e-6);
  CHECK(glm::length(g.bounds().max - Vec3(1, 1, 6)) < 1e-6);
}

TEST_CASE("a mirroring transform keeps the faces pointing outward") {
  const fs::path file = temp_dir() / "mirror.obj";
  write_obj(file, box({0, 0, 0}, {1, 1, 1}));
  Mat4 t(1.0);
  t[0][0] = -1.0;
  const Geometry g = Geometry::load(file, t);
  const auto& v = g.vertices();
  // The signed volume (divergence theorem) stays positive: faces outward.
  double vol = 0;
  for (const Triangle& f : g.triangles()) vol += glm::dot(v[f[0]], glm::cross(v[f[1]], v[f[2]])) / 6.0;
  CHECK(vol == Approx(1.0).margin(1e-12));
}

TEST_CASE("bad mesh files are refused with the file and the problem named") {
  const fs::path dir = temp_dir();
  SECTION("a missing file") {
    CHECK_THROWS_AS(Geometry::load(dir / "nothing.obj"), IoError);
    CHECK_THROWS_WITH(Geometry::load(dir / "nothing.obj"), Catch::Contains("nothing.obj: no such file"));
  }
  SECTION("an unknown ending") {
    CHECK_THAT(refusal([&] { Geometry::load(dir / "tree.fbx"); }),
               Catch::Contains("unknown mesh format \".fbx\"; brachiate reads .obj, .ply, .off, .stl, .gltf and .glb"));
  }
  SECTION("a path that is not UTF-8") {
    CHECK_THAT(refusal([&] { Geometry::load(dir / "tr\xff\xfe.obj"); }), Catch::Contains("the path is not valid UTF-8"));
  }
  SECTION("a file that is not a mesh") {
    write_text(dir / "junk.off", "this is not OFF\n");
    CHECK_THAT(refusal([&] { Geometry::load(dir / "junk.off"); }), Catch::Contains("junk.off: cannot be read as a mesh"));
    write_text(dir / "junk.glb", "glTF but not really");
    CHECK_THAT(refusal([&] { Geometry::load(dir / "junk.glb"); }), Catch::Contains("junk.glb: cannot be read as glTF"));
  }
  SECTION("a NaN or a huge coordinate") {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.v[3].y = std::nan("");
    CHECK_THAT(refusal([&] { Geometry::from_triangles(m.v, m.t, {}, "nan.obj"); }),
               Catch::Equals("nan.obj: vertex 3 has a NaN y"));
    Mesh h = box({0, 0, 0}, {1, 1, 2e6});
    write_obj(dir / "huge.obj", h);
    CHECK_THAT(refusal([&] { Geometry::load(dir / "huge.obj"); }),
               Catch::Contains("huge.obj: vertex 4 is at z = 2e+06 m, beyond the 1e+06 m limit"));
    // In range in the file, out of range once scaled.
    write_obj(dir / "big.obj", box({0, 0, 0}, {1, 1, 1}));
    Mat4 t(1.0);
    t[0][0] = 1e7;
    CHECK_THAT(refusal([&] { Geometry::load(dir / "big.obj", t); }), Catch::Contains("is at x = 1e+07 m"));
  }
  SECTION("a bad transform") {
    write_obj(dir / "ok.obj", box({0, 0, 0}, {1, 1, 1}));
    Mat4 flat(1.0);
    flat[2][2] = 0.0;
    CHECK_THAT(refusal([&] { Geometry::load(dir / "ok.obj", flat); }), Catch::Contains("the transform is singular"));
    Mat4 proj(1.0);
    proj[2][3] = 1.0;
    CHECK_THAT(refusal([&] { Geometry::load(dir / "ok.obj", proj); }), Catch::Contains("the transform is not affine"));
  }
  SECTION("an open mesh, unless open meshes are allowed") {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.t.resize(10);  // the last face (two triangles) gone: a square hole of 4 edges
    write_obj(dir / "open.obj", m);
    CHECK_THAT(refusal([&] { Geometry::load(dir / "open.obj"); }),
               Catch::Contains("open.obj: is open: 4 edges border a hole or an unclosed part"));
    GeometryOptions o;
    o.allow_open = true;
    const Geometry g = Geometry::load(dir / "open.obj", Mat4(1.0), o);
    CHECK_FALSE(g.closed());
    CHECK(g.triangle_count() == 10);
    // The +x face is the hole: the nearest points are on the hole's rim, (1, 0.5, 0) and the like.
    CHECK(g.distance({2, 0.5, 0.5}) == Approx(std::sqrt(1.25)).margin(1e-12));
  }
  SECTION("a face referring to a vertex that does not exist") {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.t[5][1] = 99;
    CHECK_THAT(refusal([&] { Geometry::from_triangles(m.v, m.t, {}, "bad.obj"); }),
               Catch::Equals("bad.obj: face 5 refers to vertex 99; the mesh has 8 vertices"));
  }
  SECTION("no faces") {
    write_text(dir / "empty.obj", "v 0 0 0\nv 1 0 0\n");
    CHECK_THAT(refusal([&] { Geometry::load(dir / "empty.obj"); }), Catch::Contains("empty.obj: cannot be read as a mesh"));
    CHECK_THAT(refusal([&] { Geometry::from_triangles({{0, 0, 0}}, {}, {}, "none"); }),
               Catch::Equals("none: has no faces; a mesh needs at least one triangle"));
  }
}

TEST_CASE("repairable defects are repaired with a warning, or refused with repair off") {
  GeometryOptions strict;
  strict.repair = false;
  SECTION("duplicated vertices") {
    // Each triangle with corners of its own, as a soup: merged into the 8-vertex box.
    const Mesh cube = box({0, 0, 0}, {1, 1, 1});
    Mesh soup;
    for (const Triangle& t : cube.t) {
      const auto b = static_cast<std::uint32_t>(soup.v.size());
      for (auto i : t) soup.v.push_back(cube.v[i]);
      soup.t.push_back({b, b + 1, b + 2});
    }
    const Geometry g = Geometry::from_triangles(soup.v, soup.t, {}, "soup");
    CHECK(g.vertex_count() == 8);
    CHECK(g.closed());
    REQUIRE(g.warnings().size() == 1);
    CHECK(g.warnings()[0] == "merged 28 duplicated vertices");
    CHECK_THAT(refusal([&] { Geometry::from_triangles(soup.v, soup.t, strict, "soup"); }),
               Catch::Equals("soup: merged 28 duplicated vertices; load it with repair on to fix this, or fix the file"));
  }
  SECTION("a degenerate face (a corner repeated)") {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.t.push_back({0, 0, 1});
    const Geometry g = Geometry::from_triangles(m.v, m.t, {}, "degenerate");
    CHECK(g.triangle_count() == 12);
    CHECK(g.closed());
    REQUIRE(g.warnings().size() == 1);
    CHECK_THAT(g.warnings()[0], Catch::Contains("removed 1 degenerate face (a corner repeated)"));
    CHECK_THAT(refusal([&] { Geometry::from_triangles(m.v, m.t, strict, "degenerate"); }),
               Catch::Contains("degenerate: removed 1 degenerate face"));
  }
  SECTION("a zero-area face (its corners on one line)") {
    // The top face's edge 4-5 split at its midpoint 8 on the top side only, and the sliver
    // (4, 5, 8) closing the gap to the front face: closed, with one face of zero area.
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.v.push_back({0.5, 0, 1});
    m.t[2] = {4, 8, 7};
    m.t.push_back({8, 5, 7});
    m.t.push_back({4, 5, 8});
    const Geometry g = Geometry::from_triangles(m.v, m.t, {}, "sliver");
    CHECK(g.closed());
    // CGAL removes it by flipping the front face's diagonal onto the midpoint: 13 faces less the
    // sliver, plus one where the flip splits the front: 14, none of zero area, the same surface.
    CHECK(g.triangle_count() == 14);
    for (const Triangle& t : g.triangles())
      CHECK(glm::length(glm::cross(g.vertices()[t[1]] - g.vertices()[t[0]], g.vertices()[t[2]] - g.vertices()[t[0]])) > 0.1);
    CHECK(g.area() == Approx(6.0).margin(1e-12));
    REQUIRE(g.warnings().size() >= 1);
    CHECK_THAT(g.warnings()[0], Catch::Contains("removed 1 degenerate face (zero area: its corners on one line)"));
    CHECK_THAT(refusal([&] { Geometry::from_triangles(m.v, m.t, strict, "sliver"); }),
               Catch::Contains("sliver: removed 1 degenerate face (zero area"));
  }
  SECTION("non-manifold: two boxes sharing one edge") {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    Mesh other = box({1, 1, 0}, {2, 2, 1});
    // Share the vertical edge x = 1, y = 1 by the same vertex indices.
    append(m, other);
    const Geometry g = Geometry::from_triangles(m.v, m.t, {}, "touching");
    CHECK(g.triangle_count() == 24);
    CHECK(g.closed());
    REQUIRE_FALSE(g.warnings().empty());
    bool split = false;
    for (const auto& w : g.warnings()) split = split || w.find("is not manifold: 2 vertices were split") != std::string::npos;
    CHECK(split);
    CHECK(g.area() == Approx(12.0).margin(1e-12));
    CHECK_THAT(refusal([&] { Geometry::from_triangles(m.v, m.t, strict, "touching"); }),
               Catch::Contains("touching: merged 2 duplicated vertices"));
  }
}

TEST_CASE("clearance queries around a trunk between two points") {
  // A square trunk 0.2 m across, 10 m tall, centred on the z axis.
  const Mesh trunk = box({-0.1, -0.1, 0}, {0.1, 0.1, 10});
  const Geometry g = Geometry::from_triangles(trunk.v, trunk.t);
  SECTION("points") {
    CHECK(g.distance({1, 0, 5}) == Approx(0.9).margin(1e-12));
    CHECK(glm::length(g.closest_point({1, 0, 5}) - Vec3(0.1, 0, 5)) < 1e-12);
    CHECK(g.distance({1, 1, 5}) == Approx(std::sqrt(2 * 0.81)).margin(1e-12));  // to the edge
    const std::vector<double> d = g.distances({{1, 0, 5}, {0, -2, 5}, {0, 0, 11}});
    REQUIRE(d.size() == 3);
    CHECK(d[0] == Approx(0.9).margin(1e-12));
    CHECK(d[1] == Approx(1.9).margin(1e-12));
    CHECK(d[2] == Approx(1.0).margin(1e-12));
    const std::size_t tri = g.closest_triangle({1, 0, 5});
    for (auto i : g.triangles()[tri]) CHECK(g.vertices()[i].x == 0.1);  // a triangle of the +x face
  }
  SECTION("a segment through the trunk is blocked for any radius") {
    CHECK(g.segment_distance({-1, 0, 5}, {1, 0, 5}) == 0.0);
    CHECK_FALSE(g.segment_clear({-1, 0, 5}, {1, 0, 5}, 0.0));
    CHECK_FALSE(g.segment_clear({-1, 0, 5}, {1, 0, 5}, 0.1));
  }
  SECTION("a segment passing beside it is clear up to its distance") {
    // Passing at y = 0.5: 0.4 m from the trunk's face y = 0.1.
    CHECK(g.segment_distance({-1, 0.5, 5}, {1, 0.5, 5}) == Approx(0.4).margin(1e-12));
    CHECK(g.segment_clear({-1, 0.5, 5}, {1, 0.5, 5}, 0.39));
    CHECK_FALSE(g.segment_clear({-1, 0.5, 5}, {1, 0.5, 5}, 0.41));
    // Diagonal past the edge (0.1, 0.1): the line x + y = 1 is (1 - 0.2) / sqrt(2) from it.
    CHECK(g.segment_distance({1, 0, 5}, {0, 1, 5}) == Approx(0.8 / std::sqrt(2.0)).margin(1e-12));
    // The ends matter: a short segment ending before the trunk.
    CHECK(g.segment_distance({-3, 0, 5}, {-1, 0, 5}) == Approx(0.9).margin(1e-12));
    // Above the top: (0, 0, 10) is the top face.
    CHECK(g.segment_distance({-1, 0, 10.25}, {1, 0, 10.25}) == Approx(0.25).margin(1e-12));
  }
  SECTION("batched segments match one at a time") {
    const std::vector<Vec3> a{{-1, 0.5, 5}, {-1, 0, 5}, {1, 0, 5}};
    const std::vector<Vec3> b{{1, 0.5, 5}, {1, 0, 5}, {0, 1, 5}};
    const auto d = g.segment_distances(a, b);
    REQUIRE(d.size() == 3);
    for (std::size_t i = 0; i < 3; ++i) CHECK(d[i] == g.segment_distance(a[i], b[i]));
    CHECK_THAT(refusal([&] { g.segment_distances(a, {b[0]}); }), Catch::Contains("3 starts but 1 ends"));
  }
  SECTION("a swing's sweep: the least distance, where it is, and whether a body of a radius clears it") {
    // A body swinging in an arc round the trunk at 1 m from its axis, then in towards it.
    std::vector<Vec3> path;
    for (int i = 0; i <= 90; ++i) {
      const double a = i * std::numbers::pi / 180;
      path.push_back({std::cos(a), std::sin(a), 5});
    }
    path.push_back({0.0, 0.3, 5});  // the last segment ends 0.2 m from the +y face
    const SweepClearance s = g.sweep_clearance(path, 0.15);
    CHECK(s.min_distance == Approx(0.2).margin(1e-12));
    CHECK(s.segment == 90);
    CHECK(glm::length(s.on_path - Vec3(0, 0.3, 5)) < 1e-9);
    CHECK(s.on_mesh.y == Approx(0.1).margin(1e-12));
    CHECK(s.clear);
    CHECK_FALSE(g.sweep_clearance(path, 0.25).clear);
    // One point is a body at rest.
    CHECK(g.sweep_clearance({{2, 0, 5}}, 0.0).min_distance == Approx(1.9).margin(1e-12));
    CHECK_THAT(refusal([&] { g.sweep_clearance({}, 0.1); }), Catch::Contains("no points"));
    CHECK_THAT(refusal([&] { g.sweep_clearance(path, -1); }), Catch::Contains("radius is -1"));
    CHECK_THAT(refusal([&] { g.segment_clear(path[0], path[1], std::nan("")); }), Catch::Contains("radius is nan"));
  }
}

TEST_CASE("segment distances from the tree match every triangle tried in turn") {
  // A tilted closed cylinder and random segments around, through and beside it.
  const Mesh c = cylinder({0, 0, 0}, {0.3, 0.2, 1.0}, 0.1, 12, 6);
  const Geometry g = Geometry::from_triangles(c.v, c.t);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.6, 1.2);
  int through = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    const double d = g.segment_distance(a, b);
    INFO("segment " << i);
    CHECK(d == Approx(every_triangle(g, a, b)).margin(1e-12));
    through += d == 0.0;
    if (d > 0) {
      CHECK(g.segment_clear(a, b, d * (1 - 1e-9)));
      CHECK_FALSE(g.segment_clear(a, b, d * (1 + 1e-9)));
    }
  }
  CHECK(through > 10);  // the cases include segments through the cylinder
  CHECK(through < 290);
  // The closed forms themselves against samples: never below them, and within their steps
  // (segment / 200 and triangle edge / 40: under 5 mm here).
  for (int i = 0; i < 3; ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    const double d = g.segment_distance(a, b), ref = sampled(g, a, b);
    CHECK(d <= ref + 1e-12);
    CHECK(ref - d < 5e-3);
  }
}

TEST_CASE("an empty geometry is infinitely far, and copies share one mesh") {
  const Geometry e;
  CHECK(e.empty());
  CHECK(std::isinf(e.distance({0, 0, 0})));
  CHECK(e.segment_clear({0, 0, 0}, {1, 0, 0}, 1.0));
  CHECK_THROWS_AS(e.closest_point({0, 0, 0}), InvalidArgument);
  const Mesh m = box({0, 0, 0}, {1, 1, 1});
  const Geometry g = Geometry::from_triangles(m.v, m.t);
  const Geometry copy = g;
  CHECK(&copy.vertices() == &g.vertices());
  const Geometry both = Geometry::merge({g, Geometry::from_triangles(box({3, 0, 0}, {4, 1, 1}).v, box({3, 0, 0}, {4, 1, 1}).t)});
  CHECK(both.triangle_count() == 24);
  CHECK(both.distance({2, 0.5, 0.5}) == Approx(1.0).margin(1e-12));
}

TEST_CASE("a saved OBJ loads back bit for bit") {
  const Mesh c = cylinder({0.1, 0.2, 0.3}, {1.7, -0.4, 2.9}, 0.0731, 12, 3);
  const Geometry g = Geometry::from_triangles(c.v, c.t);
  const fs::path file = temp_dir() / "saved.obj";
  g.save_obj(file);
  const Geometry back = Geometry::load(file);
  CHECK(back.vertices() == g.vertices());
  CHECK(back.triangles() == g.triangles());
}

TEST_CASE("polyline_clear answers as segment_clear of each segment does, and sweep_clearance finds the least segment "
          "distance, on 3,000 random swing paths and polylines") {
  // Posts and branches in a 6 m cube; swing paths (the reach graph's) and zig-zags through it.
  std::vector<Geometry> parts;
  for (const Mesh& m : {box({1.0, 1.0, 0.0}, {1.3, 1.3, 6.0}), box({4.0, 2.5, 0.0}, {4.4, 2.9, 6.0}),
                        cylinder({0.5, 3.0, 4.0}, {5.5, 3.5, 4.6}, 0.06), cylinder({2.0, 0.5, 2.5}, {3.0, 5.5, 3.5}, 0.1),
                        cylinder({3.0, 4.5, 1.0}, {3.2, 4.7, 5.0}, 0.2)})
    parts.push_back(Geometry::from_triangles(m.v, m.t));
  const Geometry g = Geometry::merge(parts);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 6.0), r(0.0, 0.5), unit(-1.0, 1.0);
  int clear = 0, blocked = 0;
  for (int i = 0; i < 3000; ++i) {
    std::vector<Vec3> path;
    if (i % 2 == 0) {
      const Vec3 a{u(rng), u(rng), 3.0 + 0.5 * u(rng)};
      const Vec3 b = a + Vec3{unit(rng), unit(rng), 0.3 * unit(rng)} * 1.2;
      path = swing_body_path(a, b, 0.75);
    } else {
      path.push_back({u(rng), u(rng), u(rng)});
      const int n = 1 + static_cast<int>(r(rng) * 40);
      for (int k = 0; k < n; ++k) path.push_back(path.back() + 0.4 * Vec3{unit(rng), unit(rng), unit(rng)});
    }
    const double radius = i % 7 == 0 ? 0.0 : r(rng);
    bool each = true;
    for (std::size_t k = 0; each && k + 1 < path.size(); ++k) each = g.segment_clear(path[k], path[k + 1], radius);
    INFO("path " << i << ", radius " << radius);
    REQUIRE(g.polyline_clear(path, radius) == each);
    (each ? clear : blocked)++;
    // sweep_clearance passes over segments that cannot beat the least so far: the least is each
    // segment's distance, tried in turn.
    double least = INFINITY;
    std::size_t at = 0;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const double d = g.segment_distance(path[k], path[k + 1]);
      if (d < least) least = d, at = k;
    }
    const SweepClearance sweep = g.sweep_clearance(path, radius);
    REQUIRE(std::abs(sweep.min_distance - least) < 1e-12);
    if (least > 0.0) CHECK(sweep.segment == at);
    CHECK(std::abs(glm::length(sweep.on_path - sweep.on_mesh) - least) < 1e-9);
  }
  CHECK(clear > 1000);  // both answers are tried often (2,400 and 600 with this seed)
  CHECK(blocked > 300);
  CHECK(g.polyline_clear({{1.15, 1.15, 3.0}}, 0.0) == g.segment_clear({1.15, 1.15, 3.0}, {1.15, 1.15, 3.0}, 0.0));
  CHECK(Geometry{}.polyline_clear({{0, 0, 0}, {1, 0, 0}}, 0.3));
  CHECK_THROWS_WITH(g.polyline_clear({}, 0.1), Catch::Contains("polyline_clear: no points"));
  CHECK_THROWS_WITH(g.polyline_clear({{0, 0, 0}}, -1.0), Catch::Contains("polyline_clear: radius is"));
}

TEST_CASE("the inside test signs the distance of points inside a cube and a cylinder") {
  const Geometry cube = Geometry::from_triangles(box({0, 0, 0}, {1, 1, 1}).v, box({0, 0, 0}, {1, 1, 1}).t, {}, "cube");
  CHECK(cube.inside({0.5, 0.5, 0.5}));
  CHECK(cube.signed_distance({0.5, 0.5, 0.5}) == Approx(-0.5).margin(1e-12));
  CHECK(cube.signed_distance({0.2, 0.5, 0.6}) == Approx(-0.2).margin(1e-12));
  CHECK(cube.signed_distance({1.3, 0.5, 0.5}) == Approx(0.3).margin(1e-12));
  CHECK(cube.signed_distance({1.0, 0.5, 0.5}) == 0.0);
  CHECK(!cube.inside({-3, 0.5, 0.5}));
  // 3,000 random points round the cube against the analytic signed distance (those within 1e-9
  // of a face left out: either sign is right there).
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  std::vector<Vec3> pts;
  std::vector<double> want;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const Vec3 out = glm::max(Vec3(0.0), glm::max(-p, p - Vec3(1.0)));
    const double depth = std::min({p.x, p.y, p.z, 1 - p.x, 1 - p.y, 1 - p.z});
    const double d = depth > 0 ? -depth : glm::length(out);
    if (std::abs(d) < 1e-9) continue;
    pts.push_back(p);
    want.push_back(d);
  }
  const std::vector<double> got = cube.signed_distances(pts);
  int wrong = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) wrong += std::abs(got[i] - want[i]) > 1e-9;
  CHECK(wrong == 0);

  // A cylinder of radius 0.3 m (32 sides) from z = 0 to 2: inside within the polygon's inradius,
  // outside beyond the radius; the distance is the analytic one to within the polygon's sag.
  const Mesh c = cylinder({0, 0, 0}, {0, 0, 2}, 0.3);
  const Geometry cyl = Geometry::from_triangles(c.v, c.t, {}, "cylinder");
  const double inr = 0.3 * std::cos(std::numbers::pi / 32), sag = 0.3 - inr;
  int checked = 0;
  wrong = 0;
  std::uniform_real_distribution<double> ux(-0.6, 0.6), uz(-0.5, 2.5);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p{ux(rng), ux(rng), uz(rng)};
    const double r = std::hypot(p.x, p.y);
    if ((r > inr - 1e-9 && r < 0.3 + 1e-9) || std::abs(p.z) < 1e-9 || std::abs(p.z - 2) < 1e-9) continue;
    const bool in = r < inr && p.z > 0 && p.z < 2;
    const double depth = std::min({0.3 - r, p.z, 2 - p.z});
    const double dr = std::max(0.0, r - 0.3), dz = std::max({0.0, -p.z, p.z - 2});
    const double d = in ? -depth : std::hypot(dr, dz);
    const double s = cyl.signed_distance(p);
    wrong += cyl.inside(p) != in || std::signbit(s) != in || std::abs(s - d) > sag + 1e-9;
    ++checked;
  }
  CHECK(checked > 2000);
  CHECK(wrong == 0);
}

TEST_CASE("the inside test counts overlapping closed parts as one inside, and an open mesh has none") {
  // Two boxes overlapping in [1, 2] x [0, 1] x [0, 1], as the forest's side branches begin inside
  // their parents': a point in the overlap is inside both (a ray leaves twice).
  Mesh m = box({0, 0, 0}, {2, 1, 1});
  append(m, box({1, 0, 0}, {3, 1, 1}));
  const Geometry two = Geometry::from_triangles(m.v, m.t, {}, "two boxes");
  CHECK(two.inside({1.5, 0.5, 0.5}));
  CHECK(two.inside({0.5, 0.5, 0.5}));
  CHECK(two.inside({2.5, 0.5, 0.5}));
  CHECK(!two.inside({3.5, 0.5, 0.5}));
  CHECK(two.signed_distance({1.5, 0.5, 0.5}) < 0.0);
  // The same cube with every face turned inward: the crossings count -1, still inside.
  Mesh in = box({0, 0, 0}, {1, 1, 1});
  for (Triangle& t : in.t) std::swap(t[1], t[2]);
  GeometryOptions keep;
  const Geometry inward = Geometry::from_triangles(in.v, in.t, keep, "inward cube");
  CHECK(inward.inside({0.5, 0.5, 0.5}));
  CHECK(!inward.inside({1.5, 0.5, 0.5}));
  // A box without its top: open, no inside, the distance unsigned.
  Mesh open = box({0, 0, 0}, {1, 1, 1});
  open.t.erase(open.t.begin() + 2, open.t.begin() + 4);
  GeometryOptions allow;
  allow.allow_open = true;
  const Geometry cup = Geometry::from_triangles(open.v, open.t, allow, "cup");
  REQUIRE(!cup.closed());
  CHECK(!cup.inside({0.5, 0.5, 0.5}));
  CHECK(cup.signed_distance({0.5, 0.5, 0.5}) == Approx(0.5).margin(1e-12));
  CHECK(!Geometry().inside({0, 0, 0}));
  CHECK(std::isinf(Geometry().signed_distance({0, 0, 0})));
}

TEST_CASE("a swing whose body path runs wholly inside the mesh is blocked, with a negative clearance") {
  // Two holds inside a 4 m block: the model path keeps 0.15 m from every face, inside.
  const Mesh b = box({-2, -2, 0}, {3, 2, 4});
  SwingObstacles o;
  o.geometry = Geometry::from_triangles(b.v, b.t, {}, "block");
  const Handhold h0{0, {0, 0, 3}}, h1{1, {1.0, 0, 3}};
  REQUIRE(o.geometry.polyline_clear(swing_body_path(h0.position, h1.position, o.reach), o.radius));
  const auto why = o.blocks(h0, h1);
  REQUIRE(why.has_value());
  CHECK(why->clearance < -0.15);
  CHECK(why->reason("block").find("the body's path between handholds 0 and 1 runs inside block, ") == 0);
  // The segment distance with a bound: the distance below it, infinity beyond.
  const Geometry& g = o.geometry;
  CHECK(g.segment_distance({5, 0, 1}, {5, 0, 3}, 2.5) == Approx(2.0).margin(1e-12));
  CHECK(std::isinf(g.segment_distance({5, 0, 1}, {5, 0, 3}, 1.5)));
  CHECK(g.segment_distance({5, 0, 1}, {5, 0, 3}, INFINITY) == Approx(2.0).margin(1e-12));
}
