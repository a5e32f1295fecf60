#include "startup.hpp"

#include <QAction>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "main_window.hpp"
#include "python_console.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

namespace {
const char* kUsage =
    "usage: brachiate-editor [SCENE.json] [--script FILE.py] [--time SECONDS] [--follow] [--ghost]\n"
    "                        [--select HANDHOLD_ID] [--screenshot FILE.png] [--help] [--version]\n"
    "\n"
    "  SCENE.json           the scene to open (unsaved edits a crash left are offered)\n"
    "  --script FILE.py     run a Python script once the scene is open (`doc` is the document)\n"
    "  --time SECONDS       show this moment of the animation\n"
    "  --follow             the follow camera (View > Follow)\n"
    "  --ghost              the ghosts of both solvers' poses (View > Ghosts)\n"
    "  --select ID          select a handhold\n"
    "  --screenshot FILE    save a picture of the window and quit\n";
}  // namespace

int parse_arguments(int argc, char** argv, StartOptions* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "brachiate-editor: %s needs %s\n%s", a.c_str(), what, kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--version") {
      std::printf("brachiate-editor %s\n", BRACHIATE_VERSION);
      return 0;
    } else if (a == "--screenshot") {
      o->screenshot = QString::fromStdString(value("a PNG file"));
    } else if (a == "--script") {
      o->script = QString::fromStdString(value("a Python file"));
    } else if (a == "--time") {
      const std::string v = value("seconds");
      char* end = nullptr;
      o->time = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end) {
        std::fprintf(stderr, "brachiate-editor: --time %s is not a number of seconds\n", v.c_str());
        return 2;
      }
    } else if (a == "--select") {
      o->select = std::atoll(value("a handhold id").c_str());
    } else if (a == "--ghost") {
      o->ghost = true;
    } else if (a == "--follow") {
      o->follow = true;
    } else if (a.size() > 1 && a[0] == '-') {
      // Qt's own options (-platform, -style ...) were taken by QApplication before this.
      std::fprintf(stderr, "brachiate-editor: unknown option %s\n%s", a.c_str(), kUsage);
      return 2;
    } else if (o->scene.isEmpty()) {
      o->scene = QString::fromLocal8Bit(argv[i]);
    } else {
      std::fprintf(stderr, "brachiate-editor: one scene at a time (%s and %s)\n", o->scene.toLocal8Bit().constData(), argv[i]);
      return 2;
    }
  }
  return -1;
}

void start(MainWindow& w, const StartOptions& o) {
  if (o.ghost) w.action("ghost")->setChecked(true);
  if (o.follow) w.action("camera_2")->trigger();
  if (!o.scene.isEmpty()) w.open_file(o.scene);
  // After the file: recovery offers that file's own unsaved edits (or, untitled, any).
  w.offer_recovery(!qEnvironmentVariableIsSet("BRACHIATE_NO_DIALOGS"));
  if (o.select >= 0) w.viewport()->select(static_cast<HandholdId>(o.select));
  if (!o.script.isEmpty()) {
    bool ok = false;
    const QString out = w.console()->run_file(o.script, &ok);
    if (!out.trimmed().isEmpty()) w.message(out.trimmed(), ok ? MessageKind::Info : MessageKind::Error);
  }
}

}  // namespace brachiate::editor
