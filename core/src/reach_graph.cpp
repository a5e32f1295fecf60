#include <brachiate/error.hpp>
#include <brachiate/reach_graph.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <unordered_map>

namespace brachiate {

// A uniform hash grid with cells of edge max_gap: every neighbour of a point lies in the 27
// cells around it. For the fixed-radius query the graph needs this beats a k-d tree (see
// bench/reach_graph_peers.cpp, which measures CGAL's Kd_tree on the same points), and it edits
// in O(neighbours) when a handhold moves.
struct ReachGraph::Impl {
  double max_gap = 1.5;
  double gap2 = 2.25;
  double inv_cell = 1.0 / 1.5;
  CostModel cost;
  std::vector<Handhold> holds;
  std::vector<Vec3> pos;  // holds[i].position, packed
  std::vector<std::vector<std::uint32_t>> adj;
  std::unordered_map<HandholdId, std::uint32_t> index;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  std::size_t edges = 0;
  double bound = 1.0;  // least cost per metre over the edges (see min_cost_per_metre())
  std::uint64_t version = 0;
  HandholdId last_edited = -1;

  struct Cell {
    std::int64_t x, y, z;
  };
  Cell cell_of(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x * inv_cell)),
            static_cast<std::int64_t>(std::floor(p.y * inv_cell)),
            static_cast<std::int64_t>(std::floor(p.z * inv_cell))};
  }
  // 21 bits an axis. Far-apart cells may share a key; that only adds candidates, which the
  // distance test then rejects.
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const std::uint64_t m = (1ull << 21) - 1;
    return ((static_cast<std::uint64_t>(x) & m) << 42) | ((static_cast<std::uint64_t>(y) & m) << 21) |
           (static_cast<std::uint64_t>(z) & m);
  }
  static std::uint64_t key(const Cell& c) { return key(c.x, c.y, c.z); }

  bool close(const Vec3& a, const Vec3& b) const {
    const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return dx * dx + dy * dy + dz * dz <= gap2;
  }

  // Cell coordinates stay within +-2^50, so that they fit an int64 with room for the +-1 of
  // a neighbour query, and doubles still tell neighbouring cells apart.
  static constexpr double kMaxCells = 1125899906842624.0;  // 2^50

  void check_position(const Handhold& h) const {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(h.position[k]))
        throw InvalidArgument("handhold " + std::to_string(h.id) + ": position[" +
                              std::to_string(k) + "] is not a finite number");
      if (!(std::abs(h.position[k]) * inv_cell <= kMaxCells)) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "handhold %lld: position[%d] is %.6g m; the reach graph takes coordinates up to "
                      "%.3g m from the origin (2^50 max gaps of %g m)",
                      static_cast<long long>(h.id), k, h.position[k], kMaxCells * max_gap, max_gap);
        throw InvalidArgument(buf);
      }
    }
  }

  // The custom cost of the swing a -> b, checked; folds its cost per metre into the bound.
  double checked_cost(const Handhold& a, const Handhold& b) {
    const double c = cost.cost(a, b);
    if (!(c >= 0.0) || !std::isfinite(c)) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "reach graph: the cost model gave %g for the swing %lld -> %lld; costs must be "
                    "finite and not negative",
                    c, static_cast<long long>(a.id), static_cast<long long>(b.id));
      throw InvalidArgument(buf);
    }
    const double d = glm::length(a.position - b.position);
    if (d > 0.0) bound = std::min(bound, c / d);
    return c;
  }

  // Evaluates the cost both ways for each of i's neighbours (i at `at`), before anything changes.
  void check_costs(const Handhold& at, const std::vector<std::uint32_t>& nbs) {
    if (cost.is_distance()) return;
    const double before = bound;
    try {
      for (std::uint32_t j : nbs) {
        checked_cost(at, holds[j]);
        checked_cost(holds[j], at);
      }
    } catch (...) {
      bound = before;
      throw;
    }
  }

  void build() {
    const std::size_t n = holds.size();
    if (n >= UINT32_MAX) throw InvalidArgument("reach graph: more than 2^32 handholds");
    index.clear();
    index.reserve(n);
    pos.resize(n);
    for (std::size_t i = 0; i < n; ++i) pos[i] = holds[i].position;
    for (std::size_t i = 0; i < n; ++i) {
      check_position(holds[i]);
      if (!index.emplace(holds[i].id, static_cast<std::uint32_t>(i)).second)
        throw InvalidArgument("reach graph: handhold id " + std::to_string(holds[i].id) +
                              " appears twice");
    }
    // Sort the points by cell so that each cell's points are contiguous in memory.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(n);
    for (std::size_t i = 0; i < n; ++i)
      order[i] = {key(cell_of(holds[i].position)), static_cast<std::uint32_t>(i)};
    std::sort(order.begin(), order.end());
    std::vector<Vec3> spos(n);
    for (std::size_t k = 0; k < n; ++k) spos[k] = holds[order[k].second].position;

    struct Run {
      std::uint32_t begin, end;
    };
    std::unordered_map<std::uint64_t, Run> runs;
    std::vector<std::uint64_t> run_keys;
    for (std::size_t k = 0; k < n;) {
      std::size_t e = k;
      while (e < n && order[e].first == order[k].first) ++e;
      runs.emplace(order[k].first, Run{static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(e)});
      run_keys.push_back(order[k].first);
      k = e;
    }
    cells.clear();
    cells.reserve(runs.size());
    for (const auto& [k, r] : runs) {
      auto& v = cells[k];
      v.reserve(r.end - r.begin);
      for (std::uint32_t j = r.begin; j < r.end; ++j) v.push_back(order[j].second);
    }

    // Each pair once: a cell with itself and with the 13 neighbour cells "after" it.
    // Each pair once: a cell with itself and with the 13 neighbour cells "after" it. Large
    // scenes split the cells between threads, each collecting its own pairs.
    using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
    auto collect = [&](std::size_t first, std::size_t last, Pairs& pairs) {
      pairs.reserve((last - first) * 128);
      for (std::size_t ri = first; ri < last; ++ri) {
        const std::uint64_t k = run_keys[ri];
        const Run r = runs.find(k)->second;
        const Cell c = cell_of(spos[r.begin]);
        for (std::uint32_t a = r.begin; a < r.end; ++a)
          for (std::uint32_t b = a + 1; b < r.end; ++b)
            if (close(spos[a], spos[b])) pairs.emplace_back(order[a].second, order[b].second);
        for (int dz = 0; dz <= 1; ++dz)
          for (int dy = (dz ? -1 : 0); dy <= 1; ++dy)
            for (int dx = (dz || dy ? -1 : 1); dx <= 1; ++dx) {
              auto it = runs.find(key(c.x + dx, c.y + dy, c.z + dz));
              if (it == runs.end() || it->first == k) continue;
              const Run o = it->second;
              for (std::uint32_t a = r.begin; a < r.end; ++a)
                for (std::uint32_t b = o.begin; b < o.end; ++b)
                  if (close(spos[a], spos[b])) pairs.emplace_back(order[a].second, order[b].second);
            }
      }
    };
    const std::size_t threads =
        n < 50000 ? 1 : std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
    std::vector<Pairs> parts(threads);
    {
      std::vector<std::thread> pool;
      const std::size_t runs_n = run_keys.size();
      for (std::size_t t = 1; t < threads; ++t)
        pool.emplace_back(collect, runs_n * t / threads, runs_n * (t + 1) / threads, std::ref(parts[t]));
      collect(0, runs_n / threads, parts[0]);
      for (auto& th : pool) th.join();
    }
    std::vector<std::uint32_t> degree(n, 0);
    std::size_t total = 0;
    for (const Pairs& pairs : parts) {
      total += pairs.size();
      for (const auto& [a, b] : pairs) {
        ++degree[a];
        ++degree[b];
      }
    }
    adj.assign(n, {});
    for (std::size_t i = 0; i < n; ++i) adj[i].reserve(degree[i]);
    for (const Pairs& pairs : parts)
      for (const auto& [a, b] : pairs) {
        adj[a].push_back(b);
        adj[b].push_back(a);
      }
    edges = total;
    bound = 1.0;
    if (!cost.is_distance()) {
      bound = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t j : adj[i]) checked_cost(holds[i], holds[j]);
      if (!std::isfinite(bound)) bound = 0.0;  // no edge with a length: nothing to bound
    }
  }

  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    const Cell c = cell_of(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = cells.find(key(c.x + dx, c.y + dy, c.z + dz));
          if (it == cells.end()) continue;
          for (std::uint32_t j : it->second)
            if (close(p, pos[j])) f(j);
        }
  }

  static void erase_value(std::vector<std::uint32_t>& v, std::uint32_t x) {
    auto it = std::find(v.begin(), v.end(), x);
    if (it != v.end()) {
      *it = v.back();
      v.pop_back();
    }
  }
  static void replace_value(std::vector<std::uint32_t>& v, std::uint32_t from, std::uint32_t to) {
    auto it = std::find(v.begin(), v.end(), from);
    if (it != v.end()) *it = to;
  }

  void unlink(std::uint32_t i) {
    for (std::uint32_t nb : adj[i]) erase_value(adj[nb], i);
    edges -= adj[i].size();
    adj[i].clear();
    const std::uint64_t k = key(cell_of(holds[i].position));
    auto it = cells.find(k);
    erase_value(it->second, i);
    if (it->second.empty()) cells.erase(it);
  }

  std::vector<std::uint32_t> near(const Vec3& p, std::uint32_t self) const {
    std::vector<std::uint32_t> out;
    for_each_near(p, [&](std::uint32_t j) {
      if (j != self) out.push_back(j);
    });
    return out;
  }

  void link(std::uint32_t i, const std::vector<std::uint32_t>& nbs) {
    for (std::uint32_t j : nbs) {
      adj[i].push_back(j);
      adj[j].push_back(i);
      ++edges;
    }
    cells[key(cell_of(holds[i].position))].push_back(i);
  }

  std::uint32_t at(HandholdId id) const {
    auto it = index.find(id);
    if (it == index.end())
      throw InvalidArgument("reach graph: no handhold has id " + std::to_string(id));
    return it->second;
  }
};

