#include <brachiate/body_mesh.hpp>
#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

#include "courses.hpp"

using namespace brachiate;

namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    if (glm::length(v) > 1e-6) return glm::normalize(v);
  }
}

// Winding number of a closed mesh round p (1 inside, 0 outside): the triangles' solid angles
// (van Oosterom and Strackee) over 4 pi.
double winding(const std::vector<Vec3>& x, const std::vector<std::array<std::uint32_t, 3>>& tris, const Vec3& p) {
  double sum = 0;
  for (const auto& t : tris) {
    const Vec3 a = x[t[0]] - p, b = x[t[1]] - p, c = x[t[2]] - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * 3.14159265358979323846);
}

// Poses the solvers make: frames of a key-based and a physics animation of a random course, and
// random bodies with random hand targets.
std::vector<RigPose> sample_poses(const Rig& rig, int count) {
  std::mt19937_64 rng(23);
  std::vector<RigPose> poses;
  const Scene s = testing::random_course(rng, 5, 0.3, 0.6);
  for (const Animation& a : {animate(s, testing::all_ids(s), KeyframeSolver{}, {30}),
                             animate(s, testing::all_ids(s), PhysicsSolver{}, {30})})
    for (std::size_t f = 0; f < a.frames.size(); f += std::max<std::size_t>(1, a.frames.size() / count))
      poses.push_back(a.frames[f]);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < count; ++i) {
    const Quat o = body_orientation(random_unit(rng), random_unit(rng));
    const Vec3 body{0, 0, 3};
    // Hands anywhere in the half of space above the waist, as a brachiating gibbon uses them
    // (reaching behind its back, linear blend skinning can fold a shoulder's flesh at the limit
    // of the girdle; the rig itself is held to the torso for any target in test_rig.cpp).
    const Vec3 up = o * Vec3{0, 0, 1};
    auto upper = [&] {
      const Vec3 d = random_unit(rng);
      return body + u(rng) * (glm::dot(d, up) < 0 ? d - 2 * glm::dot(d, up) * up : d);
    };
    poses.push_back(pose_rig(rig, body, o, {upper(), upper()}, i % 2 ? Hand::Left : Hand::Right));
  }
  return poses;
}

}  // namespace

TEST_CASE("the body mesh is one closed surface, outwards, with hands, feet and head", "[body]") {
  const Rig rig = make_rig({});
  const BodyMesh m = make_body_mesh(rig);
  REQUIRE(m.triangles.size() > 5000);
  REQUIRE(m.triangles.size() < 60000);
  // Every edge in exactly two triangles, once in each direction (a closed, oriented 2-manifold).
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : m.triangles) {
    REQUIRE(t[0] != t[1]);
    REQUIRE(t[1] != t[2]);
    REQUIRE(t[2] != t[0]);
    for (int i = 0; i < 3; ++i) ++directed[{t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>((i + 1) % 3)]}];
  }
  for (const auto& [e, n] : directed) {
    REQUIRE(n == 1);
    REQUIRE(directed.count({e.second, e.first}) == 1);
  }
  // One piece with no handles: V - E + F = 2.
  const auto V = static_cast<long>(m.positions.size()), E = static_cast<long>(directed.size() / 2),
             F = static_cast<long>(m.triangles.size());
  CHECK(V - E + F == 2);
  // Outwards: positive volume, and vertex normals agree with the faces.
  double volume = 0;
  for (const auto& t : m.triangles)
    volume += glm::dot(m.positions[t[0]], glm::cross(m.positions[t[1]], m.positions[t[2]])) / 6;
  CHECK(volume > 0.004);  // a 5.5 kg body at about 1000 kg/m^3 is 5.5 litres
  CHECK(volume < 0.012);
  for (const auto& t : m.triangles) {
    const Vec3 n = glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    REQUIRE(glm::dot(n, m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]]) > 0);
  }
  // Each extremity has flesh round its joint.
  for (Joint j : {Joint::Head, Joint::LeftHand, Joint::RightHand, Joint::LeftFoot, Joint::RightFoot}) {
    double nearest = 1e9;
    for (const Vec3& p : m.positions) nearest = std::min(nearest, glm::length(p - rig.rest_position[index(j)]));
    CHECK(nearest < 0.05);
    // The hand joint is the grip point, inside the hook (on the hold), not in the flesh.
    const bool hook = j == Joint::LeftHand || j == Joint::RightHand;
    const double w = winding(m.positions, m.triangles, rig.rest_position[index(j)] + (j == Joint::Head ? Vec3{0, 0, 0.04} : Vec3{0.0}));
    CHECK((hook ? w < 0.5 : w > 0.5));
  }
}

