#include <brachiate/body_mesh.hpp>
#include <brachiate/error.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <mutex>
#include <queue>
#include <string>
#include <unordered_map>

namespace brachiate {

namespace {

// One part of the body: a round cone (a capsule whose radius goes from ra at a to rb at b) or an
// axis-aligned ellipsoid, blended into the rest by `blend` metres, carried by one joint or, for
// the trunk, shared between two joints along an axis.
struct Part {
  enum Kind { Cone, Ellipsoid } kind = Cone;
  Vec3 a{0.0}, b{0.0};  // cone ends; ellipsoid: a = centre, b = semi-axes
  double ra = 0.0, rb = 0.0;
  double blend = 0.01;
  Joint joint = Joint::Hips;
  // Shared parts: the weight moves from `joint` to `joint2` as coordinate `axis` (|x| for axis 3)
  // goes from s0 to s1.
  Joint joint2 = Joint::Hips;
  int axis = -1;
  double s0 = 0.0, s1 = 0.0;
  Vec3 lo{0.0}, hi{0.0};  // bounds of the part, dilated by its blend

  double field(const Vec3& p) const {
    if (kind == Cone) {
      const Vec3 ba = b - a;
      const double t = std::clamp(glm::dot(p - a, ba) / std::max(glm::dot(ba, ba), 1e-18), 0.0, 1.0);
      return glm::length(p - (a + t * ba)) - (ra + t * (rb - ra));
    }
    // An ellipsoid's distance, to first order (exact on its surface, smooth everywhere).
    const Vec3 q = p - a;
    const double k0 = glm::length(q / b), k1 = glm::length(q / (b * b));
    return k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -std::min({b.x, b.y, b.z});
  }
};

double smin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

Part cone(const Vec3& a, double ra, const Vec3& b, double rb, Joint j, double blend) {
  Part p;
  p.kind = Part::Cone;
  p.a = a, p.b = b, p.ra = ra, p.rb = rb, p.joint = j, p.joint2 = j, p.blend = blend;
  const double r = std::max(ra, rb) + blend;
  p.lo = glm::min(a, b) - Vec3(r), p.hi = glm::max(a, b) + Vec3(r);
  return p;
}

Part ellipsoid(const Vec3& c, const Vec3& radii, Joint j, double blend) {
  Part p;
  p.kind = Part::Ellipsoid;
  p.a = c, p.b = radii, p.joint = j, p.joint2 = j, p.blend = blend;
  p.lo = c - radii - Vec3(blend), p.hi = c + radii + Vec3(blend);
  return p;
}

Part shared(Part p, Joint j2, int axis, double s0, double s1) {
  p.joint2 = j2, p.axis = axis, p.s0 = s0, p.s1 = s1;
  return p;
}

// The parts, in the rig's rest pose. Sizes follow a gibbon's build: a slim trunk with a broad,
// deep-shouldered chest, long thin arms, a round head with a short muzzle, hook hands.
std::vector<Part> body_parts(const Rig& rig) {
  const GibbonParams& g = rig.params;
  const auto& R = rig.rest_position;
  auto P = [&](Joint j) { return R[index(j)]; };
  const double s = g.torso_length / 0.30;                            // trunk and head
  const double ka = (g.upper_arm_length + g.forearm_length) / 0.54;  // arms and hands
  const double kl = g.leg_length / 0.415;                            // legs and feet
  const double sh = rig.shoulder_height;
  std::vector<Part> parts;
  // Trunk: pelvis and belly carried by the hips, the chest by the spine, blended across the waist.
  parts.push_back(shared(ellipsoid({0, -0.005 * s, -0.04 * s}, Vec3{0.07, 0.056, 0.066} * s, Joint::Hips, 0.03 * s),
                         Joint::Spine, 2, -0.02 * s, 0.09 * s));
  parts.push_back(shared(cone({0, 0.004 * s, -0.01 * s}, 0.064 * s, {0, 0, 0.11 * s}, 0.074 * s, Joint::Hips, 0.03 * s),
                         Joint::Spine, 2, -0.02 * s, 0.09 * s));
  parts.push_back(shared(ellipsoid({0, -0.004 * s, 0.155 * s}, Vec3{0.086, 0.066, 0.11} * s, Joint::Spine, 0.03 * s),
                         Joint::Hips, 2, 0.09 * s, -0.02 * s));
  // Neck and head, between the shoulders.
  const Vec3 head_c = P(Joint::Head) + Vec3{0, 0.012, 0.045} * s;
  parts.push_back(cone(P(Joint::Neck), 0.032 * s, P(Joint::Head), 0.03 * s, Joint::Neck, 0.02 * s));
  parts.push_back(ellipsoid(head_c, Vec3{0.046, 0.051, 0.05} * s, Joint::Head, 0.015 * s));
  parts.push_back(ellipsoid(head_c + Vec3{0, 0.043, -0.02} * s, Vec3{0.027, 0.022, 0.019} * s, Joint::Head, 0.012 * s));
  for (Hand h : {Hand::Left, Hand::Right}) {
    const double sd = h == Hand::Left ? -1.0 : 1.0;
    const Vec3 x{sd, 0, 0}, fwd{0, 1, 0};  // along the rest arm; the palm faces forward
    const Vec3 sho = P(shoulder_joint(h)), elb = P(elbow_joint(h)), hand = P(hand_joint(h));
    // Shoulder yoke (trapezius and scapula) from the base of the neck to the shoulder: the chest's
    // near the midline, the girdle's out at the shoulder.
    parts.push_back(shared(cone({0, -0.012 * s, sh - 0.004 * s}, 0.045 * s, sho, 0.04 * ka, Joint::Spine, 0.025 * s),
                           clavicle_joint(h), 3, 0.2 * g.shoulder_width, 0.45 * g.shoulder_width));
    parts.push_back(ellipsoid(sho + Vec3{0.004 * sd, 0, 0.002} * ka, Vec3{0.042, 0.04, 0.04} * ka,
                              shoulder_joint(h), 0.02 * ka));  // deltoid
    parts.push_back(cone(sho, 0.034 * ka, elb, 0.023 * ka, shoulder_joint(h), 0.02 * ka));
    const Vec3 wrist = hand - 0.045 * ka * x;
    parts.push_back(cone(elb, 0.024 * ka, wrist, 0.016 * ka, elbow_joint(h), 0.015 * ka));
    // Hook hand round the hold at the Hand joint: palm beside it, long fingers curling over it.
    const Vec3 palm_end = hand + 0.03 * ka * x - 0.03 * ka * fwd;
    parts.push_back(cone(wrist, 0.016 * ka, palm_end, 0.012 * ka, hand_joint(h), 0.012 * ka));
    const Vec3 knuckle = hand + 0.05 * ka * x + 0.005 * ka * fwd;
    const Vec3 tip = hand + 0.025 * ka * x + 0.04 * ka * fwd;
    parts.push_back(cone(palm_end, 0.011 * ka, knuckle, 0.0095 * ka, hand_joint(h), 0.008 * ka));
    parts.push_back(cone(knuckle, 0.0095 * ka, tip, 0.008 * ka, hand_joint(h), 0.006 * ka));
  }
  const Joint legs[2][3] = {{Joint::LeftUpLeg, Joint::LeftLeg, Joint::LeftFoot},
                            {Joint::RightUpLeg, Joint::RightLeg, Joint::RightFoot}};
  for (const auto& l : legs) {
    const Vec3 hip = P(l[0]), knee = P(l[1]), ankle = P(l[2]);
    parts.push_back(cone(hip, 0.042 * kl, knee, 0.027 * kl, l[0], 0.025 * kl));
    parts.push_back(cone(knee, 0.027 * kl, ankle, 0.018 * kl, l[1], 0.015 * kl));
    // Long grasping foot, forward and down from the ankle.
    const Vec3 toe = ankle + 0.085 * kl * glm::normalize(Vec3{0, 0.85, -0.5});
    parts.push_back(cone(ankle, 0.019 * kl, toe, 0.011 * kl, l[2], 0.012 * kl));
  }
  return parts;
}

double body_field(const std::vector<Part>& parts, const Vec3& p) {
  double f = 1e9;
  for (const Part& q : parts) {
    if (p.x < q.lo.x || p.y < q.lo.y || p.z < q.lo.z || p.x > q.hi.x || p.y > q.hi.y || p.z > q.hi.z) continue;
    f = smin(f, q.field(p), q.blend);
  }
  return f;
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ba = b - a;
  const double d = glm::dot(ba, ba);
  const double t = d > 1e-18 ? std::clamp(glm::dot(p - a, ba) / d, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ba));
}

// Up to four joints for a vertex: each part pulls its joint(s) by exp(-distance / falloff), so
// weights change smoothly across the blends between parts.
void weigh(const std::vector<Part>& parts, const Vec3& p, double falloff, std::array<std::uint16_t, 4>& joints,
           std::array<float, 4>& weights) {
  std::array<double, kJointCount> w{};
  std::array<double, kJointCount> nearest;
  nearest.fill(1e9);
  for (const Part& q : parts) {
    const double d = q.field(p);
    auto add = [&](Joint j, double share) {
      if (share <= 0) return;
      const double e = std::exp(-std::max(d, -falloff) / falloff) * share;
      w[index(j)] = std::max(w[index(j)], e);
      nearest[index(j)] = std::min(nearest[index(j)], d);
    };
    if (q.axis < 0) {
      add(q.joint, 1.0);
    } else {
      const double c = q.axis == 3 ? std::abs(p.x) : p[q.axis];
      const double t = smoothstep(q.s0, q.s1, c);
      add(q.joint, 1.0 - t);
      add(q.joint2, t);
    }
  }
  std::array<std::size_t, kJointCount> order;
  for (std::size_t j = 0; j < kJointCount; ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w[a] > w[b] || (w[a] == w[b] && a < b); });
  double sum = 0;
  for (int i = 0; i < 4; ++i) sum += w[order[static_cast<std::size_t>(i)]];
  std::array<double, 4> ws{};
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    joints[k] = static_cast<std::uint16_t>(order[k]);
    ws[k] = w[order[k]] / sum;
    if (ws[k] < 1e-4) ws[k] = 0;  // no joint that barely moves it
  }
  const double s2 = ws[0] + ws[1] + ws[2] + ws[3];
  float total = 0;
  for (int i = 1; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    weights[k] = static_cast<float>(ws[k] / s2);
    if (weights[k] == 0.0f) joints[k] = 0;
    total += weights[k];
  }
  weights[0] = 1.0f - total;  // the float weights sum to 1
}


