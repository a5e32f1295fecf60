#include <brachiate/error.hpp>
#include <brachiate/reach_graph.hpp>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {
// A Python cost callable, taken as any object so that a wrong one is refused with a message
// rather than pybind11's "incompatible function arguments".
struct PyCost {
  py::object f;
};
}  // namespace brachiate::python

namespace brachiate::python {
// A Geometry argument, taken as any object and cast when used: a wrong object gets a message
// rather than "incompatible arguments".
struct GeometryArg {
  py::object o;
};
}  // namespace brachiate::python

namespace pybind11::detail {
template <>
struct type_caster<brachiate::python::GeometryArg> {
  PYBIND11_TYPE_CASTER(brachiate::python::GeometryArg, const_name("brachiate._core.Geometry"));
  bool load(handle src, bool) {
    if (!src) return false;
    value.o = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const brachiate::python::GeometryArg& g, return_value_policy, handle) { return g.o.inc_ref(); }
};
template <>
struct type_caster<brachiate::python::PyCost> {
  PYBIND11_TYPE_CASTER(brachiate::python::PyCost,
                       const_name("Callable[[brachiate._core.Handhold, brachiate._core.Handhold], float]"));
  bool load(handle src, bool) {
    if (!src) return false;
    value.f = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const brachiate::python::PyCost& c, return_value_policy, handle) { return c.f.inc_ref(); }
};
}  // namespace pybind11::detail

namespace brachiate::python {

namespace {
std::string type_name(py::handle o) { return py::str(py::type::handle_of(o).attr("__name__")); }

std::string excerpt(py::handle o) {
  std::string r = py::repr(o);
  return r.size() > 40 ? r.substr(0, 37) + "..." : r;
}

// The callable as a C++ cost: a result that is not a number is refused with what it was.
std::function<double(const Handhold&, const Handhold&)> cost_function(const py::object& f) {
  if (!PyCallable_Check(f.ptr()))
    throw InvalidArgument("ReachGraph: cost is " + type_name(f) + " " + excerpt(f) +
                          "; it must be a callable cost(a, b) -> float of two Handholds");
  // One that cannot take two arguments is refused here, not by a TypeError from its first call
  // (a callable without a signature, a builtin for one, is only called).
  py::object signature;
  try {
    signature = py::module_::import("inspect").attr("signature")(f);
  } catch (py::error_already_set&) {
  }
  if (signature) {
    try {
      signature.attr("bind")(py::none(), py::none());
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_TypeError)) throw;
      throw InvalidArgument("ReachGraph: cost " + excerpt(f) + " has the signature " +
                            py::str(signature).cast<std::string>() + " (" + py::str(e.value()).cast<std::string>() +
                            "); it must take two Handholds: cost(a, b) -> float");
    }
  }
  // The object is released under the GIL, whichever thread drops the last copy.
  auto held = std::shared_ptr<py::object>(new py::object(f), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [held](const Handhold& a, const Handhold& b) -> double {
    py::gil_scoped_acquire gil;
    py::object r = (*held)(a, b);
    const bool number = !PyBool_Check(r.ptr()) &&
                        (PyFloat_Check(r.ptr()) || PyLong_Check(r.ptr()) || PyObject_HasAttrString(r.ptr(), "__float__"));
    if (number) {
      const double c = PyFloat_AsDouble(r.ptr());
      if (!(c == -1.0 && PyErr_Occurred())) return c;
      PyErr_Clear();
    }
    throw InvalidArgument("ReachGraph: cost(a, b) returned " + type_name(r) + " " + excerpt(r) + " for the swing " +
                          std::to_string(a.id) + " -> " + std::to_string(b.id) + "; it must return a float");
  };
}

CostModel make_cost(const std::optional<PyCost>& cost, const NumberArg& min_cost_per_metre_arg) {
  CostModel m;
  if (cost) m.cost = cost_function(cost->f);
  if (const auto min_cost_per_metre = number_arg(min_cost_per_metre_arg, "ReachGraph", "min_cost_per_metre")) {
    if (!std::isfinite(*min_cost_per_metre) || *min_cost_per_metre < 0.0)
      throw InvalidArgument("ReachGraph: min_cost_per_metre is " + py::repr(py::float_(*min_cost_per_metre)).cast<std::string>() +
                            "; it must be a finite number >= 0, or None (the graph measures the bound itself)");
    m.min_cost_per_metre = *min_cost_per_metre;
  }
  return m;
}
std::optional<SwingObstacles> make_obstacles(const Scene& scene, const std::optional<GeometryArg>& geometry,
                                             const NumberArg& body_radius_arg) {
  const std::optional<double> radius = number_arg(body_radius_arg, "ReachGraph", "body_radius");
  if (!geometry) {
    if (radius)
      throw InvalidArgument("ReachGraph: body_radius is for the swings' clearance of a mesh; give geometry= too");
    return std::nullopt;
  }
  if (radius && !(std::isfinite(*radius) && *radius >= 0.0))
    throw InvalidArgument("ReachGraph: body_radius is " + py::repr(py::float_(*radius)).cast<std::string>() +
                          "; it must be a finite length >= 0 (metres), or None for the gibbon's");
  Geometry g;
  try {
    g = geometry->o.cast<Geometry>();
  } catch (py::cast_error&) {
    throw InvalidArgument("ReachGraph: geometry is " + type_name(geometry->o) + " " + excerpt(geometry->o) +
                          "; it must be a brachiate.Geometry (Geometry.load(path)) or None");
  }
  return SwingObstacles::for_scene(scene, std::move(g), radius.value_or(-1.0));
}
}  // namespace

