// The segment query's branch and bound tightens its bound (best_) while CGAL's traversal walks the
// tree, so a node a child of which was entered may no longer pass do_intersect when CGAL's debug
// build re-checks it (AABB_node.h's precondition): pruning working as meant, not a wrong answer
// (the tests compare every query with every triangle tried in turn). Preconditions are off here.
#define CGAL_NO_PRECONDITIONS
// Clearance queries on a CGAL AABB tree of the mesh's triangles: point distances with CGAL's own
// queries, segment distances by a branch-and-bound traversal of the same tree (CGAL has no
// segment-triangle distance in 5.5), with the exact segment-triangle closest points at the leaves.
#include <brachiate/error.hpp>

#include "geometry_closest.hpp"
#include "geometry_impl.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>

namespace brachiate {
namespace detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tri3 = K::Triangle_3;
using TriIt = std::vector<Tri3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriIt>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

struct ClearanceTree {
  std::vector<Tri3> triangles;
  Tree tree;
};

K::Point_3 P(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 V(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

const ClearanceTree& tree_of(const Geometry::Impl& g) {
  std::call_once(g.tree_once, [&] {
    auto t = std::make_shared<ClearanceTree>();
    t->triangles.reserve(g.triangles.size());
    for (const Triangle& f : g.triangles)
      t->triangles.emplace_back(P(g.vertices[f[0]]), P(g.vertices[f[1]]), P(g.vertices[f[2]]));
    t->tree.insert(t->triangles.cbegin(), t->triangles.cend());
    t->tree.build();
    if (!t->triangles.empty()) t->tree.accelerate_distance_queries();
    g.tree = std::move(t);
  });
  return *static_cast<const ClearanceTree*>(g.tree.get());
}

// A lower bound of the distance from segment a-b to a box: the larger of the gap between the
// segment's own box and it, and the distance to its centre less its half diagonal.
double segment_box_bound(const Vec3& a, const Vec3& b, const CGAL::Bbox_3& box) {
  const Vec3 lo{box.xmin(), box.ymin(), box.zmin()}, hi{box.xmax(), box.ymax(), box.zmax()};
  const Vec3 slo = glm::min(a, b), shi = glm::max(a, b);
  const Vec3 gap = glm::max(Vec3(0.0), glm::max(lo - shi, slo - hi));
  if (a == b) return glm::length(gap);  // a point: the gap is its distance to the box
  const Vec3 c = 0.5 * (lo + hi);
  const double sphere = glm::length(c - closest_on_segment(c, a, b)) - 0.5 * glm::length(hi - lo);
  return std::max(glm::length(gap), sphere);
}

// Traversal traits for CGAL's AABB_tree::traversal_with_priority: nearer boxes first, a box only
// entered while it may hold something nearer than the best so far.
class SegmentDistance {
 public:
  using Node = CGAL::AABB_node<Traits>;
  using Priority = double;
  // With `any`, the traversal stops at the first triangle nearer than the bound (a clearance test
  // needs one, not the nearest).
  SegmentDistance(const Vec3& a, const Vec3& b, double bound, const ClearanceTree& t, bool any = false)
      : a_(a), b_(b), best_(bound), t_(t), any_(any) {}

  bool go_further() const { return best_ > 0.0 && !(any_ && found_); }
  void intersection(const Vec3&, const Primitive& p) {
    const Tri3& tri = *p.id();
    Vec3 s = a_, m;
    double d2;
    if (a_ == b_) {  // a point
      m = closest_on_triangle(a_, V(tri[0]), V(tri[1]), V(tri[2]));
      d2 = glm::dot(m - a_, m - a_);
    } else {
      d2 = segment_triangle(a_, b_, V(tri[0]), V(tri[1]), V(tri[2]), s, m);
    }
    const double d = std::sqrt(d2);
    if (d < best_) {
      best_ = d;
      on_path_ = s;
      on_mesh_ = m;
      triangle_ = static_cast<std::size_t>(p.id() - t_.triangles.cbegin());
      found_ = true;
    }
  }
  bool do_intersect(const Vec3&, const Node& n) const { return segment_box_bound(a_, b_, n.bbox()) < best_; }
  std::pair<bool, double> do_intersect_with_priority(const Vec3&, const Node& n) const {
    const double lb = segment_box_bound(a_, b_, n.bbox());
    return {lb < best_, -lb};
  }

  double best() const { return best_; }
  bool found() const { return found_; }
  Vec3 on_path_{0.0}, on_mesh_{0.0};
  std::size_t triangle_ = 0;

 private:
  Vec3 a_, b_;
  double best_;
  const ClearanceTree& t_;
  bool any_;
  bool found_ = false;
};

struct SegmentResult {
  double distance = INFINITY;
  Vec3 on_path{0.0}, on_mesh{0.0};
  bool found = false;  // below the bound given
};

// The least distance from a-b to the mesh if below `bound`; otherwise found is false. With `any`,
// found says the same but the distance is only some distance below the bound.
SegmentResult segment_query(const ClearanceTree& t, const Vec3& a, const Vec3& b, double bound, bool any = false) {
  SegmentResult r;
  if (t.triangles.empty()) return r;
  // A first bound from the ends and the middle makes the traversal prune from the start.
  for (const Vec3& p : {a, b, 0.5 * (a + b)}) {
    const auto cp = t.tree.closest_point(P(p));
    const double d = glm::length(V(cp) - p);
    if (d < bound) {
      bound = d;
      r = {d, p, V(cp), true};
    }
  }
  if (a == b || (any && r.found)) return r;
  SegmentDistance traits(a, b, bound, t, any);
  if (bound > 0.0) t.tree.traversal_with_priority(a, traits);
  if (traits.found()) r = {traits.best(), traits.on_path_, traits.on_mesh_, true};
  return r;
}

void check_radius(double radius, const char* where) {
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw InvalidArgument(std::string(where) + ": radius is " + std::to_string(radius) +
                          "; it must be a finite number >= 0 (metres)");
}

template <class F>
void parallel_for(std::size_t n, F&& f) {
  const std::size_t workers =
      n < 4096 ? 1 : std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), 16));
  if (workers == 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w * n / workers; i < (w + 1) * n / workers; ++i) f(i);
    });
  for (auto& th : pool) th.join();
}

}  // namespace
}  // namespace detail

