#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>
#include <brachiate/reach_graph.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <new>
#include <string>
#include <thread>
#include <unordered_map>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "huge_pages.hpp"

namespace brachiate {

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

// Cell coordinates stay within +-2^50, so that they fit an int64 with room for the +-1 of a
// neighbour query, and doubles still tell neighbouring cells apart.
constexpr double kMaxCells = 1125899906842624.0;  // 2^50

struct Cell {
  std::int64_t x, y, z;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  std::size_t operator()(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(c.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

struct Range {
  std::uint32_t begin = 0, end = 0;
};

// A growable array of neighbour slots that, unlike std::vector, does not zero what it reserves
// (the row fill writes every candidate and keeps the hits) and shrinks in place when done.
class Row {
 public:
  Row() = default;
  Row(Row&& o) noexcept : data_(o.data_), size_(o.size_), cap_(o.cap_) { o.data_ = nullptr, o.size_ = o.cap_ = 0; }
  Row& operator=(Row&& o) noexcept {
    std::swap(data_, o.data_), std::swap(size_, o.size_), std::swap(cap_, o.cap_);
    return *this;
  }
  Row(const Row&) = delete;
  ~Row() { std::free(data_); }
  std::uint32_t* room(std::size_t more) {  // space for `more` past the end
    if (size_ + more > cap_) resize_to(std::max(size_ + more, cap_ * 2 + 1024));
    return data_ + size_;
  }
  void grow(std::size_t k) { size_ += k; }
  void shrink_to_fit() { resize_to(size_); }
  std::size_t size() const { return size_; }
  const std::uint32_t* data() const { return data_; }
  std::uint32_t* data() { return data_; }

 private:
  void resize_to(std::size_t cap) {
    void* p = std::realloc(data_, std::max<std::size_t>(cap, 1) * sizeof(std::uint32_t));
    if (!p) throw std::bad_alloc();
    data_ = static_cast<std::uint32_t*>(p);
    cap_ = cap;
  }
  std::uint32_t* data_ = nullptr;
  std::size_t size_ = 0, cap_ = 0;
};

// A temporary array of the build, mapped from the system and given back to it when freed, so
// that it adds nothing to the process's resident size after the build (from malloc's heap, a
// few MiB freed can stay resident).
template <class T>
class MappedArray {
 public:
  MappedArray() = default;
  MappedArray(const MappedArray&) = delete;
  MappedArray& operator=(const MappedArray&) = delete;
  ~MappedArray() { reset(); }
  void resize(std::size_t n) {  // contents undefined
    reset();
    if (n == 0) return;
#if defined(__linux__)
    void* p = mmap(nullptr, n * sizeof(T), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
#else
    void* p = ::operator new(n * sizeof(T));
#endif
    data_ = static_cast<T*>(p);
    size_ = n;
  }
  void reset() {
    if (!data_) return;
#if defined(__linux__)
    munmap(data_, size_ * sizeof(T));
#else
    ::operator delete(data_);
#endif
    data_ = nullptr;
    size_ = 0;
  }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

// Handhold id -> index. Ids 0..n-1 (what sampling gives) use a table; other ids a hash map,
// which then holds only ids outside the table.
class IdIndex {
 public:
  void reset(const std::vector<Handhold>& holds) {
    table_.clear();
    map_.clear();
    HandholdId lo = 0, hi = -1;
    for (const Handhold& h : holds) lo = std::min(lo, h.id), hi = std::max(hi, h.id);
    if (lo >= 0 && hi < static_cast<HandholdId>(4 * holds.size() + 1024))
      table_.assign(static_cast<std::size_t>(hi + 1), kNone);
  }
  std::uint32_t find(HandholdId id) const {
    if (id >= 0 && static_cast<std::uint64_t>(id) < table_.size()) return table_[static_cast<std::size_t>(id)];
    auto it = map_.find(id);
    return it == map_.end() ? kNone : it->second;
  }
  bool insert(HandholdId id, std::uint32_t i) {
    if (find(id) != kNone) return false;
    set(id, i);
    return true;
  }
  void set(HandholdId id, std::uint32_t i) {
    if (id >= 0 && static_cast<std::uint64_t>(id) >= table_.size() && map_.empty() &&
        static_cast<std::uint64_t>(id) < 2 * table_.size() + 1024)
      table_.resize(static_cast<std::size_t>(id) + 1, kNone);
    if (id >= 0 && static_cast<std::uint64_t>(id) < table_.size())
      table_[static_cast<std::size_t>(id)] = i;
    else
      map_[id] = i;
  }
  void erase(HandholdId id) {
    if (id >= 0 && static_cast<std::uint64_t>(id) < table_.size())
      table_[static_cast<std::size_t>(id)] = kNone;
    else
      map_.erase(id);
  }

 private:
  std::vector<std::uint32_t> table_;
  std::unordered_map<HandholdId, std::uint32_t> map_;
};

}  // namespace

// The searches' layout: nodes ("slots") numbered in the order of the grid's cells, so that the
// neighbours of a node sit near it in memory, and neighbour lists in compressed rows (a few
// contiguous chunks, one per build thread), with custom costs computed once beside them. An edit
// gives the handholds it touches their own lists (the overlay) and leaves the rows alone; when
// the overlay grows past a quarter of the graph, the graph is rebuilt in cell order.
//
// The grid has cells of edge max_gap, so every neighbour of a point lies in the 27 cells around
// it. A scene whose cells fill their bounding box densely enough (every sampled scene) indexes
// them with an array, where a row of three cells along x is one run of slots; a sparse one (a
// 60 m column, two far-apart clusters) with a hash map. This beats a k-d tree for the fixed
// radius query (bench/reach_graph_peers.cpp measures CGAL's Kd_tree on the same points).
struct ReachGraph::Impl {
  double max_gap = 1.5;
  double gap2 = 2.25;
  double inv_cell = 1.0 / 1.5;
  double gap_wide = 1.5 * (1.0 + 1e-12);  // beyond any rounding of a distance tested against gap2
  CostModel cost;
  double bound = 1.0;  // least cost per metre over the edges (see min_cost_per_metre())
  // The swings' obstacles, and the pairs they block, by ids (which edits and compaction keep).
  std::optional<SwingObstacles> obstacles;
  std::map<std::pair<HandholdId, HandholdId>, BlockedSwing> blocked;
  std::unordered_map<HandholdId, std::vector<HandholdId>> blocked_of;

  // Public order: as given, the last taking the place of a removed one.
  std::vector<Handhold> holds;
  std::vector<std::uint32_t> slot_of_pub;
  IdIndex index;

  // Slots.
  std::vector<Vec3, detail::HugePageAllocator<Vec3>> pos;  // read in random order by the searches
  std::vector<std::uint32_t> pub_of_slot;  // kNone for a removed handhold's slot
  // Where each slot's row starts and its length. (On huge pages the search was perhaps 5% faster,
  // within the noise here, and the process's peak 0.4 MiB higher from the 2 MiB rounding.)
  std::vector<const std::uint32_t*> nb;
  std::vector<std::uint32_t> deg;
  std::vector<const double*> cw, cwi;  // costs out of and into the slot, custom costs only
  std::vector<Row> rows;
  std::vector<std::vector<double>> rows_cw, rows_cwi;
  struct Own {
    std::vector<std::uint32_t> nb;
    std::vector<double> cw, cwi;
  };
  std::unordered_map<std::uint32_t, Own> overlay;

  // Grid of the last build: each cell's run of slots; then the slots edited since, by cell.
  bool dense = false;
  Cell lo{0, 0, 0};
  std::int64_t ex = 0, ey = 0, ez = 0;
  std::vector<std::uint32_t> cell_start;  // dense: ex*ey*ez + 1 entries
  std::unordered_map<Cell, Range, CellHash> runs;  // sparse
  std::vector<bool> displaced;                     // slot no longer where its run says
  std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> edited_cells;
  std::size_t built_slots = 0, removed_slots = 0;

  // The build's float copy of the positions (relative to the grid's corner, one array per axis),
  // which tests four candidates at once: a pair whose float distance is within `fuzz` of max_gap
  // (squared) is tested again in doubles, so the rows are exactly those of the double test.
  // Empty when the scene is too large for floats to decide most pairs, and after the build.
  MappedArray<float> fx, fy, fz;
  float in2 = 0.0f, out2 = 0.0f;  // float d^2 <= in2: a pair; > out2: none; else test in doubles

  std::size_t edges = 0;
  std::uint64_t version = 0, layout = 0;
  HandholdId last_edited = -1;

  bool custom() const { return !cost.is_distance(); }

  // ---- flights (issue 14): with flights the grid's radius (max_gap above) is the leap limit;
  // the swings' own max gap is kept here, and `cost` is the caller's swing cost (`swing_cost`)
  // joined with the flights' cost.
  std::optional<Flights> flights;
  CostModel swing_cost;
  double swing_gap = 1.5, swing_gap2 = 2.25;
  bool swing_pair(const Vec3& a, const Vec3& b) const {
    const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return !flights || dx * dx + dy * dy + dz * dz <= swing_gap2;
  }
  // ---- end flights

  Cell cell_of(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x * inv_cell)), static_cast<std::int64_t>(std::floor(p.y * inv_cell)),
            static_cast<std::int64_t>(std::floor(p.z * inv_cell))};
  }

  // The cells that can hold a handhold within max_gap of p: floor((p -+ a little over max_gap) /
  // max_gap) per axis. Rounding is monotone, so this holds whatever the rounding of p / max_gap
  // and of the distance test. It is p's cell +-1 but for a point within rounding of a cell face,
  // where a pair exactly max_gap apart can lie two cells apart (p.x = -1e-320 in cell -1 and
  // 1.5 in cell 1 for max_gap 1.5): such "wide" points are queried over the cells found here.
  void reach_cells(const Vec3& p, Cell& l, Cell& h) const {
    l = cell_of(p - Vec3{gap_wide});
    h = cell_of(p + Vec3{gap_wide});
  }
  bool wide(const Vec3& p, const Cell& c) const {
    Cell l, h;
    reach_cells(p, l, h);
    return l.x < c.x - 1 || l.y < c.y - 1 || l.z < c.z - 1 || h.x > c.x + 1 || h.y > c.y + 1 || h.z > c.z + 1;
  }

  bool close(const Vec3& a, const Vec3& b) const {
    const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return dx * dx + dy * dy + dz * dz <= gap2;
  }

  static std::size_t thread_count(std::size_t n) {
    return n < 50000 ? 1 : std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
  }
  // f(part, begin, end) over `threads` contiguous parts of [0, n), the first on this thread.
  // f must not throw.
  template <class F>
  static void parallel_for(std::size_t threads, std::size_t n, const F& f) {
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t)
      pool.emplace_back([&f, t, threads, n] { f(t, n * t / threads, n * (t + 1) / threads); });
    f(0, 0, n / std::max<std::size_t>(threads, 1));
    for (auto& th : pool) th.join();
  }

