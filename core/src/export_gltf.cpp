// glTF 2.0 export through tinygltf (no image support needed: the materials are plain colours).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <brachiate/body_mesh.hpp>
#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>
#include <brachiate/export.hpp>
#include <brachiate/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "atomic_file.hpp"
#include "export_gait.hpp"

namespace brachiate {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Mesh {
  std::vector<float> positions, normals, weights;
  std::vector<std::uint16_t> joints;
  std::vector<std::uint32_t> indices;
};

// An ellipsoid from a to b (radius r across), all of it bound to joint `joint`.
void add_ellipsoid(Mesh& m, const Vec3& a, const Vec3& b, double r, int joint, int rings = 8, int segments = 12) {
  const Vec3 centre = 0.5 * (a + b);
  Vec3 axis = b - a;
  const double half = 0.5 * glm::length(axis) + r;
  axis = glm::length(axis) > 1e-9 ? glm::normalize(axis) : Vec3{0, 1, 0};
  const Vec3 u = glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 0, 1}));
  const Vec3 v = glm::cross(axis, u);
  const auto base = static_cast<std::uint32_t>(m.positions.size() / 3);
  for (int i = 0; i <= rings; ++i) {
    const double th = kPi * i / rings;
    for (int k = 0; k <= segments; ++k) {
      const double ph = 2 * kPi * k / segments;
      const Vec3 dir = std::cos(th) * axis + std::sin(th) * (std::cos(ph) * u + std::sin(ph) * v);
      const Vec3 p = centre + half * std::cos(th) * axis + r * std::sin(th) * (std::cos(ph) * u + std::sin(ph) * v);
      const Vec3 n = glm::normalize(Vec3{glm::dot(dir, u) / r, glm::dot(dir, v) / r, glm::dot(dir, axis) / half});
      const Vec3 nw = glm::normalize(n.x * u + n.y * v + n.z * axis);
      for (int c = 0; c < 3; ++c) {
        m.positions.push_back(static_cast<float>(p[c]));
        m.normals.push_back(static_cast<float>(nw[c]));
      }
      m.joints.insert(m.joints.end(), {static_cast<std::uint16_t>(joint), 0, 0, 0});
      m.weights.insert(m.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < segments; ++k) {
      const std::uint32_t p0 = base + static_cast<std::uint32_t>(i * (segments + 1) + k);
      const std::uint32_t p1 = p0 + static_cast<std::uint32_t>(segments + 1);
      m.indices.insert(m.indices.end(), {p0, p1, p0 + 1, p0 + 1, p1, p1 + 1});
    }
}

class Builder {
 public:
  tinygltf::Model model;
  std::vector<unsigned char>& data() { return model.buffers[0].data; }

  Builder() { model.buffers.emplace_back(); model.asset.version = "2.0"; model.asset.generator = "brachiate"; }

  int view(const void* bytes, std::size_t size, int target = 0) {
    auto& d = data();
    while (d.size() % 4) d.push_back(0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = d.size();
    bv.byteLength = size;
    if (target) bv.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    d.insert(d.end(), p, p + size);
    model.bufferViews.push_back(bv);
    return static_cast<int>(model.bufferViews.size() - 1);
  }

  template <class T>
  int accessor(const std::vector<T>& values, int component, int type, int per, int target = 0,
               bool minmax = false) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(T), target);
    a.componentType = component;
    a.type = type;
    a.count = values.size() / static_cast<std::size_t>(per);
    if (minmax) {
      a.minValues.assign(static_cast<std::size_t>(per), 1e300);
      a.maxValues.assign(static_cast<std::size_t>(per), -1e300);
      for (std::size_t i = 0; i < values.size(); ++i) {
        const auto c = i % static_cast<std::size_t>(per);
        a.minValues[c] = std::min(a.minValues[c], static_cast<double>(values[i]));
        a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(values[i]));
      }
    }
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  }

  int material(const char* name, double r, double g, double b, double rough) {
    tinygltf::Material m;
    m.name = name;
    m.pbrMetallicRoughness.baseColorFactor = {r, g, b, 1.0};
    m.pbrMetallicRoughness.metallicFactor = 0.0;
    m.pbrMetallicRoughness.roughnessFactor = rough;
    model.materials.push_back(m);
    return static_cast<int>(model.materials.size() - 1);
  }

  int mesh(const char* name, const Mesh& m, int material, bool skinned) {
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = accessor(m.positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3,
                                           TINYGLTF_TARGET_ARRAY_BUFFER, true);
    prim.attributes["NORMAL"] = accessor(m.normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3,
                                         TINYGLTF_TARGET_ARRAY_BUFFER);
    if (skinned) {
      prim.attributes["JOINTS_0"] = accessor(m.joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, 4,
                                             TINYGLTF_TARGET_ARRAY_BUFFER);
      prim.attributes["WEIGHTS_0"] = accessor(m.weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4,
                                              TINYGLTF_TARGET_ARRAY_BUFFER);
    }
    prim.indices = accessor(m.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 1,
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    prim.material = material;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(prim);
    model.meshes.push_back(mesh);
    return static_cast<int>(model.meshes.size() - 1);
  }
};

