#pragma once
// The Swings dock: one row per swing of the path (from, to, leading hand, gap, duration, blend
// weight, gait, motion quality, status), a dope-sheet-like strip above the timeline. Selecting swings
// limits the ghosts to them; a click frames the swing; the weight of the selected swings (all when
// none is selected) is set in one step. The gait column (issue 14) sets a swing continuous or
// ricochetal, one undo step each.
#include <QDockWidget>

class QTableWidget;
class QDoubleSpinBox;
class QPushButton;

namespace brachiate::editor {

class Document;
class MainWindow;

class SwingsDock : public QDockWidget {
  Q_OBJECT
 public:
  enum Column { From, To, Hand, Gap, Duration, Weight, Gait, Quality, Status, kColumns };  // Gait: issue 14
  SwingsDock(Document* doc, MainWindow* window);
  QTableWidget* table() { return table_; }
  QDoubleSpinBox* weight_of_selected() { return weight_; }
  QPushButton* apply_weight() { return apply_; }
  void refresh();  // from the document's animation

 private:
  std::vector<std::size_t> selected_rows() const;
  Document* doc_;
  MainWindow* window_;
  QTableWidget* table_;
  QDoubleSpinBox* weight_;
  QPushButton* apply_;
  bool refreshing_ = false;
};

}  // namespace brachiate::editor