// Local feature size: the radius of the thinnest part near p (the thin parts' surfaces lie close).
double local_radius(const std::vector<Part>& parts, const Vec3& p) {
  double best = 1e9, r = 0.05;
  for (const Part& q : parts) {
    const double d = std::abs(q.field(p));
    if (d < best + 0.004) {
      const double qr = q.kind == Part::Cone ? std::min(q.ra, q.rb) : std::min({q.b.x, q.b.y, q.b.z});
      if (d < best - 0.004 || qr < r) r = qr;
      best = std::min(best, d);
    }
  }
  return r;
}

Vec3 field_gradient(const std::vector<Part>& parts, const Vec3& p, double e) {
  return Vec3{body_field(parts, p + Vec3{e, 0, 0}) - body_field(parts, p - Vec3{e, 0, 0}),
              body_field(parts, p + Vec3{0, e, 0}) - body_field(parts, p - Vec3{0, e, 0}),
              body_field(parts, p + Vec3{0, 0, e}) - body_field(parts, p - Vec3{0, 0, e})} /
         (2 * e);
}

// Newton steps onto the zero set along the gradient (the gradient barely changes on the way).
Vec3 project(const std::vector<Part>& parts, Vec3 p, double e) {
  const Vec3 g = field_gradient(parts, p, e);
  const double gg = glm::dot(g, g);
  if (gg < 1e-12) return p;
  for (int it = 0; it < 2; ++it) p -= (body_field(parts, p) / gg) * g;
  return p;
}

