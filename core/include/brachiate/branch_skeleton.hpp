#pragma once
// Branch centre lines and radii from an arbitrary closed mesh: the mean curvature flow skeleton
// (Tagliasacchi, Alhashim, Olson, Zhang, "Mean Curvature Skeletons", SGP 2012) of each connected
// part, split into branches between its forks and tips.
#include <brachiate/error.hpp>
#include <brachiate/forest.hpp>
#include <brachiate/geometry.hpp>

#include <cstddef>
#include <functional>
#include <vector>

namespace brachiate {

struct SkeletonParams {
  // The flow's two trade-offs (the method's w_H and w_M): higher quality_speed slows the flow and
  // keeps the mesh better shaped; higher medially_centered pulls the skeleton to the medial axis.
  double quality_speed_tradeoff = 0.1;
  double medially_centered_speed_tradeoff = 0.2;
  // A part with more triangles is refused: the flow solves a sparse system of the part's size on
  // each step, and its time grows faster than the part (docs/benchmarks.md, section 10).
  std::size_t max_triangles_per_part = 200000;
  // Branches shorter than this (m) that end in a tip are dropped: the flow leaves short spurs at
  // the caps of tubes and at sharp corners.
  double min_tip_branch_length = 0.0;
  // Called before each step of the flow with the fraction of the mesh's triangles whose parts are
  // done (0 to 1; 1 once, at the end); returning false stops the flow and skeleton_branches throws
  // SkeletonCancelled. For an editor's progress bar and Cancel button; empty: runs to the end.
  std::function<bool(double done)> progress;
};

// What skeleton_branches throws when SkeletonParams::progress asked it to stop.
class SkeletonCancelled : public Error {
 public:
  SkeletonCancelled() : Error("skeleton_branches: cancelled") {}
};

// The branches of every connected part of `mesh`: each a chain of skeleton points between two
// forks, or a fork and a tip, ordered from its lower end (base) to its upper end (tip) and, from a
// fork to a tip, fork first. The radius at a point is the mean distance from it to the surface
// points the flow collapsed onto it. Branch::tree numbers the connected part. Throws
// InvalidArgument for an open or empty mesh, a part above max_triangles_per_part, or bad params.
// Not bit-reproducible: the flow's implementation orders its edge collapses by handle address, so the skeleton's
// points move with the process's heap layout (on test cylinders single radii by -11% to +5%, the
// median radius of a branch by 0.5%). The generator's branches are exact and reproducible.
std::vector<Branch> skeleton_branches(const Geometry& mesh, const SkeletonParams& params = {});

}  // namespace brachiate