  // What check_position() checks, without a message.
  bool position_ok(const Vec3& p) const {
    bool ok = true;
    for (int k = 0; k < 3; ++k) ok = ok && std::isfinite(p[k]) && std::abs(p[k]) * inv_cell <= kMaxCells;
    return ok;
  }

  void check_position(const Handhold& h) const {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(h.position[k]))
        throw InvalidArgument("handhold " + std::to_string(h.id) + ": position[" + std::to_string(k) +
                              "] is not a finite number");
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

  // The custom cost of the swing a -> b, checked; folds its cost per metre into `least`.
  double checked_cost(const Handhold& a, const Handhold& b, double& least) const {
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
    if (d > 0.0) least = std::min(least, c / d);
    return c;
  }

  const Handhold& at_slot(std::uint32_t s) const { return holds[pub_of_slot[s]]; }

  // ---- build -------------------------------------------------------------------------------

  void build() {
    const std::size_t n = holds.size();
    if (n >= kNone) throw InvalidArgument("reach graph: more than 2^32 - 1 handholds");
    const std::size_t threads = thread_count(n);

    // Positions checked and cells found on all threads; a bad position is then named by the
    // serial check (the first bad handhold, as without threads).
    std::vector<Cell> cells(n);
    std::vector<Cell> part_lo(threads), part_hi(threads);
    std::vector<char> part_ok(threads, 1);
    parallel_for(threads, n, [&](std::size_t t, std::size_t b, std::size_t e) {
      bool ok = true;
      Cell l{0, 0, 0}, h{0, 0, 0};
      for (std::size_t i = b; i < e; ++i) {
        if (!position_ok(holds[i].position)) {  // no cell: the cast would overflow
          ok = false;
          continue;
        }
        const Cell c = cell_of(holds[i].position);
        if (i == b) l = h = c;
        cells[i] = c;
        l = {std::min(l.x, c.x), std::min(l.y, c.y), std::min(l.z, c.z)};
        h = {std::max(h.x, c.x), std::max(h.y, c.y), std::max(h.z, c.z)};
      }
      part_lo[t] = l, part_hi[t] = h, part_ok[t] = ok;
    });
    if (std::find(part_ok.begin(), part_ok.end(), 0) != part_ok.end())
      for (const Handhold& h : holds) check_position(h);  // throws
    index.reset(holds);
    for (std::size_t i = 0; i < n; ++i)
      if (!index.insert(holds[i].id, static_cast<std::uint32_t>(i)))
        throw InvalidArgument("reach graph: handhold id " + std::to_string(holds[i].id) + " appears twice");
    Cell hi{0, 0, 0};
    lo = {0, 0, 0};
    bool first_part = true;
    for (std::size_t t = 0; t < threads; ++t) {
      if (n * t / threads == n * (t + 1) / threads) continue;  // an empty part
      const Cell &l = part_lo[t], &h = part_hi[t];
      if (first_part) lo = l, hi = h, first_part = false;
      lo = {std::min(lo.x, l.x), std::min(lo.y, l.y), std::min(lo.z, l.z)};
      hi = {std::max(hi.x, h.x), std::max(hi.y, h.y), std::max(hi.z, h.z)};
    }
    const double volume = (static_cast<double>(hi.x - lo.x) + 1) * (static_cast<double>(hi.y - lo.y) + 1) *
                          (static_cast<double>(hi.z - lo.z) + 1);
    dense = volume <= 2.0 * static_cast<double>(n) + 4096.0;

    // Slot order: by cell, z then y then x, so a row of cells along x is one run of slots.
    std::vector<std::uint32_t> order(n);
    runs.clear();
    cell_start.clear();
    if (dense) {
      ex = hi.x - lo.x + 1, ey = hi.y - lo.y + 1, ez = hi.z - lo.z + 1;
      const auto cell_count = static_cast<std::size_t>(ex * ey * ez);
      cell_start.assign(cell_count + 1, 0);
      std::vector<std::size_t> lin(n);
      for (std::size_t i = 0; i < n; ++i) {
        lin[i] = static_cast<std::size_t>(((cells[i].z - lo.z) * ey + (cells[i].y - lo.y)) * ex + (cells[i].x - lo.x));
        ++cell_start[lin[i] + 1];
      }
      for (std::size_t c = 0; c < cell_count; ++c) cell_start[c + 1] += cell_start[c];
      std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i) order[fill[lin[i]]++] = static_cast<std::uint32_t>(i);
    } else {
      for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
      auto before = [&](std::uint32_t a, std::uint32_t b) {
        const Cell &p = cells[a], &q = cells[b];
        return p.z != q.z ? p.z < q.z : p.y != q.y ? p.y < q.y : p.x != q.x ? p.x < q.x : a < b;
      };
      std::sort(order.begin(), order.end(), before);
      for (std::size_t k = 0; k < n;) {
        std::size_t e = k;
        while (e < n && cells[order[e]] == cells[order[k]]) ++e;
        runs.emplace(cells[order[k]], Range{static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(e)});
        k = e;
      }
    }