// Fewer, better triangles: collapse the shortest edges (relative to the local feature size) into
// points projected back onto the surface, as long as the collapse keeps the mesh a closed
// 2-manifold (the link condition) and flips or squashes no triangle.
void decimate(BodyMesh& m, const std::vector<Part>& parts, double h, double scale) {
  const std::size_t nv = m.positions.size();
  std::vector<std::vector<std::uint32_t>> vt(nv);  // triangles round each vertex
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (std::uint32_t v : m.triangles[t]) vt[v].push_back(t);
  std::vector<char> dead_t(m.triangles.size(), 0), dead_v(nv, 0);
  std::vector<double> target(nv);
  for (std::size_t v = 0; v < nv; ++v)
    target[v] = std::clamp(0.45 * local_radius(parts, m.positions[v]), 0.004 * scale, 0.013 * scale);
  std::vector<std::uint32_t> stamp(nv, 0);
  struct Item {
    double cost;
    std::uint32_t a, b, sa, sb;
    bool operator<(const Item& o) const { return cost > o.cost; }
  };
  std::priority_queue<Item> queue;
  auto push = [&](std::uint32_t a, std::uint32_t b) {
    const double c = glm::length(m.positions[a] - m.positions[b]) / std::min(target[a], target[b]);
    if (c < 0.8) queue.push({c, a, b, stamp[a], stamp[b]});
  };
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i)
      if (t[static_cast<std::size_t>(i)] < t[static_cast<std::size_t>((i + 1) % 3)])
        push(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>((i + 1) % 3)]);
  auto ring = [&](std::uint32_t v, std::vector<std::uint32_t>& out) {
    out.clear();
    for (std::uint32_t t : vt[v])
      for (std::uint32_t w : m.triangles[t])
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  std::vector<std::uint32_t> ra, rb, common;
  while (!queue.empty()) {
    const Item it = queue.top();
    queue.pop();
    const std::uint32_t a = it.a, b = it.b;
    if (dead_v[a] || dead_v[b] || stamp[a] != it.sa || stamp[b] != it.sb) continue;
    // Link condition: a and b share exactly the two vertices opposite their edge.
    ring(a, ra);
    ring(b, rb);
    if (!std::binary_search(ra.begin(), ra.end(), b)) continue;
    common.clear();
    std::set_intersection(ra.begin(), ra.end(), rb.begin(), rb.end(), std::back_inserter(common));
    if (common.size() != 2 || ra.size() < 4 || rb.size() < 4) continue;
    const Vec3 p = project(parts, 0.5 * (m.positions[a] + m.positions[b]), 0.25 * h);
    const Vec3 normal_at_p = glm::normalize(field_gradient(parts, p, 0.25 * h));
    // No edge may grow much past its target length, and no triangle left may flip or degenerate.
    const double longest = 1.4 * std::min(target[a], target[b]);
    bool ok = true;
    for (std::uint32_t w : ra) ok = ok && (w == b || glm::length(m.positions[w] - p) <= longest);
    for (std::uint32_t w : rb) ok = ok && (w == a || glm::length(m.positions[w] - p) <= longest);
    if (!ok) continue;
    for (std::uint32_t v : {a, b}) {
      for (std::uint32_t t : vt[v]) {
        const auto& tri = m.triangles[t];
        const bool has_a = tri[0] == a || tri[1] == a || tri[2] == a;
        const bool has_b = tri[0] == b || tri[1] == b || tri[2] == b;
        if (has_a && has_b) continue;  // removed by the collapse
        Vec3 q[3], r[3];
        for (int i = 0; i < 3; ++i) {
          const auto k = static_cast<std::size_t>(i);
          q[i] = m.positions[tri[k]];
          r[i] = tri[k] == v ? p : q[i];
        }
        const Vec3 n0 = glm::cross(q[1] - q[0], q[2] - q[0]), n1 = glm::cross(r[1] - r[0], r[2] - r[0]);
        const double l1 = glm::length(n1);
        const double e = std::max({glm::length(r[1] - r[0]), glm::length(r[2] - r[1]), glm::length(r[0] - r[2])});
        // Squashed to a sliver worse than it was, or turned more than 60 degrees.
        // and every face round the new point must face the way the surface does there.
        if ((l1 < 0.1 * e * e && l1 < glm::length(n0)) || glm::dot(n0, n1) <= 0.5 * glm::length(n0) * l1 ||
            glm::dot(n1, normal_at_p) <= 0.3 * l1) {
          ok = false;
          break;
        }
      }
      if (!ok) break;
    }
    if (!ok) continue;
    // Collapse b into a.
    const std::vector<std::uint32_t> around_b = vt[b];
    for (std::uint32_t t : around_b) {
      auto& tri = m.triangles[t];
      const bool has_a = tri[0] == a || tri[1] == a || tri[2] == a;
      if (has_a) {
        dead_t[t] = 1;
        for (std::uint32_t w : tri) {
          auto& l = vt[w];
          l.erase(std::remove(l.begin(), l.end(), t), l.end());
        }
      } else {
        for (auto& w : tri)
          if (w == b) w = a;
        vt[a].push_back(t);
      }
    }
    vt[b].clear();
    dead_v[b] = 1;
    m.positions[a] = p;
    target[a] = std::min(target[a], target[b]);
    ++stamp[a];
    ring(a, ra);
    for (std::uint32_t w : ra) push(std::min(a, w), std::max(a, w));
  }
  // Compact.
  std::vector<std::uint32_t> remap(nv, 0);
  std::vector<Vec3> pos;
  for (std::size_t v = 0; v < nv; ++v)
    if (!dead_v[v] && !vt[v].empty()) {
      remap[v] = static_cast<std::uint32_t>(pos.size());
      pos.push_back(m.positions[v]);
    }
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (!dead_t[t]) tris.push_back({remap[m.triangles[t][0]], remap[m.triangles[t][1]], remap[m.triangles[t][2]]});
  m.positions = std::move(pos);
  m.triangles = std::move(tris);
}

