// Compliant handholds (issue 16): Compliance on Handhold, world.branches, the branch model, the
// oscillator's closed forms and the holds' tracks over an animation as numpy arrays.
#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>
#include <brachiate/export.hpp>
#include <brachiate/quality.hpp>
#include <pybind11/stl/filesystem.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

void bind_compliance(py::module_& m) {
  py::class_<Compliance>(m, "Compliance",
                         "A compliant hold: a damped spring-mass about its rest position, moving along gravity "
                         "(docs/compliance.md).")
      .def(py::init([](double stiffness, double damping_ratio, double mass) {
             return Compliance{stiffness, damping_ratio, mass};
           }),
           "stiffness"_a, "damping_ratio"_a = Compliance{}.damping_ratio, "mass"_a = Compliance{}.mass)
      .def_readwrite("stiffness", &Compliance::stiffness, "N/m; a hanging mass m sags the hold m g / k")
      .def_readwrite("damping_ratio", &Compliance::damping_ratio, "of critical")
      .def_readwrite("mass", &Compliance::mass, "kg, the branch's effective mass moving with the hold")
      .def_property_readonly("natural_frequency", &natural_frequency, "sqrt(k / m), rad/s")
      .def_property_readonly("damped_period", &damped_period, "s between upward zero crossings of the free sway")
      .def("static_sag", &static_sag, "load_mass"_a, "gravity"_a = 9.81, "m g / k, metres")
      .def(
          "free_sway",
          [](const Compliance& c, double x, double v, py::array_t<double, py::array::forcecast> t) {
            py::array_t<double> out(t.request().shape);
            const double* in = t.data();
            double* o = out.mutable_data();
            for (py::ssize_t i = 0; i < t.size(); ++i) o[i] = free_sway(c, {x, v}, in[i]).x;
            return out;
          },
          "x"_a, "v"_a, "t"_a,
          "Displacement (m along gravity) of the unloaded hold released at x (m) and v (m/s), t seconds later.")
      .def(py::self == py::self)
      .def("__repr__", [](const Compliance& c) {
        std::ostringstream s;
        s << "Compliance(stiffness=" << c.stiffness << ", damping_ratio=" << c.damping_ratio << ", mass=" << c.mass << ")";
        return s.str();
      });

  auto handhold = py::reinterpret_borrow<py::class_<Handhold>>(m.attr("Handhold"));
  handhold.def_readwrite("compliance", &Handhold::compliance, "a Compliance (a swaying branch), or None: rigid");
  auto world = py::reinterpret_borrow<py::class_<WorldSettings>>(m.attr("WorldSettings"));
  world.def_readwrite("branches", &WorldSettings::branches,
                      "compliant holds move (sag and sway); False animates every hold as rigid");

  py::class_<WoodParams>(m, "WoodParams", "Green wood for branch_compliance (docs/compliance.md for each source).")
      .def(py::init([](double youngs_modulus, double density, double damping_ratio) {
             return WoodParams{youngs_modulus, density, damping_ratio};
           }),
           "youngs_modulus"_a = WoodParams{}.youngs_modulus, "density"_a = WoodParams{}.density,
           "damping_ratio"_a = WoodParams{}.damping_ratio)
      .def_readwrite("youngs_modulus", &WoodParams::youngs_modulus, "Pa")
      .def_readwrite("density", &WoodParams::density, "kg/m^3")
      .def_readwrite("damping_ratio", &WoodParams::damping_ratio)
      .def(py::self == py::self);

  m.def("cantilever_compliance", &cantilever_compliance, "radius"_a, "length"_a, py::arg_v("wood", WoodParams{}, "WoodParams()"),
        "A uniform round cantilever of `radius` clamped `length` from the hold: k = 3 E I / L^3.");
  m.def("branch_compliance", &branch_compliance, "branch"_a, "hold"_a, py::arg_v("wood", WoodParams{}, "WoodParams()"),
        "The beam along a Branch's centre line (tapered), clamped at its base, loaded at the hold.");
  m.def(
      "derive_compliance",
      [](Scene& s, const std::vector<Branch>& branches, const WoodParams& wood, std::optional<double> point_length) {
        return derive_compliance(s, branches, wood, point_length);
      },
      "scene"_a, "branches"_a = std::vector<Branch>{}, py::arg_v("wood", WoodParams{}, "WoodParams()"), "point_length"_a = py::none(),
      "Makes holds compliant in place: those on a known branch from it, the others from their radius and "
      "point_length (m to the trunk), or rigid without it. Returns how many.");
  m.def(
      "hold_tracks",
      [](const Scene& s, const Animation& a) {
        py::dict out;
        for (const HoldTrack& t : hold_tracks(s, a)) {
          py::array_t<double> pos({static_cast<py::ssize_t>(t.position.size()), py::ssize_t{3}});
          auto p = pos.mutable_unchecked<2>();
          for (std::size_t f = 0; f < t.position.size(); ++f)
            for (int k = 0; k < 3; ++k) p(static_cast<py::ssize_t>(f), k) = t.position[f][k];
          out[py::int_(t.hold)] = pos;
        }
        return out;
      },
      "scene"_a, "animation"_a,
      "Every compliant hold's position at every frame: {hold id: (frames, 3) array}; empty with no compliant hold.");

  auto animation = py::reinterpret_borrow<py::class_<Animation>>(m.attr("Animation"));
  animation.def(
      "quality", [](const Animation& a, const Scene& s) { return quality(s, a); }, "scene"_a,
      "The motion-quality report with the scene's compliant holds moving: each hand in contact measured against "
      "its hold's track at that frame (hold_tracks), not the hold's rest place.");

  // The exporters with a scene: its compliant holds animated too (overloads of the scene-less ones).
  m.def("export_bvh", &export_bvh_with_holds, "animation"_a, "scene"_a, "path"_a,
        "BVH with an extra ROOT per compliant hold of the scene (position channels).");
  m.def("export_csv", &export_csv_with_holds, "animation"_a, "scene"_a, "path"_a,
        "CSV with hold_<id>.x/.y/.z columns for each compliant hold of the scene.");
  m.def("export_json", &export_json_with_holds, "animation"_a, "scene"_a, "path"_a,
        "JSON with a \"holds\" list (id, rest, positions) of the scene's compliant holds.");
}

}  // namespace brachiate::python
