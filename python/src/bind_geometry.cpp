// Geometry: meshes (load, repair, clearance queries), the procedural forest, branch skeletons and
// handholds sampled on branches, and an animation's clearance of the mesh. Mesh arrays are read-only numpy views of the mesh (no copy);
// batched queries take (n, 3) arrays and release the GIL.
#include <brachiate/branch_skeleton.hpp>
#include <brachiate/error.hpp>
#include <brachiate/forest.hpp>
#include <brachiate/geometry.hpp>
#include <brachiate/quality_geometry.hpp>
#include <pybind11/operators.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <sstream>
#include <string>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

namespace {

template <typename T>
py::array_t<T> readonly_view(const T* data, std::size_t rows, py::ssize_t cols, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(rows), cols},
                   {static_cast<py::ssize_t>(cols * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))},
                   rows ? data : nullptr, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// (n, 3) points from any array-like; `what` names the argument in the refusal.
std::vector<Vec3> points_arg(const py::object& o, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a) throw InvalidArgument(std::string(what) + " must be an (n, 3) array of numbers");
  if (a.ndim() == 1 && a.shape(0) == 0) return {};
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InvalidArgument(std::string(what) + " must be an (n, 3) array; it has shape " +
                          py::str(py::make_tuple(a.request().shape)).cast<std::string>());
  std::vector<Vec3> out(static_cast<std::size_t>(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return out;
}

py::array_t<double> rows3(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  if (!v.empty()) std::copy(&v[0].x, &v[0].x + 3 * v.size(), a.mutable_data());
  return a;
}

// A binding of a Geometry query of an (n, 3) array of points (and `Extra` arguments), the query run
// without the GIL and its answer made Python's by `out`; `what` names the array in a refusal.
template <class... Extra, class R, class Out>
auto on_points(const char* what, R (Geometry::*query)(const std::vector<Vec3>&, Extra...) const, Out out) {
  return [what, query, out](const Geometry& g, const py::object& points, Extra... extra) {
    const auto p = points_arg(points, what);
    R r;
    {
      py::gil_scoped_release release;
      r = (g.*query)(p, extra...);
    }
    return out(r);
  };
}

constexpr auto as_is = [](const auto& x) { return x; };  // an answer pybind11 converts itself

// A 4x4 transform, row by row as written (numpy's layout), into glm's columns. None: identity.
Mat4 transform_arg(const py::object& o) {
  if (o.is_none()) return Mat4(1.0);
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw InvalidArgument("transform must be a 4x4 matrix (row by row, as numpy writes it) or None");
  Mat4 m(1.0);
  auto r = a.unchecked<2>();
  for (int row = 0; row < 4; ++row)
    for (int c = 0; c < 4; ++c) m[c][row] = r(row, c);
  return m;
}

py::array_t<double> transform_array(const Mat4& m) {
  py::array_t<double> a({4, 4});
  auto w = a.mutable_unchecked<2>();
  for (int row = 0; row < 4; ++row)
    for (int c = 0; c < 4; ++c) w(row, c) = m[c][row];
  return a;
}

Branch branch_from(std::int64_t id, std::int64_t tree, const py::object& points, const py::object& radii) {
  Branch b;
  b.id = id;
  b.tree = tree;
  b.points = points_arg(points, "Branch: points");
  auto r = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(radii);
  if (!r || r.ndim() != 1) throw InvalidArgument("Branch: radii must be a 1-D array of numbers");
  b.radii.assign(r.data(), r.data() + r.shape(0));
  if (b.radii.size() != b.points.size())
    throw InvalidArgument("Branch: " + std::to_string(b.points.size()) + " points but " + std::to_string(b.radii.size()) +
                          " radii; give one radius a point");
  return b;
}

HandholdSamplingParams sampling(double min_radius, double max_radius, double spacing, double min_separation,
                                double max_incline, std::uint64_t seed, HandholdId first_id) {
  HandholdSamplingParams p;
  p.min_radius = min_radius;
  p.max_radius = max_radius;
  p.spacing = spacing;
  p.min_separation = min_separation;
  p.max_incline = max_incline;
  p.seed = seed;
  p.first_id = first_id;
  return p;
}

const HandholdSamplingParams kDefaultSampling{};

}  // namespace