TEST_CASE("body weights: at most four joints a vertex, summing to one, smooth across the body", "[body]") {
  const Rig rig = make_rig({});
  const BodyMesh m = make_body_mesh(rig);
  REQUIRE(m.weights.size() == m.positions.size());
  REQUIRE(m.joints.size() == m.positions.size());
  std::size_t blended = 0;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const auto& w = m.weights[v];
    REQUIRE(w[0] + w[1] + w[2] + w[3] == Approx(1.0).margin(1e-6));
    for (int i = 0; i < 4; ++i) {
      REQUIRE(w[static_cast<std::size_t>(i)] >= 0.0f);
      REQUIRE(m.joints[v][static_cast<std::size_t>(i)] < kJointCount);
    }
    blended += w[1] > 0.05f;
  }
  // Weights blend over the joints (smooth), not one bone per vertex.
  CHECK(blended > m.positions.size() / 5);
  // Neighbouring vertices have similar weights: no edge jumps by half in any joint's share.
  double worst = 0;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t[static_cast<std::size_t>(i)], b = t[static_cast<std::size_t>((i + 1) % 3)];
      std::array<double, kJointCount> wa{}, wb{};
      for (std::size_t k = 0; k < 4; ++k) wa[m.joints[a][k]] += m.weights[a][k], wb[m.joints[b][k]] += m.weights[b][k];
      for (std::size_t j = 0; j < kJointCount; ++j) worst = std::max(worst, std::abs(wa[j] - wb[j]));
    }
  CHECK(worst < 0.5);
}

TEST_CASE("skinned, every vertex stays within the body's radius of its bones and the arms stay on the torso", "[body]") {
  const Rig rig = make_rig({});
  const BodyMesh m = make_body_mesh(rig);
  REQUIRE(m.body_radius > 0.05);
  REQUIRE(m.body_radius < 0.15);
  // Rest pose skinning is the identity (skin divides by the float weights' sum, 1 only to 6e-8).
  const SkinnedMesh rest = skin(m, rig, rest_pose(rig));
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    REQUIRE(glm::length(rest.positions[v] - m.positions[v]) < 1e-12);
    REQUIRE(glm::length(rest.normals[v] - m.normals[v]) < 1e-12);
  }
  // A mesh whose arrays disagree is refused by name.
  BodyMesh broken = m;
  broken.weights.pop_back();
  CHECK_THROWS_WITH(skin(broken, rig, rest_pose(rig)), Catch::Contains("weight sets"));
  int attached = 0, points = 0, outside = 0;
  for (const RigPose& pose : sample_poses(rig, 40)) {
    const SkinnedMesh s = skin(m, rig, pose);
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      REQUIRE(distance_to_skeleton(pose, s.positions[v]) < m.body_radius + 0.01);
      REQUIRE(std::abs(glm::length(s.normals[v]) - 1) < 1e-9);
    }
    // The shoulders are joined to the chest through the body: the straight line from the middle
    // of the thorax to each shoulder joint runs inside the skinned mesh.
    const Vec3 thorax = pose.at(Joint::Spine) + pose.rotation[index(Joint::Spine)] * Vec3{0, 0, 0.6 * rig.shoulder_height};
    for (Hand h : {Hand::Left, Hand::Right}) {
      REQUIRE(shoulder_detachment(rig, pose, h) == 0.0);
      for (double t = 0; t <= 1.0; t += 0.25) {
        const Vec3 p = glm::mix(thorax, pose.at(shoulder_joint(h)), t);
        ++points;
        outside += winding(s.positions, m.triangles, p) < 0.5;
      }
      ++attached;
    }
  }
  CHECK(attached > 100);
  // Linear blend skinning may fold the flesh over a shoulder at the very limit of the girdle
  // (55 degrees) in a rare pose: at most one point in a hundred.
  CHECK(outside * 100 <= points);
}
