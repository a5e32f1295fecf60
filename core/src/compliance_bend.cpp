// The branch bending with its compliant holds (issue 16): per mesh vertex, the share of each hold's
// displacement it moves by, from the branch's centre line (compliance.hpp, branch_bend).
#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>

#include "centre_line.hpp"
#include "vector_math.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <unordered_map>

namespace brachiate {

namespace {

constexpr double kReach = 1.5;  // a vertex within this many radii of a centre line is on it

// A centre line with arc lengths and its box (grown by kReach radii).
struct Line {
  std::vector<Vec3> points;
  std::vector<double> radii, arc;
  Vec3 lo{INFINITY}, hi{-INFINITY};

  Line(std::vector<Vec3> p, std::vector<double> r) : points(std::move(p)), radii(std::move(r)) {
    arc = detail::arc_lengths(points);
    const double grow = kReach * *std::max_element(radii.begin(), radii.end());
    for (const Vec3& q : points) lo = glm::min(lo, q - grow), hi = glm::max(hi, q + grow);
  }
  bool in_box(const Vec3& p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
  // The closest point of the centre line: distance and arc length.
  std::pair<double, double> closest(const Vec3& p) const { return detail::closest_on_line(points, arc, p); }
  double radius_at(double s) const { return detail::radius_along(arc, radii, s); }
  double length() const { return arc.back(); }
};

using Weights = std::map<std::size_t, double>;  // hold index -> share of its displacement

Weights mix(const Weights& a, double wa, const Weights& b, double wb) {
  Weights out;
  for (const auto& [h, w] : a) out[h] += wa * w;
  for (const auto& [h, w] : b) out[h] += wb * w;
  return out;
}

// The deflection shape y(s) / y(s_hold) on [0, s_hold] of a beam clamped at s = 0 with a load at
// s_hold: y'' = (s_hold - s) / (E I(s)), integrated twice on a grid (E cancels).
std::vector<double> deflection_shape(const Line& line, double s_hold, int n) {
  const double h = s_hold / n;
  std::vector<double> y(static_cast<std::size_t>(n) + 1, 0.0), curv(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double r = line.radius_at(i * h);
    curv[static_cast<std::size_t>(i)] = (s_hold - i * h) / (r * r * r * r);
  }
  double slope = 0.0;
  for (std::size_t i = 1; i <= static_cast<std::size_t>(n); ++i) {
    const double next = slope + 0.5 * h * (curv[i - 1] + curv[i]);
    y[i] = y[i - 1] + 0.5 * h * (slope + next);
    slope = next;
  }
  for (double& v : y) v /= y.back();
  return y;
}

// How one branch moves: its base by `base` (inherited from the fork), its holds (sorted by arc
// length) each by their own displacement, the beam's shape from the base to the first hold, linear
// between holds (smoothly), rigid beyond the last one (or fading out over `fade` when the tip is not known).
struct BranchMotion {
  Line line;
  Weights base;
  std::vector<std::pair<double, std::size_t>> holds;  // (arc length, hold index)
  std::vector<double> shape;                          // y / y(s_1) on [0, s_1]
  double fade = 0.0;

  explicit BranchMotion(Line l) : line(std::move(l)) {}

