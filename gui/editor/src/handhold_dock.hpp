#pragma once
// The Handhold dock: the selected handhold's id and position (metres), editable, and buttons
// that make it the start or the goal; its compliance (a springy branch: stiffness, damping ratio,
// effective mass, and the sag under the gibbon) and the scene's "branches" switch.
#include <QDockWidget>
#include <brachiate/scene.hpp>

class QCheckBox;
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
  QCheckBox* compliant() { return compliant_; }
  QDoubleSpinBox* stiffness() { return stiffness_; }
  QCheckBox* branches() { return branches_; }
  void show_handhold(HandholdId id);  // none when it is not in the scene

 private:
  Document* doc_;
  MainWindow* window_;
  QLabel* label_;
  QDoubleSpinBox* coord_[3];
  QPushButton* as_start_;
  QPushButton* as_goal_;
  // Compliance (issue 16): each edit is one undo step.
  QCheckBox* compliant_;
  QWidget* compliance_box_;
  QDoubleSpinBox* stiffness_;
  QDoubleSpinBox* damping_;
  QDoubleSpinBox* hold_mass_;
  QLabel* sag_;
  QCheckBox* branches_;
  void apply_compliance();
  bool refreshing_ = false;
};

}  // namespace brachiate::editor
