#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>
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
  const ReachGraph g(s, std::nullopt, climb);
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
  CHECK_THROWS_WITH(ReachGraph(s, std::nullopt, negative), Catch::Contains("costs must be finite and not negative"));
}

TEST_CASE("planning from an unknown handhold is refused", "[planner]") {
  const Scene s = sample_scene({});
  const ReachGraph g(s);
  CHECK_THROWS_WITH(plan(g, 123456, s.goal), Catch::Contains("start 123456 is not a handhold"));
  CHECK_THROWS_WITH(plan(g, s.start, -2), Catch::Contains("goal -2 is not a handhold"));
}

namespace {

// The cost models of the property test: each can fall below the distance somewhere.
std::vector<std::pair<const char*, CostModel::Fn>> random_costs(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.05, 3.0);
  const double k = u(rng), climb = u(rng), base = u(rng);
  return {
      {"per hop", [](const Handhold&, const Handhold&) { return 1.0; }},
      {"fraction of the distance",
       [k](const Handhold& a, const Handhold& b) { return k * glm::length(a.position - b.position); }},
      {"squared distance",
       [](const Handhold& a, const Handhold& b) {
         const Vec3 d = a.position - b.position;
         return glm::dot(d, d);
       }},
      {"climb penalty, asymmetric",
       [k, climb](const Handhold& a, const Handhold& b) {
         return k * glm::length(a.position - b.position) + climb * std::max(0.0, b.position.z - a.position.z);
       }},
      {"fixed cost per swing plus a fraction",
       [k, base](const Handhold& a, const Handhold& b) { return base + 0.1 * k * glm::length(a.position - b.position); }},
      {"random per pair",
       [seed = rng()](const Handhold& a, const Handhold& b) {
         std::mt19937_64 r(seed ^ static_cast<std::uint64_t>(a.id * 1000003 + b.id));
         return std::uniform_real_distribution<double>(0.0, 2.0)(r) * glm::length(a.position - b.position);
       }},
  };
}

// Bellman-Ford over directed custom costs.
double bellman_ford(const ReachGraph& g, HandholdId s, HandholdId t, const CostModel::Fn& cost) {
  std::map<HandholdId, double> d;
  for (const Handhold& h : g.handholds()) d[h.id] = std::numeric_limits<double>::infinity();
  d[s] = 0;
  const auto edges = g.edges();
  for (std::size_t round = 0; round < g.handhold_count(); ++round) {
    bool changed = false;
    for (const auto& [a, b] : edges) {
      const double ab = cost(g.handhold(a), g.handhold(b)), ba = cost(g.handhold(b), g.handhold(a));
      if (d[a] + ab < d[b]) d[b] = d[a] + ab, changed = true;
      if (d[b] + ba < d[a]) d[a] = d[b] + ba, changed = true;
    }
    if (!changed) break;
  }
  return d[t];
}

}  // namespace

