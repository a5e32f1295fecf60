#include "main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QSpinBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QFutureWatcher>
#include <QProgressDialog>
#include <QtConcurrent/QtConcurrentRun>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QVBoxLayout>
#include <brachiate/view.hpp>

#include "plots.hpp"
#include "python_console.hpp"
#include "recovery.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

namespace {
QString fmt(double v, int digits = 2) { return QString::number(v, 'f', digits); }
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("brachiate");
  resize(1280, 800);
  viewport_ = new Viewport(&doc_, this);
  setCentralWidget(viewport_);
  status_ = new QLabel(this);
  status_->setObjectName("status_message");
  status_->setMinimumWidth(200);
  plan_status_ = new QLabel("no scene", this);
  plan_status_->setObjectName("plan_status");
  plan_status_->setToolTip("The planned path: handholds, swings, length (m) and duration (s) of the motion");
  statusBar()->addPermanentWidget(status_, 3);
  statusBar()->addPermanentWidget(plan_status_, 2);
  messages_ = new MessagesDock(this);
  build_menus();
  build_docks();
  addDockWidget(Qt::RightDockWidgetArea, messages_);
  if (auto* plots = findChild<QDockWidget*>("plots_dock")) tabifyDockWidget(plots, messages_);
  if (auto* par = findChild<QDockWidget*>("parameters_dock")) par->raise();
  connect(&doc_, &Document::changed, this, [this] { refresh(); });
  connect(doc_.undo_stack(), &QUndoStack::cleanChanged, this, [this](bool clean) {
    update_title();
    if (clean && recovery_) recovery_->remove();  // saved, or undone to the saved state
  });
  // Autosave soon after each edit (a drag saves once it pauses); back at the saved state, the
  // recovery file goes.
  autosave_timer_.setSingleShot(true);
  connect(doc_.undo_stack(), &QUndoStack::indexChanged, this, [this] {
    if (doc_.modified()) autosave_timer_.start();
    else if (recovery_) recovery_->remove();
  });
  connect(viewport_, &Viewport::selection_changed, this, [this](HandholdId id) { refresh_selection(id); });
  connect(&play_timer_, &QTimer::timeout, this, [this] {
    if (!doc_.has_animation()) return;
    double t = time_ + 0.02 * speed_->currentData().toDouble();
    const double end = doc_.animation().end_time;
    if (t > end) {
      if (loop_->isChecked()) {
        t = 0;
      } else {
        t = end;
        play_timer_.stop();
        play_->setText("Play");
      }
    }
    set_time(t);
  });
  connect(&autosave_timer_, &QTimer::timeout, this, [this] { autosave_now(); });
  set_recovery(Recovery::default_folder());
  message("Open a scene (File > Open) or generate one (File > New, File > Generate Handholds).");
}

QAction* MainWindow::action(const QString& name) { return findChild<QAction*>(name); }

