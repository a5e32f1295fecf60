// Branch centre lines from CGAL's mean curvature flow skeleton, one connected part at a time (the
// flow needs a closed mesh of one component), chained into branches between forks and tips.

// ---- A deterministic allocator for the flow. CGAL's Mean_curvature_flow_skeletonization works on
// a Polyhedron_3 whose handles are pointers, and it orders its edge collapses by them (a
// std::set<edge_descriptor>): with the heap's addresses, the same mesh gave another skeleton
// from run to run (357 branches of 2,623-2,646 points on the bundled forest, and Handholds from
// Geometry 525-533 holds for one seed). The Polyhedron's allocator is CGAL_ALLOCATOR, so this
// translation unit (and only it: nothing else here includes CGAL, and the flow's types do not
// leave it) defines that to an arena whose addresses are a function of the sequence of
// allocations alone: one reserved span of address space, bumped through, with freed blocks
// reused last-in first-out by size. No library provides an allocator with that guarantee.
#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <unordered_map>
#include <vector>

namespace brachiate::skeleton_arena {

class Arena {
 public:
  static constexpr std::size_t kReserve = std::size_t{64} << 30;  // address space, not memory
  static constexpr std::size_t kCommit = std::size_t{64} << 20;
  Arena() {
    void* p = ::mmap(nullptr, kReserve, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    base_ = static_cast<char*>(p);
  }
  ~Arena() { ::munmap(base_, kReserve); }
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  void* allocate(std::size_t bytes, std::size_t align) {
    const std::size_t size = round(bytes);
    if (align <= 16) {
      auto it = free_.find(size);
      if (it != free_.end() && !it->second.empty()) {
        void* p = it->second.back();
        it->second.pop_back();
        return p;
      }
    }
    std::size_t at = (top_ + align - 1) / align * align;
    if (at + size > committed_) {
      const std::size_t want = (at + size + kCommit - 1) / kCommit * kCommit;
      if (want > kReserve || ::mprotect(base_ + committed_, want - committed_, PROT_READ | PROT_WRITE) != 0)
        throw std::bad_alloc();
      committed_ = want;
    }
    top_ = at + size;
    return base_ + at;
  }
  void deallocate(void* p, std::size_t bytes) { free_[round(bytes)].push_back(p); }
  bool owns(const void* p) const {
    const auto* c = static_cast<const char*>(p);
    return c >= base_ && c < base_ + kReserve;
  }

 private:
  static std::size_t round(std::size_t bytes) { return (std::max<std::size_t>(bytes, 1) + 15) / 16 * 16; }
  char* base_ = nullptr;
  std::size_t top_ = 0, committed_ = 0;
  std::unordered_map<std::size_t, std::vector<void*>> free_;
};

// The arena of the flow running on this thread (skeleton_branches sets it), else none: then the
// allocator is the global one.
inline thread_local Arena* current = nullptr;

template <class T>
struct Allocator {
  using value_type = T;
  Allocator() = default;
  template <class U>
  Allocator(const Allocator<U>&) {}
  T* allocate(std::size_t n) {
    if (current) return static_cast<T*>(current->allocate(n * sizeof(T), alignof(T)));
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{alignof(T)}));
  }
  void deallocate(T* p, std::size_t n) {
    if (current && current->owns(p)) return current->deallocate(p, n * sizeof(T));
    ::operator delete(p, std::align_val_t{alignof(T)});
  }
  template <class U>
  bool operator==(const Allocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const Allocator<U>&) const { return false; }
};

// Sets this thread's arena for its lifetime; every object of the flow must die before it.
class Scope {
 public:
  Scope() : previous_(current) { current = &arena_; }
  ~Scope() { current = previous_; }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  Arena arena_;
  Arena* previous_;
};

}  // namespace brachiate::skeleton_arena

#define CGAL_ALLOCATOR(T) brachiate::skeleton_arena::Allocator<T>
// ---- end of the deterministic allocator

#include <brachiate/branch_skeleton.hpp>
#include <brachiate/error.hpp>

#include "geometry_impl.hpp"

#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace brachiate {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<Mesh>;
using Skeleton = Skeletonization::Skeleton;
using SkVertex = boost::graph_traits<Skeleton>::vertex_descriptor;

