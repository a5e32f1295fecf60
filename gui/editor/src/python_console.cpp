// Python's headers use the word `slots`, which Qt defines as a macro: include them first.
#include <pybind11/embed.h>
#include <pybind11/stl.h>

#include "bindings.hpp"  // the Vec3 <-> tuple caster of the brachiate module
#include "python_console.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QVBoxLayout>

#include "main_window.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::editor {

namespace {

MainWindow* g_window = nullptr;  // the window whose document `doc` is

Document& doc() {
  if (!g_window) throw Error("no document is open");
  return *g_window->document();
}

}  // namespace

}  // namespace brachiate::editor

// The `doc` object scripts see. Values go in and out as brachiate's own Python types.
PYBIND11_EMBEDDED_MODULE(brachiate_editor, m) {
  using namespace brachiate;
  using brachiate::editor::doc;
  struct Doc {};
  py::class_<Doc>(m, "Document", "The document open in the editor; every edit is undoable.")
      .def_property_readonly("scene", [](Doc&) { return doc().scene(); }, "a copy of the scene")
      .def("add_handhold", [](Doc&, Vec3 p) { return doc().add_handhold(p); }, "position"_a)
      .def("move_handhold", [](Doc&, HandholdId id, Vec3 p) { doc().move_handhold(id, p); }, "id"_a, "position"_a)
      .def("delete_handhold", [](Doc&, HandholdId id) { doc().delete_handhold(id); }, "id"_a)
      .def("set_weight", [](Doc&, std::size_t swing, double w) { doc().set_weights({swing}, w); }, "swing"_a, "weight"_a)
      .def("set_weights", [](Doc&, double w) {
        std::vector<std::size_t> all(doc().animation().swings.size());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
        doc().set_weights(all, w);
      }, "weight"_a, "the same weight for every swing")
      .def("plan", [](Doc&) -> py::object {
        if (!doc().plan().ok()) return py::none();
        return py::cast(*doc().plan().path);
      }, "the current path, or None")
      .def_property_readonly("animation", [](Doc&) { return doc().animation(); })
      .def("export", [](Doc&, const std::string& file, bool wait, std::pair<int, int> size) {
        auto* w = brachiate::editor::g_window;
        w->set_video_size(size.first, size.second);
        w->export_to(QString::fromStdString(file));
        if (wait && w->exporting_video()) {
          const QString error = w->wait_for_video();
          if (!error.isEmpty()) throw Error(error.toStdString());
        }
      }, "path"_a, "wait"_a = true, "size"_a = std::pair<int, int>{1280, 720},
      "by extension (.glb .gltf .bvh .csv .json .png .mp4); an .mp4 renders in the background: "
      "wait=False returns at once, size is the video's width and height")
      .def_property_readonly("exporting_video", [](Doc&) { return brachiate::editor::g_window->exporting_video(); });
  m.attr("doc") = Doc{};
}

namespace brachiate::editor {

PythonConsole::PythonConsole(MainWindow* window, QWidget* parent) : QWidget(parent), window_(window) {
  g_window = window;
  if (!Py_IsInitialized()) {
    py::initialize_interpreter();
    // Where the brachiate package is: BRACHIATE_PYTHONPATH, else beside an installed editor
    // (<prefix>/bin -> <prefix>/lib/pythonX.Y/site-packages), else the build tree.
    py::module_ sys = py::module_::import("sys");
    py::list path = sys.attr("path");
    const QString installed = QDir(QCoreApplication::applicationDirPath() + "/../" BRACHIATE_INSTALLED_PYTHON_DIR).absolutePath();
    QStringList dirs;
    if (qEnvironmentVariableIsSet("BRACHIATE_PYTHONPATH")) dirs << qEnvironmentVariable("BRACHIATE_PYTHONPATH");
    if (QFileInfo::exists(installed + "/brachiate/__init__.py")) dirs << installed;
    dirs << BRACHIATE_PYTHON_DIR << BRACHIATE_SITE_PACKAGES;
    for (int i = 0; i < dirs.size(); ++i) path.attr("insert")(i, dirs[i].toStdString());
  }
  output_ = new QPlainTextEdit(this);
  output_->setReadOnly(true);
  output_->setPlaceholderText("Python: brachiate and doc (the open document) are here. Try doc.add_handhold((1, 2, 5))");
  input_ = new QLineEdit(this);
  input_->setObjectName("python_input");
  auto* l = new QVBoxLayout(this);
  l->addWidget(output_, 1);
  l->addWidget(input_);
  connect(input_, &QLineEdit::returnPressed, this, [this] {
    const QString code = input_->text();
    input_->clear();
    output_->appendPlainText(">>> " + code);
    const QString out = run(code);
    if (!out.isEmpty()) output_->appendPlainText(out.trimmed());
  });
}

QString PythonConsole::run(const QString& code, bool* ok, const QString& label) {
  Document& d = *window_->document();
  d.undo_stack()->beginMacro(label);
  QString printed;
  bool success = true;
  try {
    py::dict g = py::module_::import("__main__").attr("__dict__");
    py::exec(R"(
import io as _io, sys as _sys
import brachiate
from brachiate_editor import doc
_out = _io.StringIO()
_sys.stdout = _sys.stderr = _out
)", g);
    try {
      py::exec(code.toStdString(), g);
    } catch (py::error_already_set& e) {
      success = false;
      py::exec("import sys as _s; _s.stdout.write('')", g);
      printed = QString::fromStdString(e.what());
    }
    const QString out = QString::fromStdString(py::eval("_out.getvalue()", g).cast<std::string>());
    py::exec("_sys.stdout = _sys.__stdout__; _sys.stderr = _sys.__stderr__", g);
    printed = out + printed;
  } catch (const std::exception& e) {
    success = false;
    printed += e.what();
  }
  d.undo_stack()->endMacro();
  if (ok) *ok = success;
  return printed;
}

QString PythonConsole::run_file(const QString& file, bool* ok) {
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) {
    if (ok) *ok = false;
    return file + ": cannot be read";
  }
  return run(QString::fromUtf8(f.readAll()), ok, "Run " + file);
}

}  // namespace brachiate::editor
