// Branch skeletons of meshes of known cylinders (CGAL's mean curvature flow). The meshes are
// small (a few thousand triangles): the flow is the slowest step of the geometry part.
#include <brachiate/branch_skeleton.hpp>
#include <brachiate/error.hpp>
#include <brachiate/forest.hpp>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <memory>
#include <thread>

#include "test_geometry_meshes.hpp"

using namespace brachiate;
using namespace geometry_test;

namespace {

// The branch with the longest centre line.
const Branch& longest(const std::vector<Branch>& bs) {
  std::size_t best = 0;
  double best_len = -1;
  for (std::size_t i = 0; i < bs.size(); ++i) {
    double len = 0;
    for (std::size_t k = 1; k < bs[i].points.size(); ++k) len += glm::length(bs[i].points[k] - bs[i].points[k - 1]);
    if (len > best_len) {
      best_len = len;
      best = i;
    }
  }
  return bs[best];
}

}  // namespace

TEST_CASE("the skeleton of a cylinder is its axis, with its radius") {
  // A cylinder of radius 4 cm and 1.2 m, tilted, 32 sides and rings every 2.5 cm (the flow wants
  // triangles near equilateral: a ring spacing near the side length 2 pi r / 32 = 7.9 mm would be
  // ideal; 25 mm keeps the mesh at 3,000 triangles).
  const Vec3 a{0.2, -0.1, 1.0}, b{1.1, 0.5, 1.5};
  const double r = 0.04;
  const Mesh c = cylinder(a, b, r, 32, 48);
  const Geometry g = Geometry::from_triangles(c.v, c.t);
  const std::vector<Branch> bs = skeleton_branches(g);
  REQUIRE_FALSE(bs.empty());
  const Branch& main = longest(bs);
  const Vec3 axis = glm::normalize(b - a);
  // Direction: the chord of the middle 60% within 2 degrees of the axis (the flow's skeleton
  // wanders by a fraction of the ring spacing; over 0.7 m that is well under a degree).
  const std::size_t n = main.points.size();
  REQUIRE(n >= 5);
  const Vec3 chord = glm::normalize(main.points[n * 4 / 5] - main.points[n / 5]);
  CHECK(std::acos(std::min(1.0, std::abs(glm::dot(chord, axis)))) < 2.0 * std::numbers::pi / 180);
  // In the middle 60% (the points collapsed near a cap include the cap's centre, so the ends read
  // low): each point within 15% of the radius of the axis and its radius within 15% of r, the
  // median radius within 2%. CGAL's flow orders its edge collapses by handle address, so single
  // points move from process to process (over 8 heap layouts: -11% to +5% of r); the median moved
  // by 0.5%.
  std::vector<double> mid;
  for (std::size_t i = n / 5; i < n * 4 / 5; ++i) {
    const Vec3 p = main.points[i];
    const Vec3 off = (p - a) - axis * glm::dot(p - a, axis);
    CHECK(glm::length(off) < 0.15 * r);
    CHECK(main.radii[i] == Approx(r).epsilon(0.15));
    mid.push_back(main.radii[i]);
  }
  REQUIRE(mid.size() >= 3);
  std::sort(mid.begin(), mid.end());
  CHECK(mid[mid.size() / 2] == Approx(r).epsilon(0.02));
  // The whole skeleton spans most of the cylinder's length.
  double reach = 0;
  for (const Branch& br : bs)
    for (const Vec3& p : br.points) reach = std::max(reach, glm::dot(p - a, axis));
  CHECK(reach > 0.8 * glm::length(b - a));
}

