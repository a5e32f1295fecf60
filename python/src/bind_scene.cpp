#include <brachiate/error.hpp>
#include <brachiate/sampling.hpp>
#include <brachiate/scene.hpp>
#include <brachiate/scene_io.hpp>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/operators.h>
#include <pybind11/stl/filesystem.h>

#include <sstream>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

py::array_t<double> column_array(const std::vector<double>& v) {
  return py::array_t<double>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(v.size())}, v.data());
}

py::array_t<double> positions_array(const std::vector<Handhold>& hs) {
  py::array_t<double> out({static_cast<py::ssize_t>(hs.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < hs.size(); ++i)
    for (int k = 0; k < 3; ++k) a(static_cast<py::ssize_t>(i), k) = hs[i].position[k];
  return out;
}

SamplingParams sampling_params(const Vec3& box_min, const Vec3& box_max, double cell_size, double empty_probability,
                               double jitter, std::uint64_t seed, double handhold_radius) {
  SamplingParams p;
  p.box = {box_min, box_max};
  p.cell_size = cell_size;
  p.empty_probability = empty_probability;
  p.jitter = jitter;
  p.seed = seed;
  p.handhold_radius = handhold_radius;
  return p;
}

py::array_t<std::int64_t> ids_array(const std::vector<Handhold>& hs) {
  std::vector<std::int64_t> ids(hs.size());
  for (std::size_t i = 0; i < hs.size(); ++i) ids[i] = hs[i].id;
  return py::array_t<std::int64_t>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(ids.size())},
                                   ids.data());
}

