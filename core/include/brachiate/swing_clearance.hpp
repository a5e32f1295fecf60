#pragma once
// Swings that clear the geometry. With an obstacle mesh, the reach graph keeps an edge only if
// the body's path through the swing between its two holds keeps a sphere of the body's radius
// clear of the mesh; the edges it drops are kept apart with what blocks them.
//
// The body's path of the swing between holds a and b: hanging one reach below a, round a on the
// arc up to the contact pose (the key-based solver's isosceles triangle: one reach from both
// holds, below the span), then round b down to hanging below b. A brachiation a -> b -> c swings
// from the contact pose of (a, b) down round b and up to that of (b, c): the second half of the
// first edge's path and the first half of the second's. So a path whose every edge is clear keeps
// the body clear through every swing, up to the difference between the solvers' arcs (one plane
// round the hold, eased sideways by the lateral corrective) and this pair of arcs through the
// bottom. The arms and legs are not tested: the sphere stands for the torso.
#include <brachiate/geometry.hpp>
#include <brachiate/scene.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace brachiate {

// The radius the clearance tests give the body: half the torso's length (shoulders to hips) or
// half the shoulder width, whichever is more. 0.15 m for the default lar gibbon.
double body_radius(const GibbonParams& gibbon);

// What blocks one swing (an edge of the reach graph within max_gap, dropped for the geometry).
struct BlockedSwing {
  HandholdId a = 0, b = 0;   // a < b
  double clearance = 0.0;    // least distance from the body's centre path to the mesh, metres
  double body_radius = 0.0;  // what the clearance had to reach
  Vec3 on_path{0.0};         // the body's centre where it comes nearest the mesh
  Vec3 on_mesh{0.0};         // the point of the mesh nearest it
  // Set when a solver's animated swing met the mesh (clear_plan), not the graph's model path:
  // the solver ("key-based", "physics", "blend 0.5"), the part that met it ("head", "body
  // sphere"), and the animation frame where it was deepest. `clearance` is then that part's gap
  // (negative: inside) and on_path its position.
  std::string solver;
  std::string part;
  std::ptrdiff_t frame = -1;
  // "the body's path between handholds 3 and 8 comes 0.04 m from the mesh (oak.obj) at
  // (1.20, 0.35, 2.10) m; the body's radius is 0.15 m"; with a solver, "the physics solver's swing
  // between handholds 3 and 8 meets oak.obj: least distance -0.03 m (head) at frame 242, at
  // (1.20, 0.35, 2.10) m"
  std::string reason(const std::string& mesh_name = "the mesh") const;
  bool by_solver() const { return !solver.empty(); }

  bool operator==(const BlockedSwing&) const = default;
};

// The body's centre path through the swing between a and b (see the top of this file): two arcs
// of `samples_per_arc` segments each, first point one reach below a, last one reach below b.
// Holds more than two reaches apart meet at the span's middle (both arms straight).
std::vector<Vec3> swing_body_path(const Vec3& a, const Vec3& b, double reach, const Vec3& down = {0, 0, -1},
                                  int samples_per_arc = 8);

// The test the reach graph runs on each edge: a mesh, the body's reach and radius, and down.
struct SwingObstacles {
  Geometry geometry;
  double reach = 0.75;               // body centre to hand, metres (GibbonParams::arm_length)
  double radius = 0.15;              // the body's, metres
  Vec3 down{0.0, 0.0, -1.0};         // unit
  int samples_per_arc = 8;           // the arcs' chords sag a little: the test adds the sag to the radius
  // Pairs blocked whatever the model path says (keyed (a, b), a < b): the swings a solver's
  // animation found meeting the mesh (clear_plan, ReachGraph::block). blocks() returns these first.
  std::map<std::pair<HandholdId, HandholdId>, BlockedSwing> vetoed;

  // The scene's gibbon (reach and body_radius()) and gravity, with this mesh. A radius >= 0 in
  // `radius_override` replaces the body's.
  static SwingObstacles for_scene(const Scene& scene, Geometry geometry, double radius_override = -1.0);

  // Throws InvalidArgument naming a reach, radius, down or sample count that cannot be used.
  void check() const;
  // Empty when the swing between a and b keeps clear; else what blocks it. A path that keeps
  // clear of the surface but runs inside a closed mesh (Geometry::inside) is blocked too, with a
  // negative clearance.
  std::optional<BlockedSwing> blocks(const Handhold& a, const Handhold& b) const;
};

}  // namespace brachiate
