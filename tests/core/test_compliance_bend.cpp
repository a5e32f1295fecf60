// The branch bending with its compliant holds (issue 16, item 5): the mesh's weights along the
// branch, the bent vertices, and the glTF skin that carries them.
#include <brachiate/brachiate.hpp>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "courses.hpp"

using namespace brachiate;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double kPi = std::numbers::pi;

// A closed tube of 8 sides round a centre line (one ring a point, capped), as the forest's.
void add_tube(const Branch& b, std::vector<Vec3>& v, std::vector<Triangle>& t) {
  const auto base = static_cast<std::uint32_t>(v.size());
  const std::size_t n = b.points.size();
  const Vec3 d = glm::normalize(b.points.back() - b.points.front());
  const Vec3 u = glm::normalize(glm::cross(d, std::abs(d.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}));
  const Vec3 w = glm::cross(d, u);
  for (std::size_t i = 0; i < n; ++i)
    for (int s = 0; s < 8; ++s)
      v.push_back(b.points[i] + b.radii[i] * (std::cos(kPi * s / 4) * u + std::sin(kPi * s / 4) * w));
  auto at = [&](std::size_t r, int s) { return base + static_cast<std::uint32_t>(r * 8 + (s % 8)); };
  for (std::size_t r = 0; r + 1 < n; ++r)
    for (int s = 0; s < 8; ++s) {
      t.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      t.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  const auto c0 = static_cast<std::uint32_t>(v.size());
  v.push_back(b.points.front());
  const auto c1 = static_cast<std::uint32_t>(v.size());
  v.push_back(b.points.back());
  for (int s = 0; s < 8; ++s) {
    t.push_back({c0, at(0, s + 1), at(0, s)});
    t.push_back({c1, at(n - 1, s), at(n - 1, s + 1)});
  }
}

Branch straight(std::int64_t id, std::int64_t tree, const Vec3& a, const Vec3& b, double r, int points) {
  Branch br;
  br.id = id, br.tree = tree;
  for (int i = 0; i < points; ++i) {
    br.points.push_back(a + (b - a) * (static_cast<double>(i) / (points - 1)));
    br.radii.push_back(r);
  }
  return br;
}

Geometry tubes(const std::vector<Branch>& branches) {
  std::vector<Vec3> v;
  std::vector<Triangle> t;
  for (const Branch& b : branches) add_tube(b, v, t);
  GeometryOptions o;
  o.repair = false;  // the vertices stay in the order they were made
  return Geometry::from_triangles(v, t, o, "tubes");
}

// The uniform cantilever's deflection shape, a tip load at L: y(s) / y(L).
double cantilever_shape(double s, double L) { return (s / L) * (s / L) * (3 - s / L) / 2; }

// Each moving vertex's total share of hold `hold`'s displacement; 0 for the others.
std::vector<double> share_of(const BranchBend& bend, std::size_t vertices, HandholdId hold) {
  std::vector<double> w(vertices, 0.0);
  for (std::size_t k = 0; k < bend.vertices.size(); ++k)
    for (std::size_t s = 0; s < 3; ++s)
      if (bend.weights[k][s] > 0 && bend.holds[bend.joints[k][s]] == hold) w[bend.vertices[k]] += bend.weights[k][s];
  return w;
}

// A .glb read by hand: its JSON chunk and its binary chunk (the exporter's reader is not used).
struct Glb {
  nlohmann::json doc;
  std::string bin;
  explicit Glb(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto u32 = [&](std::size_t at) {
      std::uint32_t v;
      std::memcpy(&v, all.data() + at, 4);
      return static_cast<std::size_t>(v);
    };
    REQUIRE(all.substr(0, 4) == "glTF");
    const std::size_t json_len = u32(12);
    doc = nlohmann::json::parse(all.substr(20, json_len));
    const std::size_t bin_at = 20 + json_len;
    bin = all.substr(bin_at + 8, u32(bin_at));
  }
  template <class T>
  std::vector<T> read(int accessor) const {
    const auto& a = doc["accessors"][static_cast<std::size_t>(accessor)];
    const auto& v = doc["bufferViews"][a["bufferView"].get<std::size_t>()];
    static const std::map<std::string, std::size_t> per = {{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    const std::size_t n = a["count"].get<std::size_t>() * per.at(a["type"].get<std::string>());
    std::vector<T> out(n);
    std::memcpy(out.data(), bin.data() + v.value("byteOffset", 0) + a.value("byteOffset", 0), n * sizeof(T));
    return out;
  }
  int node(const std::string& name) const {
    for (std::size_t i = 0; i < doc["nodes"].size(); ++i)
      if (doc["nodes"][i].value("name", "") == name) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace

TEST_CASE("the branch bends with its hold: the beam's shape to the hold, rigid beyond, forks with it, others still",
          "[compliance][bend]") {
  // A 2 m branch along x, 2 cm thick; a twig forking up from it 1 m out; another tree's branch beside.
  const std::vector<Branch> branches = {straight(0, 0, {0, 0, 5}, {2, 0, 5}, 0.02, 41),
                                        straight(1, 0, {1, 0.01, 5}, {1, 0.8, 5.2}, 0.01, 9),
                                        straight(2, 1, {0, -0.5, 5}, {2, -0.5, 5}, 0.02, 21)};
  const Geometry mesh = tubes(branches);
  Scene scene = testing::course({{1.5, 0, 5.02}, {1.0, -0.5, 5.02}});
  scene.handholds[0].compliance = Compliance{2000.0};
  scene.handholds[0].branch = 0;
  scene.handholds[1].branch = 2;  // rigid
  const BranchBend bend = branch_bend(mesh, scene, branches);
  REQUIRE(bend.holds == std::vector<HandholdId>{0});
  const std::vector<double> w = share_of(bend, mesh.vertex_count(), 0);

  std::size_t on_branch = 0, on_twig = 0, beyond = 0;
  const double at_fork = cantilever_shape(1.0, 1.5);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Vec3 p = mesh.vertices()[i];
    if (p.y < -0.3) {
      CHECK(w[i] == 0.0);  // the other tree's branch does not move
    } else if (p.y > 0.04) {
      CHECK(w[i] == Approx(at_fork).margin(1e-5));  // the twig moves with its fork
      ++on_twig;
    } else if (std::abs(p.x - 1.0) > 0.06) {  // on the branch, away from the fork's overlap
      const double expect = p.x <= 1.5 ? cantilever_shape(p.x, 1.5) : 1.0;
      CHECK(w[i] == Approx(expect).margin(1e-5));
      on_branch += 1;
      beyond += p.x > 1.5;
    } else {
      CHECK(w[i] == Approx(at_fork).margin(0.06));  // the fork's overlap: the branch's or the twig's weight
    }
  }
  CHECK(on_branch > 250);
  CHECK(beyond > 60);
  CHECK(on_twig > 50);

  // Bent by a track 5 cm down: the ring through the hold moves 5 cm, the base ring stays.
  HoldTrack track{0, scene.handholds[0].position, {0.05}, {scene.handholds[0].position + Vec3{0, 0, -0.05}}};
  const std::vector<Vec3> bent = bent_vertices(mesh, bend, {track}, 0);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Vec3 p = mesh.vertices()[i];
    const Vec3 moved = bent[i] - p;
    CHECK(moved.x == 0.0);
    CHECK(moved.y == 0.0);
    CHECK(moved.z == Approx(-0.05 * w[i]).margin(1e-8));
    if (p.y > -0.3 && p.y < 0.04 && p.x >= 1.5) CHECK(moved.z == Approx(-0.05).margin(1e-8));
    if (p.x == 0.0) CHECK(moved.z == 0.0);
  }
  CHECK_THROWS_WITH(bent_vertices(mesh, bend, {track}, 1), Catch::Contains("frame 1 is beyond hold 0's track of 1"));

  scene.world.branches = false;
  CHECK(branch_bend(mesh, scene, branches).empty());
}

TEST_CASE("without its branch, a hold bends a straight one along its direction, as long as its cantilever",
          "[compliance][bend]") {
  const std::vector<Branch> branches = {straight(0, 0, {0, 0, 5}, {3, 0, 5}, 0.02, 61)};
  const Geometry mesh = tubes(branches);
  Scene scene = testing::course({{1.5, 0, 5.02}, {2.5, 0, 5.02}});
  // The stiffness of a 2 cm cantilever 1.5 m long: the straight branch is clamped at x = 0.
  const double L = 1.5, k = 3 * 8e9 * (kPi * std::pow(0.02, 4) / 4) / (L * L * L);
  scene.handholds[0].compliance = Compliance{k};
  scene.handholds[0].radius = 0.02;
  scene.handholds[0].direction = Vec3{1, 0, 0};
  scene.handholds[1].compliance = Compliance{k};  // no direction, no branch: bends nothing
  const BranchBend bend = branch_bend(mesh, scene);
  REQUIRE(bend.holds == std::vector<HandholdId>{0});
  const std::vector<double> w = share_of(bend, mesh.vertex_count(), 0);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const double x = mesh.vertices()[i].x;
    double expect = 0.0;
    if (x <= L) expect = cantilever_shape(x, L);
    else if (x < 1.5 * L) {  // fading over half the length beyond the hold
      const double u = (x - L) / (0.5 * L);
      expect = 1 - u * u * (3 - 2 * u);
    }
    CHECK(w[i] == Approx(expect).margin(1e-5));
  }
}

TEST_CASE("the glTF's bark is skinned to the holds: its vertices where branch_bend puts them, far ones still",
          "[compliance][bend][export]") {
  // Five holds on top of one long branch; a second tree's branch 3 m away; key-based, 30 fps.
  const std::vector<Branch> branches = {straight(7, 0, {-0.6, 0, 4.98}, {5.0, 0.05, 4.98}, 0.02, 113),
                                        straight(8, 1, {0, 3, 4.98}, {4, 3, 4.98}, 0.02, 41)};
  const Geometry mesh = tubes(branches);
  Scene scene = testing::course({{0, 0, 5}, {1.1, 0.0, 5}, {2.2, 0.02, 5}, {3.3, 0.03, 5}, {4.4, 0.04, 5}});
  for (Handhold& h : scene.handholds) h.compliance = Compliance{2000.0}, h.branch = 7, h.radius = 0.02;
  AnimateOptions ao;
  ao.fps = 30;
  const Animation anim = animate(scene, testing::all_ids(scene), KeyframeSolver{}, ao);
  REQUIRE(complete(anim));
  const auto dir = std::filesystem::temp_directory_path() / "brachiate_bend_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "bend.glb";
  GltfOptions o;
  o.geometry = &mesh;
  o.branches = &branches;
  export_gltf(anim, file, &scene, o);

  const Glb glb(file);
  const int node = glb.node("BranchesMesh");
  REQUIRE(node >= 0);
  const auto& mesh_node = glb.doc["nodes"][static_cast<std::size_t>(node)];
  const auto& skin = glb.doc["skins"][mesh_node["skin"].get<std::size_t>()];
  const std::vector<int> joints = skin["joints"].get<std::vector<int>>();
  REQUIRE(joints.size() == 6);  // the static root and the five holds
  const auto& prim = glb.doc["meshes"][mesh_node["mesh"].get<std::size_t>()]["primitives"][0];
  const std::vector<float> pos = glb.read<float>(prim["attributes"]["POSITION"].get<int>());
  const std::vector<float> wts = glb.read<float>(prim["attributes"]["WEIGHTS_0"].get<int>());
  const std::vector<std::uint16_t> jv = glb.read<std::uint16_t>(prim["attributes"]["JOINTS_0"].get<int>());
  const std::vector<float> ibm = glb.read<float>(skin["inverseBindMatrices"].get<int>());
  REQUIRE(pos.size() == 3 * mesh.vertex_count());
  // Each joint's translation keys (the root has none: it stays at the origin).
  std::map<int, std::vector<float>> keys;
  const auto& ga = glb.doc["animations"][0];
  for (const auto& ch : ga["channels"])
    if (ch["target"]["path"] == "translation")
      keys[ch["target"]["node"].get<int>()] = glb.read<float>(ga["samplers"][ch["sampler"].get<std::size_t>()]["output"].get<int>());

  const std::vector<HoldTrack> tracks = hold_tracks(scene, anim);
  const BranchBend bend = branch_bend(mesh, scene, branches);
  double most = 0.0;
  for (std::size_t f : {std::size_t{0}, anim.frames.size() / 3, anim.frames.size() / 2, anim.frames.size() - 1}) {
    const std::vector<Vec3> want = bent_vertices(mesh, bend, tracks, f);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      // Linear blend skinning with translation-only joints: sum of w (T_j + IBM_j translation) + p.
      Vec3 p{pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]}, skinned{0.0};
      for (std::size_t s = 0; s < 4; ++s) {
        const std::size_t j = jv[4 * v + s];
        const double w = wts[4 * v + s];
        const int jn = joints[j];
        Vec3 t{0.0};
        if (keys.count(jn)) t = Vec3{keys[jn][3 * f], keys[jn][3 * f + 1], keys[jn][3 * f + 2]};
        skinned += w * (p + t + Vec3{ibm[16 * j + 12], ibm[16 * j + 13], ibm[16 * j + 14]});
      }
      const Vec3 expect = to_y_up(want[v]);
      CHECK(glm::length(skinned - expect) < 2e-5);  // float32 positions and keys
      most = std::max(most, glm::length(want[v] - mesh.vertices()[v]));
      if (mesh.vertices()[v].y > 2) CHECK(glm::length(skinned - p) < 1e-6);  // the other tree stands still
    }
  }
  CHECK(most > 0.9 * scene.gibbon.mass * 9.81 / 2000);  // the bark sagged with its holds
  // Where the hand holds it the bark is on the hold's track: the ring under hold 2 (x = 2.2) at a frame it is held.
  std::size_t held = 0;
  for (std::size_t f = 0; f < anim.frames.size(); ++f)
    if (anim.frames[f].contact[0] && anim.frames[f].hold[0] == 2) held = f;
    else if (anim.frames[f].contact[1] && anim.frames[f].hold[1] == 2) held = f;
  REQUIRE(held > 0);
  const std::vector<Vec3> at = bent_vertices(mesh, bend, tracks, held);
  const double sag = tracks[2].displacement[held];
  CHECK(sag > 0.02);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3 p = mesh.vertices()[v];
    if (p.y < 1 && std::abs(p.x - 2.2) < 0.026) CHECK(p.z - at[v].z == Approx(sag).margin(0.03 * sag));
  }

  // Without compliant holds the bark is one static mesh.
  for (Handhold& h : scene.handholds) h.compliance.reset();
  export_gltf(anim, file, &scene, o);
  const Glb rigid(file);
  const int bark = rigid.node("Branches");
  REQUIRE(bark >= 0);
  CHECK(rigid.doc["nodes"][static_cast<std::size_t>(bark)].contains("mesh"));
  CHECK(rigid.node("BranchesMesh") < 0);
  CHECK(rigid.doc["skins"].size() == 1);  // the gibbon's
  std::filesystem::remove_all(dir);
}


