#include <brachiate/error.hpp>
#include <brachiate/planner.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>

namespace brachiate {

namespace {
// A distance with the digits it needs: "2.31 m", "4.2 mm", "3.1e-06 m", "1.2e+13 m".
std::string metres(double x) {
  char buf[48];
  if (x >= 0.01 && x < 1e7) std::snprintf(buf, sizeof buf, "%.2f m", x);
  else if (x >= 1e-5 && x < 0.01) std::snprintf(buf, sizeof buf, "%.3g mm", x * 1e3);
  else if (x == 0.0) std::snprintf(buf, sizeof buf, "0 m");
  else std::snprintf(buf, sizeof buf, "%.3g m", x);
  return buf;
}

[[noreturn]] void overflow(HandholdId from, HandholdId to, double so_far, double c) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "plan: path costs overflow: %g to reach handhold %lld, plus %g for the swing to %lld, "
                "is beyond the largest double; scale the cost model down",
                so_far, static_cast<long long>(from), c, static_cast<long long>(to));
  throw InvalidArgument(buf);
}
}  // namespace

std::string NoPath::message() const {
  const std::string reach = reachable_count == 1 ? "1 handhold is reachable"
                                                 : std::to_string(reachable_count) + " handholds are reachable";
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "no path: goal %lld is %s from the nearest reachable handhold %lld (max gap %s); %s "
                "from start %lld. Add or move a handhold into the gap, or regenerate the scene",
                static_cast<long long>(goal), metres(gap).c_str(), static_cast<long long>(closest_reachable),
                metres(max_gap).c_str(), reach.c_str(), static_cast<long long>(start));
  return buf;
}

PlanResult plan(const ReachGraph& graph, HandholdId start, HandholdId goal,
                const PlanOptions& options) {
  const std::ptrdiff_t s = graph.index_of(start);
  const std::ptrdiff_t g = graph.index_of(goal);
  if (s < 0) throw InvalidArgument("plan: start " + std::to_string(start) + " is not a handhold of the graph");
  if (g < 0) throw InvalidArgument("plan: goal " + std::to_string(goal) + " is not a handhold of the graph");

  const auto& holds = graph.handholds();
  const std::span<const Vec3> pos = graph.positions();
  const std::size_t n = holds.size();
  const Vec3 goal_pos = holds[static_cast<std::size_t>(g)].position;
  const CostModel& model = graph.cost_model();
  const bool distance_cost = model.is_distance();
  // A* stays exact while h never overestimates: h = (least cost per metre over the graph's edges)
  // x distance, a lower bound of any path's cost by the triangle inequality.
  const double h_scale = options.algorithm == Algorithm::AStar ? graph.min_cost_per_metre() : 0.0;
  auto h = [&](std::size_t i) { return h_scale * glm::length(pos[i] - goal_pos); };

  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<double> dist(n, inf);
  std::vector<std::uint32_t> parent(n, none);
  std::vector<char> done(n, 0);
  using Item = std::pair<double, std::uint32_t>;  // (f, node)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;

  dist[static_cast<std::size_t>(s)] = 0.0;
  open.emplace(h(static_cast<std::size_t>(s)), static_cast<std::uint32_t>(s));
  PlanResult result;
  std::vector<std::uint32_t> settled;
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (done[u]) continue;
    done[u] = 1;
    settled.push_back(u);
    if (u == static_cast<std::uint32_t>(g)) break;
    const Vec3 pu = pos[u];
    for (std::uint32_t v : graph.neighbours(u)) {
      if (done[v]) continue;
      double c;
      if (distance_cost) {
        c = glm::length(pos[v] - pu);
      } else {
        c = model.cost(holds[u], holds[v]);
        if (!(c >= 0.0) || !std::isfinite(c))
          throw InvalidArgument("plan: the cost model gave " + std::to_string(c) + " for the swing " +
                                std::to_string(holds[u].id) + " -> " + std::to_string(holds[v].id) +
                                "; costs must be finite and not negative");
      }
      const double nd = dist[u] + c;
      if (nd == inf) overflow(holds[u].id, holds[v].id, dist[u], c);
      if (nd < dist[v]) {
        dist[v] = nd;
        parent[v] = u;
        open.emplace(nd + h(v), v);
      }
    }
  }
  result.expanded = settled.size();

  if (done[static_cast<std::size_t>(g)]) {
    Path p;
    for (std::uint32_t v = static_cast<std::uint32_t>(g); v != none; v = parent[v]) {
      p.handholds.push_back(holds[v].id);
      p.positions.push_back(holds[v].position);
    }
    std::reverse(p.handholds.begin(), p.handholds.end());
    std::reverse(p.positions.begin(), p.positions.end());
    p.length = dist[static_cast<std::size_t>(g)];
    result.path = std::move(p);
    return result;
  }
  // The search ran dry, so `settled` is the whole set reachable from the start.
  NoPath np;
  np.start = start;
  np.goal = goal;
  np.max_gap = graph.max_gap();
  np.reachable_count = settled.size();
  double best = inf;
  for (std::uint32_t v : settled) {
    const double d = glm::length(holds[v].position - goal_pos);
    if (d < best) {
      best = d;
      np.closest_reachable = holds[v].id;
    }
  }
  np.gap = best;
  result.no_path = np;
  return result;
}

PlanResult plan(const Scene& scene, const PlanOptions& options) {
  validate(scene);
  const ReachGraph graph(scene);
  return plan(graph, scene.start, scene.goal, options);
}

RegenerateResult sample_until_path(const SamplingParams& params, const GibbonParams& gibbon,
                                   int max_attempts, const PlanOptions& options) {
  if (max_attempts < 1)
    throw InvalidArgument("regenerate: max_attempts is " + std::to_string(max_attempts) +
                          "; it must be at least 1");
  RegenerateResult out;
  SamplingParams p = params;
  for (int attempt = 1; attempt <= max_attempts; ++attempt) {
    p.seed = params.seed + static_cast<std::uint64_t>(attempt - 1);
    out.scene = sample_scene(p, gibbon);
    out.result = plan(out.scene, options);
    out.seed = p.seed;
    out.attempts = attempt;
    if (out.result.ok()) break;
  }
  return out;
}

}  // namespace brachiate
