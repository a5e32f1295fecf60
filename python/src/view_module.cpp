// brachiate._view: the VTK view from Python. Needs an X display (or xvfb-run).
#include <brachiate/error.hpp>
#include <brachiate/view.hpp>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

namespace py = pybind11;
using namespace py::literals;
using namespace brachiate;

namespace {

view::ViewOptions options(int width, int height, const std::string& camera, bool reach_edges) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw InvalidArgument("render: size " + std::to_string(width) + "x" + std::to_string(height) +
                          " is out of range; use 16 to 8192 pixels a side");
  view::ViewOptions o;
  o.width = width;
  o.height = height;
  o.camera = view::camera_from_name(camera);
  o.reach_edges = reach_edges;
  return o;
}

py::array_t<std::uint8_t> to_array(const view::Image& img) {
  py::array_t<std::uint8_t> a({img.height, img.width, 3});
  std::copy(img.rgb.begin(), img.rgb.end(), a.mutable_data());
  return a;
}

view::Image from_array(py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> a) {
  if (a.ndim() != 3 || a.shape(2) != 3) throw InvalidArgument("an image is an array of shape (height, width, 3)");
  view::Image img;
  img.height = static_cast<int>(a.shape(0));
  img.width = static_cast<int>(a.shape(1));
  img.rgb.assign(a.data(), a.data() + a.size());
  return img;
}

}  // namespace

PYBIND11_MODULE(_view, m) {
  py::module_::import("brachiate._core");  // the error classes and the core types
  m.doc() = "brachiate view: offscreen VTK rendering of scenes and animations";
  py::class_<view::Image>(m, "Image")
      .def_property_readonly("array", [](const view::Image& i) { return to_array(i); })
      .def("save_png", &view::Image::save_png, "path"_a)
      .def_readonly("width", &view::Image::width)
      .def_readonly("height", &view::Image::height);
  m.def(
      "render",
      [](const Scene& scene, const Animation* animation, double time, int width, int height, const std::string& camera,
         bool reach_edges) {
        const auto o = options(width, height, camera, reach_edges);
        py::gil_scoped_release release;
        return view::render_still(scene, animation, time, o);
      },
      "scene"_a, "animation"_a = nullptr, "time"_a = 0.0, "width"_a = 640, "height"_a = 360, "camera"_a = "frame",
      "reach_edges"_a = false);
  m.def("image_array", [](const view::Image& i) { return to_array(i); });
  m.def("load_png", [](const std::filesystem::path& p) { return to_array(view::Image::load_png(p)); }, "path"_a);
  m.def("save_png", [](py::array_t<std::uint8_t> a, const std::filesystem::path& p) { from_array(a).save_png(p); },
        "image"_a, "path"_a);
  m.def(
      "compare",
      [](py::array_t<std::uint8_t> a, py::array_t<std::uint8_t> b) {
        const auto c = view::compare(from_array(a), from_array(b));
        return py::make_tuple(c.error, c.global, c.worst_block, to_array(c.difference));
      },
      "a"_a, "b"_a, "(error, global, worst_block, difference image); error < 0.01 is visually identical");
  m.def(
      "render_mp4",
      [](const Scene& scene, const Animation& anim, const std::filesystem::path& file, double fps, int width, int height,
         const std::string& camera, std::function<void(std::size_t, std::size_t)> progress) {
        const auto o = options(width, height, camera, false);
        view::render_mp4(scene, anim, file, fps, o, progress ? view::Progress(progress) : view::Progress{});
      },
      "scene"_a, "animation"_a, "path"_a, "fps"_a = 30.0, "width"_a = 1280, "height"_a = 720, "camera"_a = "follow",
      "progress"_a = nullptr);
  m.def(
      "render_pngs",
      [](const Scene& scene, const Animation& anim, const std::filesystem::path& folder, double fps, int width, int height,
         const std::string& camera, std::function<void(std::size_t, std::size_t)> progress) {
        const auto o = options(width, height, camera, false);
        view::render_png_sequence(scene, anim, folder, fps, o, progress ? view::Progress(progress) : view::Progress{});
      },
      "scene"_a, "animation"_a, "folder"_a, "fps"_a = 30.0, "width"_a = 1280, "height"_a = 720, "camera"_a = "follow",
      "progress"_a = nullptr);
}
