// Python's headers use the word `slots`, which Qt defines as a macro: include them first.
#include <pybind11/embed.h>
#include <pybind11/stl.h>

#include "bindings.hpp"  // the Vec3 <-> tuple caster of the brachiate module
#include "python_console.hpp"

#include <QApplication>
#include <QDir>
#include <QEventLoop>
#include <QFile>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QThread>
#include <QUndoStack>
#include <QVBoxLayout>
#include <chrono>
#include <exception>
#include <atomic>
#include <optional>
#include <type_traits>

#include "branch_holds.hpp"
#include "main_window.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::editor {

namespace {

MainWindow* g_window = nullptr;      // the window whose document `doc` is
PythonConsole* g_console = nullptr;  // where printed text goes
// The undo step of the code running now: opened at its first edit (code that only reads leaves
// the undo stack alone), closed when it ends. GUI thread only.
QString g_macro_label;
bool g_macro_open = false;
// What the code running now printed (the worker writes, run() reads after the end).
std::mutex g_printed_mutex;
std::string g_printed;
// Stop asked of the code running now: long C++ calls (the branch skeleton) look at it.
std::atomic<bool> g_stop{false};

// Runs f on the GUI thread (where the document, its views and VTK live) and returns its value.
// From the worker the GIL is let go meanwhile, so Stop can reach the interpreter; f's exception
// is thrown again here, in the worker, for pybind11 to turn into the Python exception.
template <class F>
auto on_gui(F f, bool edit) -> decltype(f()) {
  using R = decltype(f());
  auto body = [&]() -> R {
    if (!g_window) throw Error("no document is open");
    (void)edit;  // edits open the code's undo step in Document::set_before_push (see launch)
    return f();
  };
  if (QThread::currentThread() == qApp->thread()) return body();
  std::exception_ptr error;
  std::conditional_t<std::is_void_v<R>, int, std::optional<R>> result{};
  {
    py::gil_scoped_release release;
    QMetaObject::invokeMethod(
        qApp,
        [&] {
          try {
            if constexpr (std::is_void_v<R>) body();
            else result = body();
          } catch (...) {
            error = std::current_exception();
          }
        },
        Qt::BlockingQueuedConnection);
  }
  if (error) std::rethrow_exception(error);
  if constexpr (!std::is_void_v<R>) return std::move(*result);
}

Document& doc() {
  if (!g_window) throw Error("no document is open");
  return *g_window->document();
}

// A script reading the plan or the animation after an edit sees what the document settles on:
// the path cleared of the mesh on the document's worker (Document::busy), waited for here.
void wait_settled() {
  while (on_gui([] { return doc().busy(); }, false)) {
    if (g_stop.load()) throw Error("stopped while the path was being cleared of the mesh");
    py::gil_scoped_release release;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::vector<std::size_t> all_swings() {
  std::vector<std::size_t> all(doc().animation().swings.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

const char* kBootstrap = R"(
import sys as _sys, code as _code, traceback as _traceback
import brachiate
from brachiate_editor import doc, _write

class _Out:
    def write(self, s):
        _write(s)
        return len(s)
    def flush(self):
        pass
    def isatty(self):
        return False

class _Console(_code.InteractiveConsole):
    failed = False
    def showtraceback(self):
        self.failed = True
        super().showtraceback()
    def showsyntaxerror(self, filename=None, **kw):
        self.failed = True
        super().showsyntaxerror(filename)

_console = _Console(globals(), filename="<console>")

def _redirect(on):
    _sys.stdout = _sys.stderr = _Out() if on else None
    if not on:
        _sys.stdout, _sys.stderr = _sys.__stdout__, _sys.__stderr__

def _run_line(line):
    _console.failed = False
    try:
        more = _console.push(line)
    except SystemExit:
        print("SystemExit ignored: close the editor with File > Quit")
        _console.resetbuffer()
        return False, True
    return more, not _console.failed

def _run_script(source, name):
    try:
        exec(compile(source, name, "exec"), globals())
        return True
    except SystemExit as e:
        print("SystemExit(%r) ignored: the editor stays open" % (e.code,))
        return True
    except BaseException:
        _traceback.print_exc()
        return False
)";

}  // namespace

}  // namespace brachiate::editor

// The `doc` object scripts see. Values go in and out as brachiate's own Python types.
PYBIND11_EMBEDDED_MODULE(brachiate_editor, m) {
  using namespace brachiate;
  using brachiate::editor::doc;
  using brachiate::editor::on_gui;
  struct Doc {};
  m.def("_write", [](const std::string& s) {
    {
      std::lock_guard<std::mutex> l(brachiate::editor::g_printed_mutex);
      brachiate::editor::g_printed += s;
    }
    if (auto* c = brachiate::editor::g_console) {
      const QString text = QString::fromStdString(s);
      QMetaObject::invokeMethod(c, [c, text] { c->output()->moveCursor(QTextCursor::End), c->output()->insertPlainText(text); },
                                Qt::QueuedConnection);
    }
  });
  py::class_<Doc>(m, "Document", "The document open in the editor; every edit is undoable.")
      .def_property_readonly("scene", [](Doc&) { return on_gui([] { return doc().scene(); }, false); }, "a copy of the scene")
      .def("add_handhold", [](Doc&, Vec3 p) { return on_gui([p] { return doc().add_handhold(p); }, true); }, "position"_a)
      .def("move_handhold", [](Doc&, HandholdId id, Vec3 p) { on_gui([id, p] { doc().move_handhold(id, p); }, true); }, "id"_a, "position"_a)
      .def("delete_handhold", [](Doc&, HandholdId id) { on_gui([id] { doc().delete_handhold(id); }, true); }, "id"_a)
      .def("set_weight", [](Doc&, std::size_t swing, double w) { on_gui([swing, w] { doc().set_weights({swing}, w); }, true); },
           "swing"_a, "weight"_a, "the blend weight of one swing, in [0, 1] (0 key-based, 1 physics); refused outside")
      .def("set_weights", [](Doc&, double w) { on_gui([w] { doc().set_weights(brachiate::editor::all_swings(), w); }, true); },
           "weight"_a, "the same blend weight for every swing, in [0, 1]; refused outside")
      .def("weight", [](Doc&, std::size_t swing) { return on_gui([swing] { return doc().weight(swing); }, false); }, "swing"_a)
      // ---- flight (issue 14): gaits
      .def("set_gait", [](Doc&, std::size_t swing, const std::string& g) {
             const brachiate::Gait gait = brachiate::parse_gait(g);
             on_gui([swing, gait] { doc().set_gaits({swing}, gait); }, true);
           },
           "swing"_a, "gait"_a, "one swing's gait: continuous, ricochetal or auto (the planner's choice)")
      .def("gait", [](Doc&, std::size_t swing) { return std::string(brachiate::gait_name(on_gui([swing] { return doc().gait(swing); }, false))); },
           "swing"_a, "the gait the swing is animated with")
      .def_property("plan_gait", [](Doc&) { return std::string(brachiate::gait_name(on_gui([] { return doc().plan_gait(); }, false))); },
                    [](Doc&, const std::string& g) {
                      const brachiate::Gait gait = brachiate::parse_gait(g);
                      on_gui([gait] { doc().set_plan_gait(gait); }, true);
                    },
                    "the planner's gait: continuous, auto (fly the gaps beyond two reaches) or ricochetal")
      // ---- end flight
      .def_property("solver", [](Doc&) { return on_gui([] { return doc().solver(); }, false); },
                    [](Doc&, const std::string& s) { on_gui([s] { doc().set_solver(s); }, true); },
                    "\"keyframe\", \"physics\" or \"blend\" (the per-swing weights)")
      .def_property("fps", [](Doc&) { return on_gui([] { return doc().fps(); }, false); },
                    [](Doc&, double f) { on_gui([f] { doc().set_fps(f); }, true); }, "frames per second")
      .def("set_preset", [](Doc&, const std::string& p) { on_gui([p] { doc().set_preset(p); }, true); }, "name"_a,
           "lethargic, normal or vigorous: resets the physics settings")
      .def("plan", [](Doc&) -> py::object {
        brachiate::editor::wait_settled();
        auto p = on_gui([]() -> std::optional<Path> {
          if (!doc().plan().ok()) return std::nullopt;
          return *doc().plan().path;
        }, false);
        if (!p) return py::none();
        return py::cast(*p);
      }, "the current path, or None")
      .def_property_readonly("animation", [](Doc&) {
        brachiate::editor::wait_settled();
        return on_gui([] { return doc().animation(); }, false);
      })
      .def("export", [](Doc&, const std::string& file, bool wait, std::pair<int, int> size) {
        auto* w = brachiate::editor::g_window;
        on_gui([w, file, size] {
          w->set_video_size(size.first, size.second);
          w->export_to(QString::fromStdString(file));
        }, false);
        // The video renders on its own thread; waiting here keeps the window (and Stop) alive.
        while (wait && on_gui([w] { return w->exporting_video(); }, false)) {
          py::gil_scoped_release release;
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        if (wait) {
          const QString error = on_gui([w] { return w->last_video_error(); }, false);
          if (!error.isEmpty()) throw Error(error.toStdString());
        }
      }, "path"_a, "wait"_a = true, "size"_a = std::pair<int, int>{1280, 720},
      "by extension (.glb .gltf .bvh .csv .json .usdc .usda .usdz .png .mp4); an .mp4 renders in the background: "
      "wait=False returns at once, size is the video's width and height")
      .def("handholds_from_geometry", [](Doc&, double spacing, double min_diameter, double max_diameter,
                                         std::uint64_t seed, bool replace) -> py::object {
        // As Edit > Handholds from Geometry: computed here, on the console's thread, then one edit.
        struct In {
          Scene scene;
          Geometry mesh;
          std::optional<std::vector<Branch>> known;
        };
        const In in = on_gui([] {
          In i{doc().scene(), doc().geometry(), std::nullopt};
          if (doc().branches_known()) i.known = doc().branches();
          return i;
        }, false);
        if (in.mesh.empty())
          throw InvalidArgument("handholds_from_geometry: the scene has no mesh; import one first (File > Import Geometry)");
        brachiate::editor::BranchHoldsRequest r;
        r.sampling.spacing = spacing;
        r.sampling.min_radius = 0.5 * min_diameter;
        r.sampling.max_radius = 0.5 * max_diameter;
        r.sampling.seed = seed;
        r.replace = replace;
        brachiate::editor::BranchHolds h;
        try {
          py::gil_scoped_release release;
          auto go_on = [](double) { return !brachiate::editor::g_stop.load(); };
          h = brachiate::editor::place_on_branches(in.scene, in.mesh, in.known ? *in.known : brachiate::editor::find_branches(in.mesh, go_on), r);
        } catch (const SkeletonCancelled&) {
          return py::none();  // Stop: its KeyboardInterrupt is raised as the call returns
        }
        const Geometry mesh = in.mesh;
        on_gui([&h, &mesh, seed] {
          doc().set_branches(h.branches, mesh);
          doc().replace_scene(h.scene, QString("Handholds from geometry (%1 on %2 branches, seed %3)")
                                           .arg(h.added).arg(h.branches.size()).arg(seed));
        }, true);
        return py::int_(h.added);
      }, "spacing"_a = HandholdSamplingParams{}.spacing, "min_diameter"_a = 2 * HandholdSamplingParams{}.min_radius,
      "max_diameter"_a = 2 * HandholdSamplingParams{}.max_radius, "seed"_a = HandholdSamplingParams{}.seed, "replace"_a = true,
      "handholds on top of the graspable branches of the scene's mesh (metres; its branches by mean curvature flow, "
      "found once a mesh); replace=False adds them beside the scene's. Returns how many were placed (None if stopped)")
      .def_property_readonly("exporting_video", [](Doc&) {
        return on_gui([] { return brachiate::editor::g_window->exporting_video(); }, false);
      });
  m.attr("doc") = Doc{};
}

namespace brachiate::editor {

void export_usd_in_python(const Animation& animation, const Scene& scene, const std::string& file) {
  if (!Py_IsInitialized()) throw Error("export: USD export runs in the editor's Python, which has not started");
  // Code running in the console lets the GIL go between bytecodes and while it waits for the GUI.
  py::gil_scoped_acquire gil;
  try {
    py::module_::import("brachiate").attr("export_usd")(animation, file, scene);
  } catch (py::error_already_set& e) {
    throw Error(py::str(e.value()).cast<std::string>());
  }
}

PythonConsole::PythonConsole(MainWindow* window, QWidget* parent) : QWidget(parent), window_(window) {
  g_window = window;
  g_console = this;
  if (!Py_IsInitialized()) {
    // Python's own SIGINT handler is not installed: the editor's (interrupt.hpp) stops the code.
    py::initialize_interpreter(false);
    {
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
      try {
        py::exec(kBootstrap, py::module_::import("__main__").attr("__dict__"));
      } catch (const std::exception& e) {
        qWarning("Python console: %s", e.what());
      }
    }
    PyEval_SaveThread();  // the GIL is taken by whichever thread runs Python next
  } else {
    py::gil_scoped_acquire gil;  // a new window: no half-typed block left from the last one
    try {
      py::exec("_console.resetbuffer()", py::module_::import("__main__").attr("__dict__"));
    } catch (const std::exception&) {
    }
  }
  output_ = new QPlainTextEdit(this);
  output_->setObjectName("python_output");
  output_->setReadOnly(true);
  output_->setPlaceholderText("Python: brachiate and doc (the open document) are here. Try doc.add_handhold((1, 2, 5)) or "
                              "doc.animation.end_time");
  output_->setToolTip("What the Python code printed; Ctrl+C stops code that is running");
  input_ = new QLineEdit(this);
  input_->setObjectName("python_input");
  input_->setToolTip("A line of Python, run on Enter (values are echoed as in Python's REPL; Up and Down recall earlier "
                     "lines). Ctrl+C stops code that is running.");
  prompt_ = new QLabel(">>>", this);
  stop_ = new QPushButton("Stop", this);
  stop_->setObjectName("python_stop");
  stop_->setToolTip("Interrupt the running Python code (KeyboardInterrupt); also Ctrl+C in the console, or SIGINT");
  stop_->setEnabled(false);
  auto* l = new QVBoxLayout(this);
  l->addWidget(output_, 1);
  auto* row = new QHBoxLayout;
  row->addWidget(prompt_);
  row->addWidget(input_, 1);
  row->addWidget(stop_);
  l->addLayout(row);
  input_->installEventFilter(this);
  output_->installEventFilter(this);
  connect(stop_, &QPushButton::clicked, this, [this] { interrupt(); });
  connect(input_, &QLineEdit::returnPressed, this, [this] {
    if (running_) return;  // the line waits in the field; Stop first
    const QString line = input_->text();
    input_->clear();
    if (!line.trimmed().isEmpty() && (history_.isEmpty() || history_.back() != line)) history_ << line;
    history_at_ = history_.size();
    enter(line);
  });
}

PythonConsole::~PythonConsole() {
  if (worker_.joinable()) {
    // The worker may be waiting for the GUI thread: keep serving it until it ends.
    while (running_) {
      interrupt();
      QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    }
    worker_.join();
  }
  if (g_console == this) g_console = nullptr;
  if (g_window == window_) g_window = nullptr;
}

bool PythonConsole::eventFilter(QObject* watched, QEvent* e) {
  if (e->type() == QEvent::KeyPress) {
    auto* k = static_cast<QKeyEvent*>(e);
    const bool ctrl_c = k->key() == Qt::Key_C && (k->modifiers() & Qt::ControlModifier);
    if (ctrl_c && running_) {
      interrupt();
      return true;
    }
    if (ctrl_c && watched == input_ && !input_->hasSelectedText()) {
      // As in Python's REPL: Ctrl+C abandons the line (and a block being typed).
      append(">>> " + input_->text() + "\nKeyboardInterrupt\n");
      input_->clear();
      prompt_->setText(">>>");
      py::gil_scoped_acquire gil;
      py::exec("_console.resetbuffer()", py::module_::import("__main__").attr("__dict__"));
      return true;
    }
    if (watched == input_ && (k->key() == Qt::Key_Up || k->key() == Qt::Key_Down)) {
      show_history(k->key() == Qt::Key_Up ? -1 : 1);
      return true;
    }
  }
  return QWidget::eventFilter(watched, e);
}

void PythonConsole::show_history(int step) {
  if (history_.isEmpty()) return;
  history_at_ = std::clamp(history_at_ + step, 0, static_cast<int>(history_.size()));
  input_->setText(history_at_ < history_.size() ? history_[history_at_] : QString());
}

void PythonConsole::append(const QString& text) {
  output_->moveCursor(QTextCursor::End);
  output_->insertPlainText(text);
  output_->verticalScrollBar()->setValue(output_->verticalScrollBar()->maximum());
}

void PythonConsole::interrupt() {
  const unsigned long id = worker_id_;
  if (!running_ || !id) return;
  py::gil_scoped_acquire gil;
  g_stop = true;
  PyThreadState_SetAsyncExc(id, PyExc_KeyboardInterrupt);
}

bool PythonConsole::launch(const std::string& code, Mode mode, const QString& label) {
  if (running_) return false;
  if (worker_.joinable()) worker_.join();
  g_window = window_;
  g_console = this;
  g_macro_label = label;
  g_macro_open = false;
  g_stop = false;
  Document* d = window_->document();
  d->set_before_push([d] {
    if (g_macro_open) return;
    d->undo_stack()->beginMacro(g_macro_label);
    g_macro_open = true;
  });
  {
    std::lock_guard<std::mutex> l(g_printed_mutex);
    g_printed.clear();
  }
  running_ = true;
  stop_->setEnabled(true);
  emit running_changed(true);
  const std::string name = label.toStdString();
  worker_ = std::thread([this, code, mode, name] {
    bool ok = false, more = false;
    {
      py::gil_scoped_acquire gil;
      worker_id_ = PyThread_get_thread_ident();
      try {
        py::dict g = py::module_::import("__main__").attr("__dict__");
        g["_redirect"](true);
        try {
          if (mode == Mode::Line) {
            py::tuple r = g["_run_line"](code);
            more = r[0].cast<bool>();
            ok = r[1].cast<bool>();
          } else {
            ok = g["_run_script"](code, name).cast<bool>();
          }
        } catch (py::error_already_set& e) {  // a KeyboardInterrupt between two of our own lines
          py::module_::import("brachiate_editor").attr("_write")(std::string(e.what()) + "\n");
        }
        g["_redirect"](false);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> l(g_printed_mutex);
        g_printed += e.what();
      }
      worker_id_ = 0;
      PyErr_Clear();  // an interrupt that arrived as the code ended
      PyThreadState_SetAsyncExc(PyThread_get_thread_ident(), nullptr);
    }
    QMetaObject::invokeMethod(this, [this, ok, more] { done(ok, more); }, Qt::QueuedConnection);
  });
  return true;
}

void PythonConsole::done(bool ok, bool more) {
  if (worker_.joinable()) worker_.join();
  window_->document()->set_before_push(nullptr);
  if (g_macro_open) {
    window_->document()->undo_stack()->endMacro();
    g_macro_open = false;
  }
  {
    std::lock_guard<std::mutex> l(g_printed_mutex);
    last_printed_ = QString::fromStdString(g_printed);
  }
  prompt_->setText(more ? "..." : ">>>");
  running_ = false;
  stop_->setEnabled(false);
  emit running_changed(false);
  emit finished(ok, last_printed_);
}

bool PythonConsole::start(const QString& code, const QString& label) { return launch(code.toStdString(), Mode::Script, label); }

bool PythonConsole::enter(const QString& line) {
  append(prompt_->text() + " " + line + "\n");
  return launch(line.toStdString(), Mode::Line, "Python: " + line.left(60));
}

QString PythonConsole::run(const QString& code, bool* ok, const QString& label) {
  if (!start(code, label)) {
    if (ok) *ok = false;
    return "Python code is running already; stop it first";
  }
  bool success = false;
  QEventLoop loop;
  const auto c = connect(this, &PythonConsole::finished, &loop, [&](bool r) {
    success = r;
    loop.quit();
  });
  if (running_) loop.exec();
  disconnect(c);
  if (ok) *ok = success;
  return last_printed_;
}

QString PythonConsole::run_file(const QString& file, bool* ok) {
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) {
    if (ok) *ok = false;
    return file + ": cannot be read";
  }
  return run(QString::fromUtf8(f.readAll()), ok, "Run " + QFileInfo(file).fileName());
}

}  // namespace brachiate::editor
