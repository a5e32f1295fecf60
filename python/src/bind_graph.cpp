#include <brachiate/reach_graph.hpp>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

namespace {
CostModel make_cost(std::optional<std::function<double(const Handhold&, const Handhold&)>> cost,
                    double min_cost_per_metre) {
  CostModel m;
  if (cost) m.cost = *cost;
  m.min_cost_per_metre = min_cost_per_metre;
  return m;
}
}  // namespace

void bind_graph(py::module_& m) {
  py::class_<ReachGraph>(m, "ReachGraph",
                         "Edges between every two handholds at most max_gap apart "
                         "(default two arm lengths). Edits in place: move, add, remove.")
      .def(py::init([](const Scene& scene, std::optional<double> max_gap,
                       std::optional<std::function<double(const Handhold&, const Handhold&)>> cost,
                       double min_cost_per_metre) {
             return ReachGraph(scene, max_gap.value_or(0.0), make_cost(cost, min_cost_per_metre));
           }),
           "scene"_a, "max_gap"_a = py::none(), "cost"_a = py::none(), "min_cost_per_metre"_a = 1.0,
           "cost(a, b) -> float replaces the distance cost; min_cost_per_metre is a lower bound "
           "of cost / distance that keeps A* exact (0 if unknown).")
      .def_property_readonly("max_gap", &ReachGraph::max_gap)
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