namespace {

std::string vec_repr(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

Scene scene_from_arrays(py::array_t<double, py::array::c_style | py::array::forcecast> positions,
                        HandholdId start, HandholdId goal, std::optional<py::array_t<std::int64_t>> ids,
                        double radius, std::optional<GibbonParams> gibbon) {
  if (positions.ndim() != 2 || positions.shape(1) != 3)
    throw InvalidArgument("positions must be an array of shape (n, 3)");
  const auto n = positions.shape(0);
  auto p = positions.unchecked<2>();
  Scene s;
  s.handholds.resize(static_cast<std::size_t>(n));
  std::optional<py::detail::unchecked_reference<std::int64_t, 1>> idv;
  if (ids) {
    if (ids->ndim() != 1 || ids->shape(0) != n) throw InvalidArgument("ids must have one entry per position");
    idv.emplace(ids->unchecked<1>());
  }
  for (py::ssize_t i = 0; i < n; ++i) {
    Handhold& h = s.handholds[static_cast<std::size_t>(i)];
    h.id = idv ? (*idv)(i) : static_cast<HandholdId>(i);
    h.position = {p(i, 0), p(i, 1), p(i, 2)};
    h.radius = radius;
  }
  s.start = start;
  s.goal = goal;
  if (gibbon) s.gibbon = *gibbon;
  validate(s);
  return s;
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<Handhold>(m, "Handhold", "A place the gibbon can grasp.")
      .def(py::init([](HandholdId id, Vec3 position, double radius, std::optional<std::int64_t> branch) {
             return Handhold{id, position, radius, branch};
           }),
           "id"_a, "position"_a, "radius"_a = 0.03, "branch"_a = py::none())
      .def_readwrite("id", &Handhold::id)
      .def_readwrite("position", &Handhold::position, "metres, Z up")
      .def_readwrite("radius", &Handhold::radius, "branch radius at the hold, metres")
      .def_readwrite("branch", &Handhold::branch)
      .def(py::self == py::self)
      .def("__repr__", [](const Handhold& h) {
        return "Handhold(id=" + std::to_string(h.id) + ", position=" + vec_repr(h.position) + ")";
      });

  py::class_<GibbonParams>(m, "GibbonParams",
                           "Gibbon measurements; defaults are Hylobates lar (docs/parameters.md).")
      .def(py::init([](double mass, double arm_length, double upper_arm_length, double forearm_length,
                       double shoulder_width, double torso_length, double leg_length) {
             return GibbonParams{mass, arm_length, upper_arm_length, forearm_length,
                                 shoulder_width, torso_length, leg_length};
           }),
           "mass"_a = 5.5, "arm_length"_a = 0.75, "upper_arm_length"_a = 0.26,
           "forearm_length"_a = 0.28, "shoulder_width"_a = 0.16, "torso_length"_a = 0.30,
           "leg_length"_a = 0.415)
      .def_readwrite("mass", &GibbonParams::mass, "kg")
      .def_readwrite("arm_length", &GibbonParams::arm_length, "body centre to hand, m")
      .def_readwrite("upper_arm_length", &GibbonParams::upper_arm_length)
      .def_readwrite("forearm_length", &GibbonParams::forearm_length)
      .def_readwrite("shoulder_width", &GibbonParams::shoulder_width)
      .def_readwrite("torso_length", &GibbonParams::torso_length)
      .def_readwrite("leg_length", &GibbonParams::leg_length)
      .def(py::self == py::self)
      .def("__repr__", [](const GibbonParams& g) {
        std::ostringstream s;
        s << "GibbonParams(mass=" << g.mass << ", arm_length=" << g.arm_length << ")";
        return s.str();
      });

  py::class_<WorldSettings>(m, "WorldSettings", "Gravity (m/s^2, Z up) and the bounds of the sampled volume.")
      .def(py::init<>())
      .def_readwrite("gravity", &WorldSettings::gravity, "m/s^2, Z up")
      .def_property(
          "bounds",
          [](const WorldSettings& w) -> py::object {
            if (!w.bounds) return py::none();
            return py::make_tuple(w.bounds->min, w.bounds->max);
          },
          [](WorldSettings& w, std::optional<std::pair<Vec3, Vec3>> b) {
            if (b) w.bounds = Bounds{b->first, b->second};
            else w.bounds.reset();
          },
          "(min, max) of the sampled volume, or None");

  py::class_<Scene>(m, "Scene", "Handholds, start and goal, the gibbon and the world.")
      .def(py::init<>())
      .def_static("load", &load_scene, "path"_a, "Loads and validates a scene file (raises SceneError).")
      .def_static("from_json", &parse_scene, "text"_a, "source"_a = "scene",
                  "Parses scene JSON; `source` names it in error messages.")
      .def_static("from_arrays", &scene_from_arrays, "positions"_a, "start"_a, "goal"_a,
                  "ids"_a = py::none(), "radius"_a = 0.03, "gibbon"_a = py::none(),
                  "A scene from an (n, 3) array of positions; ids default to 0..n-1.")
      .def("save", [](const Scene& s, const std::filesystem::path& p) { save_scene(s, p); }, "path"_a,
           "Validates, then writes atomically (the old file survives any failure).")
      .def("to_json", [](const Scene& s) { return scene_to_json(s); }, "The scene file's JSON text.")
      .def("validate", [](const Scene& s) { validate(s); }, "Raises SceneError naming the first broken rule.")
      .def_readwrite("handholds", &Scene::handholds, "a copy; assign a list to change it")
      .def_readwrite("start", &Scene::start)
      .def_readwrite("goal", &Scene::goal)
      .def_readwrite("gibbon", &Scene::gibbon)
      .def_readwrite("world", &Scene::world)
      .def_readwrite("path", &Scene::path, "planned handhold ids, or None")
      .def_property_readonly("positions", [](const Scene& s) { return positions_array(s.handholds); },
                             "(n, 3) array of handhold positions")
      .def_property_readonly("ids", [](const Scene& s) { return ids_array(s.handholds); })
      .def("handhold", &Scene::handhold, "id"_a, "The handhold with this id (raises InvalidArgument if none).")
      .def("add_handhold",
           [](Scene& s, Vec3 position, std::optional<HandholdId> id, double radius) {
             HandholdId new_id = 0;
             if (id) {
               new_id = *id;
               if (s.index_of(new_id) >= 0)
                 throw InvalidArgument("add_handhold: id " + std::to_string(new_id) + " is already used");
             } else {
               for (const Handhold& h : s.handholds) new_id = std::max(new_id, h.id + 1);
             }
             s.handholds.push_back(Handhold{new_id, position, radius, std::nullopt});
             return new_id;
           },
           "position"_a, "id"_a = py::none(), "radius"_a = 0.03, "Adds a handhold; returns its id.")
      .def("move_handhold",
           [](Scene& s, HandholdId id, Vec3 position) {
             const auto i = s.index_of(id);
             if (i < 0) throw InvalidArgument("move_handhold: no handhold has id " + std::to_string(id));
             s.handholds[static_cast<std::size_t>(i)].position = position;
           },
           "id"_a, "position"_a)
      .def("__len__", [](const Scene& s) { return s.handholds.size(); })
      .def(py::self == py::self)
      .def("__repr__", [](const Scene& s) {
        return "Scene(" + std::to_string(s.handholds.size()) + " handholds, start=" +
               std::to_string(s.start) + ", goal=" + std::to_string(s.goal) + ")";
      });

  m.def(
      "sample_scene",
      [](Vec3 box_min, Vec3 box_max, double cell_size, double empty_probability, double jitter,
         std::uint64_t seed, double handhold_radius, std::optional<GibbonParams> gibbon) {
        return sample_scene(sampling_params(box_min, box_max, cell_size, empty_probability, jitter, seed, handhold_radius),
                            gibbon.value_or(GibbonParams{}));
      },
      "box_min"_a = Vec3{0, 0, 3}, "box_max"_a = Vec3{16, 5, 6}, "cell_size"_a = 0.9,
      "empty_probability"_a = 0.0, "jitter"_a = 1.0, "seed"_a = 1, "handhold_radius"_a = 0.03,
      "gibbon"_a = py::none(),
      "Stratified sampling: one jittered handhold per cell of the box, start at box_min and goal "
      "at box_max. The same arguments give the same scene on every machine.");
}

}  // namespace brachiate::python
