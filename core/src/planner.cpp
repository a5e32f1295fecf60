#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>
#include <brachiate/planner.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <algorithm>
#include <type_traits>

#include "huge_pages.hpp"
#include "search_heap.hpp"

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
// x, which exceeds `limit`, with the digits that tell the two apart: a leap of 3.000000001 m
// beyond a 3 m limit reads "3.000000001 m" beside "3.00 m", not "3.00 m" twice.
std::string metres_past(double x, double limit) {
  const std::string short_form = metres(x);
  if (!(x > limit) || short_form != metres(limit)) return short_form;
  for (int digits = 4; digits <= 17; ++digits) {
    char a[48], b[48];
    std::snprintf(a, sizeof a, "%.*g m", digits, x);
    std::snprintf(b, sizeof b, "%.*g m", digits, limit);
    if (std::string(a) != b) return a;
  }
  return short_form;
}
}  // namespace

std::string NoPath::message() const {
  const std::string reach = reachable_count == 1 ? "1 handhold is reachable"
                                                 : std::to_string(reachable_count) + " handholds are reachable";
  // A pair is joined when its squared distance is within max_gap squared (as scipy's query_pairs
  // decides it); two holds placed exactly max_gap apart can miss that by a rounding while their
  // distance reads max_gap to the last digit.
  std::string gap_text = metres_past(gap, max_gap);
  if (max_gap > 0.0 && std::abs(gap - max_gap) <= max_gap * 1e-12)
    gap_text += ", over the max gap only by a rounding (move a handhold a micrometre closer),";
  char buf[500];
  std::snprintf(buf, sizeof buf,
                "no path: goal %lld is %s from the nearest reachable handhold %lld (max gap %s); %s "
                "from start %lld. Add or move a handhold into the gap, or regenerate the scene",
                static_cast<long long>(goal), gap_text.c_str(), static_cast<long long>(closest_reachable),
                metres(max_gap).c_str(), reach.c_str(), static_cast<long long>(start));
  std::string out = buf;
  // ---- flight (issue 14)
  if (leap > 0.0) {
    char lb[400];
    if (leap_limit <= 0.0)
      std::snprintf(lb, sizeof lb,
                    ". Leaps would join them, the longest %s from %lld to %lld: plan with gait auto (flights "
                    "up to gibbon.leap_limit)",
                    metres_past(leap, max_gap).c_str(), static_cast<long long>(leap_from), static_cast<long long>(leap_to));
    else
      std::snprintf(lb, sizeof lb,
                    ". The goal needs a leap of %s, from %lld to %lld, beyond the leap limit %s "
                    "(gibbon.leap_limit)",
                    metres_past(leap, leap_limit).c_str(), static_cast<long long>(leap_from),
                    static_cast<long long>(leap_to), metres(leap_limit).c_str());
    out += lb;
  }
  // ---- end flight
  if (blocked_swings > 0 && nearest_blocked) {
    out += ". The geometry blocks " +
           (blocked_swings == 1 ? std::string("the one swing") : std::to_string(blocked_swings) + " swings") +
           " out of the reachable set; nearest the goal, " + nearest_blocked->reason(mesh.empty() ? "the mesh" : mesh) +
           ". Move handholds clear of the mesh, or plan without the geometry";
  }
  return out;
}

namespace {

using Distances = std::vector<double, detail::HugePageAllocator<double>>;
using Parents = std::vector<std::uint32_t, detail::HugePageAllocator<std::uint32_t>>;

// Dijkstra or A* from slot s to slot t. h_scale x distance to the goal is the heuristic (0 for
// Dijkstra); it never overestimates (see ReachGraph::min_cost_per_metre()), so the first time
// the goal is settled its distance is exact.
// Dijkstra's keys never decrease, so it takes the radix heap; A*'s may, by a rounding error.
template <bool Custom, bool Heuristic>
void search(const ReachGraph& graph, std::uint32_t s, std::uint32_t t, double h_scale, Distances& dist,
            Parents& parent, std::size_t& settled) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const Vec3* pos = graph.positions().data();
  const Vec3 goal_pos = pos[t];
  auto h = [&](std::uint32_t v) { return Heuristic ? h_scale * glm::length(pos[v] - goal_pos) : 0.0; };
  std::conditional_t<Heuristic, detail::SearchHeap, detail::RadixHeap> open;
  dist[s] = 0.0;
  open.push(h(s), s);
  while (!open.empty()) {
    // The next slots to pop have their rows fetched ahead: the searches' main cache miss.
    std::uint32_t u;
    if constexpr (Heuristic) {
      u = open.pop().slot;
      if (!open.empty()) graph.prefetch_row(open.top().slot);
    } else {
      u = open.pop([&graph](std::uint32_t v) { graph.prefetch_row(v); }).slot;
    }
    const double du = dist[u];
    // Settled already (its distance negated): a stale entry. An entry of an unsettled slot
    // pops no earlier than its latest, lowest one, so it carries the slot's current distance.
    if (std::signbit(du)) continue;
    dist[u] = -du;
    ++settled;
    if (u == t) break;
    const Vec3 pu = pos[u];
    const auto nbs = graph.neighbours(u);
    const double* cost = Custom ? graph.costs_out(u) : nullptr;
    for (std::size_t k = 0; k < nbs.size(); ++k) {
      const std::uint32_t v = nbs[k];
      const double nd = du + (Custom ? cost[k] : glm::length(pos[v] - pu));
      if (nd < dist[v]) {  // a settled v has a negative distance
        dist[v] = nd;
        parent[v] = u;
        open.push(nd + h(v), v);
      } else if (Custom && nd == inf && dist[v] == inf) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "plan: path costs overflow: %g to reach handhold %lld, plus %g for the swing to %lld, "
                      "is beyond the largest double; scale the cost model down",
                      du, static_cast<long long>(graph.handhold_at(u).id), cost[k],
                      static_cast<long long>(graph.handhold_at(v).id));
        throw InvalidArgument(buf);
      }
    }
  }
}

}  // namespace

