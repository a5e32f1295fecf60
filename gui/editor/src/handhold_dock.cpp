#include "handhold_dock.hpp"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>

#include "document.hpp"
#include "main_window.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

HandholdDock::HandholdDock(Document* doc, MainWindow* window) : QDockWidget("Handhold", window), doc_(doc), window_(window) {
  setObjectName("handhold_dock");
  auto* w = new QWidget(this);
  auto* form = new QFormLayout(w);
  label_ = new QLabel("none selected", w);
  label_->setToolTip("The id of the selected handhold (click one in the view)");
  form->addRow("handhold", label_);
  const char* axes[3] = {"x", "y", "z"};
  const char* tips[3] = {"Position along x, metres", "Position along y, metres", "Height (z, up), metres"};
  for (int k = 0; k < 3; ++k) {
    coord_[k] = new QDoubleSpinBox(w);
    coord_[k]->setObjectName(QString("coord_") + axes[k]);
    coord_[k]->setRange(-1e4, 1e4);
    coord_[k]->setDecimals(3);
    coord_[k]->setSingleStep(0.05);
    coord_[k]->setSuffix(" m");
    coord_[k]->setToolTip(QString(tips[k]) + "; Enter applies (one undo step) and gives the keys back to the view");
    form->addRow(QString(axes[k]) + ", m", coord_[k]);
    connect(coord_[k], &QDoubleSpinBox::editingFinished, this, [this] {
      const HandholdId id = window_->viewport()->selected();
      if (refreshing_ || doc_->scene().index_of(id) < 0) return;
      const Vec3 p{coord_[0]->value(), coord_[1]->value(), coord_[2]->value()};
      try {
        if (glm::length(p - doc_->scene().handhold(id).position) > 1e-9) doc_->move_handhold(id, p);
      } catch (const std::exception& e) {
        window_->show_error(e.what());
      }
    });
  }
  as_start_ = new QPushButton("Set as start", w);
  as_start_->setToolTip("The gibbon starts on the selected handhold");
  as_goal_ = new QPushButton("Set as goal", w);
  as_goal_->setToolTip("The path ends at the selected handhold");
  connect(as_start_, &QPushButton::clicked, this, [this] {
    try {
      doc_->set_start_goal(window_->viewport()->selected(), doc_->scene().goal);
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
  connect(as_goal_, &QPushButton::clicked, this, [this] {
    try {
      doc_->set_start_goal(doc_->scene().start, window_->viewport()->selected());
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
  form->addRow(as_start_, as_goal_);
  setWidget(w);
  show_handhold(-1);
}

void HandholdDock::show_handhold(HandholdId id) {
  refreshing_ = true;
  const bool ok = doc_->scene().index_of(id) >= 0;
  label_->setText(ok ? QString::number(id) : "none selected");
  for (int k = 0; k < 3; ++k) {
    coord_[k]->setEnabled(ok);
    if (ok) coord_[k]->setValue(doc_->scene().handhold(id).position[k]);
  }
  as_start_->setEnabled(ok && id != doc_->scene().start);
  as_goal_->setEnabled(ok && id != doc_->scene().goal);
  refreshing_ = false;
}

}  // namespace brachiate::editor