std::vector<double> vec(const Vec3& v) { return {v.x, v.y, v.z}; }

// The rest pose faces glTF's +Z (the front of a glTF asset): the rig's rest frame (front +Y, Z up)
// is turned half round the up axis before Z up becomes Y up. World positions are unchanged (the
// animated rotations take the turn back), so the scene lands where the core has it.
Vec3 rest_to_gltf(const Vec3& v) { return to_y_up(Vec3{-v.x, -v.y, v.z}); }
const Quat kHalfTurnY = glm::angleAxis(3.14159265358979323846, Vec3{0, 1, 0});

std::array<Quat, kJointCount> local_rotations_gltf(const RigPose& pose) {
  std::array<Quat, kJointCount> q = local_rotations_y_up(pose);
  for (std::size_t j = 0; j < kJointCount; ++j)
    q[j] = glm::normalize(joint_parent(static_cast<Joint>(j)) < 0 ? q[j] * glm::inverse(kHalfTurnY)
                                                                  : kHalfTurnY * q[j] * glm::inverse(kHalfTurnY));
  return q;
}

// Radii of the part meshes, metres: a slim, long-armed primate.
double part_radius(Joint j, const GibbonParams& p) {
  const double k = p.arm_length / 0.75;
  switch (j) {
    case Joint::LeftArm: case Joint::RightArm: return 0.032 * k;
    case Joint::LeftForeArm: case Joint::RightForeArm: return 0.026 * k;
    case Joint::LeftUpLeg: case Joint::RightUpLeg: return 0.038 * k;
    case Joint::LeftLeg: case Joint::RightLeg: return 0.028 * k;
    default: return 0.03 * k;
  }
}

}  // namespace

