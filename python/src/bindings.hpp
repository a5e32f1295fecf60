#pragma once
// Shared by the binding files: the module's bind_x functions and the Vec3 <-> tuple caster.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <brachiate/sampling.hpp>
#include <brachiate/scene.hpp>

#include <optional>
#include <vector>

namespace pybind11::detail {

// Vec3 arrives as any sequence of three numbers (tuple, list, numpy array) and leaves as a tuple.
template <>
struct type_caster<brachiate::Vec3> {
  PYBIND11_TYPE_CASTER(brachiate::Vec3, const_name("tuple[float, float, float]"));
  bool load(handle src, bool convert) {
    if (!src || !PySequence_Check(src.ptr()) || PyUnicode_Check(src.ptr())) return false;
    sequence seq = reinterpret_borrow<sequence>(src);
    if (seq.size() != 3) return false;
    for (size_t k = 0; k < 3; ++k) {
      make_caster<double> c;
      if (!c.load(seq[k], convert)) return false;
      value[static_cast<int>(k)] = cast_op<double>(c);
    }
    return true;
  }
  static handle cast(const brachiate::Vec3& v, return_value_policy, handle) {
    return make_tuple(v.x, v.y, v.z).release();
  }
};

}  // namespace pybind11::detail

namespace brachiate::python {
// A number argument that may be None, taken as any object so that a wrong one is refused with
// InvalidArgument naming the argument (number_arg) rather than pybind11's "incompatible arguments".
struct __attribute__((visibility("hidden"))) NumberArg {  // hidden, like its py::object
  pybind11::object o;
};
// The value of an argument `name` of `where`: None -> nullopt; a bool, str or other non-number
// throws InvalidArgument ("ReachGraph: max_gap is str '1'; it must be a number or None").
std::optional<double> number_arg(const NumberArg& a, const char* where, const char* name);
}  // namespace brachiate::python

namespace pybind11::detail {
template <>
struct type_caster<brachiate::python::NumberArg> {
  PYBIND11_TYPE_CASTER(brachiate::python::NumberArg, const_name("Optional[float]"));
  bool load(handle src, bool) {
    if (!src) return false;
    value.o = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const brachiate::python::NumberArg& a, return_value_policy, handle) { return a.o.inc_ref(); }
};
}  // namespace pybind11::detail

namespace brachiate::python {
void bind_errors(pybind11::module_& m);
pybind11::array_t<double> positions_array(const std::vector<Handhold>& hs);
// A copy of v as an (n,) array. (Through an explicit shape: pybind11 2.10's (count, pointer)
// constructor gives NumPy 2 a wrong array, every element read as the first or as zero.)
pybind11::array_t<double> column_array(const std::vector<double>& v);
// The sampling keyword arguments of sample_scene and sample_until_path, as one value.
SamplingParams sampling_params(const Vec3& box_min, const Vec3& box_max, double cell_size, double empty_probability,
                               double jitter, std::uint64_t seed, double handhold_radius = 0.03);
pybind11::array_t<std::int64_t> ids_array(const std::vector<Handhold>& hs);
void bind_scene(pybind11::module_& m);
void bind_graph(pybind11::module_& m);
void bind_planner(pybind11::module_& m);
void bind_animation(pybind11::module_& m);
void bind_body_mesh(pybind11::module_& m);
void bind_geometry(pybind11::module_& m);  // after bind_scene: it adds to Scene and Handhold
void bind_clear_plan(pybind11::module_& m);  // after bind_animation and bind_geometry
void bind_compliance(pybind11::module_& m);  // after bind_scene and bind_geometry: adds to Handhold, WorldSettings
void bind_flight(pybind11::module_& m);    // last: it adds to GibbonParams, Path, NoPath, Swing, ReachGraph
}  // namespace brachiate::python
