#pragma once
// The reach graph: an edge between every two handholds at most `max_gap` apart.
// Built on a uniform hash grid of cell max_gap, so a neighbour query reads 27 cells; it edits in
// place when one handhold moves, appears or goes (the editor drags handholds).
#include <brachiate/scene.hpp>
#include <brachiate/swing_clearance.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace brachiate {

// Cost of the swing between two handholds. The graph evaluates a custom cost once for each
// direction of every edge when it builds or edits, refuses one that is negative or not finite,
// and keeps the least cost per metre over its edges: the bound that keeps A* exact for any cost.
struct CostModel {
  using Fn = std::function<double(const Handhold& from, const Handhold& to)>;
  Fn cost;  // empty: distance
  // A cap on that bound (A* uses the lesser of the two; 0 makes A* search as Dijkstra does). It
  // can only make A* more cautious, never inexact. Infinity: no cap. NaN or negative: refused.
  double min_cost_per_metre = std::numeric_limits<double>::infinity();
  bool is_distance() const { return !cost; }
};

// ---- flights (issue 14) ----------------------------------------------------------------------
// Flight edges: pairs farther apart than max_gap (two reaches) and at most leap_limit, which a
// ricochetal swing crosses by letting go and flying (flight.hpp). Their cost is `cost` (empty:
// flight_cost(), the distance plus the height a fall takes to reach the flight's release speed),
// weighed by the searches against the swing edges' cost; edits keep them up to date as they keep
// the swing edges. The geometry's obstacles test swing edges only.
struct Flights {
  double leap_limit = 3.0;  // m; GibbonParams::leap_limit
  double reach = 0.75;      // m, body centre to hand (GibbonParams::arm_length)
  double gravity = 9.81;    // m/s^2
  CostModel::Fn cost;       // empty: flight_cost(a, b, reach, gravity)
};
// The flight edges of a scene: leap_limit from scene.gibbon, gravity from scene.world.
Flights scene_flights(const Scene& scene);
// ---- end flights ------------------------------------------------------------------------------

class ReachGraph {
 public:
  // No max_gap: 2 x scene.gibbon.arm_length. A max_gap that is not a positive finite distance,
  // a handhold coordinate beyond 2^50 max gaps from the origin (where doubles no longer tell
  // the grid's cells apart) and a bad cost are refused with InvalidArgument.
  // With `obstacles` (a mesh), a pair within max_gap whose swing does not keep the body clear of
  // the mesh is no edge: it is kept among blocked_swings() with what blocks it, and edits keep
  // that list up to date as they keep the edges.
  explicit ReachGraph(const Scene& scene, std::optional<double> max_gap = std::nullopt, CostModel cost = {},
                      std::optional<SwingObstacles> obstacles = std::nullopt);
  ReachGraph(std::vector<Handhold> handholds, double max_gap, CostModel cost = {},
             std::optional<SwingObstacles> obstacles = std::nullopt);
  // ---- flights (issue 14): with `flights`, the pairs within (max_gap, leap_limit] are edges
  // too. A leap_limit that is NaN, negative or over kMaxLeapLimit, or a bad reach or gravity, is
  // refused with InvalidArgument; one at or under max_gap gives no flight edges.
  ReachGraph(const Scene& scene, std::optional<double> max_gap, CostModel cost,
             std::optional<SwingObstacles> obstacles, std::optional<Flights> flights);
  ReachGraph(std::vector<Handhold> handholds, double max_gap, CostModel cost,
             std::optional<SwingObstacles> obstacles, std::optional<Flights> flights);
  bool has_flights() const;
  double leap_limit() const;  // max_gap() without flights
  const std::optional<Flights>& flights() const;
  // An edge longer than max_gap(): a flight. Costs read from costs_out()/costs_in() (a graph
  // with flights always has them), the swing edges' from `cost` as without flights.
  bool is_flight(HandholdId a, HandholdId b) const;
  std::size_t flight_edge_count() const;  // undirected flight edges, counted
  // ---- end flights
  ReachGraph(const ReachGraph&);
  ReachGraph& operator=(const ReachGraph&);
  ReachGraph(ReachGraph&&) noexcept;
  ReachGraph& operator=(ReachGraph&&) noexcept;
  ~ReachGraph();

  double max_gap() const;
  std::size_t handhold_count() const;
  std::size_t edge_count() const;  // undirected edges