Vec3 V(const Point& p) { return {p.x(), p.y(), p.z()}; }

void check(bool ok, const char* field, double value, const char* range) {
  if (ok) return;
  std::ostringstream s;
  s << "SkeletonParams." << field << " is " << value << "; it must be " << range;
  throw InvalidArgument(s.str());
}

// Chains of the skeleton graph between vertices whose degree is not 2; a loop with no such vertex
// is cut at its first vertex.
void chains(const Skeleton& sk, const Mesh& part, std::int64_t tree, double min_tip, std::vector<Branch>& out) {
  const std::size_t n = boost::num_vertices(sk);
  if (n == 0) return;
  auto degree = [&](SkVertex v) { return boost::out_degree(v, sk); };
  std::vector<std::vector<bool>> used(n);
  for (SkVertex v = 0; v < n; ++v) used[v].assign(degree(v), false);
  auto neighbours = [&](SkVertex v) {
    std::vector<SkVertex> r;
    for (auto [e, end] = boost::out_edges(v, sk); e != end; ++e) r.push_back(boost::target(*e, sk));
    return r;
  };
  auto mark = [&](SkVertex a, SkVertex b) {
    auto na = neighbours(a);
    for (std::size_t k = 0; k < na.size(); ++k)
      if (na[k] == b && !used[a][k]) {
        used[a][k] = true;
        break;
      }
  };
  auto walk = [&](SkVertex start, std::size_t k) {
    std::vector<SkVertex> chain{start};
    SkVertex prev = start, cur = neighbours(start)[k];
    used[start][k] = true;
    mark(cur, start);
    chain.push_back(cur);
    while (degree(cur) == 2 && cur != start) {
      const auto nb = neighbours(cur);
      std::size_t next = nb[0] == prev ? 1 : 0;
      if (nb[0] == prev && nb[1] == prev) break;  // a double edge
      if (used[cur][next]) break;
      used[cur][next] = true;
      prev = cur;
      cur = nb[next];
      mark(cur, prev);
      chain.push_back(cur);
    }
    return chain;
  };
  std::vector<std::vector<SkVertex>> found;
  for (SkVertex v = 0; v < n; ++v) {
    if (degree(v) == 2) continue;
    for (std::size_t k = 0; k < degree(v); ++k)
      if (!used[v][k]) found.push_back(walk(v, k));
  }
  for (SkVertex v = 0; v < n; ++v)  // loops of degree-2 vertices only
    for (std::size_t k = 0; k < degree(v); ++k)
      if (!used[v][k]) found.push_back(walk(v, k));

  for (auto& c : found) {
    if (c.size() < 2) continue;
    const bool first_tip = degree(c.front()) == 1, last_tip = degree(c.back()) == 1;
    // Fork to tip; else lower end first.
    if ((first_tip && !last_tip) || (first_tip == last_tip && sk[c.front()].point.z() > sk[c.back()].point.z()))
      std::reverse(c.begin(), c.end());
    Branch b;
    b.tree = tree;
    for (SkVertex v : c) b.points.push_back(V(sk[v].point));
    // The radius at a point: the mean distance of its collapsed surface points from the branch's
    // line through it (the distance across the branch). The distance to the point itself, the
    // method's own reading, counts the surface points' spread along the branch too: 10% over on a
    // cylinder whose skeleton points are 2.5 ring spacings apart.
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto& corr = sk[c[i]].vertices;
      if (corr.empty()) {
        b.radii.push_back(-1.0);
        continue;
      }
      const Vec3 t = glm::normalize(b.points[std::min(i + 1, c.size() - 1)] - b.points[i > 0 ? i - 1 : 0]);
      double sum = 0;
      for (auto mv : corr) {
        const Vec3 d = V(part.point(mv)) - b.points[i];
        sum += glm::length(d - t * glm::dot(d, t));
      }
      b.radii.push_back(sum / static_cast<double>(corr.size()));
    }
    double length = 0;
    for (std::size_t i = 1; i < b.points.size(); ++i) length += glm::length(b.points[i] - b.points[i - 1]);
    if ((first_tip || last_tip) && !(first_tip && last_tip) && length < min_tip) continue;
    // Skeleton points the flow left without surface points take the nearest known radius.
    for (std::size_t i = 0; i < b.radii.size(); ++i) {
      if (b.radii[i] >= 0) continue;
      double best = -1;
      for (std::size_t d = 1; d < b.radii.size() && best < 0; ++d) {
        if (i >= d && b.radii[i - d] >= 0) best = b.radii[i - d];
        else if (i + d < b.radii.size() && b.radii[i + d] >= 0) best = b.radii[i + d];
      }
      b.radii[i] = best;
    }
    if (b.radii.front() < 0) continue;  // no surface point anywhere along it
    out.push_back(std::move(b));
  }
}

}  // namespace