void MainWindow::build_menus() {
  auto add = [this](QMenu* menu, const QString& name, const QString& text, QKeySequence key, auto slot) {
    QAction* a = menu->addAction(text);
    a->setObjectName(name);
    if (!key.isEmpty()) a->setShortcut(key);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  QMenu* file = menuBar()->addMenu("&File");
  add(file, "new", "&New", QKeySequence::New, [this] {
    if (!maybe_save()) return;
    doc_.set_scene(sample_until_path(SamplingParams{}).scene);
  });
  add(file, "open", "&Open...", QKeySequence::Open, [this] {
    if (!maybe_save()) return;
    const QString f = QFileDialog::getOpenFileName(this, "Open scene", QString(), "Scenes (*.json)");
    if (!f.isEmpty()) open_file(f);
  });
  add(file, "generate", "&Generate Handholds...", QKeySequence("Ctrl+G"), [this] {
    QDialog dlg(this);
    dlg.setWindowTitle("Generate handholds (stratified sampling)");
    auto* form = new QFormLayout(&dlg);
    auto spin = [&](double lo, double hi, double v, double step, int dec) {
      auto* b = new QDoubleSpinBox(&dlg);
      b->setRange(lo, hi);
      b->setValue(v);
      b->setSingleStep(step);
      b->setDecimals(dec);
      return b;
    };
    QDoubleSpinBox* len = spin(1, 1000, 16, 1, 1);
    QDoubleSpinBox* wid = spin(0.5, 1000, 5, 1, 1);
    QDoubleSpinBox* low = spin(-100, 100, 3, 0.5, 1);
    QDoubleSpinBox* high = spin(-100, 200, 6, 0.5, 1);
    QDoubleSpinBox* cell = spin(0.2, 10, 0.9, 0.1, 2);
    QDoubleSpinBox* empty = spin(0, 0.95, 0.15, 0.05, 2);
    auto* seed = new QSpinBox(&dlg);
    seed->setRange(1, 1 << 30);
    form->addRow("length (x), m", len);
    form->addRow("width (y), m", wid);
    form->addRow("lowest hold (z), m", low);
    form->addRow("highest hold (z), m", high);
    form->addRow("cell size, m", cell);
    form->addRow("empty-cell probability", empty);
    form->addRow("seed", seed);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dlg);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    if (dlg.exec() != QDialog::Accepted) return;
    SamplingParams p;
    p.box = {{0, 0, low->value()}, {len->value(), wid->value(), high->value()}};
    p.cell_size = cell->value();
    p.empty_probability = empty->value();
    p.seed = static_cast<std::uint64_t>(seed->value());
    // Sampling and planning a large forest runs off the GUI thread; Cancel drops the result.
    const GibbonParams gibbon = doc_.scene().gibbon;
    auto* watcher = new QFutureWatcher<RegenerateResult>(this);
    auto* progress = new QProgressDialog("Generating handholds...", "Cancel", 0, 0, this);
    progress->setWindowModality(Qt::WindowModal);
    progress->setMinimumDuration(300);
    connect(progress, &QProgressDialog::canceled, watcher, [watcher, progress] {
      watcher->disconnect();
      watcher->deleteLater();
      progress->deleteLater();
    });
    connect(watcher, &QFutureWatcher<RegenerateResult>::finished, this, [this, watcher, progress] {
      progress->deleteLater();
      watcher->deleteLater();
      try {
        RegenerateResult r = watcher->result();
        doc_.replace_scene(std::move(r.scene), QString("Generate handholds (seed %1)").arg(r.seed));
        if (!r.ok()) show_error(QString::fromStdString(r.result.no_path.message()));
      } catch (const std::exception& e) {
        show_error(e.what());
      }
    });
    watcher->setFuture(QtConcurrent::run([p, gibbon] { return sample_until_path(p, gibbon, 20); }));
  });
  recent_menu_ = file->addMenu("Open &Recent");
  add_recent(QString());
  add(file, "save", "&Save", QKeySequence::Save, [this] {
    QString f = doc_.file();
    if (f.isEmpty()) f = QFileDialog::getSaveFileName(this, "Save scene", "scene.json", "Scenes (*.json)");
    if (!f.isEmpty()) save_file(f);
  });
  add(file, "save_as", "Save &As...", QKeySequence::SaveAs, [this] {
    const QString f = QFileDialog::getSaveFileName(this, "Save scene as", "scene.json", "Scenes (*.json)");
    if (!f.isEmpty()) save_file(f);
  });
  file->addSeparator();
  const std::pair<const char*, const char*> exports[] = {
      {"export_gltf", "glTF (*.glb *.gltf)"}, {"export_bvh", "BVH (*.bvh)"}, {"export_mp4", "MP4 video (*.mp4)"},
      {"export_png", "PNG image (*.png)"}};
  for (const auto& [name, filter] : exports) {
    const QString n = name, flt = filter;
    add(file, n, "Export " + flt.section(' ', 0, 0) + "...", QKeySequence(), [this, flt] {
      const QString f = QFileDialog::getSaveFileName(this, "Export", QString(), flt);
      if (f.isEmpty()) return;
      if (flt.startsWith("MP4")) {  // the video's size, as a render dialog asks it
        const QStringList sizes = {"1280x720", "1920x1080", "960x540", "640x360"};
        const QString now = QString("%1x%2").arg(video_size_.first).arg(video_size_.second);
        bool ok = false;
        const QString pick = QInputDialog::getItem(this, "Export MP4", "Video size (follow camera):", sizes,
                                                   std::max<int>(0, sizes.indexOf(now)), false, &ok);
        if (!ok) return;
        set_video_size(pick.section('x', 0, 0).toInt(), pick.section('x', 1, 1).toInt());
      }
      export_file(f);
    });
  }
  add(file, "run_script", "&Run Script...", QKeySequence("Ctrl+R"), [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Run Python script", QString(), "Python (*.py)");
    if (f.isEmpty()) return;
    QFile in(f);
    if (!in.open(QIODevice::ReadOnly)) return show_error(f + ": cannot be read");
    // In the background, as a console line: the window stays responsive and Stop works.
    if (!console_->start(QString::fromUtf8(in.readAll()), "Run " + QFileInfo(f).fileName()))
      return show_error("Python code is running; stop it first (Stop in the Python dock)");
    if (auto* py = findChild<QDockWidget*>("python_dock")) py->raise();
    message("Running " + f + " ...");
  });
  file->addSeparator();
  add(file, "quit", "&Quit", QKeySequence::Quit, [this] { close(); });

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = doc_.undo_stack()->createUndoAction(this, "&Undo");
  undo->setObjectName("undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_.undo_stack()->createRedoAction(this, "&Redo");
  redo->setObjectName("redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  add(edit, "delete", "&Delete handhold", QKeySequence::Delete, [this] {
    try {
      if (viewport_->selected() >= 0) doc_.delete_handhold(viewport_->selected());
      viewport_->select(-1);
    } catch (const std::exception& e) {
      show_error(e.what());
    }
  });

  QMenu* viewm = menuBar()->addMenu("&View");
  const std::pair<const char*, view::Camera> cams[] = {{"Frame all", view::Camera::FrameAll}, {"Follow", view::Camera::Follow},
                                                       {"Side", view::Camera::Side}, {"Top", view::Camera::Top},
                                                       {"Perspective", view::Camera::Perspective}};
  int key = 1;
  for (const auto& [text, cam] : cams) {
    const view::Camera c = cam;
    add(viewm, QString("camera_%1").arg(key), text, QKeySequence(QString("Ctrl+%1").arg(key)), [this, c] { viewport_->set_camera(c); });
    ++key;
  }
  QAction* edges = add(viewm, "reach_edges", "Reach &edges", QKeySequence("E"), [this] {});
  edges->setCheckable(true);
  connect(edges, &QAction::toggled, this, [this](bool on) { viewport_->set_reach_edges(on); });
  QAction* ghost = add(viewm, "ghost", "G&hosts of the key-based and physics poses", QKeySequence("H"), [this] {});
  ghost->setCheckable(true);
  connect(ghost, &QAction::toggled, this, [this](bool on) { viewport_->set_ghost(on); });
  QAction* snap = add(viewm, "grid_snap", "&Grid snap (0.1 m)", QKeySequence("G"), [this] {});
  snap->setCheckable(true);
  connect(snap, &QAction::toggled, this, [this](bool on) { viewport_->set_snap(on ? 0.1 : 0.0); });

  QMenu* help = menuBar()->addMenu("&Help");
  add(help, "shortcuts", "&Shortcuts", QKeySequence::HelpContents, [this] {
    QMessageBox::information(this, "Shortcuts",
                             "Click a handhold: select; drag it: move in the view plane (G snaps to 0.1 m)\n"
                             "Ctrl+click: add a handhold; Delete: delete the selected one\n"
                             "Ctrl+Z / Ctrl+Shift+Z: undo / redo; Ctrl+1..5: cameras; E: reach edges\n"
                             "Space: play / pause; Left / Right: step a frame");
  });
  add(help, "about", "&About", QKeySequence(), [this] {
    QMessageBox::about(this, "About brachiate", "brachiate: motion planning and animation of gibbon brachiation.");
  });
}