    pos.resize(n);
    pub_of_slot = std::move(order);  // moved, not copied: the build's peak memory is the graph's
    slot_of_pub.assign(n, kNone);
    parallel_for(threads, n, [&](std::size_t, std::size_t b, std::size_t e) {  // a gather: cache misses
      for (std::size_t s = b; s < e; ++s) {
        pos[s] = holds[pub_of_slot[s]].position;
        slot_of_pub[pub_of_slot[s]] = static_cast<std::uint32_t>(s);
      }
    });
    std::vector<Cell>().swap(cells);
    make_float_positions(threads, hi);
    displaced.assign(n, 0);
    edited_cells.clear();
    overlay.clear();
    built_slots = n;
    removed_slots = 0;
    ++layout;

    // Neighbour rows, threads taking contiguous slot ranges (whole cells).
    rows.clear();
    rows.resize(threads);
    nb.assign(n, nullptr);
    deg.assign(n, 0);
    std::vector<std::size_t> first(threads + 1, n);
    first[0] = 0;
    for (std::size_t t = 1; t < threads; ++t) {
      std::size_t s = n * t / threads;
      const Cell c = cell_of(pos[s]);
      while (s > first[t - 1] && cell_of(pos[s - 1]) == c) --s;  // start at a cell's first slot
      first[t] = s;
    }
    {
      std::vector<std::thread> pool;
      for (std::size_t t = 1; t < threads; ++t) pool.emplace_back([this, t, &first] { fill_rows(first[t], first[t + 1], rows[t]); });
      fill_rows(first[0], first[1], rows[0]);
      for (auto& th : pool) th.join();
    }
    fx.reset(), fy.reset(), fz.reset();
    std::size_t total = 0;
    for (std::size_t t = 0; t < threads; ++t) {
      const std::uint32_t* p = rows[t].data();
      for (std::size_t s = first[t]; s < first[t + 1]; ++s) {
        nb[s] = p;
        p += deg[s];
      }
      total += rows[t].size();
    }
    edges = total / 2;
    block_swings(threads, first);

    cw.clear();
    cwi.clear();
    rows_cw.clear();
    rows_cwi.clear();
    bound = 1.0;
    if (custom()) {
      double least = std::numeric_limits<double>::infinity();
      cw.assign(n, nullptr);
      cwi.assign(n, nullptr);
      rows_cw.assign(threads, {});
      rows_cwi.assign(threads, {});
      for (std::size_t t = 0; t < threads; ++t) {
        rows_cw[t].resize(rows[t].size());
        rows_cwi[t].resize(rows[t].size());
        std::size_t k = 0;
        for (std::size_t s = first[t]; s < first[t + 1]; ++s) {
          cw[s] = rows_cw[t].data() + k;
          cwi[s] = rows_cwi[t].data() + k;
          for (std::uint32_t j = 0; j < deg[s]; ++j, ++k) {
            rows_cw[t][k] = checked_cost(at_slot(static_cast<std::uint32_t>(s)), at_slot(nb[s][j]), least);
            rows_cwi[t][k] = checked_cost(at_slot(nb[s][j]), at_slot(static_cast<std::uint32_t>(s)), least);
          }
        }
      }
      bound = std::isfinite(least) ? least : 0.0;  // no edge with a length: nothing to bound
    }
  }

  // ---- swings blocked by the geometry -------------------------------------------------------

  bool has_obstacles() const { return obstacles && (!obstacles->geometry.empty() || !obstacles->vetoed.empty()); }
  // A moved or removed handhold's swings are no longer the ones a solver was seen to block.
  void forget_vetoes(HandholdId id) {
    if (!obstacles || obstacles->vetoed.empty()) return;
    std::erase_if(obstacles->vetoed, [id](const auto& kv) { return kv.first.first == id || kv.first.second == id; });
  }

  void note_blocked(const BlockedSwing& b) {
    blocked[{b.a, b.b}] = b;
    blocked_of[b.a].push_back(b.b);
    blocked_of[b.b].push_back(b.a);
  }
  void forget_blocked(HandholdId id) {
    auto it = blocked_of.find(id);
    if (it == blocked_of.end()) return;
    for (HandholdId o : it->second) {
      blocked.erase({std::min(id, o), std::max(id, o)});
      auto& v = blocked_of[o];
      v.erase(std::find(v.begin(), v.end(), id));
      if (v.empty()) blocked_of.erase(o);
    }
    blocked_of.erase(id);
  }

