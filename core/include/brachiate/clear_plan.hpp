#pragma once
// Plans whose swings, as a solver animates them, keep the body clear of the mesh.
//
// The obstacle-aware reach graph (swing_clearance.hpp) keeps a swing if a model of the body's
// path, a sphere round two arcs through the contact poses, keeps clear. The solvers' bodies do not
// follow that model exactly: the head and shoulders lean out of it, the physics body overshoots
// and the rig is larger than the sphere at its ends. clear_plan closes the gap with the solver
// itself: it plans, animates the path, measures mesh_clearance() swing by swing, blocks in the
// graph (ReachGraph::block) the edge of each swing whose body meets the mesh, with the reason,
// and plans again, until the path's animation is clear or no path remains (the NoPath then
// counts those blocks among the swings the geometry blocks).
//
// What "the body" is: the body sphere of the graph's model, the rig's trunk, neck, head, shoulders
// and legs (MeshClearance::ok()), and the arms (upper arms and forearms) but for the hands and the
// hold_zone (0.18 m) of forearm beside each hand: a hand closes round its branch and the forearm
// beside it crosses the branch's section, by design. The upper arms are not excused: on the
// bundled forest they met other branches than the held one (8-25 cm from its axis), a fork or a
// twig beside the hold, which a gibbon's arm goes round. ClearPlanOptions::arms = false leaves
// the arms out as MeshClearance::ok() does.
//
// Which edge a swing blames: swing i hangs from path[i], from the contact pose with path[i-1]
// down and up to the contact with path[i+1]. Its first half is the second half of the edge
// (path[i-1], path[i])'s swing, its second half the first half of (path[i], path[i+1])'s (as the
// graph's model splits them), so a frame inside the mesh in the first half of the swing blocks
// the edge it came in by, one in the second half the edge it goes out by.
#include <brachiate/animation.hpp>
#include <brachiate/geometry.hpp>
#include <brachiate/planner.hpp>
#include <brachiate/quality_geometry.hpp>
#include <brachiate/reach_graph.hpp>
#include <brachiate/solver.hpp>

#include <string>
#include <vector>

namespace brachiate {

struct ClearPlanOptions {
  PlanOptions plan;
  AnimateOptions animate;
  MeshClearanceOptions clearance;
  bool arms = true;     // the upper arms and the elbow ends of the forearms must clear it too
  int max_rounds = 64;  // plans made at most (1 to 10000); the last one's path may still meet it
};

struct ClearPlanResult {
  PlanResult result;                   // the last plan: its path, or why there is none
  Animation animation;                 // that path animated (empty without a path)
  MeshClearanceReport clearance;       // of that animation
  std::vector<BlockedSwing> blocked;   // the edges this call blocked, in the order found
  int rounds = 0;                      // plans made
  bool arms = false;                   // as asked
  // A path whose animation keeps the body (and the arms, if asked) outside the mesh.
  bool clear() const;
  bool ok() const { return result.ok() && clear(); }
  std::string summary() const;  // a few lines for a terminal
};

// The edges to block for the swings of `animation` (of `path`) whose body meets the mesh by
// `report` (its mesh_clearance), each blamed as the top of this file says, with the solver's name
// ("blend" at weight 0 or 1 named "keyframe" or "physics", else "blend 0.5"); empty when every
// swing keeps clear. What clear_plan blocks each round, and the editor's document after a plan.
std::vector<BlockedSwing> swings_meeting_mesh(const Path& path, const Animation& animation,
                                              const MeshClearanceReport& report, const Geometry& geometry,
                                              const std::string& solver_name, bool arms = true);

// Plans from start to goal in `graph` (which keeps the blocks made: a later plan on it avoids
// them), animating with `solver` on `scene` (its handholds those of the graph) and measuring
// against `geometry`. Throws InvalidArgument for a start or goal not in the graph, a bad option,
// or a max_rounds outside 1-10000.
ClearPlanResult clear_plan(ReachGraph& graph, const Scene& scene, HandholdId start, HandholdId goal,
                           const Geometry& geometry, const SwingSolver& solver, const ClearPlanOptions& options = {});
// Builds the scene's obstacle-aware graph (SwingObstacles::for_scene with this mesh) and plans
// from scene.start to scene.goal.
ClearPlanResult clear_plan(const Scene& scene, const Geometry& geometry, const SwingSolver& solver,
                           const ClearPlanOptions& options = {});

}  // namespace brachiate