void MainWindow::build_docks() {
  // Swings: one row per swing, with its blend weight.
  auto* swings_dock = new QDockWidget("Swings", this);
  swings_dock->setObjectName("swings_dock");
  swings_ = new QTableWidget(0, 7, swings_dock);
  swings_->setHorizontalHeaderLabels({"from", "to", "hand", "gap m", "duration s", "weight", "status"});
  swings_->horizontalHeader()->setStretchLastSection(true);
  // Fixed starting widths the artist can change: sizing columns to their contents would measure
  // every cell again each time a drag changes one (a third of a drag step).
  swings_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  {
    const QFontMetrics fm(swings_->font());
    const char* widest[] = {"00000", "00000", "right", "gap m 0", "duration s", "0.00 +-", "reached"};
    for (int c = 0; c < 7; ++c) swings_->horizontalHeader()->resizeSection(c, fm.horizontalAdvance(widest[c]) + 24);
  }
  swings_->verticalHeader()->setVisible(false);
  swings_dock->setMinimumHeight(170);
  swings_->setSelectionBehavior(QAbstractItemView::SelectRows);
  auto* all = new QPushButton("Weight of selected swings...", swings_dock);
  auto* weight_all = new QDoubleSpinBox(swings_dock);
  weight_all->setRange(0, 1);
  weight_all->setSingleStep(0.1);
  connect(all, &QPushButton::clicked, this, [this, weight_all] {
    std::vector<std::size_t> rows;
    for (const QModelIndex& i : swings_->selectionModel()->selectedRows()) rows.push_back(static_cast<std::size_t>(i.row()));
    if (rows.empty())
      for (int r = 0; r < swings_->rowCount(); ++r) rows.push_back(static_cast<std::size_t>(r));
    doc_.set_weights(rows, weight_all->value());
  });
  connect(swings_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    std::vector<std::size_t> rows;  // the ghosts follow the selected swings (all when none)
    for (const QModelIndex& i : swings_->selectionModel()->selectedRows()) rows.push_back(static_cast<std::size_t>(i.row()));
    viewport_->set_ghost_swings(rows);
  });
  connect(swings_, &QTableWidget::cellClicked, this, [this](int row, int) {
    // Selecting a swing frames it: the follow camera at the swing's middle.
    if (doc_.has_animation() && row < static_cast<int>(doc_.animation().swings.size())) {
      const SwingRecord& s = doc_.animation().swings[static_cast<std::size_t>(row)];
      viewport_->set_camera(view::Camera::Follow);
      set_time(s.start_time + 0.5 * s.duration);
    }
  });
  auto* sw = new QWidget(swings_dock);
  auto* sl = new QVBoxLayout(sw);
  sl->addWidget(swings_);
  auto* row = new QHBoxLayout;
  row->addWidget(all);
  row->addWidget(weight_all);
  sl->addLayout(row);
  swings_dock->setWidget(sw);
  addDockWidget(Qt::BottomDockWidgetArea, swings_dock);

  // Handhold inspector.
  auto* hold_dock = new QDockWidget("Handhold", this);
  hold_dock->setObjectName("handhold_dock");
  auto* hw = new QWidget(hold_dock);
  auto* form = new QFormLayout(hw);
  hold_label_ = new QLabel("none selected", hw);
  form->addRow("handhold", hold_label_);
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    coord_[k] = new QDoubleSpinBox(hw);
    coord_[k]->setObjectName(QString("coord_") + axes[k]);
    coord_[k]->setRange(-1e4, 1e4);
    coord_[k]->setDecimals(3);
    coord_[k]->setSingleStep(0.05);
    coord_[k]->setSuffix(" m");
    form->addRow(axes[k], coord_[k]);
    connect(coord_[k], &QDoubleSpinBox::editingFinished, this, [this] {
      const HandholdId id = viewport_->selected();
      if (refreshing_ || doc_.scene().index_of(id) < 0) return;
      const Vec3 p{coord_[0]->value(), coord_[1]->value(), coord_[2]->value()};
      if (glm::length(p - doc_.scene().handhold(id).position) > 1e-9) doc_.move_handhold(id, p);
    });
  }
  auto* as_start = new QPushButton("Set as start", hw);
  auto* as_goal = new QPushButton("Set as goal", hw);
  connect(as_start, &QPushButton::clicked, this, [this] {
    try {
      doc_.set_start_goal(viewport_->selected(), doc_.scene().goal);
    } catch (const std::exception& e) {
      show_error(e.what());
    }
  });
  connect(as_goal, &QPushButton::clicked, this, [this] {
    try {
      doc_.set_start_goal(doc_.scene().start, viewport_->selected());
    } catch (const std::exception& e) {
      show_error(e.what());
    }
  });
  form->addRow(as_start, as_goal);
  hold_dock->setWidget(hw);
  addDockWidget(Qt::RightDockWidgetArea, hold_dock);

  // Parameters.
  auto* par_dock = new QDockWidget("Parameters", this);
  par_dock->setObjectName("parameters_dock");
  auto* pw = new QWidget(par_dock);
  auto* pf = new QFormLayout(pw);
  fps_box_ = new QComboBox(pw);
  for (int f : {24, 30, 60, 120}) fps_box_->addItem(QString::number(f), f);
  fps_box_->setCurrentText("30");
  preset_box_ = new QComboBox(pw);
  for (const char* p : {"lethargic", "normal", "vigorous"}) preset_box_->addItem(p);
  preset_box_->setCurrentText("normal");
  pf->addRow("frame rate", fps_box_);
  pf->addRow("physics character", preset_box_);
  // A labelled spin box in the Parameters form, named prefix_name for scripts and tests.
  auto form_spin = [&](const QString& prefix, const char* name, double lo, double hi, double step, int decimals) {
    auto* b = new QDoubleSpinBox(pw);
    b->setObjectName(prefix + name);
    b->setRange(lo, hi);
    b->setSingleStep(step);
    b->setDecimals(decimals);
    pf->addRow(QString(name).replace('_', ' '), b);
    return b;
  };
  auto gibbon_spin = [&](const char* name, double lo, double hi, double step, double GibbonParams::*field) {
    auto* b = form_spin("gibbon_", name, lo, hi, step, 3);
    connect(b, &QDoubleSpinBox::editingFinished, this, [this, b, field] {
      if (refreshing_) return;
      GibbonParams g = doc_.scene().gibbon;
      if (std::abs(g.*field - b->value()) < 1e-12) return;
      g.*field = b->value();
      try {
        doc_.set_gibbon(g);
      } catch (const std::exception& e) {
        show_error(e.what());
        refresh();
      }
    });
    gibbon_boxes_.emplace_back(b, field);
  };
  gibbon_spin("arm_length", 0.3, 2.0, 0.01, &GibbonParams::arm_length);
  gibbon_spin("upper_arm_length", 0.1, 1.0, 0.01, &GibbonParams::upper_arm_length);
  gibbon_spin("forearm_length", 0.1, 1.0, 0.01, &GibbonParams::forearm_length);
  gibbon_spin("mass", 1.0, 50.0, 0.1, &GibbonParams::mass);
  auto physics_spin = [&](const char* name, double lo, double hi, double step, double PhysicsSettings::*field) {
    auto* b = form_spin("physics_", name, lo, hi, step, 2);
    connect(b, &QDoubleSpinBox::editingFinished, this, [this, b, field] {
      if (refreshing_) return;
      PhysicsSettings p = doc_.physics();
      if (std::abs(p.*field - b->value()) < 1e-12) return;
      p.*field = b->value();
      try {
        doc_.set_physics(p);
      } catch (const std::exception& e) {
        show_error(e.what());
      }
    });
    physics_boxes_.emplace_back(b, field);
  };
  physics_spin("body_spring", 0, 500, 1, &PhysicsSettings::body_spring);
  physics_spin("hand_spring", 0, 5000, 10, &PhysicsSettings::hand_spring);
  physics_spin("hand_damping", 0, 500, 1, &PhysicsSettings::hand_damping);
  physics_spin("bias", 0, 5, 0.05, &PhysicsSettings::bias);
  physics_spin("arrival_speed", 0, 5, 0.05, &PhysicsSettings::arrival_speed);
  connect(fps_box_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int) { doc_.set_fps(fps_box_->currentData().toDouble()); });
  connect(preset_box_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int) { doc_.set_preset(preset_box_->currentText().toStdString()); });
  par_dock->setWidget(pw);
  addDockWidget(Qt::RightDockWidgetArea, par_dock);

  // Python console.
  auto* py_dock = new QDockWidget("Python", this);
  py_dock->setObjectName("python_dock");
  console_ = new PythonConsole(this, py_dock);
  py_dock->setWidget(console_);
  connect(console_, &PythonConsole::running_changed, this, [this](bool running) { set_editing_enabled(!running); });
  connect(console_, &PythonConsole::finished, this, [this](bool ok, const QString& printed) {
    if (!ok) message("Python: " + printed.trimmed().section('\n', -1), MessageKind::Error);
  });
  addDockWidget(Qt::RightDockWidgetArea, py_dock);
  tabifyDockWidget(par_dock, py_dock);
  par_dock->raise();

  // Plots.
  auto* plot_dock = new QDockWidget("Plots", this);
  plot_dock->setObjectName("plots_dock");
  plots_ = new Plots(&doc_, plot_dock);
  plots_->setMinimumHeight(160);
  plot_dock->setWidget(plots_);
  addDockWidget(Qt::RightDockWidgetArea, plot_dock);
  tabifyDockWidget(py_dock, plot_dock);
  par_dock->raise();

  // Timeline.
  auto* tl_dock = new QDockWidget("Timeline", this);
  tl_dock->setObjectName("timeline_dock");
  auto* tw = new QWidget(tl_dock);
  auto* tl = new QHBoxLayout(tw);
  play_ = new QPushButton("Play", tw);
  play_->setShortcut(QKeySequence(Qt::Key_Space));
  auto* back = new QPushButton("<", tw);
  back->setShortcut(QKeySequence(Qt::Key_Left));
  auto* fwd = new QPushButton(">", tw);
  fwd->setShortcut(QKeySequence(Qt::Key_Right));
  time_slider_ = new QSlider(Qt::Horizontal, tw);
  time_label_ = new QLabel("0.00 s", tw);
  loop_ = new QCheckBox("loop", tw);
  loop_->setChecked(true);
  speed_ = new QComboBox(tw);
  for (double s : {0.25, 0.5, 1.0, 2.0}) speed_->addItem(QString("%1x").arg(s), s);
  speed_->setCurrentIndex(2);
  tl->addWidget(back);
  tl->addWidget(play_);
  tl->addWidget(fwd);
  tl->addWidget(time_slider_, 1);
  tl->addWidget(time_label_);
  tl->addWidget(loop_);
  tl->addWidget(speed_);
  connect(play_, &QPushButton::clicked, this, [this] {
    if (play_timer_.isActive()) {
      play_timer_.stop();
      play_->setText("Play");
    } else {
      play_timer_.start(20);
      play_->setText("Pause");
    }
  });
  auto step = [this](int d) {
    if (!doc_.has_animation()) return;
    const double f = std::round(time_ * doc_.fps()) + d;
    set_time(std::clamp(f / doc_.fps(), 0.0, doc_.animation().time(doc_.animation().frame_count() - 1)));
  };
  connect(back, &QPushButton::clicked, this, [step] { step(-1); });
  connect(fwd, &QPushButton::clicked, this, [step] { step(1); });
  connect(time_slider_, &QSlider::valueChanged, this, [this](int v) {
    if (!refreshing_ && doc_.has_animation()) set_time(v / doc_.fps());
  });
  tl_dock->setWidget(tw);
  tw->setMaximumHeight(60);
  addDockWidget(Qt::BottomDockWidgetArea, tl_dock);
  // Swings above the timeline, side by side with nothing: a dope-sheet-like strip.
  if (auto* strip = findChild<QDockWidget*>("swings_dock")) splitDockWidget(strip, tl_dock, Qt::Vertical);
}

