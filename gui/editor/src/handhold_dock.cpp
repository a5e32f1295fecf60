#include "handhold_dock.hpp"

#include <algorithm>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QVBoxLayout>
#include <QLabel>
#include <QPushButton>

#include <brachiate/compliance.hpp>

#include "document.hpp"
#include "main_window.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

HandholdDock::HandholdDock(Document* doc, MainWindow* window) : QDockWidget("Handhold", window), doc_(doc), window_(window) {
  setObjectName("handhold_dock");
  auto* w = new QWidget(this);
  // The form, then the compliance rows below it (in a box layout, where hidden rows take no space).
  auto* outer = new QVBoxLayout(w);
  auto* form = new QFormLayout;
  outer->addLayout(form);
  label_ = new QLabel("none selected", w);
  label_->setToolTip("The id of the selected handhold (click one in the view)");
  // The id, and beside it whether the hold is compliant (no row of its own: with no compliant hold
  // the dock is as small as it was).
  compliant_ = new QCheckBox("compliant", w);
  compliant_->setObjectName("compliant");
  compliant_->setToolTip("A springy branch: the hold sags under the gibbon and sways after it lets go");
  {
    auto* row = new QHBoxLayout;
    row->setContentsMargins(0, 0, 0, 0);
    row->addWidget(label_, 1);
    row->addWidget(compliant_);
    compliant_->setMaximumHeight(label_->sizeHint().height());  // the row no taller than it was
    form->addRow("handhold", row);
  }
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

  // A compliant hold: a damped spring-mass about its position (docs/compliance.md). Its rows show
  // only while the selected hold is compliant; the scene's switch while any hold is.
  compliance_box_ = new QWidget(w);
  auto* cform = new QFormLayout(compliance_box_);
  cform->setContentsMargins(0, 0, 0, 0);
  auto spin = [&](const char* name, double lo, double hi, int decimals, double step, const char* suffix, const char* tip) {
    auto* b = new QDoubleSpinBox(compliance_box_);
    b->setObjectName(name);
    b->setRange(lo, hi);
    b->setDecimals(decimals);
    b->setSingleStep(step);
    b->setSuffix(suffix);
    b->setToolTip(tip);
    b->setMaximumWidth(coord_[0]->sizeHint().width());  // the dock keeps its width (1e9 N/m is wide)
    return b;
  };
  stiffness_ = spin("stiffness", kMinStiffness, kMaxStiffness, 1, 100.0, " N/m",
                    "Stiffness k: the hold sags m g / k under the hanging gibbon (a 2 cm branch 1 m out: about 3000)");
  damping_ = spin("damping_ratio", 0.0, kMaxDampingRatio, 3, 0.01, "", "Damping ratio of critical (trees: a few percent to 0.2)");
  hold_mass_ = spin("hold_mass", kMinHoldMass, kMaxHoldMass, 3, 0.1, " kg", "Effective mass of the branch moving with the hold");
  cform->addRow("stiffness", stiffness_);
  cform->addRow("damping", damping_);
  cform->addRow("mass", hold_mass_);
  sag_ = new QLabel("", compliance_box_);
  sag_->setWordWrap(true);
  sag_->setObjectName("sag");
  sag_->setToolTip("How far the hold sags under the gibbon's weight, and how fast it sways free");
  cform->addRow("sag", sag_);
  outer->addWidget(compliance_box_);
  connect(compliant_, &QCheckBox::toggled, this, [this] { apply_compliance(); });
  for (QDoubleSpinBox* b : {stiffness_, damping_, hold_mass_})
    connect(b, &QDoubleSpinBox::editingFinished, this, [this] { apply_compliance(); });
  branches_ = new QCheckBox("branches sway", w);
  branches_->setObjectName("branches");
  branches_->setToolTip("For the whole scene. Off: every hold is animated rigid; the compliance values are kept");
  outer->addWidget(branches_);
  connect(branches_, &QCheckBox::toggled, this, [this](bool on) {
    if (refreshing_ || doc_->scene().world.branches == on) return;
    try {
      Scene after = doc_->scene();
      after.world.branches = on;
      doc_->replace_scene(std::move(after), on ? "Branches sway" : "Branches rigid");
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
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
  const Scene& s = doc_->scene();
  const std::optional<Compliance> c = ok ? s.handhold(id).compliance : std::nullopt;
  compliant_->setEnabled(ok);
  compliant_->setChecked(c.has_value());
  const Compliance shown = c.value_or(Compliance{});
  stiffness_->setValue(shown.stiffness);
  damping_->setValue(shown.damping_ratio);
  hold_mass_->setValue(shown.mass);
  compliance_box_->setVisible(c.has_value());
  if (c) {
    const double sag = static_sag(*c, s.gibbon.mass, glm::length(s.world.gravity));
    sag_->setText(QString("%1 cm, sways %2 Hz").arg(100 * sag, 0, 'f', 2).arg(1.0 / damped_period(*c), 0, 'f', 1));
  } else {
    sag_->setText(ok ? "rigid" : "");
  }
  branches_->setChecked(s.world.branches);
  branches_->setVisible(std::any_of(s.handholds.begin(), s.handholds.end(), [](const Handhold& h) { return h.compliance.has_value(); }));
  refreshing_ = false;
}

void HandholdDock::apply_compliance() {
  const HandholdId id = window_->viewport()->selected();
  if (refreshing_ || doc_->scene().index_of(id) < 0) return;
  Handhold h = doc_->scene().handhold(id);
  std::optional<Compliance> c;
  if (compliant_->isChecked()) c = Compliance{stiffness_->value(), damping_->value(), hold_mass_->value()};
  if (c == h.compliance) return;
  h.compliance = c;
  try {
    doc_->set_handhold(h);
  } catch (const std::exception& e) {
    window_->show_error(e.what());
  }
  show_handhold(id);
}

}  // namespace brachiate::editor