TEST_CASE("A* equals Dijkstra and Bellman-Ford for random cost models, also after edits", "[planner]") {
  std::mt19937_64 rng(77);
  int cases = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Scene s = sample_scene(random_params(rng));
    for (const auto& [name, fn] : random_costs(rng)) {
      INFO(name << ", trial " << trial);
      CostModel model;
      model.cost = fn;
      ReachGraph g(s, std::nullopt, model);
      std::uniform_real_distribution<double> u(-0.4, 0.4);
      for (int edit = 0; edit < 3; ++edit) {
        const PlanResult d = plan(g, s.start, s.goal, {Algorithm::Dijkstra});
        const PlanResult a = plan(g, s.start, s.goal, {Algorithm::AStar});
        REQUIRE(d.ok() == a.ok());
        if (d.ok()) {
          ++cases;
          REQUIRE(a.path->length == Approx(d.path->length).epsilon(1e-12));
          if (trial % 8 == 0) CHECK(d.path->length == Approx(bellman_ford(g, s.start, s.goal, fn)).epsilon(1e-12));
          double sum = 0;
          for (std::size_t i = 0; i + 1 < a.path->handholds.size(); ++i)
            sum += fn(g.handhold(a.path->handholds[i]), g.handhold(a.path->handholds[i + 1]));
          CHECK(sum == Approx(a.path->length).epsilon(1e-12));
        }
        // The bound A* uses holds on every edge of the edited graph.
        if (trial % 4 == 0)
          for (const auto& [x, y] : g.edges()) {
            const double len = glm::length(g.handhold(x).position - g.handhold(y).position);
            REQUIRE(fn(g.handhold(x), g.handhold(y)) >= g.min_cost_per_metre() * len * (1 - 1e-12));
            REQUIRE(fn(g.handhold(y), g.handhold(x)) >= g.min_cost_per_metre() * len * (1 - 1e-12));
          }
        // Move a few handholds, so edits bring in new (possibly cheaper) edges.
        const auto& hs = g.handholds();
        for (int m = 0; m < 5; ++m) {
          const Handhold& h = hs[std::uniform_int_distribution<std::size_t>(0, hs.size() - 1)(rng)];
          g.move(h.id, h.position + Vec3{u(rng), u(rng), u(rng)});
        }
      }
    }
  }
  CHECK(cases > 300);
}

TEST_CASE("the distance cost keeps the bound 1, a cap lowers it and A* stays exact", "[planner]") {
  // The default parameters' first seed isolates the start (its nearest hold is 1.74 m away, the
  // max gap 1.5 m): sample until a scene has a path.
  const RegenerateResult regen = sample_until_path({});
  REQUIRE(regen.ok());
  const Scene& s = regen.scene;
  const ReachGraph plain(s);
  CHECK(plain.min_cost_per_metre() == 1.0);
  CostModel capped;
  capped.min_cost_per_metre = 0.25;
  const ReachGraph g(s, std::nullopt, capped);
  CHECK(g.min_cost_per_metre() == 0.25);
  CostModel loose;  // a cap above the measured bound changes nothing
  loose.min_cost_per_metre = 2.0;
  CHECK(ReachGraph(s, std::nullopt, loose).min_cost_per_metre() == 1.0);
  const PlanResult exact = plan(plain, s.start, s.goal, {Algorithm::Dijkstra});
  const PlanResult bound1 = plan(plain, s.start, s.goal, {Algorithm::AStar});
  const PlanResult cautious = plan(g, s.start, s.goal, {Algorithm::AStar});
  REQUIRE(exact.ok());
  REQUIRE(bound1.ok());
  REQUIRE(cautious.ok());
  CHECK(bound1.path->length == Approx(exact.path->length).epsilon(1e-12));
  CHECK(cautious.path->length == Approx(exact.path->length).epsilon(1e-12));
  // A weaker heuristic settles at least as many handholds, at most as many as Dijkstra.
  CHECK(cautious.expanded >= bound1.expanded);
  CHECK(cautious.expanded <= exact.expanded);
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    CostModel m;
    m.min_cost_per_metre = bad;
    CHECK_THROWS_AS(ReachGraph(s, std::nullopt, m), InvalidArgument);
  }
}

TEST_CASE("a cost model giving a bad number is refused when the graph is built or edited", "[planner]") {
  Scene s;
  for (int i = 0; i < 5; ++i) s.handholds.push_back({i, {1.0 * i, 0, 5}});
  s.goal = 4;
  CostModel nan_far;  // NaN only for swings that end beyond x = 4.5
  nan_far.cost = [](const Handhold&, const Handhold& b) {
    return b.position.x > 4.5 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  };
  ReachGraph g(s, std::nullopt, nan_far);
  const auto before = g.edges();
  CHECK_THROWS_WITH(g.add(Handhold{9, {5.0, 0, 5}}), Catch::Contains("gave nan for the swing 4 -> 9"));
  CHECK_THROWS_AS(g.move(3, {5.2, 0, 5}), InvalidArgument);
  CHECK(g.edges() == before);  // refused edits change nothing
  CHECK(g.handhold_count() == 5);
  CHECK(g.handhold(3).position.x == 3.0);
  CostModel inf_cost;
  inf_cost.cost = [](const Handhold&, const Handhold&) { return std::numeric_limits<double>::infinity(); };
  CHECK_THROWS_WITH(ReachGraph(s, std::nullopt, inf_cost), Catch::Contains("costs must be finite and not negative"));
}

