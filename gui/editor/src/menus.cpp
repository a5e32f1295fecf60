// The main window's menus: File, Edit, View, Help. Shortcuts follow Blender, Maya and ParaView
// where they agree; kShortcuts is what Help > Shortcuts shows (and the guide's table).
#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QFile>
#include <QLineEdit>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontMetrics>
#include <QFormLayout>
#include <QFutureWatcher>
#include <QHeaderView>
#include <QInputDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSettings>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "main_window.hpp"
#include "python_console.hpp"
#include "viewport.hpp"

namespace brachiate::editor {

const std::vector<std::pair<QString, QString>>& shortcut_table() {
  static const std::vector<std::pair<QString, QString>> t = {
      {"Left click a handhold", "select it"},
      {"Left click empty space", "deselect"},
      {"Left drag a handhold", "move it in the view plane (one undo step)"},
      {"Shift + left drag a handhold", "move it up or down only"},
      {"Ctrl + left click", "add a handhold on the plane through the selected (or nearest path) handhold, facing the camera; "
                            "the plane and the new hold show while Ctrl is held"},
      {"Left drag empty space", "turn the camera"},
      {"Middle drag / Shift + left drag empty space", "pan"},
      {"Right drag / wheel", "zoom"},
      {"F, numpad .", "frame the selected handhold (the path when none is selected)"},
      {"Ctrl+1 ... Ctrl+5", "cameras: frame all, follow, side, top, perspective"},
      {"Ctrl+B", "save the view as a camera bookmark"},
      {"E", "reach edges on or off"},
      {"B", "blocked swings (the mesh is in the way) on or off"},
      {"Ctrl+I", "import geometry (a mesh: OBJ, PLY, OFF, STL, glTF)"},
      {"Ctrl+Shift+G", "handholds from the scene's geometry (on its branches)"},
      {"H", "ghosts of the key-based and physics poses on or off"},
      {"G", "grid snap (0.1 m) on or off"},
      {"Delete", "delete the selected handhold"},
      {"Esc", "deselect"},
      {"Ctrl+Z", "undo"},
      {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
      {"Space", "play / pause (real time; frames are dropped when drawing is slower)"},
      {"Left / Right", "one frame back / on"},
      {"Ctrl+N, Ctrl+O, Ctrl+S, Ctrl+Shift+S", "new, open, save, save as"},
      {"Ctrl+G", "generate handholds"},
      {"Ctrl+R", "run a Python script"},
      {"Ctrl+C in the Python console", "stop the running code (as Stop; SIGINT too)"},
      {"Up / Down in the Python console", "earlier lines"},
      {"F1", "this table"},
      {"Ctrl+Q", "quit"},
  };
  return t;
}

namespace {

// A menu entry: its object name (what the tests and scripts find it by), text, keys and tip.
template <class Slot>
QAction* add(QMainWindow* w, QMenu* menu, const QString& name, const QString& text, QList<QKeySequence> keys,
             const QString& tip, Slot slot) {
  QAction* a = menu->addAction(text);
  a->setObjectName(name);
  if (!keys.isEmpty()) a->setShortcuts(keys);
  a->setStatusTip(tip);
  a->setToolTip(tip);
  QObject::connect(a, &QAction::triggered, w, slot);
  return a;
}

}  // namespace

// One function a menu, as ParaView's menu builders.
void MainWindow::build_menus() {
  build_file_menu();
  build_edit_menu();
  build_view_menu();
  build_help_menu();
  // Esc out of a menu leaves the menu bar in keyboard mode, where letters open menus: the keys
  // go back to the view instead.
  for (QMenu* m : menuBar()->findChildren<QMenu*>())
    connect(m, &QMenu::aboutToHide, this, [this] {
      QTimer::singleShot(0, this, [this] {
        if (!QApplication::activePopupWidget() && (!focusWidget() || focusWidget() == menuBar())) viewport_->setFocus();
      });
    });
}

void MainWindow::build_file_menu() {
  QMenu* file = menuBar()->addMenu("&File");
  add(this, file, "new", "&New", {QKeySequence::New}, "A new scene: a sampled forest with a path", [this] {
    if (!maybe_save()) return;
    doc_.set_scene(sample_until_path(SamplingParams{}).scene);
    viewport_->select(-1);
    message("New scene");
  });
  add(this, file, "open", "&Open...", {QKeySequence::Open}, "Open a scene file (.json)", [this] {
    if (!maybe_save()) return;
    const QString f = QFileDialog::getOpenFileName(this, "Open scene", QString(), "Scenes (*.json)");
    if (!f.isEmpty()) open_file(f);
  });
  add(this, file, "import_geometry", "&Import Geometry...", {QKeySequence("Ctrl+I")},
      "Add a mesh (trees, a set) to the scene: OBJ, PLY, OFF, STL, glTF. It is drawn, and swings must keep the "
      "body clear of it; undoable",
      [this] {
        QFileDialog dlg(this, "Import geometry", QString(), "Meshes (*.obj *.ply *.off *.stl *.gltf *.glb);;All files (*)");
        dlg.setObjectName("import_geometry_dialog");
        dlg.setFileMode(QFileDialog::ExistingFile);
        dlg.setOption(QFileDialog::DontUseNativeDialog);
        if (dlg.exec() == QDialog::Accepted && !dlg.selectedFiles().isEmpty()) import_geometry(dlg.selectedFiles().front());
      });
  add(this, file, "generate", "&Generate Handholds...", {QKeySequence("Ctrl+G")},
      "Sample a new forest of handholds in a box (stratified sampling); undoable", [this] { generate_dialog(); });
  recent_menu_ = file->addMenu("Open &Recent");
  add_recent(QString());
  add(this, file, "save", "&Save", {QKeySequence::Save}, "Save the scene, its plan settings and camera bookmarks", [this] {
    QString f = doc_.file();
    if (f.isEmpty()) f = QFileDialog::getSaveFileName(this, "Save scene", "scene.json", "Scenes (*.json)");
    if (!f.isEmpty()) save_file(f);
  });
  add(this, file, "save_as", "Save &As...", {QKeySequence::SaveAs}, "Save under another name", [this] {
    const QString f = QFileDialog::getSaveFileName(this, "Save scene as", doc_.file().isEmpty() ? "scene.json" : doc_.file(),
                                                   "Scenes (*.json)");
    if (!f.isEmpty()) save_file(f);
  });
  file->addSeparator();
  const std::pair<const char*, const char*> exports[] = {
      {"export_gltf", "glTF (*.glb *.gltf)"}, {"export_bvh", "BVH (*.bvh)"},
      {"export_usd", "USD (*.usdc *.usda *.usdz)"}, {"export_mp4", "MP4 video (*.mp4)"},
      {"export_png", "PNG image (*.png)"}};
  for (const auto& [name, filter] : exports) {
    const QString n = name, flt = filter;
    add(this, file, n, "Export " + flt.section(' ', 0, 0) + "...", {}, "Export the animation as " + flt, [this, flt] {
      const QString f = QFileDialog::getSaveFileName(this, "Export", QString(), flt);
      if (f.isEmpty()) return;
      if (flt.startsWith("MP4")) {  // the video's size, as a render dialog asks it
        const QStringList sizes = {"1280x720", "1920x1080", "960x540", "640x360"};
        const QString now = QString("%1x%2").arg(video_size_.first).arg(video_size_.second);
        bool ok = false;
        const QString pick = QInputDialog::getItem(this, "Export MP4", "Video size in pixels (follow camera):", sizes,
                                                   std::max<int>(0, sizes.indexOf(now)), false, &ok);
        if (!ok) return;
        set_video_size(pick.section('x', 0, 0).toInt(), pick.section('x', 1, 1).toInt());
      }
      export_file(f);
    });
  }
  add(this, file, "run_script", "&Run Script...", {QKeySequence("Ctrl+R")},
      "Run a Python file in the console (in the background; Stop interrupts it; its edits are one undo step)", [this] {
        const QString f = QFileDialog::getOpenFileName(this, "Run Python script", QString(), "Python (*.py)");
        if (!f.isEmpty()) run_script(f);
      });
  file->addSeparator();
  add(this, file, "quit", "&Quit", {QKeySequence::Quit}, "Close the editor (asks to save unsaved edits)", [this] { close(); });
}

void MainWindow::build_edit_menu() {
  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = doc_.undo_stack()->createUndoAction(this, "&Undo");
  undo->setObjectName("undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_.undo_stack()->createRedoAction(this, "&Redo");
  redo->setObjectName("redo");
  // Maya and ParaView redo with Ctrl+Y, Blender with Ctrl+Shift+Z: both.
  redo->setShortcuts({QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")});
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  add(this, edit, "delete", "&Delete Handhold", {QKeySequence::Delete}, "Delete the selected handhold", [this] {
    try {
      if (viewport_->selected() >= 0) doc_.delete_handhold(viewport_->selected());
      viewport_->select(-1);
    } catch (const std::exception& e) {
      show_error(e.what());
    }
  });
  edit->addSeparator();
  add(this, edit, "handholds_from_geometry", "&Handholds from Geometry...", {QKeySequence("Ctrl+Shift+G")},
      "Place handholds on top of the graspable branches of the scene's mesh (its branches found by mean curvature "
      "flow, in the background, cancellable); replaces or adds to the handholds, undoable",
      [this] { branch_holds_dialog(); });
  edit->addSeparator();
  add(this, edit, "deselect", "Select &None", {QKeySequence(Qt::Key_Escape)}, "Deselect the handhold", [this] { viewport_->select(-1); });
}

void MainWindow::build_view_menu() {
  QMenu* viewm = menuBar()->addMenu("&View");
  add(this, viewm, "frame_selected", "&Frame Selected", {QKeySequence(Qt::Key_F), QKeySequence(Qt::KeypadModifier | Qt::Key_Period)},
      "Centre the view on the selected handhold (on the path when none is selected)", [this] { viewport_->frame_selected(); });
  const std::pair<const char*, view::Camera> cams[] = {{"Frame &All", view::Camera::FrameAll}, {"F&ollow", view::Camera::Follow},
                                                       {"&Side", view::Camera::Side}, {"&Top", view::Camera::Top},
                                                       {"&Perspective", view::Camera::Perspective}};
  int key = 1;
  for (const auto& [text, cam] : cams) {
    const view::Camera c = cam;
    add(this, viewm, QString("camera_%1").arg(key), text, {QKeySequence(QString("Ctrl+%1").arg(key))},
        QString(text).remove('&') + " camera", [this, c] { viewport_->set_camera(c); });
    ++key;
  }
  bookmarks_menu_ = viewm->addMenu("Camera &Bookmarks");
  connect(&doc_, &Document::cameras_changed, this, [this] { fill_bookmarks(); });
  fill_bookmarks();
  viewm->addSeparator();
  QAction* edges = add(this, viewm, "reach_edges", "Reach &Edges", {QKeySequence("E")},
                       "Lines between handholds within reach (at most 2 arm lengths apart)", [] {});
  edges->setCheckable(true);
  connect(edges, &QAction::toggled, this, [this](bool on) { viewport_->set_reach_edges(on); });
  QMenu* mesh = viewm->addMenu("&Geometry");
  auto* styles = new QActionGroup(this);
  const std::tuple<const char*, const char*, view::SceneView::MeshStyle> kinds[] = {
      {"geometry_solid", "&Solid", view::SceneView::MeshStyle::Solid},
      {"geometry_translucent", "&Translucent", view::SceneView::MeshStyle::Translucent},
      {"geometry_hidden", "&Hidden", view::SceneView::MeshStyle::Hidden}};
  for (const auto& [name, text, style] : kinds) {
    const view::SceneView::MeshStyle st = style;
    QAction* a = add(this, mesh, name, text, {}, QString("Draw the scene's mesh ") + QString(text).remove('&').toLower(),
                     [this, st] { viewport_->set_mesh_style(st); });
    a->setCheckable(true);
    a->setChecked(st == viewport_->mesh_style());
    styles->addAction(a);
  }
  mesh->addSeparator();
  QAction* blocked = add(this, mesh, "blocked_swings", "&Blocked Swings", {QKeySequence("B")},
                         "Pairs in reach whose swing the mesh blocks: violet dashes between the holds, a pink tick and dot where the body would meet the mesh", [] {});
  blocked->setCheckable(true);
  connect(blocked, &QAction::toggled, this, [this](bool on) { viewport_->set_blocked_swings_shown(on); });
  QAction* ghost = add(this, viewm, "ghost", "G&hosts of the Key-Based and Physics Poses", {QKeySequence("H")},
                       "Translucent poses of each pure solver at the same moment of the swing", [] {});
  ghost->setCheckable(true);
  connect(ghost, &QAction::toggled, this, [this](bool on) { viewport_->set_ghost(on); });
  QAction* snap = add(this, viewm, "grid_snap", "&Grid Snap (0.1 m)", {QKeySequence("G")}, "Dragged handholds snap to a 0.1 m grid", [] {});
  snap->setCheckable(true);
  connect(snap, &QAction::toggled, this, [this](bool on) { viewport_->set_snap(on ? 0.1 : 0.0); });
  QAction* branch_snap = add(this, viewm, "snap_to_branches", "Snap to &Branches", {},
                             "Dragged handholds stay on top of the nearest branch of the scene's mesh, taking its "
                             "direction and radius (kept on between sessions)", [] {});
  branch_snap->setCheckable(true);
  connect(branch_snap, &QAction::toggled, this, [this](bool on) { set_snap_to_branches(on); });
  branch_snap->setChecked(QSettings("brachiate", "editor").value("snap_to_branches", false).toBool());
  viewm->addSeparator();
  QMenu* panels = viewm->addMenu("&Docks");
  for (QDockWidget* d : findChildren<QDockWidget*>()) panels->addAction(d->toggleViewAction());
}

void MainWindow::build_help_menu() {
  QMenu* help = menuBar()->addMenu("&Help");
  add(this, help, "shortcuts", "&Shortcuts", {QKeySequence::HelpContents}, "Every key and mouse action", [this] {
    QDialog dlg(this);
    dlg.setWindowTitle("Shortcuts");
    auto* t = new QTableWidget(static_cast<int>(shortcut_table().size()), 2, &dlg);
    t->setObjectName("shortcuts_table");
    t->setHorizontalHeaderLabels({"keys and mouse", "does"});
    for (int r = 0; r < t->rowCount(); ++r) {
      t->setItem(r, 0, new QTableWidgetItem(shortcut_table()[static_cast<std::size_t>(r)].first));
      t->setItem(r, 1, new QTableWidgetItem(shortcut_table()[static_cast<std::size_t>(r)].second));
    }
    t->verticalHeader()->setVisible(false);
    t->horizontalHeader()->setStretchLastSection(true);
    t->resizeColumnToContents(0);
    t->setWordWrap(true);
    t->resizeRowsToContents();
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    auto* l = new QVBoxLayout(&dlg);
    l->addWidget(t);
    auto* b = new QDialogButtonBox(QDialogButtonBox::Close, &dlg);
    connect(b, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    l->addWidget(b);
    dlg.resize(820, 640);
    if (qEnvironmentVariableIsSet("BRACHIATE_NO_DIALOGS")) {
      dlg.show();  // the tests look at it, then it closes
      QApplication::processEvents();
      shortcuts_shown_ = t->rowCount();
      return;
    }
    dlg.exec();
  });
  add(this, help, "about", "&About", {}, "About brachiate", [this] {
    QMessageBox::about(this, "About brachiate",
                       "brachiate " BRACHIATE_VERSION ": motion planning and animation of gibbon brachiation.");
  });
}

void MainWindow::fill_bookmarks() {
  bookmarks_menu_->clear();
  QAction* save = bookmarks_menu_->addAction("&Save View as Bookmark...");
  save->setObjectName("add_bookmark");
  save->setShortcut(QKeySequence("Ctrl+B"));
  save->setStatusTip("Keep this view under a name; bookmarks are saved with the scene");
  connect(save, &QAction::triggered, this, [this] {
    QString name = QString("view %1").arg(doc_.editor_settings().cameras.size() + 1);
    if (!qEnvironmentVariableIsSet("BRACHIATE_NO_DIALOGS")) {
      bool ok = false;
      name = QInputDialog::getText(this, "Camera bookmark", "Name:", QLineEdit::Normal, name, &ok);
      if (!ok || name.isEmpty()) return;
    }
    add_bookmark(name);
  });
  const auto& cams = doc_.editor_settings().cameras;
  if (!cams.empty()) bookmarks_menu_->addSeparator();
  for (std::size_t i = 0; i < cams.size(); ++i) {
    QAction* a = bookmarks_menu_->addAction(QString::fromStdString(cams[i].name));
    a->setObjectName(QString("bookmark_%1").arg(i));
    a->setStatusTip("Go to this camera bookmark");
    connect(a, &QAction::triggered, this, [this, i] {
      if (i < doc_.editor_settings().cameras.size()) viewport_->set_camera_bookmark(doc_.editor_settings().cameras[i]);
    });
  }
  if (!cams.empty()) {
    QAction* clear = bookmarks_menu_->addAction("&Remove All Bookmarks");
    connect(clear, &QAction::triggered, this, [this] { doc_.set_cameras({}, "Remove camera bookmarks"); });
  }
}

void MainWindow::add_bookmark(const QString& name) {
  CameraBookmark b = viewport_->camera_bookmark();
  b.name = name.toStdString();
  std::vector<CameraBookmark> cams = doc_.editor_settings().cameras;
  cams.push_back(b);
  doc_.set_cameras(std::move(cams), "Add camera bookmark " + name);
  message("Camera bookmark \"" + name + "\" (View > Camera Bookmarks)");
}

void MainWindow::generate_dialog() {
  QDialog dlg(this);
  dlg.setObjectName("generate_dialog");
  dlg.setWindowTitle("Generate Handholds");
  // Wide enough for its title beside a window manager's buttons.
  dlg.setMinimumWidth(QFontMetrics(dlg.font()).horizontalAdvance(dlg.windowTitle()) + 240);
  auto* form = new QFormLayout(&dlg);
  auto spin = [&](const char* name, double lo, double hi, double v, double step, int dec, const QString& tip) {
    auto* b = new QDoubleSpinBox(&dlg);
    b->setObjectName(name);
    b->setRange(lo, hi);
    b->setValue(v);
    b->setSingleStep(step);
    b->setDecimals(dec);
    b->setToolTip(tip);
    return b;
  };
  QDoubleSpinBox* len = spin("generate_length", 1, 1000, 16, 1, 1, "Length of the box along x, metres");
  QDoubleSpinBox* wid = spin("generate_width", 0.5, 1000, 5, 1, 1, "Width of the box along y, metres");
  QDoubleSpinBox* low = spin("generate_lowest", -100, 100, 3, 0.5, 1, "Height of the lowest handholds, metres");
  QDoubleSpinBox* high = spin("generate_highest", -100, 200, 6, 0.5, 1, "Height of the highest handholds, metres");
  QDoubleSpinBox* cell = spin("generate_cell", 0.2, 10, 0.9, 0.1, 2, "Edge of a sampling cell (one handhold each), metres");
  QDoubleSpinBox* empty = spin("generate_empty", 0, 0.95, 0.15, 0.05, 2, "Chance that a cell holds no handhold, 0 to 0.95");
  auto* seed = new QSpinBox(&dlg);
  seed->setObjectName("generate_seed");
  seed->setRange(1, 1 << 30);
  seed->setToolTip("Random seed; when its forest has no path, the next seeds are tried (and the one used is reported)");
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
  generate(p);
}

void MainWindow::generate(const SamplingParams& p) {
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
  const std::uint64_t asked = p.seed;
  connect(watcher, &QFutureWatcher<RegenerateResult>::finished, this, [this, watcher, progress, asked] {
    progress->deleteLater();
    watcher->deleteLater();
    try {
      RegenerateResult r = watcher->result();
      const std::size_t n = r.scene.handholds.size();
      doc_.replace_scene(std::move(r.scene), QString("Generate handholds (seed %1)").arg(r.seed));
      viewport_->select(-1);
      if (!r.ok()) show_error(QString::fromStdString(r.result.no_path.message()));
      else if (r.seed != asked)
        message(QString("Generated %1 handholds with seed %2: seed %3 gave no path from start to goal (%4 seeds tried)")
                    .arg(n).arg(r.seed).arg(asked).arg(r.attempts));
      else message(QString("Generated %1 handholds with seed %2").arg(n).arg(r.seed));
    } catch (const std::exception& e) {
      show_error(e.what());
    }
    emit generated();
  });
  watcher->setFuture(QtConcurrent::run([p, gibbon] { return sample_until_path(p, gibbon, 20); }));
}

void MainWindow::run_script(const QString& f) {
  QFile in(f);
  if (!in.open(QIODevice::ReadOnly)) return show_error(f + ": cannot be read");
  // In the background: the window stays responsive and Stop works.
  if (!console_->start(QString::fromUtf8(in.readAll()), "Run " + QFileInfo(f).fileName()))
    return show_error("Python code is running; stop it first (Stop in the Python dock)");
  if (auto* py = findChild<QDockWidget*>("python_dock")) py->raise();
  message("Running " + f + " ...");
}

}  // namespace brachiate::editor