void MainWindow::set_time(double t) {
  time_ = std::max(0.0, t);
  viewport_->set_time(time_);
  if (plots_) plots_->set_time(time_);
  refreshing_ = true;
  if (doc_.has_animation()) time_slider_->setValue(static_cast<int>(std::lround(time_ * doc_.fps())));
  refreshing_ = false;
  const int frame = doc_.has_animation() ? static_cast<int>(std::lround(time_ * doc_.fps())) : 0;
  time_label_->setText(QString("frame %1, %2 s").arg(frame).arg(fmt(time_)));
}

void MainWindow::refresh() {
  refreshing_ = true;
  const Animation& a = doc_.animation();
  swings_->setRowCount(static_cast<int>(a.swings.size()));
  for (std::size_t i = 0; i < a.swings.size(); ++i) {
    const SwingRecord& s = a.swings[i];
    const int r = static_cast<int>(i);
    const double gap = glm::length(doc_.scene().handhold(s.swing.to).position - doc_.scene().handhold(s.swing.from).position);
    const QString cells[5] = {QString::number(s.swing.from), QString::number(s.swing.to), hand_name(s.swing.leading),
                              fmt(gap), fmt(s.duration)};
    // Reuse the cells and touch only changed text: a drag refreshes the table many times a second.
    auto set_cell = [this, r](int c, const QString& text) {
      QTableWidgetItem* item = swings_->item(r, c);
      if (!item) {
        item = new QTableWidgetItem(text);
        item->setFlags(item->flags() & ~Qt::ItemIsEditable);
        swings_->setItem(r, c, item);
      } else if (item->text() != text) {
        item->setText(text);
      }
    };
    for (int c = 0; c < 5; ++c) set_cell(c, cells[c]);
    auto* w = qobject_cast<QDoubleSpinBox*>(swings_->cellWidget(r, 5));
    if (!w) {
      w = new QDoubleSpinBox(swings_);
      w->setRange(0, 1);
      w->setSingleStep(0.1);
      w->setDecimals(2);
      connect(w, &QDoubleSpinBox::editingFinished, this, [this, r, w] {
        if (!refreshing_ && std::abs(w->value() - doc_.weight(static_cast<std::size_t>(r))) > 1e-12)
          doc_.set_weights({static_cast<std::size_t>(r)}, w->value());
      });
      swings_->setCellWidget(r, 5, w);
    }
    if (w->value() != doc_.weight(i)) w->setValue(doc_.weight(i));
    QString status = s.diagnostics.reached ? "reached" : "FAILED: " + QString::fromStdString(s.diagnostics.message);
    if (s.diagnostics.retries) status += QString(", %1 retries").arg(s.diagnostics.retries);
    if (doc_.previewed(i)) status = "preview: key-based until the drag ends";
    set_cell(6, status);
  }
  if (doc_.has_animation()) time_slider_->setRange(0, static_cast<int>(a.frame_count() - 1));
  fps_box_->setCurrentText(QString::number(static_cast<int>(doc_.fps())));
  for (auto& [box, field] : gibbon_boxes_) box->setValue(doc_.scene().gibbon.*field);
  for (auto& [box, field] : physics_boxes_) box->setValue(doc_.physics().*field);
  preset_box_->setCurrentText(QString::fromStdString(doc_.preset()));
  refreshing_ = false;
  if (doc_.plan().ok()) {
    const Path& p = *doc_.plan().path;
    QString msg = QString("%1 handholds, path of %2 swings, %3 m, %4 s of motion")
                      .arg(doc_.scene().handholds.size())
                      .arg(p.swing_count())
                      .arg(fmt(p.length))
                      .arg(fmt(a.end_time));
    if (!complete(a)) msg += ": " + QString::fromStdString(a.swings.back().diagnostics.message);
    const bool failed = !complete(a);
    plan_status_->setText(msg);
    if (failed) problem(msg);
    else last_problem_.clear();
  } else if (doc_.has_scene()) {
    const QString msg = QString::fromStdString(doc_.plan().no_path.message());
    plan_status_->setText(msg);
    problem(msg);
  } else {
    plan_status_->setText("no scene");
  }
  refresh_selection(viewport_->selected());
  set_time(std::min(time_, doc_.has_animation() ? a.end_time : 0.0));
  update_title();
}

