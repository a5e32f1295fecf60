#pragma once
// Tree and set geometry: a triangle mesh value, loaded from OBJ, PLY, OFF, STL or glTF (.gltf/.glb),
// validated and repaired on the way in, and the clearance queries the planner and the quality
// report ask of it (distance to the mesh, a segment's or a swept body's clearance). The mesh
// repair and the AABB tree come from the geometry library in core/src, never from this header.
#include <brachiate/scene.hpp>

#include <glm/mat4x4.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace brachiate {

using Mat4 = glm::dmat4;  // column-major, as glm: m[3] is the translation
using Triangle = std::array<std::uint32_t, 3>;

// The largest mesh a file may hold: 2^26 (67 million) triangles, about 2.4 GB once indexed.
inline constexpr std::size_t kMaxGeometryTriangles = std::size_t{1} << 26;

struct GeometryOptions {
  // Repairs what can be repaired (each repair adds a line to Geometry::warnings()): duplicated
  // vertices merged, degenerate faces (repeated or collinear corners) removed, duplicated faces
  // removed, non-manifold vertices and edges split, faces oriented consistently. With false, each
  // of these refuses the mesh instead.
  bool repair = true;
  // An open mesh (a boundary edge: a hole, a leaf card, a trunk without caps) is refused unless
  // allowed: its distance queries are sound, but the branch skeleton needs closed surfaces.
  bool allow_open = false;
};

// What Geometry::load reads, by file name ending (case-insensitive).
enum class GeometryFormat { Obj, Ply, Off, Stl, Gltf, Glb };

// The clearance of a polyline (a body's path through a swing, sampled) against the mesh.
struct SweepClearance {
  double min_distance = 0.0;   // least distance from the polyline to the mesh, metres (0 if it cuts it)
  std::size_t segment = 0;     // index i of the segment points[i] -> points[i+1] where it is least
  Vec3 on_path{0.0};           // the point of the polyline nearest the mesh
  Vec3 on_mesh{0.0};           // the point of the mesh nearest the polyline
  bool clear = false;          // min_distance >= the radius asked for, and > 0
};

// A triangle mesh, metres, Z up. An immutable value: copies share one mesh and one AABB tree
// (built on the first query, thread-safe), so passing it around is cheap.
class Geometry {
 public:
  Geometry();  // empty: no triangles; every distance is +infinity

  // Reads a mesh, applies `transform` (a 4x4 affine, column-major as glm) to its vertices, then
  // checks and repairs it under `options`. glTF files are Y up: their vertices are turned to Z up
  // (x, y, z) -> (x, -z, y) before the transform, and each node's own transform is applied.
  // Throws IoError for a missing or unreadable file, InvalidArgument naming the file and the
  // problem for anything else: a path that is not UTF-8, an unknown ending, a file the reader
  // cannot parse, no triangles, a NaN or infinite coordinate, a coordinate beyond kMaxCoordinate
  // (after the transform), a non-affine or singular transform, an open mesh (unless allowed),
  // and, with repair off, each defect listed under GeometryOptions::repair.
  static Geometry load(const std::filesystem::path& file, const Mat4& transform = Mat4(1.0),
                       const GeometryOptions& options = {});
  // The same checks and repairs on vertices and triangles in memory. `source` names it in messages.
  static Geometry from_triangles(std::vector<Vec3> vertices, std::vector<Triangle> triangles,
                                 const GeometryOptions& options = {}, const std::string& source = "mesh");
  // The meshes side by side in one (their vertices and triangles concatenated, in order).
  static Geometry merge(const std::vector<Geometry>& parts);

  // Writes the mesh as Wavefront OBJ (one "v" a vertex, one "f" a triangle, 1-based), atomically.
  void save_obj(const std::filesystem::path& file) const;