  // Tests every edge of the rows just filled (slots [first[t], first[t + 1]) on thread t) against
  // the obstacles, drops the blocked ones from both rows and keeps them in `blocked`.
  void block_swings(std::size_t threads, const std::vector<std::size_t>& first) {
    blocked.clear();
    blocked_of.clear();
    if (!has_obstacles()) return;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> cut(threads);
    std::vector<std::vector<BlockedSwing>> why(threads);
    std::vector<std::exception_ptr> failed(threads);
    auto work = [&](std::size_t t) {
      try {
        for (std::size_t s = first[t]; s < first[t + 1]; ++s)
          for (std::uint32_t k = 0; k < deg[s]; ++k) {
            const std::uint32_t v = nb[s][k];
            if (v <= s) continue;
            if (!swing_pair(pos[s], pos[v])) continue;  // a flight (issue 14): not a swing's path
            if (auto b = obstacles->blocks(at_slot(static_cast<std::uint32_t>(s)), at_slot(v))) {
              cut[t].emplace_back(static_cast<std::uint32_t>(s), v);
              why[t].push_back(*b);
            }
          }
      } catch (...) {
        failed[t] = std::current_exception();
      }
    };
    {
      std::vector<std::thread> pool;
      for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
      work(0);
      for (auto& th : pool) th.join();
    }
    for (auto& f : failed)
      if (f) std::rethrow_exception(f);
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> drop;
    for (std::size_t t = 0; t < threads; ++t) {
      for (const auto& [a, b] : cut[t]) drop[a].push_back(b), drop[b].push_back(a);
      for (const BlockedSwing& b : why[t]) note_blocked(b);
      edges -= cut[t].size();
    }
    for (auto& [s, gone] : drop) {  // the rows stay in ascending order
      std::sort(gone.begin(), gone.end());
      std::uint32_t* row = const_cast<std::uint32_t*>(nb[s]);  // the rows' own memory (Row::data())
      std::uint32_t m = 0;
      for (std::uint32_t k = 0; k < deg[s]; ++k)
        if (!std::binary_search(gone.begin(), gone.end(), row[k])) row[m++] = row[k];
      deg[s] = m;
    }
  }

  // The float positions of a dense grid, and the band around max_gap^2 where floats cannot
  // decide. A float coordinate is off by at most R u (R: the grid's extent, u = 2^-24); a
  // candidate's difference along an axis (below D = 2 max_gap) by d = D u + 2 R u (1 + u); its
  // squared distance, summed in floats, by 3 d (2 D + d) + 3.01 u 3 (D + d)^2. The band is twice
  // that. For the 1e6 box (R = 153 m) it is 3e-5 m^2: a pair within 10 um of max_gap is tested
  // again in doubles. Past R = 2^14 max gaps the band would be too wide to help: no floats.
  void make_float_positions(std::size_t threads, const Cell& hi) {
    fx.reset(), fy.reset(), fz.reset();
#if defined(__SSE2__)
    if (!dense) return;
    const double extent = static_cast<double>(std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) + 1) * max_gap;
    if (!(extent <= 16384.0 * max_gap)) return;
    const double u = 1.0 / 16777216.0;
    const double D = 2.0 * max_gap, R = extent * (1.0 + 1e-9);
    const double d = D * u + 2.0 * R * u * (1.0 + u);
    const double band = 2.0 * (3.0 * d * (2.0 * D + d) + 3.01 * u * 3.0 * (D + d) * (D + d));
    if (!(band < 0.25 * gap2)) return;
    in2 = std::nextafter(static_cast<float>(gap2 - band), 0.0f);
    out2 = std::nextafter(static_cast<float>(gap2 + band), std::numeric_limits<float>::infinity());
    if (static_cast<double>(in2) > gap2 - band) return;  // rounding went the wrong way: no floats
    const std::size_t n = pos.size();
    const Vec3 o{static_cast<double>(lo.x) * max_gap, static_cast<double>(lo.y) * max_gap,
                 static_cast<double>(lo.z) * max_gap};
    fx.resize(n + 4), fy.resize(n + 4), fz.resize(n + 4);  // +4: a load of four past the last slot
    parallel_for(threads, n, [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t t = b; t < e; ++t) {
        fx[t] = static_cast<float>(pos[t].x - o.x);
        fy[t] = static_cast<float>(pos[t].y - o.y);
        fz[t] = static_cast<float>(pos[t].z - o.z);
      }
    });
#else
    (void)threads, (void)hi;
#endif
  }

  // The runs of slots that may hold neighbours of a point in cell c (built grid only).
  int near_runs(const Cell& c, std::array<Range, 27>& out) const {
    int k = 0;
    if (dense) {
      const std::int64_t x0 = std::max(c.x - 1, lo.x) - lo.x, x1 = std::min(c.x + 1, lo.x + ex - 1) - lo.x;
      if (x0 > x1) return 0;
      for (std::int64_t z = std::max(c.z - 1, lo.z); z <= std::min(c.z + 1, lo.z + ez - 1); ++z)
        for (std::int64_t y = std::max(c.y - 1, lo.y); y <= std::min(c.y + 1, lo.y + ey - 1); ++y) {
          const std::int64_t row = ((z - lo.z) * ey + (y - lo.y)) * ex;
          const Range r{cell_start[static_cast<std::size_t>(row + x0)], cell_start[static_cast<std::size_t>(row + x1 + 1)]};
          if (r.begin < r.end) out[k++] = r;
        }
    } else {
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dx = -1; dx <= 1; ++dx) {
            auto it = runs.find(Cell{c.x + dx, c.y + dy, c.z + dz});
            if (it != runs.end()) out[k++] = it->second;
          }
    }
    return k;
  }

  // Candidates [b, e) of slot s at p, written always and kept when within max_gap (branch-free).
  void keep_close(std::size_t s, const Vec3& p, std::uint32_t b, std::uint32_t e, Row& out) const {
    std::uint32_t* w = out.room(e - b);
    std::uint32_t m = 0;
    for (std::uint32_t t = b; t < e; ++t) {
      w[m] = t;
      m += static_cast<std::uint32_t>(close(p, pos[t]) & (t != s));
    }
    out.grow(m);
  }