BodyMesh build(const Rig& rig, const BodyMeshOptions& opt) {
  const std::vector<Part> parts = body_parts(rig);
  const double h = opt.resolution * rig.params.arm_length / 0.75;
  if (!(h > 0) || !std::isfinite(h)) throw InvalidArgument("body mesh: resolution must be a positive length");
  Vec3 lo(1e9), hi(-1e9);
  for (const Part& q : parts) lo = glm::min(lo, q.lo), hi = glm::max(hi, q.hi);
  lo -= Vec3(2 * h), hi += Vec3(2 * h);
  const auto nx = static_cast<std::size_t>(std::ceil((hi.x - lo.x) / h)) + 1;
  const auto ny = static_cast<std::size_t>(std::ceil((hi.y - lo.y) / h)) + 1;
  const auto nz = static_cast<std::size_t>(std::ceil((hi.z - lo.z) / h)) + 1;
  if (nx * ny * nz > 60'000'000) throw InvalidArgument("body mesh: resolution too fine for the body's size");
  auto node = [&](std::size_t i, std::size_t j, std::size_t k) { return (k * ny + j) * nx + i; };
  auto node_pos = [&](std::size_t n) {
    const std::size_t i = n % nx, j = (n / nx) % ny, k = n / (nx * ny);
    return lo + h * Vec3{static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)};
  };
  // The field on the grid, with no node exactly on the surface (so no degenerate triangles).
  std::vector<float> f(nx * ny * nz, 1.0f);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j) {
      const double y = lo.y + h * static_cast<double>(j), z = lo.z + h * static_cast<double>(k);
      std::vector<const Part*> row;
      for (const Part& q : parts)
        if (y >= q.lo.y && y <= q.hi.y && z >= q.lo.z && z <= q.hi.z) row.push_back(&q);
      if (row.empty()) continue;
      for (std::size_t i = 0; i < nx; ++i) {
        const Vec3 p{lo.x + h * static_cast<double>(i), y, z};
        double v = 1e9;
        for (const Part* q : row)
          if (p.x >= q->lo.x && p.x <= q->hi.x) v = smin(v, q->field(p), q->blend);
        v = std::clamp(v, -1.0, 1.0);
        if (std::abs(v) < 1e-7) v = 1e-7;
        f[node(i, j, k)] = static_cast<float>(v);
      }
    }

  BodyMesh m;
  std::unordered_map<std::uint64_t, std::uint32_t> edge_vertex;
  auto crossing = [&](std::size_t a, std::size_t b) -> std::uint32_t {
    if (a > b) std::swap(a, b);
    const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const Vec3 pa = node_pos(a), pb = node_pos(b);
    double fa = f[a], fb = f[b];
    // The zero of the exact field along the edge: regula falsi from the grid values.
    double ta = 0, tb = 1, t = fa / (fa - fb);
    for (int it2 = 0; it2 < 6; ++it2) {
      t = std::clamp(t, ta + 1e-3 * (tb - ta), tb - 1e-3 * (tb - ta));
      const double ft = body_field(parts, pa + t * (pb - pa));
      if ((ft < 0) == (fa < 0)) ta = t, fa = ft;
      else tb = t, fb = ft;
      t = ta + (tb - ta) * fa / (fa - fb);
    }
    t = std::clamp(t, 1e-3, 1 - 1e-3);
    const auto id = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back(pa + t * (pb - pa));
    edge_vertex.emplace(key, id);
    return id;
  };
  // Freudenthal's six tetrahedra of a cube (corner bits x=1, y=2, z=4), all on the 0-7 diagonal:
  // the same split in every cube, so neighbouring cubes' faces match and the surface is closed.
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  auto corner_offset = [](int c) { return Vec3{double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; };
  // Orientation sign of each tetrahedron in its listed order.
  int tet_sign[6];
  for (int t = 0; t < 6; ++t) {
    const Vec3 p0 = corner_offset(kTets[t][0]);
    const double d = glm::dot(glm::cross(corner_offset(kTets[t][1]) - p0, corner_offset(kTets[t][2]) - p0),
                              corner_offset(kTets[t][3]) - p0);
    tet_sign[t] = d > 0 ? 1 : -1;
  }
  auto parity = [](const int* perm) {
    int inv = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) inv += perm[i] > perm[j];
    return inv % 2 ? -1 : 1;
  };
  for (std::size_t k = 0; k + 1 < nz; ++k)
    for (std::size_t j = 0; j + 1 < ny; ++j)
      for (std::size_t i = 0; i + 1 < nx; ++i) {
        std::size_t n[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          n[c] = node(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          inside += f[n[c]] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        for (int t = 0; t < 6; ++t) {
          std::size_t v[4];
          bool in[4];
          int count = 0;
          for (int q = 0; q < 4; ++q) {
            v[q] = n[kTets[t][q]];
            in[q] = f[v[q]] < 0;
            count += in[q];
          }
          if (count == 0 || count == 4) continue;
          // Order the vertices (inside ones first for 1 and 2 inside, the outside one first for
          // 3) and make the order positively oriented by swapping the last two if needed.
          int perm[4], w = 0;
          const bool first_in = count != 3;
          for (int q = 0; q < 4; ++q)
            if (in[q] == first_in) perm[w++] = q;
          for (int q = 0; q < 4; ++q)
            if (in[q] != first_in) perm[w++] = q;
          if (tet_sign[t] * parity(perm) < 0) std::swap(perm[2], perm[3]);
          const std::size_t a = v[perm[0]], b = v[perm[1]], c = v[perm[2]], d = v[perm[3]];
          if (count == 1) {
            m.triangles.push_back({crossing(a, b), crossing(a, c), crossing(a, d)});
          } else if (count == 3) {  // a is the one outside: the face looks back at it
            m.triangles.push_back({crossing(a, b), crossing(a, d), crossing(a, c)});
          } else {  // a, b inside; c, d outside: the quad ac, ad, bd, bc
            const std::uint32_t ac = crossing(a, c), ad = crossing(a, d), bd = crossing(b, d), bc = crossing(b, c);
            m.triangles.push_back({ac, ad, bd});
            m.triangles.push_back({ac, bd, bc});
          }
        }
      }

  edge_vertex.clear();
  decimate(m, parts, h, rig.params.arm_length / 0.75);

  const double falloff = 0.014 * rig.params.arm_length / 0.75;
  const std::size_t nv = m.positions.size();
  m.normals.resize(nv);
  m.joints.resize(nv);
  m.weights.resize(nv);
  const RigPose rest = rest_pose(rig);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3& p = m.positions[v];
    const double e = 0.25 * h;
    const Vec3 g{body_field(parts, p + Vec3{e, 0, 0}) - body_field(parts, p - Vec3{e, 0, 0}),
                 body_field(parts, p + Vec3{0, e, 0}) - body_field(parts, p - Vec3{0, e, 0}),
                 body_field(parts, p + Vec3{0, 0, e}) - body_field(parts, p - Vec3{0, 0, e})};
    m.normals[v] = glm::length(g) > 1e-15 ? glm::normalize(g) : Vec3{0, 0, 1};
    weigh(parts, p, falloff, m.joints[v], m.weights[v]);
    m.body_radius = std::max(m.body_radius, distance_to_skeleton(rest, p));
  }
  return m;
}

}  // namespace