using detail::tree_of;

double Geometry::distance(const Vec3& p) const {
  const auto& t = tree_of(*impl_);
  if (t.triangles.empty()) return INFINITY;
  return std::sqrt(t.tree.squared_distance(detail::P(p)));
}

namespace detail {
namespace {

// The winding number along the ray from p in direction d: +1 for each triangle it leaves by the
// front (its normal, by the corners' order, along d), -1 for each it leaves by the back.
int ray_winding(const ClearanceTree& t, const Vec3& p, const Vec3& d) {
  std::vector<TriIt> hits;
  t.tree.all_intersected_primitives(K::Ray_3(P(p), K::Vector_3(d.x, d.y, d.z)), std::back_inserter(hits));
  int w = 0;
  for (const TriIt& tri : hits) {
    const K::Vector_3 n = CGAL::cross_product(tri->vertex(1) - tri->vertex(0), tri->vertex(2) - tri->vertex(0));
    const double f = n.x() * d.x + n.y() * d.y + n.z() * d.z;
    w += f > 0.0 ? 1 : f < 0.0 ? -1 : 0;
  }
  return w;
}

bool inside(const ClearanceTree& t, const Vec3& p) {
  // Directions off every axis and plane, so that a ray rarely meets an edge or a vertex (a ray
  // through one counts it twice, and the other two outvote it), and near straight down: a forest's
  // point has the least mesh below it (no canopy), so the ray meets the fewest boxes of the tree.
  static const Vec3 dirs[3] = {glm::normalize(Vec3{0.1731, 0.0912, -0.9807}),
                               glm::normalize(Vec3{-0.1513, 0.1357, -0.9791}),
                               glm::normalize(Vec3{0.0297, -0.1903, -0.9813})};
  int votes = 0;
  for (int k = 0; k < 3; ++k) {
    votes += ray_winding(t, p, dirs[k]) != 0;
    if (votes == 2 || votes + (2 - k) < 2) break;  // decided
  }
  return votes >= 2;
}

}  // namespace
}  // namespace detail