void MainWindow::update_title() {
  setWindowTitle(QString("%1[*] - brachiate").arg(doc_.file().isEmpty() ? "untitled" : QFileInfo(doc_.file()).fileName()));
  setWindowModified(doc_.modified());
}

void MainWindow::refresh_selection(HandholdId id) {
  refreshing_ = true;
  const bool ok = doc_.scene().index_of(id) >= 0;
  hold_label_->setText(ok ? QString::number(id) : "none selected");
  for (int k = 0; k < 3; ++k) {
    coord_[k]->setEnabled(ok);
    if (ok) coord_[k]->setValue(doc_.scene().handhold(id).position[k]);
  }
  refreshing_ = false;
}

void MainWindow::set_editing_enabled(bool on) {
  for (const char* dock : {"swings_dock", "handhold_dock", "parameters_dock"})
    if (auto* d = findChild<QDockWidget*>(dock)) d->widget()->setEnabled(on);
  for (const char* name : {"undo", "redo", "delete", "new", "open", "generate", "run_script", "save", "save_as"})
    if (QAction* a = action(name)) a->setEnabled(on);
  // Undo and redo follow the stack again.
  action("undo")->setEnabled(on && doc_.undo_stack()->canUndo());
  action("redo")->setEnabled(on && doc_.undo_stack()->canRedo());
  recent_menu_->setEnabled(on);
  viewport_->set_editable(on);
  if (!on) message("Python code is running: editing is off until it ends (Stop in the Python dock interrupts it)");
}

