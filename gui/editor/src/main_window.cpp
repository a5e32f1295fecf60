#include "main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QEventLoop>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QTableWidget>
#include <QtConcurrent/QtConcurrentRun>

#include "handhold_dock.hpp"
#include "parameters_dock.hpp"
#include "plots.hpp"
#include "python_console.hpp"
#include "recovery.hpp"
#include "swings_dock.hpp"
#include "timeline_dock.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("untitled[*] - brachiate");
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
  build_docks();
  build_menus();
  connect(&doc_, &Document::changed, this, [this] {
    refresh();
    find_branches_for_snapping();  // a new mesh while snapping is on
  });
  // A scene with a mesh is cleared of it on a worker after each edit (Document::set_background).
  doc_.set_background(true);
  connect(&doc_, &Document::settled, this, [this] { refresh(); });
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
  connect(&autosave_timer_, &QTimer::timeout, this, [this] { autosave_now(); });
  connect(viewport_, &Viewport::selection_changed, this, [this](HandholdId id) { handhold_->show_handhold(id); });
  connect(viewport_, &Viewport::message, this, [this](const QString& m) { message(m); });
  set_recovery(Recovery::default_folder());
  refresh();
  message("Open a scene (File > Open) or make one (File > New, File > Generate Handholds).");
}

MainWindow::~MainWindow() {
  doc_.undo_stack()->disconnect(this);  // the document outlives the members its signals reach
  doc_.disconnect(this);
  stop_video();
  stop_branch_job();
}

QAction* MainWindow::action(const QString& name) { return findChild<QAction*>(name); }
QTableWidget* MainWindow::swings_table() { return swings_->table(); }
QDoubleSpinBox* MainWindow::coordinate(int axis) { return handhold_->coordinate(axis); }
QSlider* MainWindow::timeline() { return timeline_->slider(); }

void MainWindow::build_docks() {
  swings_ = new SwingsDock(&doc_, this);
  addDockWidget(Qt::BottomDockWidgetArea, swings_);
  handhold_ = new HandholdDock(&doc_, this);
  addDockWidget(Qt::RightDockWidgetArea, handhold_);
  parameters_ = new ParametersDock(&doc_, this);
  addDockWidget(Qt::RightDockWidgetArea, parameters_);

  auto* py_dock = new QDockWidget("Python", this);
  py_dock->setObjectName("python_dock");
  console_ = new PythonConsole(this, py_dock);
  py_dock->setWidget(console_);
  addDockWidget(Qt::RightDockWidgetArea, py_dock);
  tabifyDockWidget(parameters_, py_dock);
  connect(console_, &PythonConsole::running_changed, this, [this](bool running) { set_editing_enabled(!running); });
  connect(console_, &PythonConsole::finished, this, [this](bool ok, const QString& printed) {
    if (!ok) message("Python: " + printed.trimmed(), MessageKind::Error);
  });

  auto* plot_dock = new QDockWidget("Plots", this);
  plot_dock->setObjectName("plots_dock");
  plots_ = new Plots(&doc_, plot_dock);
  plots_->setMinimumHeight(160);
  plot_dock->setWidget(plots_);
  addDockWidget(Qt::RightDockWidgetArea, plot_dock);
  tabifyDockWidget(py_dock, plot_dock);

  messages_ = new MessagesDock(this);
  addDockWidget(Qt::RightDockWidgetArea, messages_);
  tabifyDockWidget(plot_dock, messages_);
  parameters_->raise();

  timeline_ = new TimelineDock(&doc_, this);
  addDockWidget(Qt::BottomDockWidgetArea, timeline_);
  // Swings above the timeline: a dope-sheet-like strip.
  splitDockWidget(swings_, timeline_, Qt::Vertical);
}

void MainWindow::set_time(double t) {
  time_ = std::max(0.0, t);
  viewport_->set_time(time_);
  if (plots_) plots_->set_time(time_);
  timeline_->show_time(time_);
}

void MainWindow::refresh() {
  const Animation& a = doc_.animation();
  swings_->refresh();
  parameters_->refresh();
  timeline_->refresh();
  if (doc_.plan().ok()) {
    const Path& p = *doc_.plan().path;
    QString msg = QString("%1 handholds, path of %2 swings, %3 m, %4 s of motion")
                      .arg(doc_.scene().handholds.size())
                      .arg(p.swing_count())
                      .arg(QString::number(p.length, 'f', 2))
                      .arg(QString::number(a.end_time, 'f', 2));
    const bool failed = !complete(a);
    if (failed) msg += ": " + QString::fromStdString(a.swings.back().diagnostics.message);
    if (doc_.busy()) msg += "; clearing the path of the mesh ...";
    plan_status_->setText(msg);
    plan_status_->setToolTip(msg);
    if (failed) problem(msg);
    else last_problem_.clear();
  } else if (doc_.has_scene()) {
    const QString msg = QString::fromStdString(doc_.plan().no_path.message());
    plan_status_->setText(plan_status_->fontMetrics().elidedText(msg, Qt::ElideRight, std::max(200, plan_status_->width())));
    plan_status_->setToolTip(msg + " (in full in the Messages dock)");
    problem(msg);
  } else {
    plan_status_->setText("no scene");
  }
  if (!doc_.geometry_error().empty()) problem(QString::fromStdString(doc_.geometry_error()));
  handhold_->show_handhold(viewport_->selected());
  set_time(std::min(time_, doc_.has_animation() ? a.end_time : 0.0));
  update_title();
}