RigPose rest_pose(const Rig& rig) {
  RigPose p;
  p.position = rig.rest_position;
  p.rotation.fill(Quat(1, 0, 0, 0));
  return p;
}

double distance_to_skeleton(const RigPose& pose, const Vec3& p) {
  double d = 1e300;
  for (std::size_t j = 1; j < kJointCount; ++j) {
    const auto parent = static_cast<std::size_t>(joint_parent(static_cast<Joint>(j)));
    d = std::min(d, segment_distance(p, pose.position[parent], pose.position[j]));
  }
  return d;
}

BodyMesh make_body_mesh(const Rig& rig, const BodyMeshOptions& options) {
  // A few recent meshes, by parameters and resolution: exports and redraws reuse them.
  static std::mutex mutex;
  struct Entry {
    GibbonParams params;
    double resolution;
    BodyMesh mesh;
  };
  static std::vector<Entry> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const Entry& e : cache)
      if (e.params == rig.params && e.resolution == options.resolution) return e.mesh;
  }
  BodyMesh m = build(rig, options);
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 4) cache.erase(cache.begin());
  cache.push_back({rig.params, options.resolution, m});
  return m;
}

SkinnedMesh skin(const BodyMesh& mesh, const Rig& rig, const RigPose& pose) {
  SkinnedMesh out;
  skin(mesh, rig, pose, out);
  return out;
}