namespace {
double checked_gap(double max_gap) {
  if (!std::isfinite(max_gap) || max_gap <= 0.0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "reach graph: max_gap is %g; it must be a positive, finite distance in metres",
                  max_gap);
    throw InvalidArgument(buf);
  }
  return max_gap;
}
double checked_cap(double cap) {
  if (std::isnan(cap) || cap < 0.0) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "reach graph: min_cost_per_metre is %g; it must be a number >= 0 (a cap on the bound "
                  "the graph measures), or infinity for none",
                  cap);
    throw InvalidArgument(buf);
  }
  return cap;
}
}  // namespace

ReachGraph::ReachGraph(std::vector<Handhold> handholds, double max_gap, CostModel cost)
    : impl_(std::make_unique<Impl>()) {
  impl_->max_gap = checked_gap(max_gap);
  checked_cap(cost.min_cost_per_metre);
  impl_->gap2 = impl_->max_gap * impl_->max_gap;
  impl_->inv_cell = 1.0 / impl_->max_gap;
  impl_->cost = std::move(cost);
  impl_->holds = std::move(handholds);
  impl_->build();
  bind_views();
}

void ReachGraph::bind_views() {
  adj_ = &impl_->adj;
  pos_ = &impl_->pos;
}

ReachGraph::ReachGraph(const Scene& scene, std::optional<double> max_gap, CostModel cost)
    : ReachGraph(scene.handholds, max_gap.value_or(2.0 * scene.gibbon.arm_length), std::move(cost)) {}

