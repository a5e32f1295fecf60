// Swings that clear the geometry: hand-made trunks and slabs against the reach graph's edges, its
// blocked swings, its edits, and the planner's NoPath.
#include <brachiate/brachiate.hpp>
#include <brachiate/geometry.hpp>
#include <brachiate/swing_clearance.hpp>

#include <catch2/catch.hpp>
#include <random>

using namespace brachiate;

namespace {

// A closed axis-aligned box, outward faces.
Geometry box(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i) v.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  const std::vector<Triangle> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return Geometry::from_triangles(v, t, {}, "box");
}

// A trunk: a square post 0.3 m across, from the ground to 20 m, centred at (x, y).
Geometry trunk(double x, double y) { return box({x - 0.15, y - 0.15, 0.0}, {x + 0.15, y + 0.15, 20.0}); }

SwingObstacles obstacles(Geometry g) {
  SwingObstacles o;
  o.geometry = std::move(g);
  o.reach = 0.75;
  o.radius = 0.15;
  return o;
}

std::vector<std::pair<HandholdId, HandholdId>> blocked_pairs(const ReachGraph& g) {
  std::vector<std::pair<HandholdId, HandholdId>> out;
  for (const BlockedSwing& b : g.blocked_swings()) out.emplace_back(b.a, b.b);
  return out;
}

}  // namespace

TEST_CASE("the body's path of a swing hangs one reach below each hold and meets at the contact pose",
          "[swing_clearance]") {
  const Vec3 a{0, 0, 10}, b{1.2, 0.3, 10.2};
  const auto path = swing_body_path(a, b, 0.75, {0, 0, -1}, 8);
  REQUIRE(path.size() == 17);
  CHECK(glm::length(path.front() - Vec3{0, 0, 9.25}) < 1e-9);
  CHECK(glm::length(path.back() - (b + Vec3{0, 0, -0.75})) < 1e-9);
  CHECK(glm::length(path[8] - contact_pose(a, b, 0.75).body) < 1e-9);
  for (std::size_t i = 0; i <= 8; ++i) CHECK(std::abs(glm::length(path[i] - a) - 0.75) < 1e-9);
  for (std::size_t i = 8; i < path.size(); ++i) CHECK(std::abs(glm::length(path[i] - b) - 0.75) < 1e-9);
  CHECK(body_radius(GibbonParams{}) == Approx(0.15));
}

TEST_CASE("a trunk between two holds blocks their edge, and moved away it unblocks", "[swing_clearance]") {
  // Two holds 1.2 m apart at 10 m; the trunk stands between them, under the span.
  const std::vector<Handhold> holds{{0, {0, 0, 10}}, {1, {1.2, 0, 10}}, {2, {2.4, 0, 10}}};
  const ReachGraph open(holds, 1.5, {}, obstacles(trunk(5.0, 5.0)));
  CHECK(open.has_edge(0, 1));
  CHECK(open.blocked_count() == 0);

  const ReachGraph g(holds, 1.5, {}, obstacles(trunk(0.6, 0.0)));
  CHECK_FALSE(g.has_edge(0, 1));
  CHECK(g.has_edge(1, 2));  // its swing stays 0.45 m and more from the trunk's far face
  REQUIRE(g.blocked_count() == 1);
  const BlockedSwing* b = g.blocked(1, 0);
  REQUIRE(b != nullptr);
  CHECK(b->a == 0);
  CHECK(b->b == 1);
  CHECK(b->clearance == 0.0);  // the path runs through the post
  CHECK(b->body_radius == 0.15);
  CHECK(std::abs(b->on_mesh.x - 0.6) <= 0.15 + 1e-9);
  CHECK_THAT(b->reason("oak.obj"), Catch::Contains("between handholds 0 and 1 comes 0.00 m from oak.obj") &&
                                       Catch::Contains("the body's radius is 0.15 m"));
  CHECK(g.edge_count() == 1);

  // Plan from 0 to 2: no way round; the NoPath says the geometry blocks the swing.
  const PlanResult r = plan(g, 0, 2, {Algorithm::Dijkstra});
  REQUIRE_FALSE(r.ok());
  CHECK(r.no_path.blocked_swings == 1);
  REQUIRE(r.no_path.nearest_blocked);
  CHECK(r.no_path.nearest_blocked->b == 1);
  CHECK_THAT(r.no_path.message(), Catch::Contains("The geometry blocks the one swing out of the reachable set") &&
                                      Catch::Contains("from box at"));
  // Without the trunk the NoPath of a real gap says nothing of geometry.
  const PlanResult gap = plan(ReachGraph({{0, {0, 0, 10}}, {1, {5, 0, 10}}}, 1.5, {}, obstacles(trunk(9, 9))), 0, 1);
  CHECK(gap.no_path.blocked_swings == 0);
  CHECK_THAT(gap.no_path.message(), !Catch::Contains("geometry"));

  // Edits: hold 1 moved across to y = 1 takes its swings clear of the post; moved back, blocked.
  ReachGraph e(holds, 1.5, {}, obstacles(trunk(0.6, 0.0)));
  e.move(1, {0.6, 1.0, 10});
  CHECK(e.has_edge(0, 1));
  CHECK(e.blocked_count() == 0);
  e.move(1, {1.2, 0, 10});
  CHECK_FALSE(e.has_edge(0, 1));
  CHECK(blocked_pairs(e) == blocked_pairs(g));
  e.remove(0);
  CHECK(e.blocked_count() == 0);
  e.add({0, {0, 0, 10}});
  CHECK(blocked_pairs(e) == blocked_pairs(g));
  CHECK(e.edges() == g.edges());
}

