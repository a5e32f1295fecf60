#pragma once
// The gibbon's body: one continuous, closed, skinned triangle mesh (torso, head, arms with hook
// hands, tucked legs) built from the rig's proportions. The exporters write it with its skin and
// the view draws it skinned by skin(), so the editor shows what a DCC tool imports.
//
// How it is built: the body is an implicit surface, a smooth union of round cones and ellipsoids
// laid along the rig's bones in its rest pose (T-pose, body frame, Z up, the gibbon facing +Y),
// meshed by marching tetrahedra on a regular grid. Marching tetrahedra on one consistent
// tetrahedralisation of the grid gives a closed 2-manifold by construction (every edge shared by
// two triangles), with no ambiguous cases; normals are the field's gradient. Each vertex takes
// up to four joints, weighted smoothly by how close it lies to each joint's parts of the body.
#include <brachiate/rig.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace brachiate {

struct BodyMesh {
  std::vector<Vec3> positions;                          // rest pose, body frame, metres
  std::vector<Vec3> normals;                            // unit, outwards
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<std::array<std::uint16_t, 4>> joints;     // Joint indices, heaviest first
  std::vector<std::array<float, 4>> weights;            // sum to 1 (float); unused slots 0
  // The farthest any vertex lies from the rest skeleton's bones (segments parent -> joint).
  double body_radius = 0.0;
};

struct BodyMeshOptions {
  double resolution = 0.006;  // grid spacing, metres, for a 0.75 m reach (scaled with the reach)
};

// The mesh for a rig (the same parameters give the same mesh; recent ones are cached).
BodyMesh make_body_mesh(const Rig& rig, const BodyMeshOptions& options = {});

struct SkinnedMesh {
  std::vector<Vec3> positions;  // world
  std::vector<Vec3> normals;    // world, unit
};

// Linear blend skinning on the CPU: each vertex follows its joints from the rest pose to `pose`,
// exactly as a glTF viewer skins the exported mesh.
SkinnedMesh skin(const BodyMesh& mesh, const Rig& rig, const RigPose& pose);
// The same into `out`, reusing its storage (a view redrawing every frame allocates nothing).
void skin(const BodyMesh& mesh, const Rig& rig, const RigPose& pose, SkinnedMesh& out);

// The rig's rest pose (T-pose at the origin, every rotation identity): the mesh's bind pose.
RigPose rest_pose(const Rig& rig);

// Distance from p to the nearest bone (segment from a joint's parent to the joint) of `pose`.
double distance_to_skeleton(const RigPose& pose, const Vec3& p);

}  // namespace brachiate
