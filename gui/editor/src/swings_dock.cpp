#include "swings_dock.hpp"

#include <QBrush>
#include <QColor>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include <brachiate/quality.hpp>

#include "document.hpp"
#include "main_window.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

namespace {
QString fmt(double v, int digits = 2) { return QString::number(v, 'f', digits); }
}  // namespace

SwingsDock::SwingsDock(Document* doc, MainWindow* window) : QDockWidget("Swings", window), doc_(doc), window_(window) {
  setObjectName("swings_dock");
  table_ = new QTableWidget(0, kColumns, this);
  table_->setObjectName("swings_table");
  table_->setHorizontalHeaderLabels({"from", "to", "hand", "gap, m", "duration, s", "weight", "gait", "quality", "status"});
  const char* tips[kColumns] = {
      "Handhold id the swing leaves", "Handhold id the swing reaches", "The hand that reaches for the next hold",
      "Distance between the two holds, metres", "Time the swing takes, seconds",
      "Solver blend weight: 0 key-based (the paper's section 3), 1 physics (section 4), between them a blend",
      "Gait: continuous (a hand on a hold throughout) or ricochetal (let go and fly to the next hold); the "
      "planner's choice (Parameters: gait) until set here",
      "Motion quality of the swing (the core's quality report; marked when the swing breaks it)",
      "Whether the hand reached its hold, and retries"};
  for (int c = 0; c < kColumns; ++c) table_->horizontalHeaderItem(c)->setToolTip(tips[c]);
  table_->horizontalHeader()->setStretchLastSection(true);
  // Fixed starting widths the artist can change: sizing columns to their contents would measure
  // every cell again each time a drag changes one (a third of a drag step).
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  const QFontMetrics fm(table_->font());
  const char* widest[kColumns] = {"00000", "00000", "right", "gap, m 0", "duration, s", "0.00 +-", "ricochetal +-", "quality", "reached"};
  for (int c = 0; c < kColumns; ++c) table_->horizontalHeader()->resizeSection(c, fm.horizontalAdvance(widest[c]) + 24);
  table_->verticalHeader()->setVisible(false);
  table_->verticalHeader()->setDefaultSectionSize(fm.height() + 10);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  // Five rows at least, not two and a half.
  table_->setMinimumHeight(table_->horizontalHeader()->sizeHint().height() + 5 * (fm.height() + 10) + 4);
  auto* label = new QLabel("Weight of the selected swings (all when none is selected):", this);
  weight_ = new QDoubleSpinBox(this);
  weight_->setObjectName("weight_of_selected");
  weight_->setRange(0, 1);
  weight_->setSingleStep(0.1);
  weight_->setToolTip("Blend weight to give the selected swings: 0 key-based, 1 physics");
  apply_ = new QPushButton("Set weight", this);
  apply_->setObjectName("set_weight");
  apply_->setToolTip("Give the selected swings (all when none is selected) this blend weight, as one undo step");
  connect(apply_, &QPushButton::clicked, this, [this] {
    std::vector<std::size_t> rows = selected_rows();
    if (rows.empty())
      for (int r = 0; r < table_->rowCount(); ++r) rows.push_back(static_cast<std::size_t>(r));
    try {
      doc_->set_weights(rows, weight_->value());
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
  connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          [this] { window_->viewport()->set_ghost_swings(selected_rows()); });  // the ghosts follow them
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    // Selecting a swing frames it: the follow camera at the swing's middle.
    if (doc_->has_animation() && row < static_cast<int>(doc_->animation().swings.size())) {
      const SwingRecord& s = doc_->animation().swings[static_cast<std::size_t>(row)];
      window_->viewport()->set_camera(view::Camera::Follow);
      window_->set_time(s.start_time + 0.5 * s.duration);
    }
  });
  auto* w = new QWidget(this);
  auto* l = new QVBoxLayout(w);
  l->setContentsMargins(4, 2, 4, 2);
  l->addWidget(table_, 1);
  auto* row = new QHBoxLayout;
  row->addWidget(label);
  row->addWidget(weight_);
  row->addWidget(apply_);
  row->addStretch(1);
  l->addLayout(row);
  setWidget(w);
}

std::vector<std::size_t> SwingsDock::selected_rows() const {
  std::vector<std::size_t> rows;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) rows.push_back(static_cast<std::size_t>(i.row()));
  return rows;
}

