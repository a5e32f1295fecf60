#pragma once
// The editor's command line and start: what main() does, shared with the tests.
#include <QString>

namespace brachiate::editor {

class MainWindow;

struct StartOptions {
  QString scene;       // opened first; its unsaved edits, if a crash left some, are offered
  QString script;      // a Python file run once the scene is open (as Blender's --python)
  QString screenshot;  // grab the window to this PNG and quit
  double time = 0.0;
  long long select = -1;
  bool ghost = false, follow = false;
};

// Reads the arguments (argv[0] is the program). Returns -1 to go on, or the exit code to end
// with at once: 0 after --help or --version (printed to stdout, no window opened), 2 after a
// bad argument (the reason on stderr).
int parse_arguments(int argc, char** argv, StartOptions* out);

// Opens the scene, offers recovery (asking unless BRACHIATE_NO_DIALOGS is set), runs the script.
void start(MainWindow& w, const StartOptions& o);

}  // namespace brachiate::editor
