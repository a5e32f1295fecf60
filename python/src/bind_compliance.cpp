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

#include <cmath>
#include <sstream>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

namespace {

// A Compliance is refused where it is made or changed, with the scene's own limits (validate()):
// NaN, 0 or a negative stiffness made in a script was refused only when the scene was animated.
double checked(const char* field, double v, double lo, double hi, const char* unit, const char* range) {
  if (v >= lo && v <= hi) return v;
  std::ostringstream s;
  s << "Compliance." << field << " is " << v << (std::isnan(v) ? "" : std::string(" ") + unit) << "; it must be "
    << range;
  throw InvalidArgument(s.str());
}
double stiffness_ok(double k) {
  return checked("stiffness", k, kMinStiffness, kMaxStiffness, "N/m",
                 "in [10, 1e9] N/m (10 N/m sags a 5.5 kg gibbon 5.4 m; 2000 is a stout branch)");
}
double damping_ok(double z) {
  return checked("damping_ratio", z, 0.0, kMaxDampingRatio, "of critical", "in [0, 10] of critical (trees: 0.02-0.2)");
}
double mass_ok(double m) {
  return checked("mass", m, kMinHoldMass, kMaxHoldMass, "kg",
                 "in [0.001, 1000] kg (the branch's effective mass; 0.42 for a 1 m branch of 2.5 cm)");
}

}  // namespace