void MainWindow::update_title() {
  setWindowTitle(QString("%1[*] - brachiate").arg(doc_.file().isEmpty() ? "untitled" : QFileInfo(doc_.file()).fileName()));
  setWindowModified(doc_.modified());
}

void MainWindow::set_editing_enabled(bool on) {
  editing_enabled_ = on;
  swings_->widget()->setEnabled(on);
  handhold_->widget()->setEnabled(on);
  parameters_->refresh();  // enabled when there is a scene and editing is on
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

std::optional<PreparedDocument> MainWindow::prepare_document(SceneDocument d, const QString& file, const QString& what) {
  // A forest's meshes, reach graph and clear plan take seconds: they are made on a worker while
  // this loop keeps the window drawn (a frozen window for as long was what opening one showed).
  if (opening_) throw InvalidArgument("another scene is being opened; wait for it, or cancel it, first");
  struct Outcome {
    std::optional<PreparedDocument> prepared;
    QString error;
  };
  opening_ = true;
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  QProgressDialog dialog("Opening " + what + ": loading its meshes and planning a path clear of them ...", "Cancel", 0, 0,
                         this);
  dialog.setObjectName("open_progress");
  dialog.setWindowTitle("Open");
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(300);
  dialog.setAutoClose(false);
  dialog.setAutoReset(false);
  connect(&dialog, &QProgressDialog::canceled, this, [cancel] { *cancel = true; });
  QFutureWatcher<Outcome> watcher;
  QEventLoop loop;
  connect(&watcher, &QFutureWatcher<Outcome>::finished, &loop, &QEventLoop::quit);
  watcher.setFuture(QtConcurrent::run([d = std::move(d), file, cancel]() mutable {
    Outcome o;
    try {
      o.prepared = Document::prepare(std::move(d), file, cancel.get());
    } catch (const PrepareCancelled&) {
    } catch (const std::exception& e) {
      o.error = QString::fromStdString(e.what());  // QFuture carries only QExceptions
    }
    return o;
  }));
  if (!watcher.isFinished()) loop.exec();
  opening_ = false;
  Outcome o = watcher.result();
  if (!o.error.isEmpty()) throw InvalidArgument(o.error.toStdString());
  return std::move(o.prepared);
}

bool MainWindow::wait_for_clear_plan(const QString& what) {
  if (!doc_.busy()) return true;
  QProgressDialog dialog(what + ": clearing the path of the mesh first ...", "Cancel", 0, 0, this);
  dialog.setObjectName("clear_plan_progress");
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(300);
  dialog.setAutoClose(false);
  dialog.setAutoReset(false);
  QEventLoop loop;
  connect(&doc_, &Document::settled, &loop, &QEventLoop::quit);
  connect(&dialog, &QProgressDialog::canceled, &loop, &QEventLoop::quit);
  connect(&doc_, &Document::changed, &loop, [&] {
    if (!doc_.busy()) loop.quit();
  });
  loop.exec();
  return !doc_.busy();
}

bool MainWindow::open_file(const QString& file) {
  try {
    std::optional<PreparedDocument> p = prepare_document(load_scene_document(file.toStdString()), file,
                                                         QFileInfo(file).fileName());
    if (!p) {
      message("Opening " + QDir::toNativeSeparators(file) + " cancelled; the open document is unchanged");
      return false;
    }
    doc_.set_prepared(std::move(*p));
    doc_.undo_stack()->setClean();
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

bool MainWindow::import_geometry(const QString& file) {
  try {
    doc_.import_geometry(file);
    const Geometry& g = doc_.geometry();
    QString msg = QString("Imported %1: %2 triangles").arg(QDir::toNativeSeparators(file)).arg(g.triangle_count());
    for (const std::string& w : g.warnings()) msg += "; " + QString::fromStdString(w);
    const std::size_t blocked = doc_.blocked_swings().size();
    msg += QString("; the mesh blocks %1 swing%2 in reach (View > Geometry > Blocked Swings)").arg(blocked).arg(blocked == 1 ? "" : "s");
    message(msg);
    if (!doc_.geometry_error().empty()) show_error(QString::fromStdString(doc_.geometry_error()));
    return true;
  } catch (const std::exception& e) {
    show_error(e.what());  // the scene is untouched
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
    std::optional<PreparedDocument> p = prepare_document(std::move(d), source, what);
    if (!p) {
      message("Recovering the unsaved edits to " + what + " cancelled; they are kept for the next start");
      return false;
    }
    doc_.set_prepared(std::move(*p));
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
  stop_branch_job();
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