bool Geometry::inside(const Vec3& p) const {
  if (!impl_->closed) return false;
  const auto& t = tree_of(*impl_);
  if (t.triangles.empty()) return false;
  const CGAL::Bbox_3 b = t.tree.bbox();
  if (p.x < b.xmin() || p.y < b.ymin() || p.z < b.zmin() || p.x > b.xmax() || p.y > b.ymax() || p.z > b.zmax())
    return false;
  return detail::inside(t, p);
}

double Geometry::signed_distance(const Vec3& p) const {
  const double d = distance(p);
  return d > 0.0 && inside(p) ? -d : d;
}

std::vector<double> Geometry::signed_distances(const std::vector<Vec3>& points) const {
  std::vector<double> out = distances(points);
  if (!impl_->closed || out.empty() || !std::isfinite(out[0])) return out;
  detail::parallel_for(points.size(), [&](std::size_t i) {
    if (out[i] > 0.0 && inside(points[i])) out[i] = -out[i];
  });
  return out;
}

Vec3 Geometry::closest_point(const Vec3& p) const {
  const auto& t = tree_of(*impl_);
  if (t.triangles.empty()) throw InvalidArgument(source() + ": closest_point on an empty geometry");
  return detail::V(t.tree.closest_point(detail::P(p)));
}

std::size_t Geometry::closest_triangle(const Vec3& p) const {
  const auto& t = tree_of(*impl_);
  if (t.triangles.empty()) throw InvalidArgument(source() + ": closest_triangle on an empty geometry");
  const auto hit = t.tree.closest_point_and_primitive(detail::P(p));
  return static_cast<std::size_t>(hit.second - t.triangles.cbegin());
}

std::vector<double> Geometry::distances(const std::vector<Vec3>& points) const {
  const auto& t = tree_of(*impl_);
  std::vector<double> out(points.size(), INFINITY);
  if (t.triangles.empty()) return out;
  detail::parallel_for(points.size(), [&](std::size_t i) { out[i] = std::sqrt(t.tree.squared_distance(detail::P(points[i]))); });
  return out;
}

std::vector<Vec3> Geometry::closest_points(const std::vector<Vec3>& points) const {
  const auto& t = tree_of(*impl_);
  if (t.triangles.empty()) throw InvalidArgument(source() + ": closest_points on an empty geometry");
  std::vector<Vec3> out(points.size());
  detail::parallel_for(points.size(), [&](std::size_t i) { out[i] = detail::V(t.tree.closest_point(detail::P(points[i]))); });
  return out;
}

double Geometry::segment_distance(const Vec3& a, const Vec3& b) const {
  return detail::segment_query(tree_of(*impl_), a, b, INFINITY).distance;
}

bool Geometry::segment_clear(const Vec3& a, const Vec3& b, double radius) const {
  detail::check_radius(radius, "segment_clear");
  // Only a distance below the radius matters: the traversal starts with the radius as its bound
  // (the least positive double for radius 0, so that touching the surface is never clear).
  const double bound = std::max(radius, std::numeric_limits<double>::denorm_min());
  return !detail::segment_query(tree_of(*impl_), a, b, bound, true).found;
}

