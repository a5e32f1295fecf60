#include <brachiate/error.hpp>

#include "bindings.hpp"

#include <cstring>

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
// PyErr_SetString decodes the message as strict UTF-8 and raises UnicodeDecodeError instead if it
// is not; a message quoting a file's bytes must still arrive as the brachiate error.
void set_error(PyObject* type, const char* message) {
  PyObject* text = PyUnicode_DecodeUTF8(message, static_cast<Py_ssize_t>(std::strlen(message)), "backslashreplace");
  if (!text) {
    PyErr_Clear();
    PyErr_SetString(type, "(message not readable)");
    return;
  }
  PyErr_SetObject(type, text);
  Py_DECREF(text);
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
      set_error(scene_error, e.what());
    } catch (const IoError& e) {
      set_error(io_error, e.what());
    } catch (const InvalidArgument& e) {
      set_error(invalid, e.what());
    } catch (const Error& e) {
      set_error(error, e.what());
    }
  });
}

}  // namespace brachiate::python
