#pragma once
// The Parameters dock: frame rate, solver, physics character, the gibbon's measurements and the
// physics controller's springs, each with its unit; the planner's gait and the leap limit (issue 14). Every change is one undo step.
#include <QDockWidget>
#include <brachiate/physics_solver.hpp>
#include <brachiate/scene.hpp>
#include <vector>

class QComboBox;
class QDoubleSpinBox;

namespace brachiate::editor {

class Document;
class MainWindow;

class ParametersDock : public QDockWidget {
  Q_OBJECT
 public:
  ParametersDock(Document* doc, MainWindow* window);
  void refresh();  // from the document
  QComboBox* fps_box() { return fps_; }
  QComboBox* solver_box() { return solver_; }
  QComboBox* preset_box() { return preset_; }
  QComboBox* gait_box() { return gait_; }  // flight (issue 14): the planner's gait

 private:
  Document* doc_;
  MainWindow* window_;
  QComboBox* fps_;
  QComboBox* solver_;
  QComboBox* preset_;
  QComboBox* gait_;  // flight (issue 14)
  std::vector<std::pair<QDoubleSpinBox*, double GibbonParams::*>> gibbon_;
  std::vector<std::pair<QDoubleSpinBox*, double PhysicsSettings::*>> physics_;
  bool refreshing_ = false;
};

}  // namespace brachiate::editor
