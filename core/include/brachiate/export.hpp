#pragma once
// Exporters for an Animation. Every file is written atomically (the old file survives a failure).
#include <brachiate/animation.hpp>

#include <filesystem>
#include <vector>

namespace brachiate {

class Geometry;
struct Branch;

struct GltfOptions {
  bool handholds = true;   // static spheres at the scene's handholds (needs a scene)
  bool path_only = false;  // only the handholds the animation visits
  // true: one mesh skinned to the joints (for DCC tools). false: each part its own mesh, a child
  // of its joint's node, moved by the node animation alone (for viewers without skinning).
  bool skinned = true;
  // --- branch mesh (issue 16) ---
  // The scene's mesh (trees, a set) as bark in node "Branches". With compliant holds (and a scene)
  // it is skinned: near each hold that moves the branch bends with it (branch_bend, compliance.hpp),
  // a joint "Branch_<id>" under "Branches" following the hold's track. nullptr: no mesh.
  const Geometry* geometry = nullptr;
  // The mesh's branch centre lines (generate_forest's, skeleton_branches') the holds' branch ids
  // name; without them each hold bends a straight branch along its direction.
  const std::vector<Branch>* branches = nullptr;
  // --- end branch mesh
};

// glTF 2.0, binary (.glb) or JSON with an embedded buffer (.gltf), by the file's extension.
// Y up, metres. A joint hierarchy animated by rotation channels (and the root's translation), a
// skin over it and simple part meshes.
void export_gltf(const Animation& animation, const std::filesystem::path& file,
                 const Scene* scene = nullptr, const GltfOptions& options = {});

// BVH: Y up, centimetres, rotation channels Z X Y, Euler angles unwrapped frame to frame.
void export_bvh(const Animation& animation, const std::filesystem::path& file);

// Joint world positions per frame (Z up, metres, the core's frame): one row per frame.
void export_csv(const Animation& animation, const std::filesystem::path& file);
// The same as JSON, with joint names and parents, contact events and per-swing diagnostics.
void export_json(const Animation& animation, const std::filesystem::path& file);

// --- compliant holds (issue 16): the same files with the scene's compliant holds animated too
// (hold_tracks, compliance.hpp). BVH: one extra ROOT "Handhold_<id>" per compliant hold, with
// position channels only (absolute, Y up, cm); CSV: columns hold_<id>.x/.y/.z after the contacts;
// JSON: a "holds" list of {id, rest, positions}. A scene without compliant holds writes exactly the
// file the functions above write. export_gltf gives each compliant hold its own animated node.
void export_bvh_with_holds(const Animation& animation, const Scene& scene, const std::filesystem::path& file);
void export_csv_with_holds(const Animation& animation, const Scene& scene, const std::filesystem::path& file);
void export_json_with_holds(const Animation& animation, const Scene& scene, const std::filesystem::path& file);

// Local joint rotations of a frame in the exporters' Y-up frame: parent^-1 x joint; for the root
// its world rotation. Exposed for readers that check exports.
std::array<Quat, kJointCount> local_rotations_y_up(const RigPose& pose);
Vec3 to_y_up(const Vec3& z_up);  // (x, y, z) -> (x, z, -y)

}  // namespace brachiate
