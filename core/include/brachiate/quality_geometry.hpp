#pragma once
// The motion-quality report against the scene's mesh: how near an animation's body comes to the
// trees, per swing and for the whole clip, and how many frames it spends inside them.
//
// Two bodies are measured. The body sphere is the reach graph's model (its centre at the Hips
// joint, body_radius() of the gibbon): an edge the graph keeps has its model path clear, and
// this says whether the solver's actual path is too. The rig is the body mesh's trunk, neck,
// head and legs as capsules along the posed bones, each as thick as the body mesh's part. The
// arms are reported apart: the hands close round branches by design (a hand is never measured)
// and the forearm next to a hand crosses its branch, so the hold_zone of forearm beside each
// hand is left out; the rest of the arms (upper arms, the elbow end of the forearms) is measured.
#include <brachiate/animation.hpp>
#include <brachiate/geometry.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace brachiate {

struct MeshClearanceOptions {
  double body_radius = -1.0;  // m; < 0: body_radius(the animation's gibbon), the reach graph's
  double hold_zone = 0.18;    // m of forearm beside each hand left out, at a 0.75 m reach (scaled
                              // by the reach): a hand on top of a 15 cm branch and the forearm's
                              // own thickness
};

// One swing's frames (or the whole clip's, the hang at the goal included).
struct MeshClearance {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  std::size_t swing = 0;        // index; for the whole clip the number of swings
  std::size_t first_frame = 0;  // the frames measured: [first_frame, end_frame)
  std::size_t end_frame = 0;
  // The body sphere: its centre's least distance to the mesh (signed: negative with the centre
  // inside a closed mesh), that frame, and the frames where it is below the body radius (the
  // sphere meets the mesh).
  double body_distance = kNone;
  std::size_t body_frame = 0;
  int body_penetrations = 0;
  // The rig's trunk, neck, head and legs: the least gap between a part's surface and the mesh
  // (negative: that deep inside it; a part wholly inside a closed mesh, by the inside test, is as
  // deep as its distance to the wall plus its radius), the part ("torso", "head", "left thigh", ...), its frame, and
  // the frames where any part meets the mesh.
  double rig_gap = kNone;
  std::string rig_part;
  std::size_t rig_frame = 0;
  int rig_penetrations = 0;
  // The same for the arms away from the hands ("left upper arm", "right forearm").
  double arm_gap = kNone;
  std::string arm_part;
  std::size_t arm_frame = 0;
  int arm_penetrations = 0;
  // The body sphere and the rig keep outside the mesh at every frame (the arms are not counted).
  bool ok() const { return body_penetrations == 0 && rig_penetrations == 0; }
};

struct MeshClearanceReport {
  double body_radius = 0.0;  // m, what the body sphere had
  double hold_zone = 0.0;    // m of forearm left out beside each hand (scaled)
  std::vector<MeshClearance> swings;
  MeshClearance total;
  bool ok() const { return total.ok(); }
  std::string summary() const;  // a few lines for a terminal
};

// Measures every frame of the animation against the mesh (frames belong to the swing running at
// their time, as in quality()). An empty mesh gives infinite distances and no penetrations.
// Throws InvalidArgument for a NaN or infinite radius or hold zone, or a negative hold zone.
MeshClearanceReport mesh_clearance(const Animation& animation, const Geometry& geometry,
                                   const MeshClearanceOptions& options = {});

}  // namespace brachiate
