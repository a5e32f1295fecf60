#pragma once
// Handholds from the scene's mesh (Edit > Handholds from Geometry) and handholds kept on a branch
// while dragged (View > Snap to Branches). The branches come from the core's mean curvature flow
// skeleton (skeleton_branches), the handholds from its sampler (sample_handholds): these are the
// plain functions the editor runs on a worker thread and applies as one undoable edit.
#include <brachiate/branch_skeleton.hpp>
#include <brachiate/forest.hpp>
#include <brachiate/geometry.hpp>
#include <brachiate/scene.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace brachiate::editor {

struct BranchHoldsRequest {
  HandholdSamplingParams sampling;  // spacing, graspable radius range, seed: the core's defaults
  bool replace = true;              // false: added beside the scene's handholds (start and goal kept)
};

struct BranchHolds {
  Scene scene;                      // the scene with the new handholds (its path cleared)
  std::vector<Branch> branches;     // the mesh's branches as found (Add shifts the new holds' branch ids)
  std::size_t added = 0;            // handholds placed
};

// The mesh's branches (skeleton_branches), `progress` asked between the flow's steps; throws
// SkeletonCancelled when it returns false, InvalidArgument for an empty or open mesh.
std::vector<Branch> find_branches(const Geometry& mesh, const std::function<bool(double)>& progress);

// Handholds sampled on `branches` (sample_handholds) on top of `mesh`. Replace: the scene's
// handholds are replaced, its start the westmost and its goal the eastmost (as
// place_handholds_on_branches). Add: new ids, and branch ids after the scene's, handholds nearer
// than the sampling's min_separation to one the scene has left out. Throws InvalidArgument when
// none (replace: fewer than two) are found, saying what to widen.
BranchHolds place_on_branches(const Scene& scene, const Geometry& mesh, std::vector<Branch> branches,
                              const BranchHoldsRequest& request);

// `h` moved to the top of the branch nearest `p`: the nearest centre line point, raised
// perpendicular to the branch past its surface and brought down onto the mesh's closest point (as
// the sampler places them), with that branch's id, direction and radius. Without branches, `p`'s
// closest point on the mesh (direction and radius kept). Nothing when the mesh is empty.
std::optional<Handhold> on_branch(const Handhold& h, const Vec3& p, const std::vector<Branch>& branches,
                                  const Geometry& mesh);

}  // namespace brachiate::editor