ReachGraph::ReachGraph(const ReachGraph& o) : impl_(std::make_unique<Impl>(*o.impl_)) { bind_views(); }
ReachGraph& ReachGraph::operator=(const ReachGraph& o) {
  if (this != &o) {
    impl_ = std::make_unique<Impl>(*o.impl_);
    bind_views();
  }
  return *this;
}
ReachGraph::ReachGraph(ReachGraph&&) noexcept = default;
ReachGraph& ReachGraph::operator=(ReachGraph&&) noexcept = default;
ReachGraph::~ReachGraph() = default;

double ReachGraph::max_gap() const { return impl_->max_gap; }
std::size_t ReachGraph::handhold_count() const { return impl_->holds.size(); }
std::size_t ReachGraph::edge_count() const { return impl_->edges; }
const std::vector<Handhold>& ReachGraph::handholds() const { return impl_->holds; }
const CostModel& ReachGraph::cost_model() const { return impl_->cost; }
double ReachGraph::min_cost_per_metre() const {
  return std::min(impl_->bound, impl_->cost.min_cost_per_metre);
}

std::ptrdiff_t ReachGraph::index_of(HandholdId id) const {
  auto it = impl_->index.find(id);
  return it == impl_->index.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
}
const Handhold& ReachGraph::handhold(HandholdId id) const { return impl_->holds[impl_->at(id)]; }


