#pragma once
// Exact re-planning while the artist drags one handhold.
#include <brachiate/planner.hpp>

#include <memory>

namespace brachiate {

// Keeps the distances from the start and from the goal of a full search. While, since then,
// only one handhold has moved (any number of times), a re-plan needs two short searches
// through the moved handhold, guided by those distances, instead of a search of the whole
// graph. Lengths are always those of plan(); anything else (another handhold edited, a handhold
// removed, start or goal moved, a custom cost model) falls back to a full search.
class Replanner {
 public:
  Replanner(HandholdId start, HandholdId goal);
  Replanner(Replanner&&) noexcept;
  Replanner& operator=(Replanner&&) noexcept;
  ~Replanner();

  // Full search; rebuilds the caches.
  PlanResult plan(const ReachGraph& graph);
  // Call after each edit of the graph, naming the handhold that changed.
  PlanResult replan(const ReachGraph& graph, HandholdId changed);

  bool last_was_fast() const;        // the last call took the fast path
  std::size_t last_expanded() const;  // nodes the last call settled

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace brachiate
