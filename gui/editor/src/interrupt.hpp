#pragma once
// SIGINT (Ctrl+C in the terminal the editor was started from): stops the Python code running in
// the console; with none running, closes the window as File > Quit does (asking to save).
namespace brachiate::editor {

class MainWindow;

// Installs the handler for `window` (the last call wins). The signal handler only writes a byte
// to a pipe; the window's thread reads it and acts.
void install_interrupt_handler(MainWindow* window);

}  // namespace brachiate::editor