PlanResult plan(const ReachGraph& graph, HandholdId start, HandholdId goal, const PlanOptions& options) {
  const std::ptrdiff_t s = graph.slot_of(start);
  const std::ptrdiff_t g = graph.slot_of(goal);
  if (s < 0) throw InvalidArgument("plan: start " + std::to_string(start) + " is not a handhold of the graph");
  if (g < 0) throw InvalidArgument("plan: goal " + std::to_string(goal) + " is not a handhold of the graph");
  const auto ss = static_cast<std::uint32_t>(s), gs = static_cast<std::uint32_t>(g);

  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  const std::size_t n = graph.slot_count();
  Distances dist(n, inf);  // negated once settled (-0.0 for the start)
  Parents parent(n, none);
  std::size_t settled = 0;  // the settled slots are those with a negative distance
  const bool custom = !graph.cost_model().is_distance();
  const double h_scale = options.algorithm == Algorithm::AStar ? graph.min_cost_per_metre() : 0.0;
  if (h_scale > 0.0) {
    if (custom) search<true, true>(graph, ss, gs, h_scale, dist, parent, settled);
    else search<false, true>(graph, ss, gs, h_scale, dist, parent, settled);
  } else {
    if (custom) search<true, false>(graph, ss, gs, 0.0, dist, parent, settled);
    else search<false, false>(graph, ss, gs, 0.0, dist, parent, settled);
  }

  PlanResult result;
  result.expanded = settled;
  if (std::signbit(dist[gs])) {
    Path p;
    for (std::uint32_t v = gs; v != none; v = parent[v]) {
      p.handholds.push_back(graph.handhold_at(v).id);
      p.positions.push_back(graph.handhold_at(v).position);
    }
    std::reverse(p.handholds.begin(), p.handholds.end());
    std::reverse(p.positions.begin(), p.positions.end());
    p.length = -dist[gs];
    // ---- flight (issue 14)
    for (std::size_t i = 0; i + 1 < p.handholds.size(); ++i)
      p.gaits.push_back(options.gait == Gait::Ricochetal || graph.is_flight(p.handholds[i], p.handholds[i + 1])
                            ? Gait::Ricochetal
                            : Gait::Continuous);
    // ---- end flight
    result.path = std::move(p);
    return result;
  }
  // The search ran dry, so the settled slots are the whole set reachable from the start.
  NoPath np;
  np.start = start;
  np.goal = goal;
  np.max_gap = graph.max_gap();
  np.reachable_count = settled;
  const Vec3 goal_pos = graph.positions()[gs];
  double best = inf;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (!std::signbit(dist[v])) continue;
    const double d = glm::length(graph.positions()[v] - goal_pos);
    if (d < best) {
      best = d;
      np.closest_reachable = graph.handhold_at(v).id;
    }
  }
  np.gap = best;
  // Swings the geometry blocks that would have left the reachable set.
  double nearest = inf;
  for (const BlockedSwing& b : graph.blocked_swings()) {
    const auto sa = static_cast<std::uint32_t>(graph.slot_of(b.a)), sb = static_cast<std::uint32_t>(graph.slot_of(b.b));
    const bool ra = std::signbit(dist[sa]), rb = std::signbit(dist[sb]);
    if (ra == rb) continue;
    ++np.blocked_swings;
    const double d = glm::length(graph.positions()[ra ? sb : sa] - goal_pos);  // its far end to the goal
    if (d < nearest) nearest = d, np.nearest_blocked = b;
  }
  if (graph.obstacles()) np.mesh = graph.obstacles()->geometry.source();
  // ---- flight (issue 14)
  {
    std::vector<char> reached(n, 0);
    for (std::uint32_t v = 0; v < n; ++v) reached[v] = std::signbit(dist[v]) ? 1 : 0;
    explain_leap(graph, gs, reached, np);
  }
  // ---- end flight
  result.no_path = np;
  return result;
}

PlanResult plan(const Scene& scene, const PlanOptions& options) {
  validate(scene);
  // ---- flight (issue 14)
  if (options.gait != Gait::Continuous) {
    const ReachGraph graph(scene, std::nullopt, {}, std::nullopt, scene_flights(scene));
    return plan(graph, scene.start, scene.goal, options);
  }
  // ---- end flight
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