void MainWindow::message(const QString& text, MessageKind kind) {
  last_message_ = text;
  // One line in the bar, elided; the whole text in its tooltip and in the Messages dock.
  const QString line = text.section('\n', 0, 0);
  status_->setText(status_->fontMetrics().elidedText(line, Qt::ElideRight, std::max(200, status_->width())));
  status_->setToolTip(text);
  status_->setStyleSheet(kind == MessageKind::Error ? "color: #b01818;" : "");
  messages_->add(text, kind);
}

void MainWindow::problem(const QString& text) {
  // A diagnostic of the plan goes to the Messages once it settles (not at every step of a drag).
  if (text == last_problem_ || doc_.interactive()) return;
  last_problem_ = text;
  message(text, MessageKind::Error);
}

void MainWindow::show_error(const QString& what) {
  message(what, MessageKind::Error);
  if (!qEnvironmentVariableIsSet("BRACHIATE_NO_DIALOGS")) QMessageBox::warning(this, "brachiate", what);
}

bool MainWindow::open_file(const QString& file) {
  try {
    doc_.load(file);
    add_recent(file);
    viewport_->select(-1);
    set_time(0);
    update_title();
    message("Opened " + QDir::toNativeSeparators(file));
    return true;
  } catch (const std::exception& e) {
    show_error(e.what());  // the open document is untouched
    return false;
  }
}

