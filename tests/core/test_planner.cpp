#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

using namespace brachiate;

namespace {

// Bellman-Ford over the edge list: an independent shortest-path length.
double bellman_ford(const ReachGraph& g, HandholdId s, HandholdId t) {
  const auto n = g.handhold_count();
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  d[static_cast<std::size_t>(g.index_of(s))] = 0;
  const auto edges = g.edges();
  for (std::size_t round = 0; round < n; ++round) {
    bool changed = false;
    for (const auto& [a, b] : edges) {
      const auto ia = static_cast<std::size_t>(g.index_of(a)), ib = static_cast<std::size_t>(g.index_of(b));
      const double w = glm::length(g.handhold(a).position - g.handhold(b).position);
      if (d[ia] + w < d[ib]) d[ib] = d[ia] + w, changed = true;
      if (d[ib] + w < d[ia]) d[ia] = d[ib] + w, changed = true;
    }
    if (!changed) break;
  }
  return d[static_cast<std::size_t>(g.index_of(t))];
}

SamplingParams random_params(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  SamplingParams p;
  p.box = {{0, 0, 0}, {4 + 10 * u(rng), 2 + 4 * u(rng), 1 + 3 * u(rng)}};
  p.cell_size = 0.5 + 0.5 * u(rng);
  p.empty_probability = 0.4 * u(rng);
  p.seed = rng();
  return p;
}

}  // namespace

TEST_CASE("A* and Dijkstra give equal path lengths, equal to Bellman-Ford", "[planner]") {
  std::mt19937_64 rng(2024);
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Scene s = sample_scene(random_params(rng));
    const ReachGraph g(s);
    const PlanResult d = plan(g, s.start, s.goal, {Algorithm::Dijkstra});
    const PlanResult a = plan(g, s.start, s.goal, {Algorithm::AStar});
    REQUIRE(d.ok() == a.ok());
    const double bf = bellman_ford(g, s.start, s.goal);
    if (!d.ok()) {
      CHECK(std::isinf(bf));
      continue;
    }
    ++solved;
    CHECK(d.path->length == Approx(bf).epsilon(1e-12));
    CHECK(a.path->length == Approx(d.path->length).epsilon(1e-12));
    CHECK(a.expanded <= d.expanded);
    // The path is a chain of reach edges from start to goal whose costs add up.
    const Path& p = *a.path;
    REQUIRE(p.handholds.front() == s.start);
    REQUIRE(p.handholds.back() == s.goal);
    double sum = 0;
    for (std::size_t i = 0; i + 1 < p.handholds.size(); ++i) {
      CHECK(g.has_edge(p.handholds[i], p.handholds[i + 1]));
      sum += glm::length(p.positions[i + 1] - p.positions[i]);
    }
    CHECK(sum == Approx(p.length).epsilon(1e-12));
    CHECK(p.swing_count() == p.handholds.size() - 1);
  }
  CHECK(solved > 100);
}

TEST_CASE("a disconnected scene gives NoPath with the reachable set and the gap", "[planner]") {
  // Two rows of holds 0.5 m apart, the second starting 2.3 m past the end of the first.
  Scene s;
  for (int i = 0; i < 10; ++i) s.handholds.push_back({i, {0.5 * i, 0, 5}});
  for (int i = 0; i < 10; ++i) s.handholds.push_back({100 + i, {4.5 + 2.3 + 0.5 * i, 0, 5}});
  s.start = 0;
  s.goal = 109;
  for (Algorithm alg : {Algorithm::Dijkstra, Algorithm::AStar}) {
    const PlanResult r = plan(s, {alg});
    REQUIRE_FALSE(r.ok());
    CHECK(r.no_path.reachable_count == 10);
    CHECK(r.no_path.closest_reachable == 9);
    CHECK(r.no_path.gap == Approx(2.3 + 4.5).margin(1e-9));
    CHECK(r.no_path.max_gap == Approx(1.5));
    CHECK_THAT(r.no_path.message(),
               Catch::Contains("no path: goal 109 is 6.80 m from the nearest reachable handhold 9 (max gap 1.50 m)"));
  }
}

TEST_CASE("regenerate samples following seeds until a path exists and reports the seed", "[planner]") {
  SamplingParams p;
  p.box = {{0, 0, 0}, {12, 1.5, 1}};
  p.cell_size = 1.0;
  p.empty_probability = 0.35;
  // Find a seed whose scene has no path, so that regenerating has work to do.
  std::uint64_t failing = 0;
  for (std::uint64_t seed = 1; seed < 500 && !failing; ++seed) {
    p.seed = seed;
    if (!plan(sample_scene(p)).ok()) failing = seed;
  }
  REQUIRE(failing != 0);
  p.seed = failing;
  const RegenerateResult r = sample_until_path(p, {}, 200);
  REQUIRE(r.ok());
  CHECK(r.seed > failing);
  CHECK(r.attempts == static_cast<int>(r.seed - failing) + 1);
  SamplingParams q = p;
  q.seed = r.seed;
  CHECK(sample_scene(q) == r.scene);
  for (std::uint64_t seed = failing; seed < r.seed; ++seed) {
    q.seed = seed;
    CHECK_FALSE(plan(sample_scene(q)).ok());
  }
  const RegenerateResult once = sample_until_path(p, {}, 1);
  CHECK_FALSE(once.ok());
  CHECK(once.attempts == 1);
}

TEST_CASE("a custom cost model changes the path and A* stays exact", "[planner]") {
  SamplingParams p;
  p.box = {{0, 0, 0}, {10, 3, 3}};
  p.cell_size = 0.7;
  p.seed = 9;
  const Scene s = sample_scene(p);
  CostModel climb;
  climb.cost = [](const Handhold& a, const Handhold& b) {
    return glm::length(a.position - b.position) + 4.0 * std::abs(a.position.z - b.position.z);
  };
  const ReachGraph plain(s);
  const ReachGraph g(s, 0.0, climb);
  const PlanResult d = plan(g, s.start, s.goal, {Algorithm::Dijkstra});
  const PlanResult a = plan(g, s.start, s.goal, {Algorithm::AStar});
  REQUIRE(d.ok());
  CHECK(a.path->length == Approx(d.path->length).epsilon(1e-12));
  double climbed = 0, climbed_plain = 0;
  const PlanResult pp = plan(plain, s.start, s.goal);
  for (std::size_t i = 0; i + 1 < a.path->positions.size(); ++i)
    climbed += std::abs(a.path->positions[i + 1].z - a.path->positions[i].z);
  for (std::size_t i = 0; i + 1 < pp.path->positions.size(); ++i)
    climbed_plain += std::abs(pp.path->positions[i + 1].z - pp.path->positions[i].z);
  CHECK(climbed <= climbed_plain + 1e-9);
  CHECK(climbed == Approx(3.0).margin(1e-9));  // climbs only what it must: goal is 3 m up

  CostModel negative;
  negative.cost = [](const Handhold&, const Handhold&) { return -1.0; };
  const ReachGraph bad(s, 0.0, negative);
  CHECK_THROWS_WITH(plan(bad, s.start, s.goal), Catch::Contains("costs must be finite and not negative"));
}

TEST_CASE("planning from an unknown handhold is refused", "[planner]") {
  const Scene s = sample_scene({});
  const ReachGraph g(s);
  CHECK_THROWS_WITH(plan(g, 123456, s.goal), Catch::Contains("start 123456 is not a handhold"));
  CHECK_THROWS_WITH(plan(g, s.start, -2), Catch::Contains("goal -2 is not a handhold"));
}
