// The gibbon's skinned body mesh: brachiate.body_mesh(rig) and BodyMesh, its arrays as read-only
// numpy views of the mesh (no copy) and skin(pose), the same linear blend skinning the view draws
// and a glTF viewer applies to the exported mesh.
#include <brachiate/body_mesh.hpp>
#include <brachiate/error.hpp>
#include <brachiate/rig.hpp>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

namespace {

// The mesh with the rig it was built for: skin() needs the rig's rest joints.
struct RigMesh {
  Rig rig;
  BodyMesh mesh;
};

// A read-only rows x cols view of contiguous elements inside `owner`.
template <typename T>
py::array_t<T> view_of(const T* data, std::size_t rows, py::ssize_t cols, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(rows), cols}, {static_cast<py::ssize_t>(cols * sizeof(T)),
                                                             static_cast<py::ssize_t>(sizeof(T))},
                   rows ? data : nullptr, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array_t<double> rows_of(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  if (!v.empty()) std::copy(&v[0].x, &v[0].x + 3 * v.size(), a.mutable_data());
  return a;
}

std::shared_ptr<RigMesh> mesh_for(const Rig& rig, double resolution) {
  if (!std::isfinite(resolution) || resolution < 0.002 || resolution > 0.05)
    throw InvalidArgument("body_mesh: resolution is " + std::to_string(resolution) +
                          " m; use 0.002 to 0.05 m (default 0.006; finer is slower: 0.003 takes seconds)");
  BodyMeshOptions o;
  o.resolution = resolution;
  auto m = std::make_shared<RigMesh>();
  m->rig = rig;
  py::gil_scoped_release release;
  m->mesh = make_body_mesh(rig, o);
  return m;
}

SkinnedMesh skinned(const RigMesh& r, const RigPose& pose) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vec3& p = pose.position[j];
    const Quat& q = pose.rotation[j];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(q.w) ||
        !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
      throw InvalidArgument(std::string("skin: the pose's joint ") + joint_name(static_cast<Joint>(j)) + " is not finite");
  }
  SkinnedMesh s;
  py::gil_scoped_release release;
  skin(r.mesh, r.rig, pose, s);
  return s;
}

}  // namespace

void bind_body_mesh(py::module_& m) {
  py::class_<RigMesh, std::shared_ptr<RigMesh>>(
      m, "BodyMesh",
      "The gibbon's one closed, skinned body mesh in the rig's rest (bind) pose: body frame, metres, Z up, facing +Y. "
      "Arrays are read-only views of the mesh (no copy).")
      .def_property_readonly("rig", [](const RigMesh& r) { return r.rig; }, "the rig the mesh was built for")
      .def_property_readonly(
          "vertices", [](py::object self) { const auto& r = self.cast<const RigMesh&>(); return view_of(&r.mesh.positions.data()->x, r.mesh.positions.size(), 3, self); },
          "N x 3 float64, rest pose, metres")
      .def_property_readonly(
          "normals", [](py::object self) { const auto& r = self.cast<const RigMesh&>(); return view_of(&r.mesh.normals.data()->x, r.mesh.normals.size(), 3, self); },
          "N x 3 float64, unit, outwards")
      .def_property_readonly(
          "triangles", [](py::object self) { const auto& r = self.cast<const RigMesh&>(); return view_of(r.mesh.triangles.data()->data(), r.mesh.triangles.size(), 3, self); },
          "M x 3 uint32 vertex indices, counter-clockwise seen from outside")
      .def_property_readonly(
          "joints", [](py::object self) { const auto& r = self.cast<const RigMesh&>(); return view_of(r.mesh.joints.data()->data(), r.mesh.joints.size(), 4, self); },
          "N x 4 uint16 joint indices (into JOINT_NAMES), heaviest first; unused slots 0 with weight 0")
      .def_property_readonly(
          "weights", [](py::object self) { const auto& r = self.cast<const RigMesh&>(); return view_of(r.mesh.weights.data()->data(), r.mesh.weights.size(), 4, self); },
          "N x 4 float32 skin weights, each row summing to 1")
      .def_property_readonly("body_radius", [](const RigMesh& r) { return r.mesh.body_radius; },
                             "the farthest any vertex lies from the rest skeleton's bones, metres")
      .def("rest_pose", [](const RigMesh& r) { return rest_pose(r.rig); },
           "The bind pose (T-pose at the origin, every rotation identity): skin(rest_pose()) gives the vertices back.")
      .def(
          "skin",
          [](const RigMesh& r, const RigPose& pose) { return rows_of(skinned(r, pose).positions); }, "pose"_a,
          "World positions (N x 3) of the vertices skinned to `pose` (linear blend skinning, as a glTF viewer "
          "does): any pose of the rig, e.g. animation.frame(i) or animation.sample(t).")
      .def(
          "skin_with_normals",
          [](const RigMesh& r, const RigPose& pose) {
            const SkinnedMesh s = skinned(r, pose);
            return std::make_pair(rows_of(s.positions), rows_of(s.normals));
          },
          "pose"_a, "(positions, normals), each N x 3, of the mesh skinned to `pose` (normals unit).")
      .def_property_readonly("vertex_count", [](const RigMesh& r) { return r.mesh.positions.size(); })
      .def_property_readonly("triangle_count", [](const RigMesh& r) { return r.mesh.triangles.size(); })
      .def("__repr__", [](const RigMesh& r) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "BodyMesh(%zu vertices, %zu triangles, reach %.3f m)", r.mesh.positions.size(),
                      r.mesh.triangles.size(), r.rig.params.arm_length);
        return std::string(buf);
      });

  m.def(
      "body_mesh",
      [](py::object rig, double resolution) {
        if (rig.is_none()) return mesh_for(make_rig(GibbonParams{}), resolution);
        if (py::isinstance<GibbonParams>(rig)) return mesh_for(make_rig(rig.cast<GibbonParams>()), resolution);
        if (py::isinstance<Rig>(rig)) return mesh_for(rig.cast<const Rig&>(), resolution);
        throw InvalidArgument("body_mesh: rig is a " + std::string(py::str(py::type::of(rig).attr("__name__"))) +
                              "; pass a Rig (animation.rig), GibbonParams or None for the default gibbon");
      },
      "rig"_a = py::none(), "resolution"_a = 0.006,
      "The gibbon's skinned body mesh for a Rig (e.g. animation.rig), GibbonParams or the default gibbon: the same "
      "mesh the view draws and glTF export writes. resolution is the meshing grid spacing in metres for a 0.75 m "
      "reach.");
}

}  // namespace brachiate::python