void SwingsDock::refresh() {
  refreshing_ = true;
  const Animation& a = doc_->animation();
  const MotionQuality quality = a.frames.empty() ? MotionQuality{} : brachiate::quality(a);
  const bool blend = doc_->solver() == "blend";
  table_->setRowCount(static_cast<int>(a.swings.size()));
  for (std::size_t i = 0; i < a.swings.size(); ++i) {
    const SwingRecord& s = a.swings[i];
    const int r = static_cast<int>(i);
    const double gap = glm::length(doc_->scene().handhold(s.swing.to).position - doc_->scene().handhold(s.swing.from).position);
    // Reuse the cells and touch only changed text: a drag refreshes the table many times a second.
    auto set_cell = [this, r](int c, const QString& text) {
      QTableWidgetItem* item = table_->item(r, c);
      if (!item) {
        item = new QTableWidgetItem(text);
        item->setFlags(item->flags() & ~Qt::ItemIsEditable);
        table_->setItem(r, c, item);
      } else if (item->text() != text) {
        item->setText(text);
      }
    };
    set_cell(From, QString::number(s.swing.from));
    set_cell(To, QString::number(s.swing.to));
    set_cell(Hand, hand_name(s.swing.leading));
    set_cell(Gap, fmt(gap));
    set_cell(Duration, fmt(s.duration));
    auto* w = qobject_cast<QDoubleSpinBox*>(table_->cellWidget(r, Weight));
    if (!w) {
      w = new QDoubleSpinBox(table_);
      w->setRange(0, 1);
      w->setSingleStep(0.1);
      w->setDecimals(2);
      w->setToolTip("Blend weight of this swing: 0 key-based, 1 physics");
      connect(w, &QDoubleSpinBox::editingFinished, this, [this, r, w] {
        if (!refreshing_ && std::abs(w->value() - doc_->weight(static_cast<std::size_t>(r))) > 1e-12) {
          try {
            doc_->set_weights({static_cast<std::size_t>(r)}, w->value());
          } catch (const std::exception& e) {
            window_->show_error(e.what());
          }
        }
      });
      table_->setCellWidget(r, Weight, w);
    }
    w->setEnabled(blend);  // the key-based and physics solvers are weight 0 and 1 for every swing
    if (w->value() != doc_->weight(i)) w->setValue(doc_->weight(i));
    // ---- flight (issue 14): the swing's gait, as animated; a choice is one undo step.
    auto* g = qobject_cast<QComboBox*>(table_->cellWidget(r, Gait));
    if (!g) {
      g = new QComboBox(table_);
      g->addItem("continuous", "continuous");
      g->addItem("ricochetal", "ricochetal");
      g->setToolTip("Gait of this swing: continuous contact, or ricochetal (a flight between release and grasp)");
      connect(g, QOverload<int>::of(&QComboBox::activated), this, [this, r, g](int) {
        if (refreshing_) return;
        const brachiate::Gait chosen = parse_gait(g->currentData().toString().toStdString());
        if (chosen == doc_->gait(static_cast<std::size_t>(r))) return;
        try {
          doc_->set_gaits({static_cast<std::size_t>(r)}, chosen);
        } catch (const std::exception& e) {
          window_->show_error(e.what());
        }
      });
      table_->setCellWidget(r, Gait, g);
    }
    {
      const int want = doc_->gait(i) == brachiate::Gait::Ricochetal ? 1 : 0;
      if (g->currentIndex() != want) g->setCurrentIndex(want);
    }
    // ---- end flight
    // The core's motion-quality report: "ok", or the number of limits the swing breaks, each
    // named in the tooltip.
    if (i < quality.swings.size()) {
      const SwingQuality& sq = quality.swings[i];
      set_cell(Quality, sq.ok() ? "ok" : QString("%1 broken").arg(sq.broken.size()));
      QString tip = sq.ok() ? "Every motion-quality limit held" : "";
      for (const std::string& b : sq.broken) tip += (tip.isEmpty() ? "" : "\n") + QString::fromStdString(b);
      if (QTableWidgetItem* it = table_->item(r, Quality)) {
        it->setToolTip(tip);
        it->setForeground(sq.ok() ? QBrush() : QBrush(QColor(200, 90, 0)));
      }
    } else {
      set_cell(Quality, "");
    }
    QString status = s.diagnostics.reached ? "reached" : "FAILED: " + QString::fromStdString(s.diagnostics.message);
    if (s.diagnostics.retries) status += QString(", %1 retries").arg(s.diagnostics.retries);
    if (doc_->previewed(i)) status = "preview: key-based until the drag ends";
    set_cell(Status, status);
    if (QTableWidgetItem* it = table_->item(r, Status)) it->setToolTip(status);
  }
  weight_->setEnabled(blend);
  apply_->setEnabled(blend && !a.swings.empty());
  refreshing_ = false;
}

}  // namespace brachiate::editor