std::optional<double> number_arg(const NumberArg& a, const char* where, const char* name) {
  PyObject* o = a.o.ptr();
  if (o == Py_None) return std::nullopt;
  if (!PyBool_Check(o) && (PyFloat_Check(o) || PyLong_Check(o) || PyObject_HasAttrString(o, "__float__") ||
                           PyObject_HasAttrString(o, "__index__"))) {
    const double v = PyFloat_AsDouble(o);
    if (!(v == -1.0 && PyErr_Occurred())) return v;
    PyErr_Clear();
  }
  throw InvalidArgument(std::string(where) + ": " + name + " is " + type_name(a.o) + " " + excerpt(a.o) +
                        "; it must be a number or None");
}

void bind_graph(py::module_& m) {
  py::class_<BlockedSwing>(m, "BlockedSwing",
                           "A pair of handholds within max_gap whose swing the geometry blocks: the body's path "
                           "between them comes nearer the mesh than the body's radius.")
      .def_readonly("a", &BlockedSwing::a, "the smaller id")
      .def_readonly("b", &BlockedSwing::b)
      .def_readonly("clearance", &BlockedSwing::clearance,
                    "least distance from the body's centre path to the mesh, metres (0: it cuts the mesh)")
      .def_readonly("body_radius", &BlockedSwing::body_radius, "the clearance the swing needed, metres")
      .def_property_readonly("on_path", [](const BlockedSwing& b) { return b.on_path; },
                             "the body's centre where it comes nearest the mesh")
      .def_property_readonly("on_mesh", [](const BlockedSwing& b) { return b.on_mesh; },
                             "the point of the mesh nearest it")
      .def_readonly("solver", &BlockedSwing::solver,
                    "the solver whose animated swing met the mesh (clear_plan), or \"\" for the graph's model path")
      .def_readonly("part", &BlockedSwing::part, "the body part that met the mesh (solver blocks)")
      .def_readonly("frame", &BlockedSwing::frame, "the animation frame where it was deepest, or -1")
      .def_property_readonly("by_solver", &BlockedSwing::by_solver)
      .def("reason", &BlockedSwing::reason, "mesh_name"_a = "the mesh", "What blocks the swing, in a sentence.")
      .def("__repr__", [](const BlockedSwing& b) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "BlockedSwing(%lld, %lld, clearance=%.4g, body_radius=%.4g)",
                      static_cast<long long>(b.a), static_cast<long long>(b.b), b.clearance, b.body_radius);
        return std::string(buf);
      });

  py::class_<ReachGraph>(m, "ReachGraph",
                         "Edges between every two handholds at most max_gap apart "
                         "(default two arm lengths). Edits in place: move, add, remove.")
      .def(py::init([](const Scene& scene, const NumberArg& max_gap, std::optional<PyCost> cost,
                       const NumberArg& min_cost_per_metre, std::optional<GeometryArg> geometry,
                       const NumberArg& body_radius) {
             auto obstacles = make_obstacles(scene, geometry, body_radius);
             return ReachGraph(scene, number_arg(max_gap, "ReachGraph", "max_gap"),
                               make_cost(cost, min_cost_per_metre), std::move(obstacles));
           }),
           "scene"_a, "max_gap"_a = py::none(), "cost"_a = py::none(), "min_cost_per_metre"_a = py::none(),
           "geometry"_a = py::none(), "body_radius"_a = py::none(),
           "cost(a, b) -> float replaces the distance cost; it is called once for each direction of every edge "
           "(and again for the edges an edit makes) and must return a finite float >= 0. A* stays exact with "
           "any cost: the graph measures the least cost per metre over its edges. min_cost_per_metre, if given, "
           "caps that bound (0: A* searches as Dijkstra does). With geometry (a Geometry), a pair whose swing "
           "would bring the body (a sphere of body_radius, default the gibbon's: half its torso) nearer the mesh "
           "than its radius is no edge; it is listed in blocked_swings.")
      .def_property_readonly("blocked_swings", &ReachGraph::blocked_swings,
                             "the pairs within max_gap that the geometry blocks, sorted by (a, b)")
      .def_property_readonly("blocked_count", &ReachGraph::blocked_count)
      .def("blocked", [](const ReachGraph& g, HandholdId a, HandholdId b) -> std::optional<BlockedSwing> {
             const BlockedSwing* s = g.blocked(a, b);
             return s ? std::optional<BlockedSwing>(*s) : std::nullopt;
           }, "a"_a, "b"_a, "What blocks the swing between a and b, or None (an edge, or out of reach).")
      .def_property_readonly("has_geometry", [](const ReachGraph& g) { return g.obstacles().has_value(); },
                             "whether the swings are tested against a mesh")
      .def_property_readonly("max_gap", &ReachGraph::max_gap)
      .def_property_readonly("min_cost_per_metre", &ReachGraph::min_cost_per_metre,
                             "the least cost per metre over the edges (1 for the distance cost), the bound "
                             "A*'s heuristic uses")
      .def_property_readonly("edge_count", &ReachGraph::edge_count)
      .def_property_readonly("handhold_count", &ReachGraph::handhold_count)
      .def_property_readonly("handholds", &ReachGraph::handholds)
      .def_property_readonly("positions", [](const ReachGraph& g) { return positions_array(g.handholds()); })
      .def_property_readonly("ids", [](const ReachGraph& g) { return ids_array(g.handholds()); })
      .def("neighbours", &ReachGraph::neighbour_ids, "id"_a, "Ids of the handholds in reach, sorted.")
      .def("has_edge", &ReachGraph::has_edge, "a"_a, "b"_a)
      .def("edges",
           [](const ReachGraph& g) {
             const auto e = g.edges();
             py::array_t<std::int64_t> out({static_cast<py::ssize_t>(e.size()), py::ssize_t{2}});
             auto a = out.mutable_unchecked<2>();
             for (std::size_t i = 0; i < e.size(); ++i) {
               a(static_cast<py::ssize_t>(i), 0) = e[i].first;
               a(static_cast<py::ssize_t>(i), 1) = e[i].second;
             }
             return out;
           },
           "(m, 2) array of id pairs, smaller id first, sorted")
      .def("move", &ReachGraph::move, "id"_a, "position"_a)
      .def("add",
           [](ReachGraph& g, HandholdId id, Vec3 position, double radius) {
             g.add(Handhold{id, position, radius, std::nullopt});
           },
           "id"_a, "position"_a, "radius"_a = 0.03)
      .def("remove", &ReachGraph::remove, "id"_a)
      .def("__len__", &ReachGraph::handhold_count)
      .def("__repr__", [](const ReachGraph& g) {
        return "ReachGraph(" + std::to_string(g.handhold_count()) + " handholds, " +
               std::to_string(g.edge_count()) + " edges, max_gap=" + std::to_string(g.max_gap()) + ")";
      });
}

}  // namespace brachiate::python
