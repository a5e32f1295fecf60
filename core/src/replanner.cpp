#include <brachiate/error.hpp>
#include <brachiate/replanner.hpp>

#include <algorithm>
#include <limits>
#include <queue>

namespace brachiate {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Work arrays reused between searches; only the entries a search touched are reset.
struct Search {
  std::vector<double> g;
  std::vector<std::uint32_t> parent;
  std::vector<char> closed;
  std::vector<std::uint32_t> touched;

  void prepare(std::size_t n) {
    for (std::uint32_t t : touched) {
      g[t] = kInf;
      parent[t] = kNone;
      closed[t] = 0;
    }
    touched.clear();
    if (g.size() < n) {
      g.resize(n, kInf);
      parent.resize(n, kNone);
      closed.resize(n, 0);
    }
  }
  void relax(std::uint32_t v, double gv, std::uint32_t from) {
    if (g[v] == kInf) touched.push_back(v);
    g[v] = gv;
    parent[v] = from;
  }
};

double dist(const ReachGraph& g, std::uint32_t a, std::uint32_t b) {
  return glm::length(g.handholds()[a].position - g.handholds()[b].position);
}

// A* from several sources (node, initial cost) to `target`, never entering `excluded`. Gives up
// (returns infinity) once the best open f reaches `bound`.
template <class H>
double astar(const ReachGraph& graph, Search& s, const std::vector<std::pair<std::uint32_t, double>>& sources,
             std::uint32_t target, std::uint32_t excluded, const H& h, double bound, std::size_t& expanded) {
  s.prepare(graph.handhold_count());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const auto& [v, g0] : sources)
    if (v != excluded && g0 < s.g[v]) {
      s.relax(v, g0, kNone);
      open.emplace(g0 + h(v), v);
    }
  const std::span<const Vec3> holds = graph.positions();
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (s.closed[u]) continue;
    if (f >= bound) return kInf;
    s.closed[u] = 1;
    ++expanded;
    if (u == target) return s.g[u];
    const Vec3 pu = holds[u];
    for (std::uint32_t v : graph.neighbours(u)) {
      if (v == excluded || s.closed[v]) continue;
      const double nd = s.g[u] + glm::length(holds[v] - pu);
      if (nd < s.g[v]) {
        s.relax(v, nd, u);
        open.emplace(nd + h(v), v);
      }
    }
  }
  return kInf;
}

void dijkstra_all(const ReachGraph& graph, std::uint32_t source, std::vector<double>& d,
                  std::vector<std::uint32_t>* parent, std::size_t& expanded) {
  const std::size_t n = graph.handhold_count();
  d.assign(n, kInf);
  if (parent) parent->assign(n, kNone);
  std::vector<char> closed(n, 0);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[source] = 0;
  open.emplace(0.0, source);
  const std::span<const Vec3> holds = graph.positions();
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    ++expanded;
    const Vec3 pu = holds[u];
    for (std::uint32_t v : graph.neighbours(u)) {
      const double nd = du + glm::length(holds[v] - pu);
      if (nd < d[v]) {
        d[v] = nd;
        if (parent) (*parent)[v] = u;
        open.emplace(nd, v);
      }
    }
  }
}

}  // namespace

struct Replanner::Impl {
  HandholdId start, goal;
  const ReachGraph* graph = nullptr;
  std::uint64_t seen_version = 0;
  std::size_t count = 0;
  std::vector<double> from_start, to_goal;  // exact on the graph as it was at the full search
  std::vector<std::uint32_t> path0;         // indices, start first
  double length0 = kInf;
  HandholdId floating = -1;                 // the one handhold changed since
  std::vector<std::uint32_t> avoid_path;    // best path that avoids it
  double avoid_length = kInf;
  Search search;
  bool fast = false;
  std::size_t expanded = 0;

  PlanResult result_from(const ReachGraph& g, const std::vector<std::uint32_t>& idx, double length) const {
    PlanResult r;
    Path p;
    for (std::uint32_t v : idx) {
      p.handholds.push_back(g.handholds()[v].id);
      p.positions.push_back(g.handholds()[v].position);
    }
    p.length = length;
    r.path = std::move(p);
    r.expanded = expanded;
    return r;
  }
};

Replanner::Replanner(HandholdId start, HandholdId goal) : impl_(std::make_unique<Impl>()) {
  impl_->start = start;
  impl_->goal = goal;
}
Replanner::Replanner(Replanner&&) noexcept = default;
Replanner& Replanner::operator=(Replanner&&) noexcept = default;
Replanner::~Replanner() = default;

bool Replanner::last_was_fast() const { return impl_->fast; }
std::size_t Replanner::last_expanded() const { return impl_->expanded; }