std::vector<HandholdId> ReachGraph::neighbour_ids(HandholdId id) const {
  std::vector<HandholdId> out;
  for (std::uint32_t j : impl_->adj[impl_->at(id)]) out.push_back(impl_->holds[j].id);
  std::sort(out.begin(), out.end());
  return out;
}

bool ReachGraph::has_edge(HandholdId a, HandholdId b) const {
  const auto& v = impl_->adj[impl_->at(a)];
  const std::uint32_t j = impl_->at(b);
  return std::find(v.begin(), v.end(), j) != v.end();
}

double ReachGraph::cost(std::size_t from, std::size_t to) const {
  const Handhold& a = impl_->holds[from];
  const Handhold& b = impl_->holds[to];
  if (impl_->cost.is_distance()) return glm::length(a.position - b.position);
  return impl_->cost.cost(a, b);
}

void ReachGraph::move(HandholdId id, const Vec3& position) {
  const std::uint32_t i = impl_->at(id);
  Handhold moved = impl_->holds[i];
  moved.position = position;
  impl_->check_position(moved);
  std::vector<std::uint32_t> nbs = impl_->near(position, i);
  impl_->check_costs(moved, nbs);
  impl_->unlink(i);
  impl_->holds[i].position = position;
  impl_->pos[i] = position;
  impl_->link(i, nbs);
  ++impl_->version;
  impl_->last_edited = id;
}

void ReachGraph::add(const Handhold& h) {
  impl_->check_position(h);
  if (impl_->index.count(h.id))
    throw InvalidArgument("reach graph: handhold id " + std::to_string(h.id) + " is already used");
  const auto i = static_cast<std::uint32_t>(impl_->holds.size());
  if (i == UINT32_MAX) throw InvalidArgument("reach graph: more than 2^32 handholds");
  std::vector<std::uint32_t> nbs = impl_->near(h.position, i);
  impl_->check_costs(h, nbs);
  impl_->holds.push_back(h);
  impl_->pos.push_back(h.position);
  impl_->adj.emplace_back();
  impl_->index.emplace(h.id, i);
  impl_->link(i, nbs);
  ++impl_->version;
  impl_->last_edited = h.id;
}

void ReachGraph::remove(HandholdId id) {
  Impl& m = *impl_;
  const std::uint32_t i = m.at(id);
  m.unlink(i);
  const auto last = static_cast<std::uint32_t>(m.holds.size() - 1);
  if (i != last) {
    // The last handhold takes the freed slot; rename it wherever it is referenced.
    for (std::uint32_t nb : m.adj[last]) Impl::replace_value(m.adj[nb], last, i);
    auto& cell = m.cells[Impl::key(m.cell_of(m.holds[last].position))];
    Impl::replace_value(cell, last, i);
    m.holds[i] = m.holds[last];
    m.pos[i] = m.pos[last];
    m.adj[i] = std::move(m.adj[last]);
    m.index[m.holds[i].id] = i;
  }
  m.index.erase(id);
  m.holds.pop_back();
  m.pos.pop_back();
  m.adj.pop_back();
  ++m.version;
  m.last_edited = id;
}

std::uint64_t ReachGraph::version() const { return impl_->version; }
HandholdId ReachGraph::last_edited() const { return impl_->last_edited; }

std::vector<std::pair<HandholdId, HandholdId>> ReachGraph::edges() const {
  std::vector<std::pair<HandholdId, HandholdId>> out;
  out.reserve(impl_->edges);
  for (std::size_t i = 0; i < impl_->holds.size(); ++i)
    for (std::uint32_t j : impl_->adj[i]) {
      const HandholdId a = impl_->holds[i].id, b = impl_->holds[j].id;
      if (a < b) out.emplace_back(a, b);
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace brachiate