bool MainWindow::save_file(const QString& file) {
  try {
    doc_.save(file);
    add_recent(file);
    if (recovery_) recovery_->remove();
    update_title();
    message("Saved " + QDir::toNativeSeparators(file));
    return true;
  } catch (const std::exception& e) {
    show_error(e.what());  // the file on disk is unchanged: saves are atomic
    return false;
  }
}

bool MainWindow::export_file(const QString& file) {
  try {
    export_to(file);
    return true;
  } catch (const std::exception& e) {
    show_error(e.what());
    return false;
  }
}

void MainWindow::export_to(const QString& file) {
  if (!doc_.has_animation()) throw Error("export: there is no animation (the scene has no path)");
  const std::string f = file.toStdString();
  const QString ext = QFileInfo(file).suffix().toLower();
  if (ext == "glb" || ext == "gltf") export_gltf(doc_.animation(), f, &doc_.scene());
  else if (ext == "bvh") export_bvh(doc_.animation(), f);
  else if (ext == "csv") export_csv(doc_.animation(), f);
  else if (ext == "json") export_json(doc_.animation(), f);
  else if (ext == "png") view::render_still(doc_.scene(), &doc_.animation(), time_, {1280, 720}).save_png(f);
  else if (ext == "mp4") return start_video(file);  // reports when it is written
  else throw Error("export: " + f + " has no known extension; use .glb, .gltf, .bvh, .csv, .json, .png or .mp4");
  message("Exported " + file);
}

void MainWindow::start_video(const QString& file) {
  if (video_) throw Error("an MP4 export (" + video_->file.toStdString() + ") is already running; wait for it or cancel it");
  const view::ViewOptions o{video_size_.first, video_size_.second, view::Camera::Follow};
  view::check_video_size(o);  // here, so a bad size is refused before the worker starts
  if (o.width < 16 || o.height < 16) throw InvalidArgument("export: a video needs at least 16 x 16 pixels");
  video_ = std::make_unique<Video>();
  last_video_error_.clear();
  Video* v = video_.get();
  v->file = file;
  // The worker renders copies: the artist may edit, undo or open another scene meanwhile. Its
  // SceneView has its own offscreen window and X connection, so nothing is shared with the GUI.
  auto scene = std::make_shared<const Scene>(doc_.scene());
  auto animation = std::make_shared<const Animation>(doc_.animation());
  const double fps = doc_.fps();
  const std::string f = file.toStdString();
  v->dialog = new QProgressDialog("Rendering " + file + " ...", "Cancel", 0, 0, this);
  v->dialog->setWindowModality(Qt::NonModal);  // editing goes on while the video renders
  v->dialog->setMinimumDuration(0);
  v->dialog->setAutoClose(false);
  v->dialog->setAutoReset(false);
  connect(v->dialog, &QProgressDialog::canceled, this, [this] { cancel_video(); });
  auto* poll = new QTimer(v->dialog);
  connect(poll, &QTimer::timeout, v->dialog, [v] {
    v->dialog->setMaximum(static_cast<int>(v->total.load()));
    v->dialog->setValue(static_cast<int>(v->done.load()));
  });
  poll->start(100);
  connect(v->watcher.get(), &QFutureWatcher<QString>::finished, this, [this, v] {
    const QString error = v->watcher->result();
    last_video_error_ = error;
    const QString file_name = v->file;
    v->watcher.release()->deleteLater();  // not deleted inside its own signal
    video_.reset();
    if (error.isEmpty()) message("Exported " + file_name);
    else show_error(error);
    emit video_finished(file_name, error);
  });
  v->watcher->setFuture(QtConcurrent::run([v, scene, animation, fps, f, o]() -> QString {
    try {
      view::render_mp4(*scene, *animation, f, fps, o, [v, &f](std::size_t done, std::size_t total) {
        v->total = total;
        v->done = done;
        if (v->cancel) throw Error("export of " + f + " cancelled; no file was written");
      });
      return {};
    } catch (const std::exception& e) {
      return QString::fromStdString(e.what());
    }
  }));
  message("Rendering " + file + " in the background ...");
}