void bind_geometry(py::module_& m) {
  py::class_<SweepClearance>(m, "SweepClearance", "The clearance of a swept body's path against a mesh.")
      .def_readonly("min_distance", &SweepClearance::min_distance, "least distance from the path to the mesh, m")
      .def_readonly("segment", &SweepClearance::segment, "index i of the segment points[i] -> points[i+1] where it is least")
      .def_readonly("on_path", &SweepClearance::on_path, "the point of the path nearest the mesh")
      .def_readonly("on_mesh", &SweepClearance::on_mesh, "the point of the mesh nearest the path")
      .def_readonly("clear", &SweepClearance::clear, "min_distance >= radius (and > 0)")
      .def("__repr__", [](const SweepClearance& s) {
        std::ostringstream o;
        o << "SweepClearance(min_distance=" << s.min_distance << ", segment=" << s.segment
          << ", clear=" << (s.clear ? "True" : "False") << ")";
        return o.str();
      });

  py::class_<Geometry>(m, "Geometry",
                       "A triangle mesh (metres, Z up) with clearance queries on an AABB tree. Immutable; "
                       "vertices and triangles are read-only views of the mesh (no copy).")
      .def(py::init<>(), "An empty mesh: every distance is infinite.")
      .def_static(
          "load",
          [](const std::filesystem::path& path, const py::object& transform, bool repair, bool allow_open) {
            GeometryOptions o;
            o.repair = repair;
            o.allow_open = allow_open;
            const Mat4 t = transform_arg(transform);
            py::gil_scoped_release release;
            return Geometry::load(path, t, o);
          },
          "path"_a, "transform"_a = py::none(), "repair"_a = true, "allow_open"_a = false,
          "Reads .obj, .ply, .off, .stl, .gltf or .glb, applies a 4x4 transform (row by row), checks and repairs "
          "it (each repair listed in warnings; with repair=False each is refused). Raises IoError or "
          "InvalidArgument naming the file and the problem.")
      .def_static(
          "from_arrays",
          [](const py::object& vertices, const py::object& triangles, bool repair, bool allow_open, const std::string& source) {
            std::vector<Vec3> v = points_arg(vertices, "Geometry.from_arrays: vertices");
            auto t = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
            if (!t || t.ndim() != 2 || t.shape(1) != 3)
              throw InvalidArgument("Geometry.from_arrays: triangles must be an (m, 3) array of vertex indices");
            std::vector<Triangle> tri(static_cast<std::size_t>(t.shape(0)));
            auto r = t.unchecked<2>();
            for (py::ssize_t i = 0; i < t.shape(0); ++i)
              for (int k = 0; k < 3; ++k) {
                const std::int64_t x = r(i, k);
                if (x < 0 || x >= static_cast<std::int64_t>(v.size()))
                  throw InvalidArgument(source + ": face " + std::to_string(i) + " refers to vertex " + std::to_string(x) +
                                        "; the mesh has " + std::to_string(v.size()) + " vertices");
                tri[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(x);
              }
            GeometryOptions o;
            o.repair = repair;
            o.allow_open = allow_open;
            py::gil_scoped_release release;
            return Geometry::from_triangles(std::move(v), std::move(tri), o, source);
          },
          "vertices"_a, "triangles"_a, "repair"_a = true, "allow_open"_a = false, "source"_a = "mesh",
          "A mesh from an (n, 3) array of vertices and an (m, 3) array of indices, checked as load() checks a file.")
      .def_static("merge", &Geometry::merge, "parts"_a, "The meshes side by side in one.")
      .def("save_obj", &Geometry::save_obj, "path"_a, "Writes Wavefront OBJ atomically (loads back bit for bit).")
      .def_property_readonly("vertices", [](py::object self) {
             const Geometry& g = self.cast<const Geometry&>();
             return readonly_view(g.vertices().empty() ? nullptr : &g.vertices()[0].x, g.vertex_count(), 3, self);
           }, "(n, 3) float64, read-only")
      .def_property_readonly("triangles", [](py::object self) {
             const Geometry& g = self.cast<const Geometry&>();
             return readonly_view(g.triangles().empty() ? nullptr : g.triangles()[0].data(), g.triangle_count(), 3, self);
           }, "(m, 3) uint32 vertex indices, read-only")
      .def_property_readonly("triangle_count", &Geometry::triangle_count)
      .def_property_readonly("vertex_count", &Geometry::vertex_count)
      .def_property_readonly("warnings", &Geometry::warnings, "one line per repair made while loading")
      .def_property_readonly("source", &Geometry::source)
      .def_property_readonly("bounds", [](const Geometry& g) { return py::make_tuple(g.bounds().min, g.bounds().max); },
                             "(min, max) corners")
      .def_property_readonly("closed", &Geometry::closed, "no boundary edge")
      .def_property_readonly("area", &Geometry::area, "m^2")
      .def("__len__", &Geometry::triangle_count)
      .def("distance", &Geometry::distance, "point"_a, "Distance to the surface (unsigned), m.")
      .def("closest_point", &Geometry::closest_point, "point"_a)
      .def("closest_triangle", &Geometry::closest_triangle, "point"_a)
      .def("distances", on_points("distances: points", &Geometry::distances, column_array), "points"_a,
           "distance() of each row of an (n, 3) array, on all cores.")
      .def("closest_points", on_points("closest_points: points", &Geometry::closest_points, rows3), "points"_a,
           "closest_point() of each row of an (n, 3) array, on all cores.")
      .def("segment_distance",
           [](const Geometry& g, const Vec3& a, const Vec3& b, double below) { return g.segment_distance(a, b, below); },
           "a"_a, "b"_a, "below"_a = INFINITY,
           "Least distance from the segment a-b to the surface (0 if it passes through); inf when not below `below`.")
      .def("inside", &Geometry::inside, "point"_a,
           "Whether the point lies inside the closed mesh (winding number along three rays; overlapping closed "
           "parts are one inside). False for an open or empty mesh.")
      .def("signed_distance", &Geometry::signed_distance, "point"_a, "distance(), negative inside the mesh, m.")
      .def("signed_distances", on_points("signed_distances: points", &Geometry::signed_distances, column_array), "points"_a,
           "signed_distance() of each row of an (n, 3) array, on all cores.")
      .def("segment_clear", &Geometry::segment_clear, "a"_a, "b"_a, "radius"_a,
           "True when a sphere of radius moved from a to b keeps clear of the surface.")
      .def(
          "segment_distances",
          [](const Geometry& g, const py::object& starts, const py::object& ends) {
            const auto a = points_arg(starts, "segment_distances: starts");
            const auto b = points_arg(ends, "segment_distances: ends");
            std::vector<double> d;
            {
              py::gil_scoped_release release;
              d = g.segment_distances(a, b);
            }
            return column_array(d);
          },
          "starts"_a, "ends"_a, "segment_distance() of each pair of rows.")
      .def("polyline_clear", on_points<double>("polyline_clear: points", &Geometry::polyline_clear, as_is), "points"_a,
           "radius"_a,
           "segment_clear() of every segment of the polyline (an (n, 3) array), the same answer; parts far from the "
           "mesh are cleared by one query each.")
      .def("sweep_clearance", on_points<double>("sweep_clearance: points", &Geometry::sweep_clearance, as_is),
           "points"_a, "radius"_a, "The clearance of a body of radius swept along the polyline (an (n, 3) array).")
      .def("__repr__", [](const Geometry& g) {
        return "Geometry(" + std::to_string(g.triangle_count()) + " triangles, " + std::to_string(g.vertex_count()) +
               " vertices, source=" + py::repr(py::str(g.source())).cast<std::string>() + ")";
      });

  py::class_<Branch>(m, "Branch", "A branch's centre line (base to tip) with its radius at each point.")
      .def(py::init(&branch_from), "id"_a, "tree"_a, "points"_a, "radii"_a)
      .def_readonly("id", &Branch::id)
      .def_readonly("tree", &Branch::tree, "the tree, or connected part of the mesh, it belongs to")
      .def_property_readonly("points", [](const Branch& b) { return rows3(b.points); }, "(n, 3) centre line, m")
      .def_property_readonly("radii", [](const Branch& b) { return column_array(b.radii); }, "(n,) radius at each point, m")
      .def_property_readonly("length", [](const Branch& b) {
        double l = 0;
        for (std::size_t i = 1; i < b.points.size(); ++i) l += glm::length(b.points[i] - b.points[i - 1]);
        return l;
      }, "m of centre line")
      .def("__repr__", [](const Branch& b) {
        return "Branch(id=" + std::to_string(b.id) + ", tree=" + std::to_string(b.tree) + ", " +
               std::to_string(b.points.size()) + " points)";
      });

  py::class_<Forest>(m, "Forest", "A generated forest: its mesh and the branches it was built from.")
      .def_readonly("mesh", &Forest::mesh)
      .def_readonly("branches", &Forest::branches)
      .def("__repr__", [](const Forest& f) {
        return "Forest(" + std::to_string(f.branches.size()) + " branches, " + std::to_string(f.mesh.triangle_count()) +
               " triangles)";
      });

  const ForestParams fd{};
  m.def(
      "generate_forest",
      [](int trees, std::uint64_t seed, double spacing, double height_min, double height_max, double crown_radius,
         double crown_height, int attraction_points, double segment_length, double influence_radius,
         double kill_radius, double tip_radius, int sides) {
        ForestParams p{trees, seed, spacing, height_min, height_max, crown_radius, crown_height, attraction_points,
                       segment_length, influence_radius, kill_radius, tip_radius, sides};
        py::gil_scoped_release release;
        return generate_forest(p);
      },
      "trees"_a = fd.trees, "seed"_a = fd.seed, "spacing"_a = fd.spacing, "height_min"_a = fd.height_min,
      "height_max"_a = fd.height_max, "crown_radius"_a = fd.crown_radius, "crown_height"_a = fd.crown_height,
      "attraction_points"_a = fd.attraction_points, "segment_length"_a = fd.segment_length,
      "influence_radius"_a = fd.influence_radius, "kill_radius"_a = fd.kill_radius, "tip_radius"_a = fd.tip_radius,
      "sides"_a = fd.sides,
      "Trees grown by space colonisation into closed tubes; the same arguments give the same forest on every "
      "machine.");

  const SkeletonParams sd{};
  m.def(
      "skeleton_branches",
      [](const Geometry& g, double quality_speed_tradeoff, double medially_centered_speed_tradeoff,
         std::size_t max_triangles_per_part, double min_tip_branch_length) {
        SkeletonParams p{quality_speed_tradeoff, medially_centered_speed_tradeoff, max_triangles_per_part,
                         min_tip_branch_length};
        py::gil_scoped_release release;
        return skeleton_branches(g, p);
      },
      "geometry"_a, "quality_speed_tradeoff"_a = sd.quality_speed_tradeoff,
      "medially_centered_speed_tradeoff"_a = sd.medially_centered_speed_tradeoff,
      "max_triangles_per_part"_a = sd.max_triangles_per_part, "min_tip_branch_length"_a = sd.min_tip_branch_length,
      "Branches of a closed mesh from CGAL's mean curvature flow skeleton, one connected part at a time.");

  const HandholdSamplingParams& hd = kDefaultSampling;
  m.def(
      "sample_handholds",
      [](const std::vector<Branch>& branches, const Geometry& surface, double min_radius, double max_radius,
         double spacing, double min_separation, double max_incline, std::uint64_t seed, HandholdId first_id) {
        const auto p = sampling(min_radius, max_radius, spacing, min_separation, max_incline, seed, first_id);
        py::gil_scoped_release release;
        return sample_handholds(branches, surface, p);
      },
      "branches"_a, "surface"_a, "min_radius"_a = hd.min_radius, "max_radius"_a = hd.max_radius,
      "spacing"_a = hd.spacing, "min_separation"_a = hd.min_separation, "max_incline"_a = hd.max_incline,
      "seed"_a = hd.seed, "first_id"_a = hd.first_id,
      "Handholds stratified along the branches a gibbon can grasp (radius 0.5-7.5 cm), each on top of its branch "
      "on the surface, with the branch's direction, radius and id.");

  py::class_<MeshClearance>(m, "MeshClearance",
                            "One swing's (or the whole clip's) clearance of the mesh: the body sphere's least distance, "
                            "the rig's and the arms' least gap (negative inside), their frames, the frames inside.")
      .def_readonly("swing", &MeshClearance::swing, "index; for the whole clip the number of swings")
      .def_readonly("first_frame", &MeshClearance::first_frame)
      .def_readonly("end_frame", &MeshClearance::end_frame, "one past the last frame measured")
      .def_readonly("body_distance", &MeshClearance::body_distance, "m from the body centre to the mesh, least")
      .def_readonly("body_frame", &MeshClearance::body_frame)
      .def_readonly("body_penetrations", &MeshClearance::body_penetrations,
                    "frames whose body centre is nearer the mesh than the body radius")
      .def_readonly("rig_gap", &MeshClearance::rig_gap, "m between the trunk, neck, head or legs and the mesh, least")
      .def_readonly("rig_part", &MeshClearance::rig_part)
      .def_readonly("rig_frame", &MeshClearance::rig_frame)
      .def_readonly("rig_penetrations", &MeshClearance::rig_penetrations, "frames where a part meets the mesh")
      .def_readonly("arm_gap", &MeshClearance::arm_gap, "m, the arms away from the hands (not in ok)")
      .def_readonly("arm_part", &MeshClearance::arm_part)
      .def_readonly("arm_frame", &MeshClearance::arm_frame)
      .def_readonly("arm_penetrations", &MeshClearance::arm_penetrations)
      .def_property_readonly("ok", &MeshClearance::ok, "the body sphere and the rig keep outside the mesh")
      .def("__repr__", [](const MeshClearance& c) {
        std::ostringstream o;
        o << "MeshClearance(swing=" << c.swing << ", body_distance=" << c.body_distance << ", rig_gap=" << c.rig_gap
          << ", body_penetrations=" << c.body_penetrations << ", rig_penetrations=" << c.rig_penetrations << ")";
        return o.str();
      });

  py::class_<MeshClearanceReport>(m, "MeshClearanceReport", "An animation's clearance of the mesh, per swing and in all.")
      .def_readonly("body_radius", &MeshClearanceReport::body_radius, "m, the body sphere's")
      .def_readonly("hold_zone", &MeshClearanceReport::hold_zone, "m of forearm beside each hand left out")
      .def_readonly("swings", &MeshClearanceReport::swings)
      .def_readonly("total", &MeshClearanceReport::total)
      .def_property_readonly("ok", &MeshClearanceReport::ok)
      .def("summary", &MeshClearanceReport::summary)
      .def("__repr__", [](const MeshClearanceReport& r) {
        return "MeshClearanceReport(" + std::to_string(r.swings.size()) + " swings, ok=" + (r.ok() ? "True" : "False") + ")";
      });

  const MeshClearanceOptions mco{};
  auto mesh_clearance_of = [](const Animation& a, const Geometry& g, const NumberArg& body_radius, double hold_zone) {
    MeshClearanceOptions o;
    if (auto r = number_arg(body_radius, "mesh_clearance", "body_radius")) o.body_radius = *r;
    o.hold_zone = hold_zone;
    py::gil_scoped_release release;
    return mesh_clearance(a, g, o);
  };
  const char* mesh_clearance_doc =
      "The least distance from the body to the mesh, per swing and in all, with the frame and the frames inside: "
      "the body sphere (the reach graph's: the body centre, body_radius, default the gibbon's), the rig's trunk, "
      "neck, head and legs (capsules of the body mesh's thickness) and, apart, the arms; the hands and hold_zone m "
      "of forearm beside each hand (at a 0.75 m reach) are left out, since they close round branches.";
  m.def("mesh_clearance", mesh_clearance_of, "animation"_a, "geometry"_a, "body_radius"_a = py::none(),
        "hold_zone"_a = mco.hold_zone, mesh_clearance_doc);
  auto animation = py::reinterpret_borrow<py::class_<Animation>>(m.attr("Animation"));
  animation.def("mesh_clearance", mesh_clearance_of, "geometry"_a, "body_radius"_a = py::none(),
                "hold_zone"_a = mco.hold_zone, mesh_clearance_doc);

  m.def("load_scene_geometry", &load_scene_geometry, "scene"_a, "scene_file"_a,
        "The scene's meshes, paths taken relative to scene_file's folder, loaded and merged.");

  py::class_<GeometryReference>(m, "GeometryReference", "A mesh a scene stands in: its path and transform.")
      .def(py::init([](const std::string& path, const py::object& transform, bool allow_open) {
             return GeometryReference{path, transform_arg(transform), allow_open};
           }),
           "path"_a, "transform"_a = py::none(), "allow_open"_a = false)
      .def_readwrite("path", &GeometryReference::path, "relative to the scene file's folder, or absolute")
      .def_property(
          "transform", [](const GeometryReference& r) { return transform_array(r.transform); },
          [](GeometryReference& r, const py::object& t) { r.transform = transform_arg(t); }, "4x4, row by row")
      .def_readwrite("allow_open", &GeometryReference::allow_open)
      .def(py::self == py::self)
      .def("__repr__", [](const GeometryReference& r) {
        return "GeometryReference(" + py::repr(py::str(r.path)).cast<std::string>() + ")";
      });

  // The scene's and handholds' geometry members, on the classes bind_scene made.
  auto handhold = py::reinterpret_borrow<py::class_<Handhold>>(m.attr("Handhold"));
  handhold.def_readwrite("direction", &Handhold::direction, "the branch's direction at the hold (unit), or None");
  auto scene = py::reinterpret_borrow<py::class_<Scene>>(m.attr("Scene"));
  scene.def_readwrite("geometry", &Scene::geometry, "the meshes it stands in (a copy; assign a list to change it)");
  scene.def(
      "attach_geometry",
      [](Scene& s, const std::filesystem::path& mesh, const std::optional<std::filesystem::path>& scene_file,
         const py::object& transform, bool allow_open) {
        std::filesystem::path p = mesh;
        if (scene_file) {
          const auto folder = std::filesystem::absolute(*scene_file).parent_path();
          p = std::filesystem::absolute(mesh).lexically_normal().lexically_relative(folder.lexically_normal());
          if (p.empty()) p = std::filesystem::absolute(mesh);
        }
        s.geometry.push_back(GeometryReference{p.generic_string(), transform_arg(transform), allow_open});
      },
      "mesh"_a, "scene_file"_a = py::none(), "transform"_a = py::none(), "allow_open"_a = false,
      "Adds a mesh reference; with scene_file, its path is written relative to that file's folder.");
  scene.def(
      "load_geometry", [](const Scene& s, const std::filesystem::path& scene_file) { return load_scene_geometry(s, scene_file); },
      "scene_file"_a, "The scene's meshes loaded and merged (paths relative to scene_file's folder).");
  scene.def(
      "place_handholds_on_branches",
      [](Scene& s, const std::vector<Branch>& branches, const Geometry& surface, double min_radius, double max_radius,
         double spacing, double min_separation, double max_incline, std::uint64_t seed) {
        const auto p = sampling(min_radius, max_radius, spacing, min_separation, max_incline, seed, 0);
        place_handholds_on_branches(s, branches, surface, p);
      },
      "branches"_a, "surface"_a, "min_radius"_a = hd.min_radius, "max_radius"_a = hd.max_radius,
      "spacing"_a = hd.spacing, "min_separation"_a = hd.min_separation, "max_incline"_a = hd.max_incline,
      "seed"_a = hd.seed,
      "Replaces the handholds by those sampled on the branches; start is the westmost (least x), goal the "
      "eastmost; the path is cleared.");
}

}  // namespace brachiate::python