namespace detail {
namespace {

// Whether some triangle lies nearer the segment a-b (or the point a = b) than `bound`: the
// traversal alone, stopping at the first such triangle.
bool any_within(const ClearanceTree& t, const Vec3& a, const Vec3& b, double bound) {
  SegmentDistance traits(a, b, bound, t, true);
  t.tree.traversal_with_priority(a, traits);
  return traits.found();
}

// A margin beyond the rounding of the distances near p (coordinates are at most 1e6 m).
double rounding_margin(const Vec3& p, double size) { return 1e-9 + 1e-12 * (glm::length(p) + size); }

// Whether segments [i, j) of the polyline keep `radius` clear, as segment_clear says of each. The
// points' bounding ball (which holds the segments: it is convex) with nothing within `radius` of
// it, by a margin beyond rounding, clears them all; otherwise each half is tried. A segment with
// nothing within radius plus the margin is clear; one with something near gets segment_clear's
// own test, so that the answer is segment_clear's to the last bit.
bool polyline_clear(const ClearanceTree& t, const std::vector<Vec3>& p, std::size_t i, std::size_t j, double radius,
                    double bound) {
  if (j - i == 1) {
    if (!any_within(t, p[i], p[j], bound + rounding_margin(p[i], glm::length(p[j] - p[i]) + radius))) return true;
    return !segment_query(t, p[i], p[j], bound, true).found;
  }
  Vec3 lo = p[i], hi = p[i];
  for (std::size_t k = i + 1; k <= j; ++k) lo = glm::min(lo, p[k]), hi = glm::max(hi, p[k]);
  const Vec3 c = 0.5 * (lo + hi);
  double ball = 0.0;
  for (std::size_t k = i; k <= j; ++k) ball = std::max(ball, glm::length(p[k] - c));
  if (!any_within(t, c, c, ball + radius + rounding_margin(c, ball + radius))) return true;
  const std::size_t m = i + (j - i) / 2;
  return polyline_clear(t, p, i, m, radius, bound) && polyline_clear(t, p, m, j, radius, bound);
}

}  // namespace
}  // namespace detail

double Geometry::segment_distance(const Vec3& a, const Vec3& b, double below) const {
  const auto& t = tree_of(*impl_);
  if (!(below < INFINITY)) return detail::segment_query(t, a, b, INFINITY).distance;
  if (!(below > 0.0) || !detail::any_within(t, a, b, below)) return INFINITY;
  const auto r = detail::segment_query(t, a, b, below);
  return r.found ? r.distance : INFINITY;
}

bool Geometry::polyline_clear(const std::vector<Vec3>& points, double radius) const {
  detail::check_radius(radius, "polyline_clear");
  if (points.empty()) throw InvalidArgument("polyline_clear: no points; give the body's path as one point or more");
  if (points.size() == 1) return segment_clear(points[0], points[0], radius);
  const auto& t = tree_of(*impl_);
  if (t.triangles.empty()) return true;
  const double bound = std::max(radius, std::numeric_limits<double>::denorm_min());
  return detail::polyline_clear(t, points, 0, points.size() - 1, radius, bound);
}

std::vector<double> Geometry::segment_distances(const std::vector<Vec3>& starts, const std::vector<Vec3>& ends) const {
  if (starts.size() != ends.size())
    throw InvalidArgument("segment_distances: " + std::to_string(starts.size()) + " starts but " +
                          std::to_string(ends.size()) + " ends; give one end per start");
  const auto& t = tree_of(*impl_);
  std::vector<double> out(starts.size(), INFINITY);
  detail::parallel_for(starts.size(), [&](std::size_t i) {
    out[i] = detail::segment_query(t, starts[i], ends[i], INFINITY).distance;
  });
  return out;
}

SweepClearance Geometry::sweep_clearance(const std::vector<Vec3>& points, double radius) const {
  detail::check_radius(radius, "sweep_clearance");
  if (points.empty()) throw InvalidArgument("sweep_clearance: no points; give the body's path as one point or more");
  const auto& t = tree_of(*impl_);
  SweepClearance out;
  out.min_distance = INFINITY;
  out.on_path = points.front();
  double bound = INFINITY;
  const std::size_t segments = points.size() == 1 ? 1 : points.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3& a = points[i];
    const Vec3& b = points.size() == 1 ? points[i] : points[i + 1];
    // Each segment only needs to beat the least so far: one that lies farther, by the distance from
    // its middle less its half length (and a margin beyond rounding), is passed over.
    if (std::isfinite(bound) && !t.triangles.empty()) {
      const Vec3 c = 0.5 * (a + b);
      const double half = 0.5 * glm::length(b - a);
      if (!detail::any_within(t, c, c, half + bound + detail::rounding_margin(c, half + bound))) continue;
    }
    const auto r = detail::segment_query(t, a, b, bound);
    if (r.found && r.distance < out.min_distance) {
      bound = r.distance;
      out.min_distance = r.distance;
      out.segment = i;
      out.on_path = r.on_path;
      out.on_mesh = r.on_mesh;
    }
    if (bound == 0.0) break;
  }
  out.clear = out.min_distance >= radius && out.min_distance > 0.0;
  return out;
}

}  // namespace brachiate