void export_gltf(const Animation& anim, const std::filesystem::path& file, const Scene* scene,
                 const GltfOptions& options) {
  if (anim.frames.empty()) throw InvalidArgument("export_gltf: the animation has no frames");
  const std::string ext = file.extension().string();
  const bool binary = ext == ".glb" || ext == ".GLB";
  if (!binary && ext != ".gltf" && ext != ".GLTF")
    throw InvalidArgument("export_gltf: " + file.string() + " should end in .glb or .gltf");

  Builder b;
  const Rig& rig = anim.rig;
  // Joint nodes in rest pose (a T-pose): translation = rest offset, rotation identity.
  for (std::size_t j = 0; j < kJointCount; ++j) {
    tinygltf::Node n;
    n.name = joint_name(static_cast<Joint>(j));
    n.translation = vec(rest_to_gltf(rig.rest_offset[j]));
    b.model.nodes.push_back(n);
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const int p = joint_parent(static_cast<Joint>(j));
    if (p >= 0) b.model.nodes[static_cast<std::size_t>(p)].children.push_back(static_cast<int>(j));
  }

  // Part meshes in the rest pose, each bound rigidly to the joint that carries it.
  struct Part {
    Vec3 from, to;
    double radius;
    Joint joint;
  };
  std::vector<Part> parts;
  const auto& R = rig.rest_position;
  auto P = [&](Joint j) { return rest_to_gltf(R[index(j)]); };
  const GibbonParams& gp = rig.params;
  const double k = gp.arm_length / 0.75;
  const Vec3 hips_mid = 0.5 * (P(Joint::LeftUpLeg) + P(Joint::RightUpLeg));
  parts.push_back({hips_mid, P(Joint::Neck), 0.075 * k, Joint::Hips});
  parts.push_back({P(Joint::Head), P(Joint::Head), 0.055 * k, Joint::Head});
  parts.push_back({P(Joint::Neck), P(Joint::Head), 0.03 * k, Joint::Neck});
  for (Hand h : {Hand::Left, Hand::Right}) {
    parts.push_back({P(shoulder_joint(h)), P(elbow_joint(h)), part_radius(shoulder_joint(h), gp), shoulder_joint(h)});
    parts.push_back({P(elbow_joint(h)), P(hand_joint(h)), part_radius(elbow_joint(h), gp), elbow_joint(h)});
    parts.push_back({P(hand_joint(h)), P(hand_joint(h)), 0.028 * k, hand_joint(h)});
  }
  const Joint legs[2][3] = {{Joint::LeftUpLeg, Joint::LeftLeg, Joint::LeftFoot},
                            {Joint::RightUpLeg, Joint::RightLeg, Joint::RightFoot}};
  for (const auto& l : legs) {
    parts.push_back({P(l[0]), P(l[1]), part_radius(l[0], gp), l[0]});
    parts.push_back({P(l[1]), P(l[2]), part_radius(l[1], gp), l[1]});
    parts.push_back({P(l[2]), P(l[2]), 0.03 * k, l[2]});
  }
  const int fur = b.material("gibbon_fur", 0.32, 0.24, 0.16, 0.9);
  std::vector<int> top_nodes = {0};
  if (options.skinned) {
    // The body mesh (body_mesh.hpp): one closed surface, up to four joints a vertex.
    const BodyMesh bm = make_body_mesh(rig);
    Mesh body;
    body.positions.reserve(3 * bm.positions.size());
    for (std::size_t v = 0; v < bm.positions.size(); ++v) {
      const Vec3 p = rest_to_gltf(bm.positions[v]), nrm = rest_to_gltf(bm.normals[v]);
      for (int c = 0; c < 3; ++c) {
        body.positions.push_back(static_cast<float>(p[c]));
        body.normals.push_back(static_cast<float>(nrm[c]));
      }
      body.joints.insert(body.joints.end(), bm.joints[v].begin(), bm.joints[v].end());
      body.weights.insert(body.weights.end(), bm.weights[v].begin(), bm.weights[v].end());
    }
    for (const auto& t : bm.triangles) body.indices.insert(body.indices.end(), t.begin(), t.end());
    const int gibbon_mesh = b.mesh("gibbon", body, fur, true);
    // Skin: inverse bind matrices undo each joint's rest placement (rest rotations are identity).
    tinygltf::Skin skin;
    skin.name = "gibbon_skin";
    std::vector<float> ibm;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      skin.joints.push_back(static_cast<int>(j));
      const Vec3 t = rest_to_gltf(R[j]);
      const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
                           static_cast<float>(-t.x), static_cast<float>(-t.y), static_cast<float>(-t.z), 1};
      ibm.insert(ibm.end(), m, m + 16);
    }
    skin.inverseBindMatrices = b.accessor(ibm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 16);
    skin.skeleton = 0;
    b.model.skins.push_back(skin);
    tinygltf::Node mesh_node;
    mesh_node.name = "Gibbon";
    mesh_node.mesh = gibbon_mesh;
    mesh_node.skin = 0;
    b.model.nodes.push_back(mesh_node);
    top_nodes.push_back(static_cast<int>(b.model.nodes.size() - 1));
  } else {
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const Part& p = parts[i];
      const Vec3 origin = P(p.joint);
      Mesh m;
      add_ellipsoid(m, p.from - origin, p.to - origin, p.radius, 0);
      tinygltf::Node n;
      n.name = std::string(joint_name(p.joint)) + "_part" + std::to_string(i);
      n.mesh = b.mesh(n.name.c_str(), m, fur, false);
      b.model.nodes.push_back(n);
      b.model.nodes[index(p.joint)].children.push_back(static_cast<int>(b.model.nodes.size() - 1));
    }
  }
  tinygltf::Scene sc;
  sc.name = "brachiation";
  sc.nodes = top_nodes;

  // Compliant holds (issue 16): each its own node, animated by a translation channel below.
  std::vector<HoldTrack> tracks;
  std::vector<int> track_nodes;
  if (options.handholds && scene) tracks = hold_tracks(*scene, anim);
  if (options.handholds && scene) {
    std::set<HandholdId> visited;
    for (const SwingRecord& s : anim.swings) visited.insert({s.swing.from, s.swing.to});
    std::set<HandholdId> moving;
    {
      std::vector<HoldTrack> kept;
      for (HoldTrack& t : tracks) {
        moving.insert(t.hold);
        if (!options.path_only || visited.count(t.hold)) kept.push_back(std::move(t));
      }
      tracks = std::move(kept);
    }
    int wood_moving = -1;
    for (const HoldTrack& t : tracks) {
      if (wood_moving < 0) wood_moving = b.material("handhold", 0.30, 0.45, 0.18, 0.8);
      Mesh m;
      add_ellipsoid(m, Vec3{0.0}, Vec3{0.0}, std::max(scene->handhold(t.hold).radius, 0.01), 0, 6, 8);
      tinygltf::Node hn;
      hn.name = "Handhold_" + std::to_string(t.hold);
      hn.mesh = b.mesh(hn.name.c_str(), m, wood_moving, false);
      hn.translation = vec(to_y_up(t.rest));
      b.model.nodes.push_back(hn);
      track_nodes.push_back(static_cast<int>(b.model.nodes.size() - 1));
      sc.nodes.push_back(track_nodes.back());
    }
    Mesh holds;
    for (const Handhold& h : scene->handholds) {
      if (options.path_only && !visited.count(h.id)) continue;
      if (moving.count(h.id)) continue;
      const Vec3 c = to_y_up(h.position);
      add_ellipsoid(holds, c, c, std::max(h.radius, 0.01), 0, 6, 8);
    }
    if (!holds.positions.empty()) {
      const int wood = wood_moving >= 0 ? wood_moving : b.material("handhold", 0.30, 0.45, 0.18, 0.8);
      tinygltf::Node hn;
      hn.name = "Handholds";
      hn.mesh = b.mesh("handholds", holds, wood, false);
      b.model.nodes.push_back(hn);
      sc.nodes.push_back(static_cast<int>(b.model.nodes.size() - 1));
    }
  }
  // --- flights (issue 14): which swings fly, in the scene's extras (Blender: the scene's custom
  // properties; three.js: scene.userData). Only an animation with a flight carries them.
  if (std::any_of(anim.swings.begin(), anim.swings.end(), [](const SwingRecord& r) { return r.diagnostics.release_time >= 0.0; })) {
    tinygltf::Value::Array swings;
    for (const SwingRecord& r : anim.swings) {
      tinygltf::Value::Object o;
      o["index"] = tinygltf::Value(static_cast<int>(r.swing.index));
      o["from"] = tinygltf::Value(static_cast<int>(r.swing.from));
      o["to"] = tinygltf::Value(static_cast<int>(r.swing.to));
      o["gait"] = tinygltf::Value(std::string(gait_name(detail::animated_gait(r))));
      if (!r.diagnostics.note.empty()) {  // the continuous fallback: the gait asked for, and why not
        o["requested_gait"] = tinygltf::Value(std::string(gait_name(r.swing.gait)));
        o["note"] = tinygltf::Value(r.diagnostics.note);
      }
      o["start_time"] = tinygltf::Value(r.start_time);
      o["duration"] = tinygltf::Value(r.duration);
      if (r.diagnostics.release_time >= 0.0) {
        o["release_time"] = tinygltf::Value(r.start_time + r.diagnostics.release_time);  // s into the clip
        o["flight_time"] = tinygltf::Value(r.diagnostics.flight_time);
      }
      swings.emplace_back(std::move(o));
    }
    tinygltf::Value::Object extras;
    extras["brachiate_swings"] = tinygltf::Value(std::move(swings));
    sc.extras = tinygltf::Value(std::move(extras));
  }
  // --- end flights
  // --- branch mesh (issue 16): the scene's mesh as bark, skinned where compliant holds bend it ---
  std::vector<std::pair<int, HoldTrack>> bend_nodes;  // joint node, the hold's track
  if (options.geometry && !options.geometry->empty()) {
    const Geometry& g = *options.geometry;
    BranchBend bend;
    std::vector<HoldTrack> all;
    if (scene) {
      bend = branch_bend(g, *scene, options.branches ? *options.branches : std::vector<Branch>{});
      all = hold_tracks(*scene, anim);
    }
    // The holds that move get a joint; a hold at rest throughout is the static root's.
    std::vector<std::uint16_t> joint_of(bend.holds.size(), 0);
    tinygltf::Node root;
    root.name = "Branches";
    const int root_node = static_cast<int>(b.model.nodes.size());
    b.model.nodes.push_back(root);
    sc.nodes.push_back(root_node);
    tinygltf::Skin skin;
    skin.name = "branches_skin";
    skin.joints.push_back(root_node);
    std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    for (std::size_t i = 0; i < bend.holds.size() && !bend.empty(); ++i) {
      const auto t = std::find_if(all.begin(), all.end(), [&](const HoldTrack& h) { return h.hold == bend.holds[i]; });
      if (t == all.end() || std::none_of(t->displacement.begin(), t->displacement.end(), [](double x) { return x != 0; }))
        continue;
      tinygltf::Node jn;
      jn.name = "Branch_" + std::to_string(t->hold);
      const Vec3 rest = to_y_up(t->rest);
      jn.translation = vec(rest);
      const int node = static_cast<int>(b.model.nodes.size());
      b.model.nodes.push_back(jn);
      b.model.nodes[static_cast<std::size_t>(root_node)].children.push_back(node);
      joint_of[i] = static_cast<std::uint16_t>(skin.joints.size());
      skin.joints.push_back(node);
      const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
                           static_cast<float>(-rest.x), static_cast<float>(-rest.y), static_cast<float>(-rest.z), 1};
      ibm.insert(ibm.end(), m, m + 16);
      bend_nodes.push_back({node, *t});
    }
    const bool bends = skin.joints.size() > 1;
    // Smooth normals (area-weighted), in the rest pose: the bend moves the vertices by centimetres.
    const auto& verts = g.vertices();
    std::vector<Vec3> normal(verts.size(), Vec3{0.0});
    for (const Triangle& t : g.triangles()) {
      const Vec3 n = glm::cross(verts[t[1]] - verts[t[0]], verts[t[2]] - verts[t[0]]);
      for (std::uint32_t v : t) normal[v] += n;
    }
    Mesh bark;
    for (std::size_t v = 0; v < verts.size(); ++v) {
      const Vec3 p = to_y_up(verts[v]);
      const double len = glm::length(normal[v]);
      const Vec3 n = to_y_up(len > 0 ? normal[v] / len : Vec3{0, 0, 1});
      for (int c = 0; c < 3; ++c) {
        bark.positions.push_back(static_cast<float>(p[c]));
        bark.normals.push_back(static_cast<float>(n[c]));
      }
    }
    if (bends) {
      bark.joints.assign(4 * verts.size(), 0);
      bark.weights.assign(4 * verts.size(), 0.0f);
      for (std::size_t v = 0; v < verts.size(); ++v) bark.weights[4 * v] = 1.0f;
      for (std::size_t q = 0; q < bend.vertices.size(); ++q) {
        const std::size_t v = bend.vertices[q];
        float rest_share = 1.0f;
        for (std::size_t s = 0; s < 3; ++s) {
          const std::uint16_t j = joint_of[bend.joints[q][s]];
          const float w = bend.weights[q][s];
          if (j == 0 || w <= 0.0f) continue;
          bark.joints[4 * v + 1 + s] = j;
          bark.weights[4 * v + 1 + s] = w;
          rest_share -= w;
        }
        bark.weights[4 * v] = std::max(0.0f, rest_share);
      }
    }
    for (const Triangle& t : g.triangles()) bark.indices.insert(bark.indices.end(), t.begin(), t.end());
    const int bark_material = b.material("bark", 0.40, 0.31, 0.23, 0.95);
    const int bark_mesh = b.mesh("branches", bark, bark_material, bends);
    if (bends) {
      skin.inverseBindMatrices = b.accessor(ibm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 16);
      skin.skeleton = root_node;
      b.model.skins.push_back(skin);
      tinygltf::Node mn;
      mn.name = "BranchesMesh";
      mn.mesh = bark_mesh;
      mn.skin = static_cast<int>(b.model.skins.size() - 1);
      b.model.nodes.push_back(mn);
      sc.nodes.push_back(static_cast<int>(b.model.nodes.size() - 1));
    } else {
      b.model.nodes[static_cast<std::size_t>(root_node)].mesh = bark_mesh;
    }
  }
  // --- end branch mesh
  b.model.scenes.push_back(sc);
  b.model.defaultScene = 0;

  // Animation: the root's translation, every joint's local rotation, sampled per frame.
  const std::size_t n = anim.frames.size();
  std::vector<float> times(n);
  for (std::size_t f = 0; f < n; ++f) times[f] = static_cast<float>(anim.time(f));
  const int input = b.accessor(times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 1, 0, true);
  std::vector<std::vector<float>> rot(kJointCount, std::vector<float>(n * 4));
  std::vector<float> root(n * 3);
  std::array<Quat, kJointCount> prev;
  for (std::size_t f = 0; f < n; ++f) {
    auto local = local_rotations_gltf(anim.frames[f]);
    const Vec3 t = to_y_up(anim.frames[f].body());
    for (int c = 0; c < 3; ++c) root[f * 3 + static_cast<std::size_t>(c)] = static_cast<float>(t[c]);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      Quat q = local[j];
      if (f > 0 && glm::dot(q, prev[j]) < 0) q = -q;  // keep consecutive keys in one hemisphere
      prev[j] = q;
      const glm::quat qf = glm::normalize(glm::quat(static_cast<float>(q.w), static_cast<float>(q.x),
                                                    static_cast<float>(q.y), static_cast<float>(q.z)));
      const float xyzw[4] = {qf.x, qf.y, qf.z, qf.w};
      std::memcpy(&rot[j][f * 4], xyzw, sizeof xyzw);
    }
  }
  tinygltf::Animation ta;
  ta.name = "brachiation";
  auto channel = [&](int node, const char* path, int output) {
    tinygltf::AnimationSampler s;
    s.input = input;
    s.output = output;
    s.interpolation = "LINEAR";
    ta.samplers.push_back(s);
    tinygltf::AnimationChannel c;
    c.sampler = static_cast<int>(ta.samplers.size() - 1);
    c.target_node = node;
    c.target_path = path;
    ta.channels.push_back(c);
  };
  channel(0, "translation", b.accessor(root, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3));
  for (std::size_t j = 0; j < kJointCount; ++j)
    channel(static_cast<int>(j), "rotation", b.accessor(rot[j], TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4));
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    std::vector<float> pos(n * 3);
    for (std::size_t f = 0; f < n; ++f) {
      const Vec3 t = to_y_up(tracks[i].position[f]);
      for (int c = 0; c < 3; ++c) pos[f * 3 + static_cast<std::size_t>(c)] = static_cast<float>(t[c]);
    }
    channel(track_nodes[i], "translation", b.accessor(pos, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3));
  }
  // --- branch mesh (issue 16): each bending hold's joint follows its track
  for (const auto& [node, track] : bend_nodes) {
    std::vector<float> pos(n * 3);
    for (std::size_t f = 0; f < n; ++f) {
      const Vec3 t = to_y_up(track.position[f]);
      for (int c = 0; c < 3; ++c) pos[f * 3 + static_cast<std::size_t>(c)] = static_cast<float>(t[c]);
    }
    channel(node, "translation", b.accessor(pos, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3));
  }
  // --- end branch mesh
  b.model.animations.push_back(ta);

  if (!binary) {
    // A .gltf carries its buffer inline as a data URI, so it is one self-contained file.
    b.model.buffers[0].uri.clear();
  }
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&b.model, stream, /*prettyPrint=*/!binary, binary))
    throw IoError(file.string() + ": tinygltf could not serialise the model");
  detail::write_file_atomically(file, stream.str());
}

}  // namespace brachiate
