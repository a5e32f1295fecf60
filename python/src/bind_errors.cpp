#include <brachiate/error.hpp>

#include "bindings.hpp"

namespace py = pybind11;

namespace brachiate::python {

namespace {
PyObject* new_exception(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string full = std::string("brachiate.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
  if (!cls) throw py::error_already_set();
  m.add_object(name, py::handle(cls));
  return cls;
}
}  // namespace

void bind_errors(py::module_& m) {
  // Error is the base of all; each also derives from the builtin a Python user would catch.
  static PyObject* error =
      new_exception(m, "Error", py::make_tuple(py::handle(PyExc_Exception)), "Base of brachiate's errors.");
  static PyObject* scene_error = new_exception(
      m, "SceneError", py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)),
      "A scene file or value that breaks the format's rules; the message names the place.");
  static PyObject* io_error =
      new_exception(m, "IoError", py::make_tuple(py::handle(error), py::handle(PyExc_OSError)),
                    "A file that cannot be read or written.");
  static PyObject* invalid = new_exception(
      m, "InvalidArgument", py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)),
      "An argument out of its range.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      PyErr_SetString(scene_error, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(io_error, e.what());
    } catch (const InvalidArgument& e) {
      PyErr_SetString(invalid, e.what());
    } catch (const Error& e) {
      PyErr_SetString(error, e.what());
    }
  });
}

}  // namespace brachiate::python
