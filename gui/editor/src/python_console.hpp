#pragma once
// The Python console dock and File > Run Script: an embedded interpreter in which `brachiate`
// and `doc`, the open document, are available. Code runs on a worker thread, so the window stays
// responsive; `doc` calls are carried out on the GUI thread. Stop, Ctrl+C in the console and
// SIGINT raise KeyboardInterrupt in the running code (the interpreter's own asynchronous
// exception, seen between two bytecodes). A console line is compiled as Python's REPL does, so
// an expression's value is echoed; a script's edits undo as one step. While code runs, the
// window's editing is switched off (the camera, playback and Stop still work).
#include <QWidget>
#include <atomic>
#include <mutex>
#include <string>
#include <thread>

class QPlainTextEdit;
class QLineEdit;
class QLabel;
class QPushButton;

namespace brachiate {
struct Animation;
struct Scene;
}  // namespace brachiate

namespace brachiate::editor {

class MainWindow;

// USD export: brachiate.export_usd (Python, usd-core) in the embedded interpreter, from the GUI
// thread. Throws brachiate::Error with Python's one-line message (no usd-core: the pip command).
void export_usd_in_python(const Animation& animation, const Scene& scene, const std::string& file);

class PythonConsole : public QWidget {
  Q_OBJECT
 public:
  explicit PythonConsole(MainWindow* window, QWidget* parent = nullptr);
  ~PythonConsole() override;  // interrupts code still running and waits for it

  // Runs code (a whole script) as one undo step and waits for it, the events of the window
  // going on meanwhile; returns what it printed (errors included). `ok` tells success.
  QString run(const QString& code, bool* ok = nullptr, const QString& label = "Python script");
  QString run_file(const QString& file, bool* ok = nullptr);
  // The same without waiting: finished() tells the end. False (and nothing run) while code runs.
  bool start(const QString& code, const QString& label = "Python script");
  // One line typed in the console: compiled as the REPL does (values echoed, a block continues
  // on the next line). What it prints appears in the output.
  bool enter(const QString& line);
  bool running() const { return running_; }
  void interrupt();  // KeyboardInterrupt in the running code; nothing when none runs

  QLineEdit* input() { return input_; }
  QPlainTextEdit* output() { return output_; }
  QPushButton* stop_button() { return stop_; }

 signals:
  void running_changed(bool running);
  void finished(bool ok, const QString& printed);

 protected:
  bool eventFilter(QObject* watched, QEvent* e) override;

 private:
  enum class Mode { Script, Line };
  bool launch(const std::string& code, Mode mode, const QString& label);
  void done(bool ok, bool more);
  void append(const QString& text);
  void show_history(int step);

  MainWindow* window_;
  QPlainTextEdit* output_;
  QLineEdit* input_;
  QLabel* prompt_;
  QPushButton* stop_;
  std::thread worker_;
  std::atomic<bool> running_{false};
  std::atomic<unsigned long> worker_id_{0};
  QStringList history_;
  int history_at_ = 0;
  QString last_printed_;
};

}  // namespace brachiate::editor