#if defined(__SSE2__)
  // keep_close for slot s on the float positions, four candidates at a time: the same hits in
  // the same order.
  void keep_close_float(std::size_t s, std::uint32_t b, std::uint32_t e, Row& out) const {
    if (s >= b && s < e) {  // the slot itself, left out by splitting the run
      keep_close_float_run(s, b, static_cast<std::uint32_t>(s), out);
      keep_close_float_run(s, static_cast<std::uint32_t>(s + 1), e, out);
    } else {
      keep_close_float_run(s, b, e, out);
    }
  }
  void keep_close_float_run(std::size_t s, std::uint32_t b, std::uint32_t e, Row& out) const {
    const Vec3& p = pos[s];
    std::uint32_t* w = out.room(e - b + 4);
    std::uint32_t m = 0;
    const __m128 qx = _mm_set1_ps(fx[s]), qy = _mm_set1_ps(fy[s]), qz = _mm_set1_ps(fz[s]);
    const __m128 in = _mm_set1_ps(in2), maybe = _mm_set1_ps(out2);
    const __m128 lane = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    for (std::uint32_t t = b; t < e; t += 4) {
      const __m128 dx = _mm_sub_ps(_mm_loadu_ps(&fx[t]), qx), dy = _mm_sub_ps(_mm_loadu_ps(&fy[t]), qy),
                   dz = _mm_sub_ps(_mm_loadu_ps(&fz[t]), qz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      // Lanes past e are not candidates.
      const __m128 valid = _mm_cmplt_ps(lane, _mm_set1_ps(static_cast<float>(e - t)));
      unsigned hit = static_cast<unsigned>(_mm_movemask_ps(_mm_and_ps(_mm_cmple_ps(d2, in), valid)));
      const unsigned near = static_cast<unsigned>(_mm_movemask_ps(_mm_and_ps(_mm_cmple_ps(d2, maybe), valid)));
      if (near != hit)  // within the band of max_gap: the double test decides
        for (unsigned j = 0; j < 4; ++j)
          if (((near & ~hit) >> j) & 1u) hit |= static_cast<unsigned>(close(p, pos[t + j])) << j;
      w[m] = t, m += hit & 1u;
      w[m] = t + 1, m += (hit >> 1) & 1u;
      w[m] = t + 2, m += (hit >> 2) & 1u;
      w[m] = t + 3, m += hit >> 3;
    }
    out.grow(m);
  }
#endif
  bool floats() const { return !fx.empty(); }

  // f(range) for the built runs of slots of every cell in the box [l, h].
  template <class F>
  void for_runs_in(const Cell& l, const Cell& h, F&& f) const {
    for (std::int64_t z = l.z; z <= h.z; ++z)
      for (std::int64_t y = l.y; y <= h.y; ++y) {
        if (dense) {
          if (z < lo.z || z >= lo.z + ez || y < lo.y || y >= lo.y + ey) continue;
          const std::int64_t x0 = std::max(l.x, lo.x) - lo.x, x1 = std::min(h.x, lo.x + ex - 1) - lo.x;
          if (x0 > x1) continue;
          const std::int64_t row = ((z - lo.z) * ey + (y - lo.y)) * ex;
          const Range r{cell_start[static_cast<std::size_t>(row + x0)], cell_start[static_cast<std::size_t>(row + x1 + 1)]};
          if (r.begin < r.end) f(r);
        } else {
          for (std::int64_t x = l.x; x <= h.x; ++x) {
            auto it = runs.find(Cell{x, y, z});
            if (it != runs.end()) f(it->second);
          }
        }
      }
  }

  // Slot s's neighbours when s is a wide point (see reach_cells).
  void keep_close_wide(std::size_t s, const Vec3& p, Row& out) const {
    Cell l, h;
    reach_cells(p, l, h);
    for_runs_in(l, h, [&](const Range& r) { keep_close(s, p, r.begin, r.end, out); });
  }

  // Neighbour lists of slots [first, last), which start and end at cell boundaries.
  void fill_rows(std::size_t first, std::size_t last, Row& out) {
    out.room((last - first) * 36);
    if (dense) return fill_rows_dense(first, last, out);
    std::array<Range, 27> near{};
    for (std::size_t s = first; s < last;) {
      const Cell c = cell_of(pos[s]);
      std::size_t e = s + 1;
      while (e < last && cell_of(pos[e]) == c) ++e;
      const int k = near_runs(c, near);
      for (; s < e; ++s) {
        const Vec3 p = pos[s];
        const std::size_t before = out.size();
        if (wide(p, c)) {
          keep_close_wide(s, p, out);
          deg[s] = static_cast<std::uint32_t>(out.size() - before);
          continue;
        }
        for (int r = 0; r < k; ++r) {
          const std::uint32_t b = near[r].begin, n = near[r].end - b;
          std::uint32_t* w = out.room(n);
          std::uint32_t m = 0;
          for (std::uint32_t j = 0; j < n; ++j) {  // branch-free: write always, keep the hits
            const std::uint32_t t = b + j;
            w[m] = t;
            m += static_cast<std::uint32_t>(close(p, pos[t]) & (t != s));
          }
          out.grow(m);
        }
        deg[s] = static_cast<std::uint32_t>(out.size() - before);
      }
    }
    out.shrink_to_fit();
  }

  // The dense grid's row fill. Of the 27 cells around a point, those whose box lies farther than
  // max_gap from it hold no neighbour; skipping them per point (a row of three cells along x
  // shortened at either end, or left out) spares about a quarter of the distance tests. Boxes
  // are compared in cell units (a cell's edge is max_gap) with a margin of 1e-5 cells, far above
  // the rounding of p * inv_cell below 2^30 cells; farther out nothing is skipped.
  void fill_rows_dense(std::size_t first, std::size_t last, Row& out) {
    constexpr double kPruneLimit = 1073741824.0;  // 2^30 cells
    constexpr double kMargin = 1e-5;
    constexpr double kReach2 = (1.0 + kMargin) * (1.0 + kMargin);
    struct Line {
      std::uint32_t at[4];  // slots of the cells x-1, x, x+1 begin at at[0..2]; at[3] ends x+1
      int dy, dz;
    };
    std::array<Line, 9> lines{};
    for (std::size_t s = first; s < last;) {
      const Cell c = cell_of(pos[s]);
      std::size_t e = s + 1;
      while (e < last && cell_of(pos[e]) == c) ++e;
      int k = 0;
      const std::int64_t x = c.x - lo.x;
      for (std::int64_t z = std::max(c.z - 1, lo.z); z <= std::min(c.z + 1, lo.z + ez - 1); ++z)
        for (std::int64_t y = std::max(c.y - 1, lo.y); y <= std::min(c.y + 1, lo.y + ey - 1); ++y) {
          const auto row = static_cast<std::size_t>(((z - lo.z) * ey + (y - lo.y)) * ex + x);
          Line& l = lines[k++];
          l.at[1] = cell_start[row];
          l.at[2] = cell_start[row + 1];
          l.at[0] = x > 0 ? cell_start[row - 1] : l.at[1];
          l.at[3] = x + 1 < ex ? cell_start[row + 2] : l.at[2];
          l.dy = static_cast<int>(y - c.y);
          l.dz = static_cast<int>(z - c.z);
        }
      for (; s < e; ++s) {
        const Vec3 p = pos[s];
        const std::size_t before = out.size();
        const double qx = p.x * inv_cell, qy = p.y * inv_cell, qz = p.z * inv_cell;
        if (wide(p, c)) {
          keep_close_wide(s, p, out);
        } else if (std::abs(qx) < kPruneLimit && std::abs(qy) < kPruneLimit && std::abs(qz) < kPruneLimit) {
          // Where p sits in its cell, in [0, 1) along each axis, and its gaps to the faces.
          const double ux = qx - static_cast<double>(c.x), uy = qy - static_cast<double>(c.y),
                       uz = qz - static_cast<double>(c.z);
          const double gy[3] = {uy * uy, 0.0, (1.0 - uy) * (1.0 - uy)};
          const double gz[3] = {uz * uz, 0.0, (1.0 - uz) * (1.0 - uz)};
          const double gx_lo = ux * ux, gx_hi = (1.0 - ux) * (1.0 - ux);
          for (int r = 0; r < k; ++r) {
            const Line& l = lines[r];
            const double yz = gy[l.dy + 1] + gz[l.dz + 1];
            if (yz > kReach2) continue;
            const std::uint32_t from = yz + gx_lo <= kReach2 ? l.at[0] : l.at[1];
            const std::uint32_t to = yz + gx_hi <= kReach2 ? l.at[3] : l.at[2];
#if defined(__SSE2__)
            if (floats()) {
              keep_close_float(s, from, to, out);
              continue;
            }
#endif
            keep_close(s, p, from, to, out);
          }
        } else {
          for (int r = 0; r < k; ++r) keep_close(s, p, lines[r].at[0], lines[r].at[3], out);
        }
        deg[s] = static_cast<std::uint32_t>(out.size() - before);
      }
    }
    out.shrink_to_fit();
  }

  // ---- edits -------------------------------------------------------------------------------

  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    Cell l, h;
    reach_cells(p, l, h);
    const Cell c = cell_of(p);  // the box is c +-1 but for a wide point
    l = {std::min(l.x, c.x - 1), std::min(l.y, c.y - 1), std::min(l.z, c.z - 1)};
    h = {std::max(h.x, c.x + 1), std::max(h.y, c.y + 1), std::max(h.z, c.z + 1)};
    for_runs_in(l, h, [&](const Range& r) {
      for (std::uint32_t t = r.begin; t < r.end; ++t)
        if (!displaced[t] && close(p, pos[t])) f(t);
    });
    for (std::int64_t z = l.z; z <= h.z; ++z)
      for (std::int64_t y = l.y; y <= h.y; ++y)
        for (std::int64_t x = l.x; x <= h.x; ++x) {
          auto it = edited_cells.find(Cell{x, y, z});
          if (it == edited_cells.end()) continue;
          for (std::uint32_t t : it->second)
            if (close(p, pos[t])) f(t);
        }
  }

  // Slot s's own list, copied from its row the first time.
  Own& own(std::uint32_t s) {
    auto [it, fresh] = overlay.try_emplace(s);
    if (fresh) {
      it->second.nb.assign(nb[s], nb[s] + deg[s]);
      if (custom()) {
        it->second.cw.assign(cw[s], cw[s] + deg[s]);
        it->second.cwi.assign(cwi[s], cwi[s] + deg[s]);
      }
    }
    return it->second;
  }
  void point(std::uint32_t s, const Own& o) {
    nb[s] = o.nb.data();
    deg[s] = static_cast<std::uint32_t>(o.nb.size());
    if (custom()) {
      cw[s] = o.cw.data();
      cwi[s] = o.cwi.data();
    }
  }
  void drop_neighbour(std::uint32_t s, std::uint32_t t) {
    Own& o = own(s);
    for (std::size_t k = 0; k < o.nb.size(); ++k)
      if (o.nb[k] == t) {
        o.nb[k] = o.nb.back();
        o.nb.pop_back();
        if (custom()) {
          o.cw[k] = o.cw.back(), o.cw.pop_back();
          o.cwi[k] = o.cwi.back(), o.cwi.pop_back();
        }
        break;
      }
    point(s, o);
  }
  void add_neighbour(std::uint32_t s, std::uint32_t t, double c_out, double c_in) {
    Own& o = own(s);
    o.nb.push_back(t);
    if (custom()) o.cw.push_back(c_out), o.cwi.push_back(c_in);
    point(s, o);
  }

  void leave_cell(std::uint32_t s) {
    if (s < built_slots && !displaced[s]) {
      displaced[s] = 1;
      return;
    }
    auto it = edited_cells.find(cell_of(pos[s]));
    auto& v = it->second;
    v.erase(std::find(v.begin(), v.end(), s));
    if (v.empty()) edited_cells.erase(it);
  }

  void unlink(std::uint32_t s) {
    for (std::uint32_t k = 0; k < deg[s]; ++k) drop_neighbour(nb[s][k], s);
    edges -= deg[s];
    Own& o = own(s);
    o.nb.clear(), o.cw.clear(), o.cwi.clear();
    point(s, o);
    leave_cell(s);
  }

  // Links slot s, now at h.position, to `near` with costs out/in computed beforehand.
  void link(std::uint32_t s, const std::vector<std::uint32_t>& near, const std::vector<double>& out,
            const std::vector<double>& in) {
    Own& o = own(s);
    o.nb = near;
    if (custom()) o.cw = out, o.cwi = in;
    point(s, o);
    for (std::size_t k = 0; k < near.size(); ++k)
      add_neighbour(near[k], s, custom() ? in[k] : 0.0, custom() ? out[k] : 0.0);
    edges += near.size();
    edited_cells[cell_of(pos[s])].push_back(s);
  }

  // Neighbours of slot s placed as h, and their costs, before anything changes (a bad cost
  // leaves the graph as it was).
  void prepare(const Handhold& h, std::uint32_t s, std::vector<std::uint32_t>& near, std::vector<double>& out,
               std::vector<double>& in, double& least, std::vector<BlockedSwing>& cut) const {
    for_each_near(h.position, [&](std::uint32_t t) {
      if (t != s) near.push_back(t);
    });
    if (has_obstacles()) {
      std::size_t m = 0;
      for (std::uint32_t t : near) {
        if (!swing_pair(h.position, pos[t])) near[m++] = t;  // a flight (issue 14)
        else if (auto b = obstacles->blocks(h, at_slot(t))) cut.push_back(*b);
        else near[m++] = t;
      }
      near.resize(m);
    }
    if (!custom()) return;
    least = bound;
    for (std::uint32_t t : near) {
      out.push_back(checked_cost(h, at_slot(t), least));
      in.push_back(checked_cost(at_slot(t), h, least));
    }
  }

  void maybe_compact() {
    const std::size_t slots = pos.size();
    const std::size_t limit = std::max<std::size_t>(4096, slots / 4);
    if (overlay.size() > limit || removed_slots + (slots - built_slots) > limit) build();
  }

  std::uint32_t pub(HandholdId id) const {
    const std::uint32_t i = index.find(id);
    if (i == kNone) throw InvalidArgument("reach graph: no handhold has id " + std::to_string(id));
    return i;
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

ReachGraph::ReachGraph(std::vector<Handhold> handholds, double max_gap, CostModel cost,
                       std::optional<SwingObstacles> obstacles)
    : ReachGraph(std::move(handholds), max_gap, std::move(cost), std::move(obstacles), std::nullopt) {}

// ---- flights (issue 14) -----------------------------------------------------------------------
namespace {
void check_flights(const Flights& f) {
  auto bad = [](const char* field, double v, const char* range) {
    char buf[240];
    std::snprintf(buf, sizeof buf, "reach graph: flights.%s is %g; it must be %s", field, v, range);
    throw InvalidArgument(buf);
  };
  if (!(f.leap_limit >= 0.0 && f.leap_limit <= kMaxLeapLimit))
    bad("leap_limit", f.leap_limit, "in [0, 50] m (at most max_gap: no flight edges)");
  if (!(f.reach > 0.0 && f.reach <= kMaxBodyLength)) bad("reach", f.reach, "in (0, 5] m");
  if (!(f.gravity >= kMinGravity && f.gravity <= kMaxGravity)) bad("gravity", f.gravity, "in [0.1, 100] m/s^2");
}
}  // namespace

Flights scene_flights(const Scene& scene) {
  Flights f;
  f.leap_limit = scene.gibbon.leap_limit;
  f.reach = scene.gibbon.arm_length;
  f.gravity = glm::length(scene.world.gravity);
  return f;
}

ReachGraph::ReachGraph(const Scene& scene, std::optional<double> max_gap, CostModel cost,
                       std::optional<SwingObstacles> obstacles, std::optional<Flights> flights)
    : ReachGraph(scene.handholds, max_gap.value_or(2.0 * scene.gibbon.arm_length), std::move(cost),
                 std::move(obstacles), std::move(flights)) {}

bool ReachGraph::has_flights() const { return impl_->flights.has_value(); }
double ReachGraph::leap_limit() const { return impl_->flights ? impl_->max_gap : max_gap(); }
const std::optional<Flights>& ReachGraph::flights() const { return impl_->flights; }
bool ReachGraph::is_flight(HandholdId a, HandholdId b) const {
  return has_edge(a, b) && !impl_->swing_pair(handhold(a).position, handhold(b).position);
}
std::size_t ReachGraph::flight_edge_count() const {
  if (!impl_->flights) return 0;
  std::size_t n = 0;
  for (std::uint32_t s = 0; s < slots_; ++s) {
    if (impl_->pub_of_slot[s] == kNone) continue;
    for (std::uint32_t t : neighbours(s))
      if (t > s && !impl_->swing_pair(pos_[s], pos_[t])) ++n;
  }
  return n;
}
// ---- end flights

ReachGraph::ReachGraph(std::vector<Handhold> handholds, double max_gap, CostModel cost,
                       std::optional<SwingObstacles> obstacles, std::optional<Flights> flights)
    : impl_(std::make_unique<Impl>()) {
  impl_->max_gap = checked_gap(max_gap);
  checked_cap(cost.min_cost_per_metre);
  if (obstacles) obstacles->check();
  // ---- flights (issue 14): the grid reaches to the leap limit and one cost joins both kinds.
  impl_->swing_gap = impl_->max_gap;
  impl_->swing_gap2 = impl_->max_gap * impl_->max_gap;
  impl_->swing_cost = cost;
  if (flights) {
    check_flights(*flights);
    if (flights->leap_limit > max_gap) {
      impl_->max_gap = flights->leap_limit;
      CostModel joined;
      joined.min_cost_per_metre = cost.min_cost_per_metre;
      joined.cost = [swing = cost.cost, fly = flights->cost, gap2 = impl_->swing_gap2, reach = flights->reach,
                     g = flights->gravity](const Handhold& a, const Handhold& b) {
        const double dx = a.position.x - b.position.x, dy = a.position.y - b.position.y,
                     dz = a.position.z - b.position.z;
        if (dx * dx + dy * dy + dz * dz <= gap2) return swing ? swing(a, b) : glm::length(a.position - b.position);
        return fly ? fly(a, b) : flight_cost(a, b, reach, g);
      };
      cost = std::move(joined);
      impl_->flights = std::move(flights);
    }
  }
  // ---- end flights
  impl_->obstacles = std::move(obstacles);
  impl_->gap2 = impl_->max_gap * impl_->max_gap;
  impl_->inv_cell = 1.0 / impl_->max_gap;
  impl_->gap_wide = impl_->max_gap * (1.0 + 1e-12);
  impl_->cost = std::move(cost);
  impl_->holds = std::move(handholds);
  impl_->build();
  bind_views();
}

void ReachGraph::bind_views() {
  const Impl& m = *impl_;
  nb_ = m.nb.data();
  deg_ = m.deg.data();
  cw_ = m.custom() ? m.cw.data() : nullptr;
  cwi_ = m.custom() ? m.cwi.data() : nullptr;
  pos_ = m.pos.data();
  slots_ = m.pos.size();
}

ReachGraph::ReachGraph(const Scene& scene, std::optional<double> max_gap, CostModel cost,
                       std::optional<SwingObstacles> obstacles)
    : ReachGraph(scene.handholds, max_gap.value_or(2.0 * scene.gibbon.arm_length), std::move(cost),
                 std::move(obstacles), std::nullopt) {}

// A copy is built anew from the handholds (its slots are its own); costs and blocked swings are
// computed again.
ReachGraph::ReachGraph(const ReachGraph& o)
    : ReachGraph(o.impl_->holds, o.impl_->swing_gap, o.impl_->swing_cost, o.impl_->obstacles, o.impl_->flights) {
  impl_->bound = std::min(impl_->bound, o.impl_->bound);
  impl_->version = o.impl_->version;
  impl_->last_edited = o.impl_->last_edited;
}
ReachGraph& ReachGraph::operator=(const ReachGraph& o) {
  if (this != &o) *this = ReachGraph(o);
  return *this;
}
ReachGraph::ReachGraph(ReachGraph&&) noexcept = default;
ReachGraph& ReachGraph::operator=(ReachGraph&&) noexcept = default;
ReachGraph::~ReachGraph() = default;

double ReachGraph::max_gap() const { return impl_->swing_gap; }
std::size_t ReachGraph::handhold_count() const { return impl_->holds.size(); }
std::size_t ReachGraph::edge_count() const { return impl_->edges; }
const std::vector<Handhold>& ReachGraph::handholds() const { return impl_->holds; }
const CostModel& ReachGraph::cost_model() const { return impl_->cost; }
double ReachGraph::min_cost_per_metre() const { return std::min(impl_->bound, impl_->cost.min_cost_per_metre); }

const std::optional<SwingObstacles>& ReachGraph::obstacles() const { return impl_->obstacles; }
std::size_t ReachGraph::blocked_count() const { return impl_->blocked.size(); }
std::vector<BlockedSwing> ReachGraph::blocked_swings() const {
  std::vector<BlockedSwing> out;
  out.reserve(impl_->blocked.size());
  for (const auto& [key, b] : impl_->blocked) out.push_back(b);
  return out;
}
const BlockedSwing* ReachGraph::blocked(HandholdId a, HandholdId b) const {
  auto it = impl_->blocked.find({std::min(a, b), std::max(a, b)});
  return it == impl_->blocked.end() ? nullptr : &it->second;
}

std::ptrdiff_t ReachGraph::index_of(HandholdId id) const {
  const std::uint32_t i = impl_->index.find(id);
  return i == kNone ? -1 : static_cast<std::ptrdiff_t>(i);
}
std::ptrdiff_t ReachGraph::slot_of(HandholdId id) const {
  const std::uint32_t i = impl_->index.find(id);
  return i == kNone ? -1 : static_cast<std::ptrdiff_t>(impl_->slot_of_pub[i]);
}
const Handhold& ReachGraph::handhold(HandholdId id) const { return impl_->holds[impl_->pub(id)]; }
const Handhold& ReachGraph::handhold_at(std::uint32_t slot) const { return impl_->at_slot(slot); }
std::uint64_t ReachGraph::layout_version() const { return impl_->layout; }

std::vector<HandholdId> ReachGraph::neighbour_ids(HandholdId id) const {
  const std::uint32_t s = impl_->slot_of_pub[impl_->pub(id)];
  std::vector<HandholdId> out;
  for (std::uint32_t t : neighbours(s)) out.push_back(impl_->at_slot(t).id);
  std::sort(out.begin(), out.end());
  return out;
}

bool ReachGraph::has_edge(HandholdId a, HandholdId b) const {
  const std::uint32_t sa = impl_->slot_of_pub[impl_->pub(a)], sb = impl_->slot_of_pub[impl_->pub(b)];
  const auto n = neighbours(sa);
  return std::find(n.begin(), n.end(), sb) != n.end();
}

double ReachGraph::cost(std::size_t from, std::size_t to) const {
  const Handhold& a = impl_->holds[from];
  const Handhold& b = impl_->holds[to];
  if (impl_->cost.is_distance()) return glm::length(a.position - b.position);
  return impl_->cost.cost(a, b);
}

void ReachGraph::move(HandholdId id, const Vec3& position) {
  Impl& m = *impl_;
  const std::uint32_t i = m.pub(id);
  m.forget_vetoes(id);
  const std::uint32_t s = m.slot_of_pub[i];
  Handhold moved = m.holds[i];
  moved.position = position;
  m.check_position(moved);
  std::vector<std::uint32_t> near;
  std::vector<double> out, in;
  std::vector<BlockedSwing> cut;
  double least = m.bound;
  m.prepare(moved, s, near, out, in, least, cut);
  m.unlink(s);
  m.forget_blocked(id);
  m.holds[i].position = position;
  m.pos[s] = position;
  m.link(s, near, out, in);
  for (const BlockedSwing& b : cut) m.note_blocked(b);
  m.bound = least;
  ++m.version;
  m.last_edited = id;
  m.maybe_compact();
  bind_views();
}

void ReachGraph::add(const Handhold& h) {
  Impl& m = *impl_;
  // What validate(Scene) asks of a handhold, so that the graph's handholds make a valid scene.
  if (h.id < 0)
    throw InvalidArgument("reach graph: handhold id " + std::to_string(h.id) + " is negative; ids must be 0 or more");
  if (!(h.radius > 0.0 && h.radius <= 1.0)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "handhold %lld: radius is %g m; it must be greater than 0 and at most 1",
                  static_cast<long long>(h.id), h.radius);
    throw InvalidArgument(buf);
  }
  if (h.branch && *h.branch < 0)
    throw InvalidArgument("handhold " + std::to_string(h.id) + ": branch is " + std::to_string(*h.branch) +
                          "; it must be 0 or more");
  m.check_position(h);
  if (m.index.find(h.id) != kNone)
    throw InvalidArgument("reach graph: handhold id " + std::to_string(h.id) + " is already used");
  if (m.pos.size() + 1 >= kNone) throw InvalidArgument("reach graph: more than 2^32 - 1 handholds");
  const auto s = static_cast<std::uint32_t>(m.pos.size());
  std::vector<std::uint32_t> near;
  std::vector<double> out, in;
  std::vector<BlockedSwing> cut;
  double least = m.bound;
  m.prepare(h, s, near, out, in, least, cut);
  const auto i = static_cast<std::uint32_t>(m.holds.size());
  m.holds.push_back(h);
  m.slot_of_pub.push_back(s);
  m.index.insert(h.id, i);
  m.pos.push_back(h.position);
  m.pub_of_slot.push_back(i);
  m.nb.push_back(nullptr);
  m.deg.push_back(0);
  m.displaced.push_back(1);
  if (m.custom()) m.cw.push_back(nullptr), m.cwi.push_back(nullptr);
  m.link(s, near, out, in);
  for (const BlockedSwing& b : cut) m.note_blocked(b);
  m.bound = least;
  ++m.version;
  m.last_edited = h.id;
  m.maybe_compact();
  bind_views();
}

