#pragma once
// The Python console dock and File > Run Script: an embedded interpreter in which `brachiate`
// and `doc`, the open document, are available. A script's edits undo as one step.
#include <QWidget>

class QPlainTextEdit;
class QLineEdit;

namespace brachiate::editor {

class MainWindow;

class PythonConsole : public QWidget {
  Q_OBJECT
 public:
  explicit PythonConsole(MainWindow* window, QWidget* parent = nullptr);
  // Runs code as one undo step; returns what it printed (errors included). `ok` tells success.
  QString run(const QString& code, bool* ok = nullptr, const QString& label = "Python script");
  QString run_file(const QString& file, bool* ok = nullptr);
  QLineEdit* input() { return input_; }
  QPlainTextEdit* output() { return output_; }

 private:
  MainWindow* window_;
  QPlainTextEdit* output_;
  QLineEdit* input_;
};

}  // namespace brachiate::editor