void skin(const BodyMesh& mesh, const Rig& rig, const RigPose& pose, SkinnedMesh& out) {
  const std::size_t n = mesh.positions.size();
  if (mesh.weights.size() != n || mesh.joints.size() != n || mesh.normals.size() != n)
    throw InvalidArgument("skin: the mesh has " + std::to_string(n) + " positions but " +
                          std::to_string(mesh.normals.size()) + " normals, " + std::to_string(mesh.joints.size()) +
                          " joint sets and " + std::to_string(mesh.weights.size()) + " weight sets");
  out.positions.resize(n);
  out.normals.resize(n);
  // Each joint's rest-to-pose map as a rotation and a translation: x -> R x + t.
  std::array<glm::dmat3, kJointCount> rot;
  std::array<Vec3, kJointCount> shift;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    rot[j] = glm::mat3_cast(pose.rotation[j]);
    shift[j] = pose.position[j] - rot[j] * rig.rest_position[j];
  }
  for (std::size_t v = 0; v < n; ++v) {
    Vec3 p{0.0}, q{0.0};
    double sum = 0.0;  // float weights sum to 1 only to 6e-8: divide by it, so the rest pose is exact
    for (int i = 0; i < 4; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double w = mesh.weights[v][k];
      if (w == 0.0) continue;
      const std::size_t j = mesh.joints[v][k];
      if (j >= kJointCount) throw InvalidArgument("skin: vertex " + std::to_string(v) + " names joint " + std::to_string(j) +
                                                  "; joints are 0 to " + std::to_string(kJointCount - 1));
      p += w * (rot[j] * mesh.positions[v] + shift[j]);
      q += w * (rot[j] * mesh.normals[v]);
      sum += w;
    }
    out.positions[v] = sum > 0 ? p / sum : mesh.positions[v];
    const double len = glm::length(q);
    out.normals[v] = len > 1e-12 ? q / len : mesh.normals[v];
  }
}

}  // namespace brachiate