void bind_compliance(py::module_& m) {
  py::class_<Compliance>(m, "Compliance",
                         "A compliant hold: a damped spring-mass about its rest position, moving along gravity "
                         "(docs/compliance.md). Raises InvalidArgument for a field outside the scene's limits: "
                         "stiffness 10 to 1e9 N/m, damping_ratio 0 to 10, mass 0.001 to 1000 kg.")
      .def(py::init([](double stiffness, double damping_ratio, double mass) {
             return Compliance{stiffness_ok(stiffness), damping_ok(damping_ratio), mass_ok(mass)};
           }),
           "stiffness"_a, "damping_ratio"_a = Compliance{}.damping_ratio, "mass"_a = Compliance{}.mass)
      // --- (issue 16): the setters keep the same limits as the constructor.
      .def_property(
          "stiffness", [](const Compliance& c) { return c.stiffness; },
          [](Compliance& c, double k) { c.stiffness = stiffness_ok(k); },
          "N/m, in [10, 1e9]; a hanging mass m sags the hold m g / k")
      .def_property(
          "damping_ratio", [](const Compliance& c) { return c.damping_ratio; },
          [](Compliance& c, double z) { c.damping_ratio = damping_ok(z); }, "of critical, in [0, 10]")
      .def_property(
          "mass", [](const Compliance& c) { return c.mass; }, [](Compliance& c, double v) { c.mass = mass_ok(v); },
          "kg, in [0.001, 1000]: the branch's effective mass moving with the hold")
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

  m.def(
      "hold_energy",
      [](const Scene& s, const Animation& a) {
        py::dict out;
        auto array = [](const std::vector<double>& v) {
          // The shape as a vector: with NumPy 2 pybind11 2.10's count constructor made arrays of
          // stride 0 (every element the first).
          py::array_t<double> arr(std::vector<py::ssize_t>{static_cast<py::ssize_t>(v.size())});
          std::copy(v.begin(), v.end(), arr.mutable_data());
          return arr;
        };
        for (const HoldTrack& t : hold_tracks(s, a)) {
          py::dict d;
          d["spring"] = array(t.spring_energy);
          d["kinetic"] = array(t.kinetic_energy);
          d["damping_loss"] = array(t.damping_loss);
          d["velocity"] = array(t.velocity);
          out[py::int_(t.hold)] = d;
        }
        return out;
      },
      "scene"_a, "animation"_a,
      "Every compliant hold's energy at every frame: {hold id: {'spring', 'kinetic', 'damping_loss', 'velocity'}}, "
      "arrays of one value a frame: J (k x^2 / 2; m v^2 / 2 with the branch's effective mass; what the damper has "
      "taken since frame 0) and m/s along gravity. Empty with no compliant hold.");

  // The swing's locked hold's energy beside the body's (SwingDiagnostics.energy_start / energy_end).
  auto diagnostics = py::reinterpret_borrow<py::class_<SwingDiagnostics>>(m.attr("SwingDiagnostics"));
  diagnostics.def_readonly("hold_energy_start", &SwingDiagnostics::hold_energy_start,
                           "J: the locked hold's spring and kinetic energy at the swing's start (0 on a rigid hold)")
      .def_readonly("hold_energy_end", &SwingDiagnostics::hold_energy_end,
                    "J: the locked hold's spring and kinetic energy at the swing's end (0 on a rigid hold)")
      .def_readonly("hold_damping_loss", &SwingDiagnostics::hold_damping_loss,
                    "J: what the locked hold's damping took over the swing");

  auto animation = py::reinterpret_borrow<py::class_<Animation>>(m.attr("Animation"));
  animation.def(
      "quality", [](const Animation& a, const Scene& s) { return quality(s, a); }, "scene"_a,
      "The motion-quality report with the scene's compliant holds moving: each hand in contact measured against "
      "its hold's track at that frame (hold_tracks), not the hold's rest place.");

  py::class_<BranchBend>(m, "BranchBend",
                         "How a mesh bends near the scene's compliant holds (branch_bend): per moving vertex, "
                         "up to 3 holds and the share of each one's displacement it moves by.")
      .def_readonly("holds", &BranchBend::holds, "the hold ids, in the order joints index them")
      .def_property_readonly("vertices",
                             [](const BranchBend& b) {
                               py::array_t<std::int64_t> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(b.vertices.size())});
                               auto o = out.mutable_unchecked<1>();
                               for (std::size_t i = 0; i < b.vertices.size(); ++i)
                                 o(static_cast<py::ssize_t>(i)) = static_cast<std::int64_t>(b.vertices[i]);
                               return out;
                             },
                             "(n,) indices of the mesh vertices that move")
      .def_property_readonly("joints",
                             [](const BranchBend& b) {
                               py::array_t<std::int64_t> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(b.joints.size()), 3});
                               auto o = out.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < b.joints.size(); ++i)
                                 for (int k = 0; k < 3; ++k) o(static_cast<py::ssize_t>(i), k) = b.joints[i][static_cast<std::size_t>(k)];
                               return out;
                             },
                             "(n, 3) indices into holds")
      .def_property_readonly("weights",
                             [](const BranchBend& b) {
                               py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(b.weights.size()), 3});
                               auto o = out.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < b.weights.size(); ++i)
                                 for (int k = 0; k < 3; ++k) o(static_cast<py::ssize_t>(i), k) = b.weights[i][static_cast<std::size_t>(k)];
                               return out;
                             },
                             "(n, 3) each hold's share of its displacement (0 in unused slots)")
      .def("__len__", [](const BranchBend& b) { return b.vertices.size(); });
  m.def(
      "branch_bend",
      [](const Geometry& mesh, const Scene& s, const std::vector<Branch>& branches, const WoodParams& wood) {
        return branch_bend(mesh, s, branches, wood);
      },
      "mesh"_a, "scene"_a, "branches"_a = std::vector<Branch>{}, py::arg_v("wood", WoodParams{}, "WoodParams()"),
      "How the mesh bends near the scene's compliant holds: along the holds' branches (by id) when given, "
      "else along each hold's direction (docs/compliance.md).");
  m.def(
      "bent_vertices",
      [](const Geometry& mesh, const BranchBend& bend, const Scene& s, const Animation& a, std::size_t frame) {
        const std::vector<Vec3> v = bent_vertices(mesh, bend, hold_tracks(s, a), frame);
        py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(v.size()), 3});
        auto o = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < v.size(); ++i)
          for (int k = 0; k < 3; ++k) o(static_cast<py::ssize_t>(i), k) = v[i][k];
        return out;
      },
      "mesh"_a, "bend"_a, "scene"_a, "animation"_a, "frame"_a,
      "The mesh's vertices (n, 3) at a frame of the animation, bent by the holds' tracks.");

  // --- branch mesh (issue 16): export_gltf with the scene's mesh as bark (moved from bind_animation.cpp)
  m.def("export_gltf",
        [](const Animation& a, const std::filesystem::path& f, const Scene* scene, bool handholds, bool path_only,
           bool skinned, const Geometry* geometry, const std::vector<Branch>& branches) {
          GltfOptions o{handholds, path_only, skinned};
          o.geometry = geometry;
          o.branches = &branches;
          export_gltf(a, f, scene, o);
        },
        "animation"_a, "path"_a, "scene"_a = nullptr, "handholds"_a = true, "path_only"_a = false, "skinned"_a = true,
        "geometry"_a = nullptr, "branches"_a = std::vector<Branch>{},
        "glTF 2.0: .glb (binary) or .gltf (embedded buffer), Y up; handholds from `scene` if given; "
        "skinned=False gives rigid part meshes under the joints, for viewers without skinning; `geometry` (a "
        "Geometry) adds the mesh as bark, bending near the scene's compliant holds (along `branches` by id, "
        "else each hold's direction).");
  // --- end branch mesh

  // The exporters with a scene: its compliant holds animated too (overloads of the scene-less ones).
  m.def("export_bvh", &export_bvh_with_holds, "animation"_a, "scene"_a, "path"_a,
        "BVH with an extra ROOT per compliant hold of the scene (position channels).");
  m.def("export_csv", &export_csv_with_holds, "animation"_a, "scene"_a, "path"_a,
        "CSV with hold_<id>.x/.y/.z columns for each compliant hold of the scene.");
  m.def("export_json", &export_json_with_holds, "animation"_a, "scene"_a, "path"_a,
        "JSON with a \"holds\" list (id, rest, positions) of the scene's compliant holds.");
}

}  // namespace brachiate::python