  std::size_t triangle_count() const;
  std::size_t vertex_count() const;
  bool empty() const { return triangle_count() == 0; }
  const std::vector<Vec3>& vertices() const;
  const std::vector<Triangle>& triangles() const;
  // One line per repair made while loading ("merged 12 duplicated vertices"); empty if none.
  const std::vector<std::string>& warnings() const;
  // Where the mesh came from (the file name, or from_triangles' source), for messages.
  const std::string& source() const;
  Bounds bounds() const;   // min and max corner; both 0 when empty
  bool closed() const;     // no boundary edge
  double area() const;     // total surface area, m^2

  // Euclidean distance from `p` to the nearest point of the surface (unsigned: inside a closed
  // mesh it is the distance to the wall, not 0). +infinity when empty.
  double distance(const Vec3& p) const;
  // Whether `p` lies inside the closed mesh. Three rays from p in fixed, unaligned directions each
  // sum their crossings, +1 leaving by a triangle's front and -1 by its back (the winding number
  // along the ray); p is inside when at least two rays sum to nonzero. Overlapping closed parts
  // (a side branch's tube begun inside its parent's) are one inside, whichever way each part's
  // triangles face. False for an open or empty mesh, which has no inside.
  bool inside(const Vec3& p) const;
  // distance(p), negative when inside(p).
  double signed_distance(const Vec3& p) const;
  // signed_distance() of each point; runs on all cores for large batches.
  std::vector<double> signed_distances(const std::vector<Vec3>& points) const;
  // The nearest point of the surface to `p`. Throws InvalidArgument when empty.
  Vec3 closest_point(const Vec3& p) const;
  // distance() of each point; runs on all cores for large batches.
  std::vector<double> distances(const std::vector<Vec3>& points) const;
  // closest_point() of each point; runs on all cores for large batches. Throws when empty.
  std::vector<Vec3> closest_points(const std::vector<Vec3>& points) const;
  // Index of the triangle holding closest_point(p).
  std::size_t closest_triangle(const Vec3& p) const;
  // Least distance from the segment a-b to the surface (0 when it passes through it).
  double segment_distance(const Vec3& a, const Vec3& b) const;
  // The same when it is below `below`, else +infinity: a query with nothing that near is one
  // traversal of the tree's nearby boxes (the clearance report's frames after the first).
  double segment_distance(const Vec3& a, const Vec3& b, double below) const;
  // True when a sphere of `radius` moved from a to b keeps clear of the surface: the segment's
  // distance is at least `radius` (and above 0: touching is not clear). Throws InvalidArgument for
  // a negative or NaN radius.
  bool segment_clear(const Vec3& a, const Vec3& b, double radius) const;
  // segment_clear() of every segment of the polyline `points` (one point alone: a sphere at rest),
  // the same answer; parts of the polyline far from the mesh are cleared by one point query each.
  // Throws InvalidArgument for no points or a bad radius.
  bool polyline_clear(const std::vector<Vec3>& points, double radius) const;
  // segment_distance() of each segment starts[i] -> ends[i] (the two lists of equal length).
  std::vector<double> segment_distances(const std::vector<Vec3>& starts, const std::vector<Vec3>& ends) const;
  // The clearance of a body of `radius` swept along the polyline `points` (one point alone is a
  // sphere at rest). Throws InvalidArgument for no points or a bad radius.
  SweepClearance sweep_clearance(const std::vector<Vec3>& points, double radius) const;

  struct Impl;  // opaque: defined in core/src

 private:
  explicit Geometry(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
  friend struct GeometryAccess;  // core/src (skeleton, forest) reaches the mesh
};

// The scene's meshes (scene.geometry), each path taken relative to the folder of `scene_file`
// (absolute paths as they are), loaded with their transforms and merged into one; an empty
// Geometry when there are none. Errors are those of Geometry::load, prefixed with the reference:
// "scene.json: geometry[0]: trees/oak.obj: is open: ...".
Geometry load_scene_geometry(const Scene& scene, const std::filesystem::path& scene_file);

// The format of a file name by its ending, or throws InvalidArgument listing the known endings.
GeometryFormat geometry_format(const std::filesystem::path& file);

}  // namespace brachiate