  void finish() {
    std::sort(holds.begin(), holds.end());
    if (!holds.empty() && holds.front().first > 1e-9) shape = deflection_shape(line, holds.front().first, 400);
  }
  bool moves() const { return !holds.empty() || !base.empty(); }
  Weights at(double s) const {
    if (holds.empty()) return base;
    const double s1 = holds.front().first;
    if (s <= s1) {
      double y = 1.0;
      if (!shape.empty()) {
        const double x = std::clamp(s / s1, 0.0, 1.0) * (static_cast<double>(shape.size()) - 1);
        const auto i = std::min(static_cast<std::size_t>(x), shape.size() - 2);
        y = shape[i] + (x - static_cast<double>(i)) * (shape[i + 1] - shape[i]);
      }
      return mix(base, 1.0 - y, {{holds.front().second, 1.0}}, y);
    }
    for (std::size_t k = 0; k + 1 < holds.size(); ++k) {
      const auto& [sa, a] = holds[k];
      const auto& [sb, b] = holds[k + 1];
      if (s <= sb) {
        // Flat at both holds (a smoothstep): a straight line between them kinks the bark under each.
        const double u = sb > sa ? detail::smoothstep((s - sa) / (sb - sa)) : 1.0;
        return mix({{a, 1.0}}, 1.0 - u, {{b, 1.0}}, u);
      }
    }
    double w = 1.0;
    if (fade > 0) w = 1.0 - detail::smoothstep(std::clamp((s - holds.back().first) / fade, 0.0, 1.0));
    return {{holds.back().second, w}};
  }
};

}  // namespace

BranchBend branch_bend(const Geometry& mesh, const Scene& scene, const std::vector<Branch>& branches,
                       const WoodParams& wood) {
  if (!(std::isfinite(wood.youngs_modulus) && wood.youngs_modulus > 0))
    throw InvalidArgument("branch_bend: WoodParams.youngs_modulus is " + std::to_string(wood.youngs_modulus) +
                          "; it must be above 0 Pa");
  BranchBend out;
  if (!scene.world.branches || mesh.empty()) return out;
  const double g = glm::length(scene.world.gravity);
  const Vec3 up = g > 0 ? -scene.world.gravity / g : Vec3{0, 0, 1};

  std::vector<BranchMotion> lines;
  std::vector<std::int64_t> tree;
  std::unordered_map<std::int64_t, std::size_t> by_id;
  for (const Branch& b : branches) {
    if (b.points.size() < 2 || b.radii.size() != b.points.size()) continue;
    by_id.emplace(b.id, lines.size());
    lines.emplace_back(Line(b.points, b.radii));
    tree.push_back(b.tree);
  }
  const std::size_t real = lines.size();

  // Holds on a branch the list does not have, but with a direction: one straight-ish branch
  // through the holds of each branch id (each hold alone without one), sorted along it.
  std::map<std::pair<bool, std::int64_t>, std::vector<std::pair<const Handhold*, std::size_t>>> groups;
  for (const Handhold& h : scene.handholds) {
    const Compliance* c = active_compliance(scene, h);
    if (!c) continue;
    std::size_t line = real;
    if (h.branch)
      if (auto it = by_id.find(*h.branch); it != by_id.end()) line = it->second;
    if (line == real && (!h.direction || glm::length(*h.direction) < 1e-9)) continue;
    const std::size_t index = out.holds.size();
    out.holds.push_back(h.id);
    if (line < real) {
      lines[line].holds.push_back({lines[line].line.closest(h.position).second, index});
    } else {
      const auto key = h.branch ? std::make_pair(true, *h.branch) : std::make_pair(false, static_cast<std::int64_t>(index));
      groups[key].push_back({&h, index});
    }
  }
  for (auto& [key, holds] : groups) {
    // The centre under each hold (it sits on the branch's top, across its own direction), chained
    // from the hindmost one (no other behind it along its direction) to the nearest next.
    auto dir = [](const Handhold& h) { return glm::normalize(*h.direction); };
    auto centre = [&](const Handhold& h) {
      const Vec3 hd = dir(h), across = up - glm::dot(up, hd) * hd;
      return h.position - h.radius * detail::safe_normalize(across, up);
    };
    std::size_t start = 0;
    for (std::size_t i = 0; i < holds.size(); ++i) {
      bool hindmost = true;
      for (std::size_t j = 0; j < holds.size(); ++j)
        hindmost = hindmost && (i == j || glm::dot(centre(*holds[j].first) - centre(*holds[i].first), dir(*holds[i].first)) > 0);
      if (hindmost) { start = i; break; }
    }
    std::swap(holds[0], holds[start]);
    for (std::size_t k = 1; k < holds.size(); ++k) {
      const Vec3 at = centre(*holds[k - 1].first);
      std::size_t best = k;
      for (std::size_t j = k + 1; j < holds.size(); ++j)
        if (glm::length(centre(*holds[j].first) - at) < glm::length(centre(*holds[best].first) - at)) best = j;
      std::swap(holds[k], holds[best]);
    }
    // The clamp as far back as the first hold's cantilever of its radius and stiffness is long.
    auto length = [&](const Handhold& h) {
      const double r = std::max(h.radius, 1e-3);
      const double inertia = std::numbers::pi * r * r * r * r / 4.0;
      return std::clamp(std::cbrt(3.0 * wood.youngs_modulus * inertia / h.compliance->stiffness), 4 * r, 10.0);
    };
    const Handhold& first = *holds.front().first;
    const Handhold& last = *holds.back().first;
    std::vector<Vec3> pts = {centre(first) - length(first) * dir(first)};
    std::vector<double> radii = {std::max(first.radius, 1e-3)};
    for (const auto& [h, index] : holds) {
      const Vec3 c = centre(*h);
      if (glm::length(c - pts.back()) < 1e-9) continue;
      pts.push_back(c);
      radii.push_back(std::max(h->radius, 1e-3));
    }
    pts.push_back(centre(last) + 0.5 * length(last) * dir(last));
    radii.push_back(std::max(last.radius, 1e-3));
    lines.emplace_back(Line(pts, radii));
    lines.back().fade = 0.5 * length(last);
    for (const auto& [h, index] : holds) lines.back().holds.push_back({lines.back().line.closest(h->position).second, index});
  }
  if (out.holds.empty()) return out;
  for (BranchMotion& m : lines) m.finish();

  // Forks: a branch's parent is the branch of its tree whose centre line, past its own base, its
  // first point lies on (a sibling from the same fork starts there: it is passed over).
  std::vector<std::vector<std::pair<std::size_t, double>>> children(real);
  std::vector<bool> has_parent(real, false);
  for (std::size_t c = 0; c < real; ++c) {
    const Vec3 p = lines[c].line.points.front();
    double best = INFINITY, at = 0.0;
    std::size_t parent = real;
    for (std::size_t q = 0; q < real; ++q) {
      if (q == c || tree[q] != tree[c] || !lines[q].line.in_box(p)) continue;
      const auto [dist, s] = lines[q].line.closest(p);
      if (s < 1e-9 || dist > kReach * lines[q].line.radius_at(s) + lines[c].line.radii.front()) continue;
      if (dist < best) best = dist, at = s, parent = q;
    }
    if (parent < real) children[parent].push_back({c, at}), has_parent[c] = true;
  }
  // Inherit the forks' motion from the roots down (each branch once: a skeleton may loop).
  std::vector<bool> seen(real, false);
  std::vector<std::size_t> order;
  for (std::size_t r = 0; r < real; ++r)
    if (!has_parent[r]) order.push_back(r), seen[r] = true;
  for (std::size_t k = 0; k < order.size(); ++k)
    for (const auto& [c, s] : children[order[k]]) {
      if (seen[c]) continue;
      seen[c] = true;
      lines[c].base = lines[order[k]].at(s);
      std::erase_if(lines[c].base, [](const auto& e) { return e.second < 1e-6; });
      order.push_back(c);
    }

  // Each vertex on the branch whose bark it is nearest to (its distance from the tube of that
  // branch's radius), among those it lies within kReach radii of, moving as that branch does.
  // Nearest in radii instead gave the bark of a thin twig near its fork to the thick branch it
  // forks from: 1 cm out from a 1 cm twig is 1 of its radii, but 5 cm from a 6 cm branch's line
  // is 0.8 of those (the bundled forest's hold 47: its bark moved with the holds of the branch
  // below, not with its own).
  const std::vector<Vec3>& verts = mesh.vertices();
  std::vector<std::size_t> moving;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].moves()) moving.push_back(i);
  for (std::size_t v = 0; v < verts.size(); ++v) {
    const Vec3& p = verts[v];
    bool near = false;
    for (std::size_t i : moving) near = near || lines[i].line.in_box(p);
    if (!near) continue;
    double best = INFINITY, at = 0.0;
    std::size_t own = lines.size();
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (!lines[i].line.in_box(p)) continue;
      const auto [dist, s] = lines[i].line.closest(p);
      const double r = lines[i].line.radius_at(s);
      const double off_bark = std::abs(dist - r);
      if (dist <= kReach * r && off_bark < best) best = off_bark, at = s, own = i;
    }
    if (own == lines.size() || !lines[own].moves()) continue;
    std::vector<std::pair<double, std::size_t>> w;
    for (const auto& [hold, share] : lines[own].at(at))
      if (share >= 1e-6) w.push_back({share, hold});
    if (w.empty()) continue;
    std::sort(w.begin(), w.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    w.resize(std::min<std::size_t>(w.size(), 3));
    double sum = 0.0;
    for (const auto& e : w) sum += e.first;
    std::array<std::uint16_t, 3> j{0, 0, 0};
    std::array<float, 3> f{0, 0, 0};
    for (std::size_t k = 0; k < w.size(); ++k) {
      j[k] = static_cast<std::uint16_t>(w[k].second);
      f[k] = static_cast<float>(sum > 1.0 ? w[k].first / sum : w[k].first);  // overlapping fallbacks
    }
    out.vertices.push_back(static_cast<std::uint32_t>(v));
    out.joints.push_back(j);
    out.weights.push_back(f);
  }
  if (out.holds.size() > 65535) throw InvalidArgument("branch_bend: more than 65535 compliant holds bend the mesh");
  return out;
}