std::vector<Branch> skeleton_branches(const Geometry& geometry, const SkeletonParams& params) {
  check(std::isfinite(params.quality_speed_tradeoff) && params.quality_speed_tradeoff > 0, "quality_speed_tradeoff",
        params.quality_speed_tradeoff, "above 0");
  check(std::isfinite(params.medially_centered_speed_tradeoff) && params.medially_centered_speed_tradeoff > 0,
        "medially_centered_speed_tradeoff", params.medially_centered_speed_tradeoff, "above 0");
  check(std::isfinite(params.min_tip_branch_length) && params.min_tip_branch_length >= 0, "min_tip_branch_length",
        params.min_tip_branch_length, "0 or more (metres)");
  if (geometry.empty()) throw InvalidArgument(geometry.source() + ": skeleton of an empty mesh");
  const skeleton_arena::Scope arena;  // first, so that the flow's objects all go before it
  if (!geometry.closed())
    throw InvalidArgument(geometry.source() +
                          ": is open; the skeleton needs closed surfaces (close the mesh's holes first)");
  Mesh mesh;
  mesh.reserve(static_cast<Mesh::size_type>(geometry.vertex_count()), 0,
               static_cast<Mesh::size_type>(geometry.triangle_count()));
  for (const Vec3& v : geometry.vertices()) mesh.add_vertex(Point(v.x, v.y, v.z));
  for (const Triangle& t : geometry.triangles())
    if (mesh.add_face(Mesh::Vertex_index(t[0]), Mesh::Vertex_index(t[1]), Mesh::Vertex_index(t[2])) ==
        Mesh::null_face())
      throw InvalidArgument(geometry.source() + ": is not a manifold surface; load it with repair on");
  std::vector<Mesh> parts;
  CGAL::Polygon_mesh_processing::split_connected_components(mesh, parts);
  std::vector<Branch> out;
  const std::size_t total = std::max<std::size_t>(1, mesh.number_of_faces());
  std::size_t done = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Mesh& part = parts[i];
    if (part.number_of_faces() > params.max_triangles_per_part)
      throw InvalidArgument(geometry.source() + ": part " + std::to_string(i) + " has " +
                            std::to_string(part.number_of_faces()) + " triangles, more than max_triangles_per_part (" +
                            std::to_string(params.max_triangles_per_part) + "); the flow would take too long");
    Skeletonization mcs(part);
    mcs.set_quality_speed_tradeoff(params.quality_speed_tradeoff);
    mcs.set_medially_centered_speed_tradeoff(params.medially_centered_speed_tradeoff);
    if (!params.progress) {
      mcs.contract_until_convergence();
    } else {
      // contract_until_convergence()'s loop, asking between its steps whether to go on.
      const double original = CGAL::Polygon_mesh_processing::area(part);
      double last = 0;
      for (std::size_t step = 0;;) {
        if (!params.progress(static_cast<double>(done) / static_cast<double>(total))) throw SkeletonCancelled();
        mcs.contract();
        const double now = CGAL::Polygon_mesh_processing::area(mcs.meso_skeleton());
        if (std::abs(last - now) / original < mcs.area_variation_factor()) break;
        last = now;
        if (++step >= mcs.max_iterations()) break;
      }
    }
    done += part.number_of_faces();
    Skeleton sk;
    mcs.convert_to_skeleton(sk);
    chains(sk, part, static_cast<std::int64_t>(i), params.min_tip_branch_length, out);
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].id = static_cast<std::int64_t>(i);
  if (params.progress && !params.progress(1.0)) throw SkeletonCancelled();
  return out;
}

}  // namespace brachiate