TEST_CASE("costs whose sum overflows are refused, not reported as no path", "[planner]") {
  Scene s;
  for (int i = 0; i < 4; ++i) s.handholds.push_back({i, {1.0 * i, 0, 5}});
  s.goal = 3;
  CostModel huge;
  huge.cost = [](const Handhold&, const Handhold&) { return 1e308; };
  const ReachGraph g(s, std::nullopt, huge);
  for (Algorithm alg : {Algorithm::Dijkstra, Algorithm::AStar})
    CHECK_THROWS_WITH(plan(g, s.start, s.goal, {alg}), Catch::Contains("path costs overflow"));
  Replanner r(s.start, s.goal);
  CHECK_THROWS_WITH(r.plan(g), Catch::Contains("path costs overflow"));
}

TEST_CASE("NoPath messages give tiny gaps in mm and count one handhold in the singular", "[planner]") {
  NoPath np;
  np.start = 1;
  np.goal = 2;
  np.reachable_count = 1;
  np.closest_reachable = 1;
  np.gap = 0.0042;
  np.max_gap = 0.003;
  CHECK(np.message().find("goal 2 is 4.2 mm from the nearest reachable handhold 1 (max gap 3 mm); "
                          "1 handhold is reachable from start 1") != std::string::npos);
  np.reachable_count = 2;
  np.gap = 2.3149;
  np.max_gap = 1.5;
  CHECK(np.message().find("is 2.31 m from") != std::string::npos);
  CHECK(np.message().find("2 handholds are reachable") != std::string::npos);
  np.gap = 3e-9;
  CHECK(np.message().find("is 3e-09 m from") != std::string::npos);
}

TEST_CASE("A gap a rounding past the max gap reads with the digits that tell it from the limit", "[planner]") {
  // Two holds of a sampled course exactly 1.5 m apart by their distance, but a rounding over by
  // their squared distance: no edge, and the message must not read "1.50 m from ... (max gap 1.50 m)"
  // as if nothing were wrong.
  Scene s;
  s.handholds = {{0, Vec3{-2.193616450979478, 0.1372145783374899, 9.733193041360288}, 0.03},
                 {1, Vec3{-3.5145284812838264, -0.35550469826523307, 9.220924437343474}, 0.03}};
  s.start = 0;
  s.goal = 1;
  const Vec3 d = s.handholds[1].position - s.handholds[0].position;
  REQUIRE(std::abs(glm::length(d) - 1.5) < 1e-15);
  REQUIRE(glm::dot(d, d) > 2.25);  // joined by squared distance, as scipy's query_pairs: no edge
  const PlanResult r = plan(s);
  REQUIRE(!r.ok());
  CHECK_THAT(r.no_path.message(),
             Catch::Contains("m, over the max gap only by a rounding (move a handhold a micrometre "
                             "closer), from the nearest reachable handhold 0 (max gap 1.50 m)"));
  // Moved a micrometre closer, the two are joined.
  s.handholds[1].position = s.handholds[0].position + d * (1.0 - 1e-6 / 1.5);
  CHECK(plan(s).ok());
  NoPath np;
  np.start = 0;
  np.goal = 1;
  np.reachable_count = 1;
  np.gap = std::nextafter(1.5, 2.0);
  np.max_gap = 1.5;
  CHECK(np.message().find("is 1.5000000000000002 m, over the max gap only by a rounding") != std::string::npos);
  np.leap = np.gap;
  CHECK(np.message().find("the longest 1.5000000000000002 m from") != std::string::npos);
}
