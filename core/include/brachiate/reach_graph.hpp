#pragma once
// The reach graph: an edge between every two handholds at most `max_gap` apart.
// Built on a uniform hash grid of cell max_gap, so a neighbour query reads 27 cells; it edits in
// place when one handhold moves, appears or goes (the editor drags handholds).
#include <brachiate/scene.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace brachiate {

// Cost of the swing between two handholds. `min_cost_per_metre` is a lower bound of
// cost / distance; A* uses it to stay exact (leave 0 if no bound is known).
struct CostModel {
  std::function<double(const Handhold& from, const Handhold& to)> cost;  // empty: distance
  double min_cost_per_metre = 1.0;
  bool is_distance() const { return !cost; }
};

class ReachGraph {
 public:
  // max_gap <= 0 means 2 x scene.gibbon.arm_length.
  explicit ReachGraph(const Scene& scene, double max_gap = 0.0, CostModel cost = {});
  ReachGraph(std::vector<Handhold> handholds, double max_gap, CostModel cost = {});
  ReachGraph(const ReachGraph&);
  ReachGraph& operator=(const ReachGraph&);
  ReachGraph(ReachGraph&&) noexcept;
  ReachGraph& operator=(ReachGraph&&) noexcept;
  ~ReachGraph();

  double max_gap() const;
  std::size_t handhold_count() const;
  std::size_t edge_count() const;  // undirected edges

  const std::vector<Handhold>& handholds() const;  // dense; order changes on remove
  std::ptrdiff_t index_of(HandholdId id) const;     // -1 when absent
  const Handhold& handhold(HandholdId id) const;    // throws InvalidArgument
  // Neighbour indices (into handholds()) of the handhold at `index`, in no set order. Inline:
  // the planners call it for every settled handhold.
  std::span<const std::uint32_t> neighbours(std::size_t index) const { return (*adj_)[index]; }
  // Handhold positions by index, packed (the planners' hot loop reads these).
  std::span<const Vec3> positions() const { return *pos_; }
  std::vector<HandholdId> neighbour_ids(HandholdId id) const;
  bool has_edge(HandholdId a, HandholdId b) const;
  double cost(std::size_t from_index, std::size_t to_index) const;
  const CostModel& cost_model() const;

  // Edits, each touching only the cells and edges near the handhold.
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
  // Views into impl_, whose address survives moves of the ReachGraph.
  const std::vector<std::vector<std::uint32_t>>* adj_ = nullptr;
  const std::vector<Vec3>* pos_ = nullptr;
  void bind_views();
};

}  // namespace brachiate
