#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "brachiate core: scenes, handhold sampling, reach graph and path planning";
  m.attr("__version__") = BRACHIATE_VERSION;
  brachiate::python::bind_errors(m);
  brachiate::python::bind_scene(m);
  brachiate::python::bind_graph(m);
  brachiate::python::bind_planner(m);
  brachiate::python::bind_animation(m);
  brachiate::python::bind_body_mesh(m);
  brachiate::python::bind_geometry(m);
  brachiate::python::bind_clear_plan(m);
  brachiate::python::bind_compliance(m);
  brachiate::python::bind_flight(m);
}
