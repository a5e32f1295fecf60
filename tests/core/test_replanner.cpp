#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>
#include <random>

using namespace brachiate;

TEST_CASE("dragging one handhold re-plans to the length of a full plan", "[replanner]") {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 6; ++trial) {
    SamplingParams p;
    p.box = {{0, 0, 0}, {20, 6, 3}};
    p.cell_size = 0.75;
    p.empty_probability = 0.1 + 0.05 * trial;
    p.seed = 100 + static_cast<std::uint64_t>(trial);
    const Scene s = sample_scene(p);
    ReachGraph g(s);
    Replanner r(s.start, s.goal);
    const PlanResult first = r.plan(g);
    const PlanResult full = plan(g, s.start, s.goal);
    REQUIRE(first.ok() == full.ok());
    if (!first.ok()) continue;
    CHECK(first.path->length == Approx(full.path->length).epsilon(1e-12));
    // Drag a handhold of the path, then one off it, through random positions.
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    for (HandholdId dragged : {first.path->handholds[first.path->handholds.size() / 2], HandholdId{7}}) {
      const Vec3 home = g.handhold(dragged).position;
      int fast = 0;
      for (int step = 0; step < 60; ++step) {
        g.move(dragged, home + Vec3{u(rng), u(rng), u(rng)} * (step % 10 == 9 ? 4.0 : 1.0));
        const PlanResult got = r.replan(g, dragged);
        const PlanResult want = plan(g, s.start, s.goal, {Algorithm::Dijkstra});
        REQUIRE(got.ok() == want.ok());
        if (want.ok()) {
          REQUIRE(got.path->length == Approx(want.path->length).epsilon(1e-12));
          const auto& ids = got.path->handholds;
          REQUIRE(ids.front() == s.start);
          REQUIRE(ids.back() == s.goal);
          double sum = 0;
          for (std::size_t i = 0; i + 1 < ids.size(); ++i) {
            REQUIRE(g.has_edge(ids[i], ids[i + 1]));
            sum += glm::length(g.handhold(ids[i]).position - g.handhold(ids[i + 1]).position);
          }
          REQUIRE(sum == Approx(got.path->length).epsilon(1e-12));
        } else {
          CHECK(got.no_path.reachable_count == want.no_path.reachable_count);
        }
        fast += r.last_was_fast();
      }
      CHECK(fast >= 59);  // only the first move of a newly dragged handhold rebuilds the caches
    }
  }
}

TEST_CASE("other edits fall back to a full search and stay exact", "[replanner]") {
  SamplingParams p;
  p.box = {{0, 0, 0}, {12, 4, 2}};
  p.cell_size = 0.7;
  p.seed = 4;
  const Scene s = sample_scene(p);
  ReachGraph g(s);
  Replanner r(s.start, s.goal);
  r.plan(g);
  g.remove(5);
  PlanResult a = r.replan(g, 5);
  CHECK_FALSE(r.last_was_fast());
  CHECK(a.path->length == Approx(plan(g, s.start, s.goal).path->length).epsilon(1e-12));
  g.move(9, {1, 1, 1});
  g.move(10, {2, 1, 1});  // two edits before one replan
  a = r.replan(g, 10);
  CHECK_FALSE(r.last_was_fast());
  CHECK(a.path->length == Approx(plan(g, s.start, s.goal).path->length).epsilon(1e-12));
  g.move(s.goal, g.handhold(s.goal).position + Vec3{0.1, 0, 0});
  a = r.replan(g, s.goal);
  CHECK_FALSE(r.last_was_fast());
  CHECK(a.path->length == Approx(plan(g, s.start, s.goal).path->length).epsilon(1e-12));
}

TEST_CASE("a drag on a graph with a custom cost re-plans to Dijkstra's length", "[replanner]") {
  std::mt19937_64 rng(8);
  const std::vector<CostModel::Fn> costs = {
      [](const Handhold&, const Handhold&) { return 1.0; },
      [](const Handhold& a, const Handhold& b) { return 0.3 * glm::length(a.position - b.position); },
      [](const Handhold& a, const Handhold& b) {
        const Vec3 d = a.position - b.position;
        return glm::dot(d, d) + 2.0 * std::max(0.0, b.position.z - a.position.z);
      },
  };
  for (std::size_t c = 0; c < costs.size(); ++c) {
    SamplingParams p;
    p.box = {{0, 0, 0}, {12, 4, 2}};
    p.cell_size = 0.7;
    p.seed = 40 + c;
    const Scene s = sample_scene(p);
    CostModel model;
    model.cost = costs[c];
    ReachGraph g(s, std::nullopt, model);
    Replanner r(s.start, s.goal);
    const PlanResult first = r.plan(g);
    REQUIRE(first.ok());
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (HandholdId dragged : {first.path->handholds[first.path->handholds.size() / 2], HandholdId{5}}) {
      const Vec3 home = g.handhold(dragged).position;
      for (int step = 0; step < 30; ++step) {
        g.move(dragged, home + Vec3{u(rng), u(rng), u(rng)});
        const PlanResult got = r.replan(g, dragged);
        const PlanResult want = plan(g, s.start, s.goal, {Algorithm::Dijkstra});
        REQUIRE(got.ok() == want.ok());
        if (!want.ok()) continue;
        REQUIRE(got.path->length == Approx(want.path->length).epsilon(1e-12));
        double sum = 0;
        const auto& ids = got.path->handholds;
        for (std::size_t i = 0; i + 1 < ids.size(); ++i) sum += costs[c](g.handhold(ids[i]), g.handhold(ids[i + 1]));
        REQUIRE(sum == Approx(got.path->length).epsilon(1e-12));
      }
    }
  }
}
