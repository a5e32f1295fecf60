#pragma once
// Shortest brachiation path through the reach graph: Dijkstra (the paper) or A*.
#include <brachiate/gait.hpp>
#include <brachiate/reach_graph.hpp>
#include <brachiate/sampling.hpp>
#include <brachiate/scene.hpp>

#include <optional>
#include <string>
#include <vector>

namespace brachiate {

enum class Algorithm { Dijkstra, AStar };

struct Path {
  std::vector<HandholdId> handholds;  // start first, goal last
  std::vector<Vec3> positions;        // of those handholds
  double length = 0.0;                // total cost (metres with the distance cost)
  // ---- flight (issue 14): the gait of each swing (swing_count() entries): Ricochetal over a
  // flight edge, and over every edge with PlanOptions::gait Ricochetal.
  std::vector<Gait> gaits;
  std::size_t flight_count() const;
  // ---- end flight
  std::size_t swing_count() const { return handholds.empty() ? 0 : handholds.size() - 1; }
};

// Why there is no path: how far the start's reachable set got towards the goal.
struct NoPath {
  HandholdId start = 0;
  HandholdId goal = 0;
  std::size_t reachable_count = 0;   // handholds reachable from the start, the start included
  HandholdId closest_reachable = 0;  // the reachable handhold nearest to the goal
  double gap = 0.0;                  // its distance to the goal, metres
  double max_gap = 0.0;
  // With obstacles: the swings within max_gap out of the reachable set that the geometry blocks
  // (none: the geometry is not what stops the path), and of those the one whose far end lies
  // nearest the goal.
  std::size_t blocked_swings = 0;
  std::optional<BlockedSwing> nearest_blocked;
  std::string mesh;  // the mesh's name (Geometry::source()), for the message
  // ---- flight (issue 14): the leap the goal needs: the longest hop of the path whose longest
  // hop is least (scenes up to 3,000 handholds; larger ones: the shortest gap between the
  // reachable set and the handholds the goal is reachable from), its ends (0, -1: not measured),
  // and the graph's leap limit (0: planned without flights).
  double leap = 0.0;
  HandholdId leap_from = -1, leap_to = -1;
  double leap_limit = 0.0;
  // ---- end flight
  std::string message() const;  // "no path: goal 57 is 2.31 m from ..."
};

struct PlanResult {
  std::optional<Path> path;
  NoPath no_path;  // meaningful when !path
  std::size_t expanded = 0;  // nodes the search settled
  bool ok() const { return path.has_value(); }
};

struct PlanOptions {
  Algorithm algorithm = Algorithm::AStar;
  // ---- flight (issue 14): Continuous plans swings only (as before flights). Auto and
  // Ricochetal add flight edges up to scene.gibbon.leap_limit (plan(Scene)); Ricochetal also
  // flies every swing within two reaches. With a graph given, its edges decide.
  Gait gait = Gait::Continuous;
  // ---- end flight
};

// Throws InvalidArgument when start or goal is not in the graph.
PlanResult plan(const ReachGraph& graph, HandholdId start, HandholdId goal,
                const PlanOptions& options = {});
// Builds the graph (max_gap 2 x arm length) and plans from scene.start to scene.goal.
PlanResult plan(const Scene& scene, const PlanOptions& options = {});

struct RegenerateResult {
  Scene scene;             // the last scene sampled
  PlanResult result;       // its plan
  std::uint64_t seed = 0;  // the seed that gave `scene`
  int attempts = 0;        // scenes sampled
  bool ok() const { return result.ok(); }
};

// Samples with params.seed, params.seed + 1, ... until a path exists or `max_attempts` scenes
// were tried (the paper advises regenerating when sampling left no path).
RegenerateResult sample_until_path(const SamplingParams& params, const GibbonParams& gibbon = {},
                                   int max_attempts = 10, const PlanOptions& options = {});

}  // namespace brachiate