TEST_CASE("a thin twig's bark bends with its own hold, not with the thick branch it forks from", "[compliance][bend]") {
  // The bundled forest's hold 47 sits on a 1 cm twig 17 cm from hold 0 on the 6 cm branch it
  // forks from. Every hold compliant (1 m to the trunk), the twig's two bark vertices 1.4-1.6 cm
  // from hold 47 were given to the thick branch: 1.04 of the twig's radii out from its centre
  // line, but 1.02 (and 0.58) of the thick one's, so they bent with holds 0 and 1 and did not
  // move at all with hold 47's sag.
  const std::filesystem::path file = "examples/scenes/forest.json";
  Scene s = load_scene(file);
  const Geometry mesh = load_scene_geometry(s, file);
  REQUIRE(derive_compliance(s, {}, WoodParams{}, 1.0) == s.handholds.size());
  const Handhold& h47 = s.handhold(47);
  REQUIRE(h47.radius == Approx(0.01));
  const BranchBend bend = branch_bend(mesh, s, {});
  // The bark within 2 cm of hold 47.
  std::vector<std::size_t> near;
  for (std::size_t v = 0; v < mesh.vertices().size(); ++v)
    if (glm::length(mesh.vertices()[v] - h47.position) < 0.02) near.push_back(v);
  REQUIRE(near.size() == 2);
  const std::vector<double> share = share_of(bend, mesh.vertices().size(), 47);
  for (std::size_t v : near) {
    CAPTURE(v, glm::length(mesh.vertices()[v] - h47.position));
    CHECK(share[v] > 0.95);  // 0 before: all of it went to holds 0 and 1
  }
  // At a sag of hold 47 alone (its static sag under the gibbon, 29 cm), they move down with it;
  // the thick branch's bark beside hold 0 does not.
  const double sag = static_sag(*h47.compliance, s.gibbon.mass, 9.81);
  HoldTrack t;
  t.hold = 47;
  t.rest = h47.position;
  t.displacement = {sag};
  t.position = {h47.position + Vec3{0, 0, -sag}};
  const std::vector<Vec3> bent = bent_vertices(mesh, bend, {t}, 0);
  for (std::size_t v : near) CHECK(mesh.vertices()[v].z - bent[v].z > 0.95 * sag);
  const Handhold& h0 = s.handhold(0);
  for (std::size_t v = 0; v < mesh.vertices().size(); ++v)
    if (glm::length(mesh.vertices()[v] - h0.position) < 0.03) CHECK(glm::length(bent[v] - mesh.vertices()[v]) < 1e-3 * sag);
}