void ReachGraph::remove(HandholdId id) {
  Impl& m = *impl_;
  const std::uint32_t i = m.pub(id);
  m.forget_vetoes(id);
  const std::uint32_t s = m.slot_of_pub[i];
  m.unlink(s);
  m.forget_blocked(id);
  m.overlay.erase(s);
  m.nb[s] = nullptr;
  m.deg[s] = 0;
  m.pub_of_slot[s] = kNone;
  ++m.removed_slots;
  // The last handhold takes the freed public place.
  const auto last = static_cast<std::uint32_t>(m.holds.size() - 1);
  if (i != last) {
    m.holds[i] = m.holds[last];
    m.slot_of_pub[i] = m.slot_of_pub[last];
    m.pub_of_slot[m.slot_of_pub[i]] = i;
    m.index.set(m.holds[i].id, i);
  }
  m.index.erase(id);
  m.holds.pop_back();
  m.slot_of_pub.pop_back();
  ++m.version;
  m.last_edited = id;
  m.maybe_compact();
  bind_views();
}

void ReachGraph::block(BlockedSwing why) {
  Impl& m = *impl_;
  if (why.a > why.b) std::swap(why.a, why.b);
  const std::uint32_t ia = m.pub(why.a), ib = m.pub(why.b);
  if (why.a == why.b)
    throw InvalidArgument("reach graph: block of handhold " + std::to_string(why.a) + " with itself; give two handholds");
  if (!m.obstacles) m.obstacles.emplace();  // no mesh: the vetoes alone
  m.obstacles->vetoed[{why.a, why.b}] = why;
  const std::uint32_t sa = m.slot_of_pub[ia], sb = m.slot_of_pub[ib];
  bool edge = false;
  for (std::uint32_t k = 0; k < m.deg[sa]; ++k) edge |= m.nb[sa][k] == sb;
  if (edge) {
    m.drop_neighbour(sa, sb);
    m.drop_neighbour(sb, sa);
    --m.edges;
  }
  if (auto it = m.blocked.find({why.a, why.b}); it != m.blocked.end()) it->second = why;
  else m.note_blocked(why);
  ++m.version;
  m.last_edited = -1;
  m.maybe_compact();
  bind_views();
}

std::uint64_t ReachGraph::version() const { return impl_->version; }
HandholdId ReachGraph::last_edited() const { return impl_->last_edited; }

std::vector<std::pair<HandholdId, HandholdId>> ReachGraph::edges() const {
  std::vector<std::pair<HandholdId, HandholdId>> out;
  out.reserve(impl_->edges);
  for (std::uint32_t s = 0; s < slots_; ++s) {
    if (impl_->pub_of_slot[s] == kNone) continue;
    const HandholdId a = impl_->at_slot(s).id;
    for (std::uint32_t t : neighbours(s)) {
      const HandholdId b = impl_->at_slot(t).id;
      if (a < b) out.emplace_back(a, b);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace brachiate