TEST_CASE("a swing is blocked by a mesh nearer its body than the radius, and clear beyond it", "[swing_clearance]") {
  // The body hangs lowest, one reach below the holds, at z = 9.25: a slab whose top is 1 cm
  // inside or outside the body's 0.15 m.
  const std::vector<Handhold> holds{{0, {0, 0, 10}}, {1, {1.2, 0, 10}}};
  for (const double gap : {0.01, -0.01}) {
    const double top = 9.25 - 0.15 - gap;
    const ReachGraph g(holds, 1.5, {}, obstacles(box({-3, -3, top - 1}, {4, 3, top})));
    INFO("slab top " << top);
    CHECK(g.has_edge(0, 1) == (gap > 0));
    if (gap < 0) CHECK(g.blocked(0, 1)->clearance == Approx(0.14).margin(1e-6));
  }
  // No geometry, an empty one: nothing blocked.
  CHECK(ReachGraph(holds, 1.5, {}, obstacles(Geometry())).has_edge(0, 1));
  SwingObstacles bad = obstacles(trunk(0, 0));
  bad.radius = -1;
  CHECK_THROWS_AS(ReachGraph(holds, 1.5, {}, bad), InvalidArgument);
}

TEST_CASE("after random moves, adds and removes among trunks, edges and blocked swings equal a rebuild",
          "[swing_clearance]") {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> x(0, 8), y(0, 4), z(8, 11);
  std::vector<Geometry> posts;
  for (int i = 0; i < 6; ++i) posts.push_back(trunk(x(rng), y(rng)));
  const SwingObstacles o = obstacles(Geometry::merge(posts));
  std::vector<Handhold> hs;
  for (int i = 0; i < 150; ++i) hs.push_back({i, {x(rng), y(rng), z(rng)}});
  ReachGraph g(hs, 1.5, {}, o);
  REQUIRE(g.blocked_count() > 0);
  HandholdId next = 1000;
  for (int step = 0; step < 240; ++step) {
    const auto& cur = g.handholds();
    const HandholdId pick = cur[std::uniform_int_distribution<std::size_t>(0, cur.size() - 1)(rng)].id;
    switch (step % 3) {
      case 0: g.move(pick, {x(rng), y(rng), z(rng)}); break;
      case 1: g.add({next++, {x(rng), y(rng), z(rng)}}); break;
      case 2: g.remove(pick); break;
    }
    if (step % 40 == 39) {
      const ReachGraph rebuilt(g.handholds(), 1.5, {}, o);
      REQUIRE(g.edges() == rebuilt.edges());
      REQUIRE(blocked_pairs(g) == blocked_pairs(rebuilt));
      REQUIRE(g.edge_count() == rebuilt.edge_count());
      // Every pair within reach is an edge or blocked, never both.
      for (const BlockedSwing& b : g.blocked_swings()) {
        CHECK_FALSE(g.has_edge(b.a, b.b));
        CHECK(glm::length(g.handhold(b.a).position - g.handhold(b.b).position) <= 1.5);
      }
      // A* and Dijkstra agree on the obstacle-aware graph.
      const HandholdId s = g.handholds().front().id, t = g.handholds().back().id;
      const PlanResult da = plan(g, s, t, {Algorithm::Dijkstra}), aa = plan(g, s, t, {Algorithm::AStar});
      REQUIRE(da.ok() == aa.ok());
      if (da.ok()) CHECK(da.path->length == Approx(aa.path->length).epsilon(1e-12));
    }
  }
}