TEST_CASE("two cylinders give two parts, each with its own radius, and handholds on them") {
  Mesh m = cylinder({0, 0, 2}, {1.5, 0, 2}, 0.02, 24, 50);
  append(m, cylinder({0, 1, 2}, {1.5, 1, 2.2}, 0.06, 32, 50));
  const Geometry g = Geometry::from_triangles(m.v, m.t);
  const std::vector<Branch> bs = skeleton_branches(g);
  std::vector<double> mid_radius(2, 0.0);
  for (std::int64_t t = 0; t < 2; ++t) {
    std::vector<Branch> part;
    for (const Branch& b : bs)
      if (b.tree == t) part.push_back(b);
    REQUIRE_FALSE(part.empty());
    const Branch& main = longest(part);
    const std::size_t n = main.radii.size();
    std::vector<double> mid(main.radii.begin() + static_cast<std::ptrdiff_t>(n / 5),
                            main.radii.begin() + static_cast<std::ptrdiff_t>(n * 4 / 5));
    REQUIRE(mid.size() >= 3);
    std::sort(mid.begin(), mid.end());
    mid_radius[static_cast<std::size_t>(t)] = mid[mid.size() / 2];
  }
  // Medians of the middle 60%, within 2% (see the test above for the spread).
  CHECK(mid_radius[0] == Approx(0.02).epsilon(0.02));
  CHECK(mid_radius[1] == Approx(0.06).epsilon(0.02));
  // Handholds from the skeleton: on the mesh within 1 mm, along each cylinder.
  HandholdSamplingParams hp;
  hp.spacing = 0.3;
  const auto holds = sample_handholds(bs, g, hp);
  REQUIRE(holds.size() >= 6);
  for (const Handhold& h : holds) {
    CHECK(g.distance(h.position) < 1e-3);
    // Along the cylinders, within 25 degrees (one hold of this mesh lies 19.5 degrees off the
    // axis, where the flow's chain bends at the cylinder's end).
    CHECK(std::abs(h.direction->x) > 0.9);
    CHECK(h.position.z > 2.0);               // on top
  }
}

TEST_CASE("the skeleton refuses an open mesh and bad parameters") {
  Mesh m = box({0, 0, 0}, {1, 1, 1});
  m.t.resize(10);
  GeometryOptions open;
  open.allow_open = true;
  const Geometry g = Geometry::from_triangles(m.v, m.t, open, "open.obj");
  CHECK_THROWS_WITH(skeleton_branches(g), Catch::Contains("open.obj: is open; the skeleton needs closed surfaces"));
  SkeletonParams p;
  p.quality_speed_tradeoff = -1;
  const Mesh c = cylinder({0, 0, 0}, {1, 0, 0}, 0.05);
  CHECK_THROWS_WITH(skeleton_branches(Geometry::from_triangles(c.v, c.t), p),
                    Catch::Contains("SkeletonParams.quality_speed_tradeoff is -1"));
  p = {};
  p.max_triangles_per_part = 10;
  CHECK_THROWS_WITH(skeleton_branches(Geometry::from_triangles(c.v, c.t), p), Catch::Contains("more than max_triangles_per_part (10)"));
}

TEST_CASE("the skeleton is the same bits on every call, whatever the heap and the thread") {
  // The flow ordered its edge collapses by heap address: the same mesh gave another skeleton from
  // run to run (and so another set of handholds for one seed).
  Mesh m = cylinder({0, 0, 2}, {1.5, 0, 2}, 0.03, 24, 50);
  append(m, cylinder({0, 1, 2}, {1.5, 1, 2.2}, 0.05, 28, 50));
  const Geometry g = Geometry::from_triangles(m.v, m.t);
  auto same = [](const std::vector<Branch>& a, const std::vector<Branch>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].points.size() != b[i].points.size() || a[i].radii.size() != b[i].radii.size()) return false;
      if (std::memcmp(a[i].points.data(), b[i].points.data(), a[i].points.size() * sizeof(Vec3)) != 0) return false;
      if (std::memcmp(a[i].radii.data(), b[i].radii.data(), a[i].radii.size() * sizeof(double)) != 0) return false;
    }
    return true;
  };
  const std::vector<Branch> first = skeleton_branches(g);
  REQUIRE(first.size() >= 2);
  // Another heap: blocks of many sizes taken and every other one given back.
  std::vector<std::unique_ptr<char[]>> junk;
  for (int i = 0; i < 20000; ++i) junk.emplace_back(new char[static_cast<std::size_t>(16 + (i * 37) % 3000)]);
  for (std::size_t i = 0; i < junk.size(); i += 2) junk[i].reset();
  CHECK(same(skeleton_branches(g), first));
  // Two at once, on two threads.
  std::vector<Branch> a, b;
  std::thread ta([&] { a = skeleton_branches(g); }), tb([&] { b = skeleton_branches(g); });
  ta.join();
  tb.join();
  CHECK(same(a, first));
  CHECK(same(b, first));
}