MainWindow::~MainWindow() {
  doc_.undo_stack()->disconnect(this);  // the document outlives the members its signals reach
  doc_.disconnect(this);
  stop_video();
}

MainWindow::Video::~Video() { delete dialog; }

void MainWindow::stop_video() {
  // Closing stops a video being rendered; the worker removes its partial file.
  if (!video_) return;
  video_->cancel = true;
  video_->watcher->waitForFinished();
  video_->watcher->disconnect();
  video_.reset();
}

QString MainWindow::wait_for_video() {
  if (!video_) return {};
  QString error;
  const QMetaObject::Connection c = connect(this, &MainWindow::video_finished, this,
                                            [&error](const QString&, const QString& e) { error = e; });
  video_->watcher->waitForFinished();
  while (video_) QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents);  // delivers finished
  disconnect(c);
  return error;
}

void MainWindow::cancel_video() {
  if (video_) video_->cancel = true;  // the worker stops after its frame and removes the file
}

std::pair<std::size_t, std::size_t> MainWindow::video_progress() const {
  if (!video_) return {0, 0};
  return {video_->done.load(), video_->total.load()};
}

void MainWindow::set_recovery(const QString& folder, int delay_ms) {
  if (recovery_) recovery_->remove();
  recovery_ = std::make_unique<Recovery>(folder);
  autosave_timer_.setInterval(delay_ms);
}

void MainWindow::autosave_now() {
  autosave_timer_.stop();
  if (!recovery_ || !doc_.modified() || !doc_.has_scene()) return;
  try {
    recovery_->write(doc_.document(), doc_.file());
  } catch (const std::exception& e) {
    message(QString("Autosave failed: ") + e.what(), MessageKind::Error);
  }
}

bool MainWindow::offer_recovery(bool ask) {
  if (!recovery_) return false;
  const QString open = doc_.file();
  // With a scene file open, only its own edits; untitled, the edits of any file.
  const std::vector<Recovery::Orphan> found = recovery_->orphans(open);
  if (found.empty()) return false;
  const Recovery::Orphan& o = found.front();
  const QString what = o.source.isEmpty() ? "an untitled scene" : QFileInfo(o.source).fileName();
  if (ask && !qEnvironmentVariableIsSet("BRACHIATE_NO_DIALOGS")) {
    QMessageBox box(QMessageBox::Question, "Recover unsaved edits",
                    QString("brachiate did not close cleanly. Recover the unsaved edits to %1 (autosaved %2)?")
                        .arg(what, o.written.toString("yyyy-MM-dd hh:mm:ss")),
                    QMessageBox::NoButton, this);
    QPushButton* yes = box.addButton("Recover", QMessageBox::AcceptRole);
    QPushButton* discard = box.addButton("Discard", QMessageBox::DestructiveRole);
    box.addButton("Not now", QMessageBox::RejectRole);
    box.setDefaultButton(yes);
    box.exec();
    if (box.clickedButton() == discard) {
      Recovery::discard(o);
      message("Discarded the unsaved edits to " + what);
      return false;
    }
    if (box.clickedButton() != yes) return false;  // kept for the next start
  }
  try {
    SceneDocument d = load_scene_document(o.file.toStdString());
    const QString source = QString::fromStdString(d.editor.unsaved_edits_of);
    doc_.set_document(std::move(d), source);
    // Recovered edits are unsaved work: the document is modified, and this window's own
    // recovery file keeps them before the old one goes.
    doc_.undo_stack()->resetClean();
    update_title();
    autosave_now();
    Recovery::discard(o);
    viewport_->select(-1);
    set_time(0);
    message("Recovered the unsaved edits to " + what + " (from " + o.file + ")");
    return true;
  } catch (const std::exception& e) {
    show_error(QString("Could not recover ") + o.file + ": " + e.what());
    return false;
  }
}

bool MainWindow::maybe_save() {
  if (!doc_.modified()) return true;
  if (qEnvironmentVariableIsSet("BRACHIATE_NO_DIALOGS")) return true;
  const auto r = QMessageBox::question(this, "Unsaved changes", "Save the changes to the scene first?",
                                       QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (r == QMessageBox::Cancel) return false;
  if (r == QMessageBox::Save) action("save")->trigger();
  return !doc_.modified() || r == QMessageBox::Discard;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!maybe_save()) {
    e->ignore();
    return;
  }
  stop_video();
  if (recovery_) recovery_->remove();  // a clean exit leaves nothing to recover
  e->accept();
}

void MainWindow::add_recent(const QString& file) {
  QSettings settings("brachiate", "editor");
  QStringList list = settings.value("recent").toStringList();
  if (!file.isEmpty()) {
    list.removeAll(file);
    list.prepend(file);
    while (list.size() > 8) list.removeLast();
    settings.setValue("recent", list);
  }
  recent_menu_->clear();
  for (const QString& f : list) {
    QAction* a = recent_menu_->addAction(f);
    connect(a, &QAction::triggered, this, [this, f] {
      if (maybe_save()) open_file(f);
    });
  }
}

}  // namespace brachiate::editor
