#include "parameters_dock.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QScrollArea>
#include <cmath>

#include "document.hpp"
#include "main_window.hpp"

namespace brachiate::editor {

ParametersDock::ParametersDock(Document* doc, MainWindow* window) : QDockWidget("Parameters", window), doc_(doc), window_(window) {
  setObjectName("parameters_dock");
  auto* w = new QWidget(this);
  auto* form = new QFormLayout(w);
  fps_ = new QComboBox(w);
  fps_->setObjectName("fps");
  for (int f : {24, 30, 60, 120}) fps_->addItem(QString("%1 fps").arg(f), f);
  fps_->setToolTip("Frames per second of the animation (and of its exports); the physics steps at 1 kHz whatever the rate");
  solver_ = new QComboBox(w);
  solver_->setObjectName("solver");
  solver_->addItem("blend (per-swing weights)", "blend");
  solver_->addItem("key-based", "keyframe");
  solver_->addItem("physics", "physics");
  solver_->setToolTip("Blend: each swing's weight in the Swings dock (0 key-based, 1 physics). Key-based: IK poses and "
                      "pendulum timing (the paper's section 3). Physics: the pendulum simulation (section 4).");
  preset_ = new QComboBox(w);
  preset_->setObjectName("preset");
  for (const char* p : {"lethargic", "normal", "vigorous"}) preset_->addItem(p);
  preset_->setToolTip("The physics character (the paper's section 5.3); choosing one resets the springs below");
  // ---- flight (issue 14): the planner's gait.
  gait_ = new QComboBox(w);
  gait_->setObjectName("gait");
  gait_->addItem("continuous", "continuous");  // short: the dock keeps its width (the tooltip says more)
  gait_->addItem("auto", "auto");
  gait_->addItem("ricochetal", "ricochetal");
  gait_->setToolTip("How the planner crosses gaps: continuous contact only; auto adds flight edges up to the leap limit "
                    "and flies the gaps beyond two reaches; ricochetal flies every swing. Each swing's own gait is in "
                    "the Swings dock");
  connect(gait_, QOverload<int>::of(&QComboBox::activated), this, [this](int) {
    try {
      doc_->set_plan_gait(parse_gait(gait_->currentData().toString().toStdString()));
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
  // ---- end flight
  form->addRow("frame rate", fps_);
  form->addRow("solver", solver_);
  form->addRow("physics character", preset_);
  form->addRow("gait", gait_);  // flight (issue 14)
  auto spin = [&](const QString& name, const QString& label, const QString& unit, const QString& tip, double lo, double hi,
                  double step, int decimals) {
    auto* b = new QDoubleSpinBox(w);
    b->setObjectName(name);
    b->setRange(lo, hi);
    b->setSingleStep(step);
    b->setDecimals(decimals);
    if (!unit.isEmpty()) b->setSuffix(" " + unit);
    b->setToolTip(tip + (unit.isEmpty() ? QString() : ", " + unit) + "; Enter applies it (one undo step)");
    form->addRow(unit.isEmpty() ? label : label + ", " + unit, b);
    return b;
  };
  auto gibbon = [&](const char* name, const QString& label, const QString& unit, const QString& tip, double lo, double hi,
                    double step, double GibbonParams::*field) {
    QDoubleSpinBox* b = spin(QString("gibbon_") + name, label, unit, tip, lo, hi, step, 3);
    connect(b, &QDoubleSpinBox::editingFinished, this, [this, b, field] {
      if (refreshing_) return;
      GibbonParams g = doc_->scene().gibbon;
      if (std::abs(g.*field - b->value()) < 1e-12) return;
      g.*field = b->value();
      try {
        doc_->set_gibbon(g);
      } catch (const std::exception& e) {
        window_->show_error(e.what());
        refresh();
      }
    });
    gibbon_.emplace_back(b, field);
  };
  gibbon("arm_length", "arm length", "m", "Reach from the body centre to the hand: the planner's unit (2 reaches = the largest gap)",
         0.3, 2.0, 0.01, &GibbonParams::arm_length);
  gibbon("upper_arm_length", "upper arm", "m", "Shoulder to elbow", 0.1, 1.0, 0.01, &GibbonParams::upper_arm_length);
  gibbon("forearm_length", "forearm", "m", "Elbow to hand", 0.1, 1.0, 0.01, &GibbonParams::forearm_length);
  gibbon("mass", "mass", "kg", "Total body mass (Hylobates lar: about 5.5 kg)", 1.0, 50.0, 0.1, &GibbonParams::mass);
  gibbon("leap_limit", "leap limit", "m",  // flight (issue 14)
         "The longest gap a ricochetal flight is planned over (gait auto or ricochetal); default 3 m, docs/parameters.md",
         0.0, kMaxLeapLimit, 0.05, &GibbonParams::leap_limit);
  auto physics = [&](const char* name, const QString& label, const QString& unit, const QString& tip, double lo, double hi,
                     double step, double PhysicsSettings::*field) {
    QDoubleSpinBox* b = spin(QString("physics_") + name, label, unit, tip, lo, hi, step, 2);
    connect(b, &QDoubleSpinBox::editingFinished, this, [this, b, field] {
      if (refreshing_) return;
      PhysicsSettings p = doc_->physics();
      if (std::abs(p.*field - b->value()) < 1e-12) return;
      p.*field = b->value();
      try {
        doc_->set_physics(p);
      } catch (const std::exception& e) {
        window_->show_error(e.what());
      }
    });
    physics_.emplace_back(b, field);
  };
  physics("body_spring", "body spring", "1/s²", "Stiffness per kg drawing the body to its contact pose (critically damped)", 0, 500,
          1, &PhysicsSettings::body_spring);
  physics("hand_spring", "hand spring", "1/s²", "Stiffness drawing the free hand onto the next hold", 0, 5000, 10,
          &PhysicsSettings::hand_spring);
  physics("hand_damping", "hand damping", "1/s", "Damping of the free hand relative to the body", 0, 500, 1,
          &PhysicsSettings::hand_damping);
  physics("bias", "bias", "g", "Velocity bias towards the target, in units of gravity (pumping)", 0, 5, 0.05,
          &PhysicsSettings::bias);
  physics("arrival_speed", "arrival speed", "m/s", "Speed the controller aims to have left at the contact pose", 0, 5, 0.05,
          &PhysicsSettings::arrival_speed);
  connect(fps_, QOverload<int>::of(&QComboBox::activated), this, [this](int) {
    try {
      doc_->set_fps(fps_->currentData().toDouble());
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
  connect(solver_, QOverload<int>::of(&QComboBox::activated), this, [this](int) {
    try {
      doc_->set_solver(solver_->currentData().toString().toStdString());
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
  connect(preset_, QOverload<int>::of(&QComboBox::activated), this, [this](int) {
    try {
      doc_->set_preset(preset_->currentText().toStdString());
    } catch (const std::exception& e) {
      window_->show_error(e.what());
    }
  });
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(w);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setWidget(scroll);
}

void ParametersDock::refresh() {
  refreshing_ = true;
  const int f = fps_->findData(static_cast<int>(doc_->fps()));
  if (f >= 0) fps_->setCurrentIndex(f);
  solver_->setCurrentIndex(std::max(0, solver_->findData(QString::fromStdString(doc_->solver()))));
  preset_->setCurrentText(QString::fromStdString(doc_->preset()));
  gait_->setCurrentIndex(std::max(0, gait_->findData(QString(gait_name(doc_->plan_gait())))));  // flight (issue 14)
  for (auto& [box, field] : gibbon_) box->setValue(doc_->scene().gibbon.*field);
  for (auto& [box, field] : physics_) box->setValue(doc_->physics().*field);
  widget()->setEnabled(doc_->has_scene());  // nothing to set with no document open
  refreshing_ = false;
}

}  // namespace brachiate::editor