PlanResult Replanner::plan(const ReachGraph& graph) {
  Impl& m = *impl_;
  m.fast = false;
  m.expanded = 0;
  m.graph = &graph;
  m.seen_version = graph.version();
  m.count = graph.handhold_count();
  m.floating = -1;
  m.search = Search{};
  const std::ptrdiff_t s = graph.index_of(m.start), t = graph.index_of(m.goal);
  if (s < 0 || t < 0 || !graph.cost_model().is_distance()) {
    m.graph = nullptr;  // no caches: every call is a full search
    return brachiate::plan(graph, m.start, m.goal);
  }
  std::vector<std::uint32_t> parent;
  dijkstra_all(graph, static_cast<std::uint32_t>(s), m.from_start, &parent, m.expanded);
  dijkstra_all(graph, static_cast<std::uint32_t>(t), m.to_goal, nullptr, m.expanded);
  m.length0 = m.from_start[static_cast<std::size_t>(t)];
  m.path0.clear();
  if (m.length0 == kInf) {
    m.graph = nullptr;
    PlanResult r = brachiate::plan(graph, m.start, m.goal);  // for the NoPath diagnostics
    return r;
  }
  for (std::uint32_t v = static_cast<std::uint32_t>(t); v != kNone; v = parent[v]) m.path0.push_back(v);
  std::reverse(m.path0.begin(), m.path0.end());
  return m.result_from(graph, m.path0, m.length0);
}

PlanResult Replanner::replan(const ReachGraph& graph, HandholdId changed) {
  Impl& m = *impl_;
  const bool fast_ok = m.graph == &graph && graph.version() == m.seen_version + 1 &&
                       graph.last_edited() == changed && changed != m.start && changed != m.goal &&
                       (m.floating < 0 || m.floating == changed) && graph.handhold_count() == m.count &&
                       graph.index_of(changed) >= 0;
  if (!fast_ok) return plan(graph);
  m.seen_version = graph.version();
  m.fast = true;
  m.expanded = 0;
  const auto im = static_cast<std::uint32_t>(graph.index_of(changed));
  const auto s = static_cast<std::uint32_t>(graph.index_of(m.start));
  const auto t = static_cast<std::uint32_t>(graph.index_of(m.goal));
  auto h_start = [&](std::uint32_t v) { return m.from_start[v]; };
  auto h_goal = [&](std::uint32_t v) { return m.to_goal[v]; };

  if (m.floating < 0) {
    // The best path that avoids the dragged handhold does not change while it is dragged.
    m.floating = changed;
    if (std::find(m.path0.begin(), m.path0.end(), im) == m.path0.end()) {
      m.avoid_path = m.path0;
      m.avoid_length = m.length0;
    } else {
      m.avoid_length = astar(graph, m.search, {{s, 0.0}}, t, im, h_goal, kInf, m.expanded);
      m.avoid_path.clear();
      if (m.avoid_length < kInf) {
        for (std::uint32_t v = t; v != kNone; v = m.search.parent[v]) m.avoid_path.push_back(v);
        std::reverse(m.avoid_path.begin(), m.avoid_path.end());
      }
    }
  }

  // The best path through the dragged handhold: start ... n1 - moved - n2 ... goal.
  std::vector<std::pair<std::uint32_t, double>> sources;
  double to_goal_bound = kInf;
  for (std::uint32_t n : graph.neighbours(im)) {
    const double c = dist(graph, im, n);
    sources.emplace_back(n, c);
    to_goal_bound = std::min(to_goal_bound, c + m.to_goal[n]);
  }
  double through = kInf;
  std::vector<std::uint32_t> first, second;
  if (!sources.empty()) {
    const double d1 = astar(graph, m.search, sources, s, im, h_start, m.avoid_length - to_goal_bound, m.expanded);
    if (d1 < kInf) {
      for (std::uint32_t v = s; v != kNone; v = m.search.parent[v]) first.push_back(v);  // start .. n1
      const double d2 = astar(graph, m.search, sources, t, im, h_goal, m.avoid_length - d1, m.expanded);
      if (d2 < kInf) {
        for (std::uint32_t v = t; v != kNone; v = m.search.parent[v]) second.push_back(v);  // goal .. n2
        through = d1 + d2;
      }
    }
  }
  if (through < m.avoid_length) {
    std::vector<std::uint32_t> path = first;
    path.push_back(im);
    path.insert(path.end(), second.rbegin(), second.rend());
    return m.result_from(graph, path, through);
  }
  if (m.avoid_length < kInf) return m.result_from(graph, m.avoid_path, m.avoid_length);
  m.fast = false;
  PlanResult r = brachiate::plan(graph, m.start, m.goal);  // no path at all: full diagnostics
  return r;
}

}  // namespace brachiate