  const std::vector<Handhold>& handholds() const;  // in the order given; order changes on remove
  std::ptrdiff_t index_of(HandholdId id) const;     // into handholds(), -1 when absent
  const Handhold& handhold(HandholdId id) const;    // throws InvalidArgument

  // The searches' view. Handholds are numbered by "slot", in the order of the grid's cells, so
  // that neighbours sit near each other in memory; neighbour lists are compressed rows, with a
  // custom cost computed once for each entry (both directions). Slots of removed handholds stay
  // empty until the graph compacts itself, which renumbers the slots and changes layout_version().
  // Inline: the planners call these for every settled handhold.
  std::size_t slot_count() const { return slots_; }
  std::span<const std::uint32_t> neighbours(std::uint32_t slot) const { return {nb_[slot], deg_[slot]}; }
  // Costs along neighbours(slot): out of the slot (to each neighbour) and into it (from each);
  // nullptr with the distance cost, which the planners compute from positions().
  const double* costs_out(std::uint32_t slot) const { return cw_ ? cw_[slot] : nullptr; }
  const double* costs_in(std::uint32_t slot) const { return cwi_ ? cwi_[slot] : nullptr; }
  std::span<const Vec3> positions() const { return {pos_, slots_}; }  // by slot
  // A hint that a search will soon read neighbours(slot): the row's first cache line is fetched
  // ahead (a row is a random place in memory to a search, and its first read is a cache miss).
  void prefetch_row([[maybe_unused]] std::uint32_t slot) const {
#if defined(__GNUC__)
    __builtin_prefetch(nb_[slot]);
#endif
  }
  std::ptrdiff_t slot_of(HandholdId id) const;                        // -1 when absent
  const Handhold& handhold_at(std::uint32_t slot) const;
  std::uint64_t layout_version() const;

  std::vector<HandholdId> neighbour_ids(HandholdId id) const;
  bool has_edge(HandholdId a, HandholdId b) const;
  double cost(std::size_t from_index, std::size_t to_index) const;  // indices into handholds()
  const CostModel& cost_model() const;
  // The lower bound of cost / distance over every edge (1 for the distance cost), capped by
  // cost_model().min_cost_per_metre; A*'s heuristic is this times the distance to the goal.
  // Edits lower it when a new edge is cheaper and leave it when one goes (still a bound).
  double min_cost_per_metre() const;

  const std::optional<SwingObstacles>& obstacles() const;
  // The pairs within max_gap that the geometry blocks, sorted by (a, b), a < b.
  std::vector<BlockedSwing> blocked_swings() const;
  std::size_t blocked_count() const;
  const BlockedSwing* blocked(HandholdId a, HandholdId b) const;  // nullptr when the pair is not blocked
  // Blocks the pair (why.a, why.b) whatever the model path says: its edge goes (if it is one) and
  // `why` joins blocked_swings(). clear_plan blocks the swings a solver's animation found meeting
  // the mesh. The block is kept in obstacles()->vetoed (a graph without obstacles gets some, with
  // no mesh), so copies and rebuilds keep it, until either handhold moves or goes. Counts as an
  // edit (version()) of no one handhold (last_edited() -1). Throws InvalidArgument for an
  // unknown handhold or a == b.
  void block(BlockedSwing why);

  // Edits, each touching only the cells and edges near the handhold (and, with a custom cost,
  // calling it for the new edges before anything changes: a bad cost leaves the graph as it was).
  void move(HandholdId id, const Vec3& position);
  void add(const Handhold& handhold);  // throws InvalidArgument for a duplicate id or NaN
  void remove(HandholdId id);          // throws InvalidArgument for an unknown id

  // Counts edits; with last_edited() it lets a Replanner tell which handhold changed.
  std::uint64_t version() const;
  HandholdId last_edited() const;  // the handhold of the latest move/add/remove, -1 if none

  // All undirected edges as (id, id) pairs with the smaller id first, sorted.
  std::vector<std::pair<HandholdId, HandholdId>> edges() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // Views into impl_ (whose address survives moves of the ReachGraph), renewed by every edit.
  const std::uint32_t* const* nb_ = nullptr;
  const std::uint32_t* deg_ = nullptr;
  const double* const* cw_ = nullptr;
  const double* const* cwi_ = nullptr;
  const Vec3* pos_ = nullptr;
  std::size_t slots_ = 0;
  void bind_views();
};

}  // namespace brachiate
