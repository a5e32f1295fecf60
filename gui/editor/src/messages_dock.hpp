#pragma once
// The Messages dock: every status message, error and diagnostic in full, newest first, with the
// time it came. The status bar shows the newest one; this keeps them all (up to kKept).
#include <QDockWidget>
#include <QString>

class QListWidget;

namespace brachiate::editor {

enum class MessageKind { Info, Error };

class MessagesDock : public QDockWidget {
  Q_OBJECT
 public:
  explicit MessagesDock(QWidget* parent = nullptr);
  void add(const QString& text, MessageKind kind);
  int count() const;
  QString text(int row) const;  // the message alone (no time), row 0 the newest
  QListWidget* list() { return list_; }
  static constexpr int kKept = 1000;

 private:
  QListWidget* list_;
};

}  // namespace brachiate::editor