std::vector<Vec3> bent_vertices(const Geometry& mesh, const BranchBend& bend, const std::vector<HoldTrack>& tracks,
                                std::size_t frame) {
  std::vector<Vec3> out = mesh.vertices();
  std::unordered_map<HandholdId, const HoldTrack*> by_hold;
  for (const HoldTrack& t : tracks) by_hold.emplace(t.hold, &t);
  std::vector<Vec3> moved(bend.holds.size(), Vec3{0.0});
  for (std::size_t i = 0; i < bend.holds.size(); ++i) {
    const auto it = by_hold.find(bend.holds[i]);
    if (it == by_hold.end()) continue;
    if (frame >= it->second->position.size())
      throw InvalidArgument("bent_vertices: frame " + std::to_string(frame) + " is beyond hold " +
                            std::to_string(bend.holds[i]) + "'s track of " +
                            std::to_string(it->second->position.size()) + " frames");
    moved[i] = it->second->position[frame] - it->second->rest;
  }
  for (std::size_t k = 0; k < bend.vertices.size(); ++k) {
    Vec3 d{0.0};
    for (std::size_t s = 0; s < 3; ++s) d += static_cast<double>(bend.weights[k][s]) * moved[bend.joints[k][s]];
    out[bend.vertices[k]] += d;
  }
  return out;
}

}  // namespace brachiate
