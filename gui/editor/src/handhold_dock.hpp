#pragma once
// The Handhold dock: the selected handhold's id and position (metres), editable, and buttons
// that make it the start or the goal.
#include <QDockWidget>
#include <brachiate/scene.hpp>

class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace brachiate::editor {

class Document;
class MainWindow;

class HandholdDock : public QDockWidget {
  Q_OBJECT
 public:
  HandholdDock(Document* doc, MainWindow* window);
  QDoubleSpinBox* coordinate(int axis) { return coord_[axis]; }
  void show_handhold(HandholdId id);  // none when it is not in the scene

 private:
  Document* doc_;
  MainWindow* window_;
  QLabel* label_;
  QDoubleSpinBox* coord_[3];
  QPushButton* as_start_;
  QPushButton* as_goal_;
  bool refreshing_ = false;
};

}  // namespace brachiate::editor
