// The editor driven through its real widgets with QTest, under xvfb-run.
#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QMouseEvent>
#include <QScreen>
#include <QStatusBar>
#include <cstring>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QSettings>
#include <QTemporaryDir>
#include <QFileDialog>
#include <QTextStream>
#include <QProcess>
#include <QSignalSpy>
#include <QTimer>
#include <QVTKOpenGLStereoWidget.h>
#include <QtTest/QtTest>
#include <brachiate/view.hpp>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>

#include <QLineEdit>
#include <QPlainTextEdit>

#include "main_window.hpp"
#include "startup.hpp"
#include "swings_dock.hpp"
#include "timeline_dock.hpp"
#include "parameters_dock.hpp"
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFontMetrics>
#include <QSpinBox>
#include <functional>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QListWidget>
#include <QAbstractButton>
#include <QElapsedTimer>
#include "interrupt.hpp"
#include <QPushButton>
#include "recovery.hpp"
#include <brachiate/scene_document.hpp>
#include <csignal>
#include "plots.hpp"
#include "python_console.hpp"
#include "viewport.hpp"
#include <QStandardPaths>
#include <QProgressDialog>
#include <QComboBox>

using namespace brachiate;
using brachiate::editor::MainWindow;

namespace {

const QString kDefault = QString(BRACHIATE_SOURCE_DIR) + "/examples/scenes/default.json";
const QString kForest = QString(BRACHIATE_SOURCE_DIR) + "/examples/scenes/forest.json";  // 24,156 triangles

// The farthest any joint of `a` is from the same joint of `b` at the same frame (equal frame counts).
double worst_joint_gap(const Animation& a, const Animation& b) {
  double worst = 0.0;
  for (std::size_t f = 0; f < a.frames.size(); ++f)
    for (std::size_t j = 0; j < a.frames[f].position.size(); ++j)
      worst = std::max(worst, glm::length(a.frames[f].position[j] - b.frames[f].position[j]));
  return worst;
}

// Mouse events go where the window system delivers them: the viewport's embedded OpenGL window.
void send_mouse(editor::Viewport* vp, QEvent::Type type, QPoint p, Qt::MouseButton button, Qt::MouseButtons buttons,
                Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  QMouseEvent e(type, p, vp->mapToGlobal(p), button, buttons, modifiers);
  QApplication::sendEvent(vp->embeddedOpenGLWindow(), &e);
}

Vec3 camera_position(QVTKOpenGLStereoWidget* w) {
  double p[3];
  w->renderWindow()->GetRenderers()->GetFirstRenderer()->GetActiveCamera()->GetPosition(p);
  return {p[0], p[1], p[2]};
}

// Shows the window and waits until it is the active one (the key and focus tests need it).
bool show_active(MainWindow& w) {
  w.show();
  w.activateWindow();
  return QTest::qWaitForWindowActive(&w);
}

HandholdId middle_of_path(MainWindow& w) {
  const Path& p = *w.document()->plan().path;
  return p.handholds[p.handholds.size() / 2];
}

HandholdId middle_of_path_of(const QString& file) {
  const Path p = *brachiate::plan(load_scene(file.toStdString())).path;
  return p.handholds[p.handholds.size() / 2];
}

// Starts the real editor on `scene` with a script that moves the middle handhold of the path,
// waits for its recovery file, kills it with SIGKILL and returns where the handhold went.
Vec3 run_and_kill_editor(const QString& dir, const QString& recovery, const QString& scene) {
  const QString script = dir + "/move.py";
  QFile f(script);
  if (!f.open(QIODevice::WriteOnly)) return {};
  f.write("p = doc.plan().handholds\nh = p[len(p) // 2]\nx, y, z = doc.scene.handhold(h).position\n"
          "doc.move_handhold(h, (x + 0.1, y + 0.2, z - 0.1))\n");
  f.close();
  QProcess editor;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("BRACHIATE_RECOVERY_DIR", recovery);
  env.insert("BRACHIATE_NO_DIALOGS", "1");
  editor.setProcessEnvironment(env);
  editor.start(BRACHIATE_EDITOR_EXE, {scene, "--script", script});
  if (!editor.waitForStarted(10000)) return {};
  QString written;
  for (int i = 0; i < 600 && written.isEmpty(); ++i) {
    QTest::qWait(50);
    const QStringList files = QDir(recovery).entryList({"recovery-*.json"});
    if (!files.isEmpty()) written = recovery + "/" + files.front();
  }
  QTest::qWait(200);  // the atomic rename is done once the name is there; margin for the check below
  ::kill(static_cast<pid_t>(editor.processId()), SIGKILL);
  editor.waitForFinished(10000);
  if (written.isEmpty()) return {};
  const SceneDocument d = load_scene_document(written.toStdString());
  return d.scene.handhold(middle_of_path_of(kDefault)).position;
}

// The viewport as it is on screen (after a render).
QImage grab_viewport(MainWindow& w) {
  auto* vp = w.viewport();
  vp->renderWindow()->Render();
  QTest::qWait(150);
  const QPoint at = vp->mapToGlobal(QPoint(0, 0));
  return w.screen()->grabWindow(0, at.x(), at.y(), vp->width(), vp->height()).toImage();
}

// Pixels within `radius` of `centre` whose colour passes `is`.
template <class F>
int count_pixels(const QImage& img, QPoint centre, int radius, F is) {
  int n = 0;
  for (int y = std::max(0, centre.y() - radius); y <= std::min(img.height() - 1, centre.y() + radius); ++y)
    for (int x = std::max(0, centre.x() - radius); x <= std::min(img.width() - 1, centre.x() + radius); ++x)
      n += is(img.pixelColor(x, y)) ? 1 : 0;
  return n;
}

}  // namespace

class EditorTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    qputenv("BRACHIATE_NO_DIALOGS", "1");
    QStandardPaths::setTestModeEnabled(true);  // QSettings (recent files, Snap to Branches) out of the user's
    QSettings("brachiate", "editor").remove("snap_to_branches");  // as a first start
  }

  void drag_a_handhold_then_undo_and_redo() {
    QTemporaryDir tmp;
    qputenv("BRACHIATE_RECOVERY_FILE", (tmp.path() + "/rec.json").toUtf8());
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    QTest::qWait(200);
    const HandholdId id = middle_of_path(w);
    const Vec3 before = w.document()->scene().handhold(id).position;
    auto* vp = w.viewport();
    const QPoint at = vp->screen_position(id);
    QCOMPARE(vp->pick(at), id);
    const Vec3 eye = camera_position(vp);
    const int still_samples = vp->multisamples();
    send_mouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 5; ++i) send_mouse(vp, QEvent::MouseMove, at + QPoint(8 * i, -6 * i), Qt::NoButton, Qt::LeftButton);
    QCOMPARE(vp->multisamples(), 0);  // interactive quality while dragging
    send_mouse(vp, QEvent::MouseButtonRelease, at + QPoint(40, -30), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(vp->multisamples(), still_samples);
    // The drag moved the handhold, not the camera, and the handhold followed the cursor.
    QVERIFY(glm::length(camera_position(vp) - eye) < 1e-12);
    const QPoint now = vp->screen_position(id);
    QVERIFY(std::abs(now.x() - (at.x() + 40)) <= 2 && std::abs(now.y() - (at.y() - 30)) <= 2);
    const Vec3 dragged = w.document()->scene().handhold(id).position;
    QVERIFY(glm::length(dragged - before) > 0.05);
    QCOMPARE(vp->selected(), id);
    QVERIFY(w.document()->modified());
    // The five moves of one drag undo as one step.
    w.action("undo")->trigger();
    QVERIFY(glm::length(w.document()->scene().handhold(id).position - before) < 1e-12);
    QVERIFY(!w.document()->modified());
    w.action("redo")->trigger();
    QVERIFY(glm::length(w.document()->scene().handhold(id).position - dragged) < 1e-12);
    // The inspector moves it too, and re-plans at once.
    QDoubleSpinBox* z = w.coordinate(2);
    QVERIFY(std::abs(z->value() - dragged.z) < 1e-3);  // shown to the millimetre
    z->setValue(dragged.z + 0.25);
    emit z->editingFinished();
    QVERIFY(std::abs(w.document()->scene().handhold(id).position.z - (dragged.z + 0.25)) < 1e-3);
    QVERIFY(w.document()->plan().ok());
    w.action("undo")->trigger();
    QVERIFY(std::abs(w.document()->scene().handhold(id).position.z - dragged.z) < 1e-12);
    // Shift-drag moves along the vertical only.
    const QPoint p2 = vp->screen_position(id);
    send_mouse(vp, QEvent::MouseButtonPress, p2, Qt::LeftButton, Qt::LeftButton);
    send_mouse(vp, QEvent::MouseMove, p2 + QPoint(30, -40), Qt::NoButton, Qt::LeftButton, Qt::ShiftModifier);
    send_mouse(vp, QEvent::MouseButtonRelease, p2 + QPoint(30, -40), Qt::LeftButton, Qt::NoButton);
    const Vec3 up = w.document()->scene().handhold(id).position;
    QVERIFY(std::abs(up.x - dragged.x) < 1e-12 && std::abs(up.y - dragged.y) < 1e-12);
    QVERIFY(up.z > dragged.z + 0.05);
  }

  void a_drag_previews_blended_swings_and_solves_them_on_release() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    std::vector<std::size_t> all(w.document()->animation().swings.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    w.document()->set_weights(all, 0.5);
    QVERIFY(!w.document()->previewing());
    const HandholdId id = middle_of_path(w);
    auto* vp = w.viewport();
    const QPoint at = vp->screen_position(id);
    send_mouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 3; ++i) send_mouse(vp, QEvent::MouseMove, at + QPoint(3 * i, -2 * i), Qt::NoButton, Qt::LeftButton);
    // Mid-drag: the swings into and out of the dragged handhold are previewed key-based.
    QVERIFY(w.document()->previewing());
    const Path& path = *w.document()->plan().path;
    const auto on_path = std::find(path.handholds.begin(), path.handholds.end(), id) - path.handholds.begin();
    QVERIFY(on_path > 0);
    QVERIFY(w.document()->previewed(static_cast<std::size_t>(on_path - 1)));
    QVERIFY(w.swings_table()->item(static_cast<int>(on_path - 1), editor::SwingsDock::Status)->text().startsWith("preview"));
    QVERIFY(!w.document()->previewed(0));  // before the handhold: still the remembered blend
    const Animation key = w.document()->pure_animation(false);
    const std::size_t k = static_cast<std::size_t>(on_path - 1);
    // Key-based timing (from the blended swing's end state: the pendulum's to 1 ms, or a little
    // longer where that state's free hand would be too fast) and poses at the same phase (to the
    // interpolation between frames: the swings start at different times in the two animations).
    const SwingRecord& mid = w.document()->animation().swings[k];
    QVERIFY(std::abs(mid.duration / key.swings[k].duration - 1.0) < 0.1);
    const double t_key = key.swings[k].start_time + 0.3 * key.swings[k].duration;  // the same phase of swing k in each
    const double t_mid = mid.start_time + 0.3 * mid.duration;
    QVERIFY(glm::length(w.document()->animation().sample(t_mid).body() - key.sample(t_key).body()) < 0.01);
    send_mouse(vp, QEvent::MouseButtonRelease, at + QPoint(9, -6), Qt::LeftButton, Qt::NoButton);
    // Released: every swing is the true 0.5 blend, bit for bit.
    QVERIFY(!w.document()->previewing());
    AnimateOptions o;
    o.fps = w.document()->fps();
    o.default_weight = 0.5;
    const Animation direct = animate(w.document()->scene(), *w.document()->plan().path,
                                     BlendSolver(KeyframeSolver{}, PhysicsSolver{w.document()->physics()}), o);
    const Animation& got = w.document()->animation();
    QCOMPARE(got.frame_count(), direct.frame_count());
    for (std::size_t f = 0; f < direct.frame_count(); f += 7)
      QVERIFY(glm::length(got.frames[f].body() - direct.frames[f].body()) < 1e-12);
    double apart = 0.0;  // the physics is back: the body leaves the key-based path somewhere
    for (std::size_t f = 0; f < got.frame_count(); ++f)
      apart = std::max(apart, glm::length(got.frames[f].body() - key.sample(got.time(f)).body()));
    QVERIFY(apart > 0.01);
    QCOMPARE(w.document()->undo_stack()->count(), 2);  // the weights, and the drag as one step
  }

  void shortcuts_work_after_clicking_in_the_viewport() {
    // Through the window system's path (QTest on the QWindow): the click focuses the viewport's
    // embedded OpenGL window, and the main window's shortcuts must still reach their actions.
    MainWindow w;
    QVERIFY(show_active(w));
    QVERIFY(w.open_file(kDefault));
    const std::size_t n = w.document()->scene().handholds.size();
    const HandholdId id = middle_of_path(w);
    auto* vp = w.viewport();
    QTest::mouseClick(vp->embeddedOpenGLWindow(), Qt::LeftButton, Qt::NoModifier, vp->screen_position(id));
    QTRY_COMPARE(vp->selected(), id);
    QWindow* focus = QGuiApplication::focusWindow() ? QGuiApplication::focusWindow() : w.windowHandle();
    QTest::keyClick(focus, Qt::Key_Delete);
    QTRY_COMPARE(w.document()->scene().handholds.size(), n - 1);
    QVERIFY(w.document()->scene().index_of(id) < 0);
    focus = QGuiApplication::focusWindow() ? QGuiApplication::focusWindow() : w.windowHandle();
    QTest::keyClick(focus, Qt::Key_Z, Qt::ControlModifier);
    QTRY_COMPARE(w.document()->scene().handholds.size(), n);
  }

  void dragging_empty_space_turns_the_camera_and_edits_nothing() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    QPoint at(vp->width() / 2, 12);  // sky
    QCOMPARE(vp->pick(at), HandholdId{-1});
    const Vec3 eye = camera_position(vp);
    send_mouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 5; ++i) send_mouse(vp, QEvent::MouseMove, at + QPoint(20 * i, 4 * i), Qt::NoButton, Qt::LeftButton);
    send_mouse(vp, QEvent::MouseButtonRelease, at + QPoint(100, 20), Qt::LeftButton, Qt::NoButton);
    QVERIFY(glm::length(camera_position(vp) - eye) > 0.1);  // VTK's trackball turned the view
    QVERIFY(!w.document()->modified());
    QCOMPARE(w.document()->undo_stack()->count(), 0);
  }

  void a_swing_weight_changes_that_swing_only() {
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    const Animation before = w.document()->animation();
    QTableWidget* t = w.swings_table();
    QCOMPARE(t->rowCount(), static_cast<int>(before.swings.size()));
    auto* spin = qobject_cast<QDoubleSpinBox*>(t->cellWidget(5, 5));
    QVERIFY(spin);
    spin->setValue(1.0);
    emit spin->editingFinished();
    const Animation& after = w.document()->animation();
    QCOMPARE(w.document()->weight(5), 1.0);
    QCOMPARE(w.document()->weight(4), 0.0);
    const auto first = static_cast<std::size_t>(std::ceil(before.swings[5].start_time * before.fps - 1e-9));
    for (std::size_t f = 0; f < first; ++f) QVERIFY(after.frames[f].position == before.frames[f].position);
    QVERIFY(after.swings[5].solver == "blend");
    QVERIFY(std::abs(after.swings[5].duration - before.swings[5].duration) > 1e-6);
    for (std::size_t i = 0; i < 5; ++i) QCOMPARE(after.swings[i].duration, before.swings[i].duration);
    w.action("undo")->trigger();
    QCOMPARE(w.document()->weight(5), 0.0);
  }

  void export_writes_a_valid_glb() {
    QTemporaryDir tmp;
    MainWindow w;
    QVERIFY(w.open_file(kDefault));
    const QString glb = tmp.path() + "/editor.glb";
    QVERIFY(w.action("export_gltf"));
    QVERIFY(w.export_file(glb));  // what File > Export glTF does with the chosen file
    const QString tools = QString(BRACHIATE_SOURCE_DIR) + "/tests/tools";
    const QString cmd = QString("BRACHIATE_NODE_MODULES='%1/node_modules' node '%1/validate_gltf.mjs' '%2' > '%3/report.json'")
                            .arg(tools, glb, tmp.path());
    QCOMPARE(std::system(cmd.toUtf8().constData()), 0);  // 0 errors from the Khronos validator
    QVERIFY(!w.export_file(tmp.path() + "/editor.fbx"));  // refused with a message, nothing written
    QVERIFY(!QFileInfo::exists(tmp.path() + "/editor.fbx"));
  }

  void export_writes_a_usd_stage_through_the_embedded_python() {
    QTemporaryDir tmp;
    MainWindow w;
    QVERIFY(w.open_file(kDefault));
    QVERIFY(w.action("export_usd"));
    const QString usda = tmp.path() + "/editor.usda";
    QVERIFY(w.export_file(usda));  // what File > Export USD does with the chosen file
    QFile f(usda);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray text = f.readAll();
    QVERIFY(text.contains("upAxis = \"Z\""));
    QVERIFY(text.contains("def SkelRoot \"Gibbon\""));
    const int last = static_cast<int>(w.document()->animation().frames.size()) - 1;
    QVERIFY(text.contains(QByteArray("endTimeCode = ") + QByteArray::number(last)));
    QVERIFY(text.contains("int[] primvars:handholdId"));
    // The check of the stage itself (validators, joints, skinning) is tests/python/test_usd_export.py.
    bool ok = false;
    w.console()->run("import sys\n_pxr = sys.modules.get('pxr')\nsys.modules['pxr'] = None", &ok);  // no usd-core
    QVERIFY(ok);
    std::string error;
    try {
      w.export_to(tmp.path() + "/without.usdc");
    } catch (const std::exception& e) {
      error = e.what();
    }
    w.console()->run("sys.modules['pxr'] = _pxr", &ok);
    QCOMPARE(QString::fromStdString(error), QString("USD export needs the usd-core package: pip install brachiate[usd] "
                                                    "(or pip install usd-core)"));
    QVERIFY(!QFileInfo::exists(tmp.path() + "/without.usdc"));
    // From the console too: the export takes the GIL on the GUI thread while the console's code waits.
    w.console()->run(QString("doc.export(r'%1')").arg(tmp.path() + "/scripted.usdz"), &ok);
    QVERIFY(ok);
    QVERIFY(QFileInfo(tmp.path() + "/scripted.usdz").size() > 100000);
  }

  void mp4_export_renders_in_the_background_and_can_be_cancelled() {
    QTemporaryDir tmp;
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    w.set_video_size(320, 180);
    const QString mp4 = tmp.path() + "/editor.mp4";
    QSignalSpy finished(&w, &MainWindow::video_finished);
    QVERIFY(w.export_file(mp4));
    QVERIFY(w.exporting_video());
    QVERIFY(!w.export_file(tmp.path() + "/second.mp4"));  // one video at a time
    // The GUI thread stays free: timers tick and edits go on while the frames render.
    int ticks = 0;
    QTimer tick;
    connect(&tick, &QTimer::timeout, [&] { ++ticks; });
    tick.start(20);
    QTRY_VERIFY_WITH_TIMEOUT(w.video_progress().first > 5, 60000);
    const HandholdId id = middle_of_path(w);
    const Animation rendered = w.document()->animation();
    w.document()->move_handhold(id, w.document()->scene().handhold(id).position + Vec3{0, 0, 0.3});
    QVERIFY(w.exporting_video());
    QTRY_VERIFY_WITH_TIMEOUT(!w.exporting_video(), 120000);
    QVERIFY(ticks > 10);
    QCOMPARE(finished.count(), 1);
    QCOMPARE(finished.at(0).at(1).toString(), QString());
    // Every frame of the animation as it was when the export started.
    QProcess probe;
    probe.start("ffprobe", {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames,width,height", "-of", "csv=p=0", mp4});
    QVERIFY(probe.waitForFinished(60000));
    const QStringList f = QString::fromUtf8(probe.readAllStandardOutput()).trimmed().split(',');
    QCOMPARE(f.size(), 3);
    QCOMPARE(f[0].toInt(), 320);
    QCOMPARE(f[1].toInt(), 180);
    const int frames = static_cast<int>(std::floor(rendered.time(rendered.frames.size() - 1) * rendered.fps + 1e-9)) + 1;
    QCOMPARE(f[2].toInt(), frames);
    // Cancelled part way: no file, a message, and the next export may start.
    const QString cut = tmp.path() + "/cut.mp4";
    QVERIFY(w.export_file(cut));
    QTRY_VERIFY_WITH_TIMEOUT(w.video_progress().first > 3, 60000);
    w.cancel_video();
    QTRY_VERIFY_WITH_TIMEOUT(!w.exporting_video(), 60000);
    QCOMPARE(finished.count(), 2);
    QVERIFY(finished.at(1).at(1).toString().contains("cancelled"));
    QVERIFY(!QFileInfo::exists(cut));
    // From a script: doc.export waits for the video unless told not to.
    bool ok = false;
    const QString scripted = tmp.path() + "/scripted.mp4";
    w.console()->run(QString("doc.export(r'%1', size=(160, 90))").arg(scripted), &ok);
    QVERIFY(ok);
    QVERIFY(!w.exporting_video());
    QVERIFY(QFileInfo(scripted).size() > 1000);
    const QString err = w.console()->run(QString("doc.export(r'%1', size=(161, 90))").arg(tmp.path() + "/odd.mp4"), &ok);
    QVERIFY(!ok);
    QVERIFY(err.contains("even width and height"));
  }

  void a_bad_file_leaves_the_document_alone() {
    QTemporaryDir tmp;
    MainWindow w;
    QVERIFY(w.open_file(kDefault));
    QFile bad(tmp.path() + "/bad.json");
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("{\"format\": \"brachiate-scene\", \"version\": 1, \"handholds\": [");
    bad.close();
    const std::size_t n = w.document()->scene().handholds.size();
    QVERIFY(!w.open_file(bad.fileName()));
    QCOMPARE(w.document()->scene().handholds.size(), n);
    QVERIFY(w.last_message().contains("not valid JSON"));
    QVERIFY(w.messages()->text(0).contains("not valid JSON"));
  }

  void a_console_script_undoes_as_one_step() {
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    const std::size_t n = w.document()->scene().handholds.size();
    QLineEdit* in = w.console()->input();
    in->setText("a = doc.add_handhold((1.0, 2.0, 5.0)); b = doc.add_handhold((2.0, 2.0, 5.0)); print(a, b, len(doc.scene))");
    QTest::keyClick(in, Qt::Key_Return);
    QTRY_VERIFY2(w.document()->scene().handholds.size() == n + 2 && !w.console()->running(),
                 qPrintable(w.console()->output()->toPlainText()));
    QVERIFY(w.console()->output()->toPlainText().contains(QString::number(n + 2)));
    w.action("undo")->trigger();  // both additions, one step
    QCOMPARE(w.document()->scene().handholds.size(), n);
    bool ok = true;
    const QString err = w.console()->run("doc.delete_handhold(-7)", &ok);
    QVERIFY(!ok);
    QVERIFY(err.contains("no handhold has id -7"));
    QCOMPARE(w.document()->scene().handholds.size(), n);
  }

  void python_that_never_ends_keeps_the_window_responsive_and_stops() {
    MainWindow w;
    QVERIFY(show_active(w));
    QVERIFY(w.open_file(kDefault));
    editor::install_interrupt_handler(&w);
    editor::PythonConsole* c = w.console();
    QLineEdit* in = c->input();
    auto loop_forever = [&] {
      in->setFocus();
      in->setText("while True: pass");  // a block: as in the REPL, an empty line runs it
      QTest::keyClick(in, Qt::Key_Return);
      QTRY_VERIFY(!c->running());
      QTest::keyClick(in, Qt::Key_Return);
      QTRY_VERIFY(c->running());
      // The event loop goes on: timers fire, the timeline moves, the camera turns.
      // (A frozen loop would never count five ticks; a slow machine only counts them later.)
      int ticks = 0;
      QTimer tick;
      connect(&tick, &QTimer::timeout, [&] { ++ticks; });
      tick.start(10);
      QTRY_VERIFY_WITH_TIMEOUT(ticks >= 5, 10000);
      QVERIFY(c->running());
      w.set_time(1.0);
      QCOMPARE(w.timeline()->value(), static_cast<int>(std::lround(1.0 * w.document()->fps())));
      // Editing waits for the code: its edits are one undo step of their own.
      QVERIFY(!w.viewport()->editable());
      QVERIFY(!w.action("delete")->isEnabled());
      QVERIFY(c->stop_button()->isEnabled());
    };
    auto stopped = [&] {
      QTRY_VERIFY_WITH_TIMEOUT(!c->running(), 5000);
      QVERIFY(c->output()->toPlainText().contains("KeyboardInterrupt"));
      QVERIFY(w.viewport()->editable());
      QVERIFY(w.action("delete")->isEnabled());
      c->output()->clear();
    };
    loop_forever();
    QTest::mouseClick(c->stop_button(), Qt::LeftButton);  // the Stop button
    stopped();
    loop_forever();
    QTest::keyClick(in, Qt::Key_C, Qt::ControlModifier);  // Ctrl+C in the console
    stopped();
    loop_forever();
    ::raise(SIGINT);  // Ctrl+C in the terminal the editor was started from
    stopped();
    QVERIFY(w.isVisible());  // SIGINT stopped the code, not the editor
    QCOMPARE(w.document()->undo_stack()->count(), 0);  // code that edited nothing left no step
  }

  void the_console_echoes_values_as_pythons_repl_does() {
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    editor::PythonConsole* c = w.console();
    auto type = [&](const QString& line) {
      c->input()->setText(line);
      QTest::keyClick(c->input(), Qt::Key_Return);
      QTRY_VERIFY(!c->running());
    };
    type("6 * 7");
    QVERIFY2(c->output()->toPlainText().contains(">>> 6 * 7\n42\n"), qPrintable(c->output()->toPlainText()));
    type("round(doc.animation.end_time, 2)");
    QVERIFY(c->output()->toPlainText().contains(QString::number(w.document()->animation().end_time, 'f', 2)));
    type("x = 5");  // a statement echoes nothing
    QVERIFY(c->output()->toPlainText().endsWith(">>> x = 5\n"));
    // A block continues on the next line, as in the REPL.
    type("for i in range(2):");
    type("    print('swing', i)");
    type("");
    QVERIFY2(c->output()->toPlainText().contains("swing 0\nswing 1\n"), qPrintable(c->output()->toPlainText()));
    type("None");
    QVERIFY(c->output()->toPlainText().endsWith(">>> None\n"));
  }

  void a_weight_outside_0_to_1_is_refused_not_clamped() {
    MainWindow w;
    QVERIFY(w.open_file(kDefault));
    bool ok = true;
    const QString err = w.console()->run("doc.set_weights(7)", &ok);
    QVERIFY(!ok);
    QVERIFY2(err.contains("weight 7 is outside [0, 1]"), qPrintable(err));
    QCOMPARE(w.document()->weight(0), 0.0);
    QCOMPARE(w.document()->undo_stack()->count(), 0);
    w.console()->run("doc.set_weights(0.5)", &ok);
    QVERIFY(ok);
    QCOMPARE(w.document()->weight(3), 0.5);
    QCOMPARE(w.document()->undo_stack()->count(), 1);
  }

  void plots_follow_the_animation_and_the_time() {
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    const Animation& a = w.document()->animation();
    QCOMPARE(w.plots()->series(0).size(), a.frame_count());
    // Body height is plotted as the body's z; energy as a height is never below it.
    for (std::size_t f = 0; f < a.frame_count(); f += 17) {
      QVERIFY(std::abs(w.plots()->series(1)[f] - a.frames[f].body().z) < 1e-9);
      QVERIFY(w.plots()->series(3)[f] >= w.plots()->series(1)[f] - 1e-12);
    }
    w.set_time(2.5);
    QCOMPARE(w.plots()->cursor(), 2.5);
    // An edit updates the series at once and the chart within its redraw interval.
    const HandholdId id = middle_of_path(w);
    w.document()->move_handhold(id, w.document()->scene().handhold(id).position + Vec3{0, 0, 0.2});
    QCOMPARE(w.plots()->series(0).size(), w.document()->animation().frame_count());
    QVERIFY(std::abs(w.plots()->series(1)[40] - w.document()->animation().frames[40].body().z) < 1e-9);
    QVERIFY(w.plots()->chart_pending());
    QTRY_VERIFY_WITH_TIMEOUT(!w.plots()->chart_pending(), 10 * brachiate::editor::Plots::kRedrawIntervalMs);
    // Shown, the dock draws the chart: the three curves' colours are on screen.
    auto* dock = w.findChild<QDockWidget*>("plots_dock");
    QVERIFY(dock);
    dock->raise();
    QTRY_VERIFY(w.plots()->isVisible());
    QTest::qWait(300);
    const QPoint at = w.plots()->mapToGlobal(QPoint(0, 0));
    const QImage img =
        w.screen()->grabWindow(0, at.x(), at.y(), w.plots()->width(), w.plots()->height()).toImage();
    QVERIFY(img.width() > 100 && img.height() > 100);
    int blue = 0, orange = 0, green = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const QColor c = img.pixelColor(x, y);
        blue += std::abs(c.red() - 40) < 30 && std::abs(c.green() - 110) < 30 && std::abs(c.blue() - 200) < 30;
        orange += std::abs(c.red() - 220) < 30 && std::abs(c.green() - 120) < 30 && std::abs(c.blue() - 30) < 30;
        green += std::abs(c.red() - 60) < 30 && std::abs(c.green() - 160) < 30 && std::abs(c.blue() - 80) < 30;
      }
    // Each axis says its unit (metres left, speed right); the legend is off the curves.
    QCOMPARE(w.plots()->axis_title(vtkAxis::LEFT), std::string("height and E / mg, m"));
    QCOMPARE(w.plots()->axis_title(vtkAxis::RIGHT), std::string("speed, m/s"));
    QCOMPARE(w.plots()->speed_axis_corner(), 1);
    QVERIFY2(blue > 50 && orange > 50 && green > 50,
             qPrintable(QString("curve pixels: %1 blue, %2 orange, %3 green").arg(blue).arg(orange).arg(green)));
  }

  void an_edit_of_what_a_swing_reads_solves_it_again_and_matches_a_fresh_animation() {
    // The document's swing memo answers a swing whose inputs are the same bytes. Making a hold
    // of the path compliant changes what its swings read (the hold's spring) without moving it:
    // the animation must follow, as a fresh animate() of the edited scene has it.
    MainWindow w;
    QVERIFY(w.open_file(kDefault));
    editor::Document* doc = w.document();
    doc->set_solver("physics");
    QVERIFY(doc->plan().ok());
    const Animation before = doc->animation();
    const std::vector<HandholdId>& path = doc->plan().path->handholds;
    QVERIFY(path.size() >= 4);
    Handhold h = doc->scene().handhold(path[1]);
    QVERIFY(!h.compliance);
    h.compliance = Compliance{400.0, 0.1, 0.5};
    doc->set_handhold(h);
    QVERIFY(doc->plan().ok());
    QVERIFY(doc->plan().path->handholds == path);  // the same path, now over a springy hold
    AnimateOptions o;
    o.fps = doc->fps();
    o.default_weight = 1.0;
    const BlendSolver fresh{KeyframeSolver{doc->settings().keyframe}, PhysicsSolver{doc->settings().physics}};
    const Animation direct = animate(doc->scene(), *doc->plan().path, fresh, o);
    const Animation& after = doc->animation();
    QCOMPARE(after.frame_count(), direct.frame_count());
    double moved = 0.0;
    for (std::size_t f = 0; f < direct.frame_count(); ++f) {
      for (std::size_t j = 0; j < kJointCount; ++j)
        QVERIFY(glm::length(after.frames[f].position[j] - direct.frames[f].position[j]) < 1e-12);
      if (f < before.frame_count()) moved = std::max(moved, glm::length(after.frames[f].body() - before.frames[f].body()));
    }
    QVERIFY2(moved > 0.01, qPrintable(QString("the body moved %1 m from the rigid hold's animation").arg(moved)));
  }

  void ghosts_show_each_solvers_pose_for_the_selected_swings() {
    using G = view::SceneView::Ghost;
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    const Animation phys = w.document()->pure_animation(true);
    const Animation key = w.document()->pure_animation(false);
    QVERIFY(!phys.frames.empty() && !key.frames.empty());
    // The ghosts come through the document's swing memo; they are the pure solvers' animations.
    AnimateOptions o;
    o.fps = w.document()->fps();
    const Animation direct = animate(w.document()->scene(), *w.document()->plan().path,
                                     PhysicsSolver{w.document()->physics()}, o);
    QCOMPARE(phys.frame_count(), direct.frame_count());
    for (std::size_t f = 0; f < direct.frame_count(); f += 13)
      for (std::size_t j = 0; j < kJointCount; ++j)
        QVERIFY(glm::length(phys.frames[f].position[j] - direct.frames[f].position[j]) < 1e-12);
    auto* vp = w.viewport();
    const std::size_t k = 2;
    // A third of the way into swing k of the document's animation; the ghosts show the same
    // moment of swing k in each solver's own animation (their swings start at other times).
    double local = 0.0;
    auto go = [&] {
      const SwingRecord& s = w.document()->animation().swings[k];
      local = s.duration / 3;
      w.set_time(s.start_time + local);
    };
    auto at = [&](const Animation& a) {
      return a.sample(a.swings[k].start_time + std::clamp(local, 0.0, a.swings[k].duration)).body();
    };
    go();
    QVERIFY(!vp->ghost_pose(G::KeyBased) && !vp->ghost_pose(G::Physics));  // off
    w.action("ghost")->setChecked(true);
    // Weight 0: the gibbon is the key-based pose; the ghost is the physics one.
    QVERIFY(!vp->ghost_pose(G::KeyBased));
    QVERIFY(vp->ghost_pose(G::Physics));
    QVERIFY(glm::length(vp->ghost_pose(G::Physics)->body() - at(phys)) < 1e-12);
    QVERIFY(glm::length(at(phys) - at(key)) > 1e-3);
    // A blend: both solvers' ghosts, at the same moment of the swing.
    w.document()->set_weights({k}, 0.5);
    go();
    QVERIFY(vp->ghost_pose(G::KeyBased) && vp->ghost_pose(G::Physics));
    QVERIFY(glm::length(vp->ghost_pose(G::KeyBased)->body() - at(key)) < 1e-9);
    QVERIFY(glm::length(vp->ghost_pose(G::Physics)->body() - at(phys)) < 1e-9);
    // All physics: the key-based ghost only.
    w.document()->set_weights({k}, 1.0);
    go();
    QVERIFY(vp->ghost_pose(G::KeyBased) && !vp->ghost_pose(G::Physics));
    // With swings selected in the dock, ghosts only during those.
    w.swings_table()->selectRow(5);
    QVERIFY(!vp->ghost_pose(G::KeyBased) && !vp->ghost_pose(G::Physics));
    w.swings_table()->selectRow(static_cast<int>(k));
    QVERIFY(vp->ghost_pose(G::KeyBased));
    w.action("ghost")->setChecked(false);
    QVERIFY(!vp->ghost_pose(G::KeyBased) && !vp->ghost_pose(G::Physics));
  }

  void parameters_and_generation_are_undoable() {
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    const double before = w.document()->animation().swings[2].duration;
    auto* arm = w.findChild<QDoubleSpinBox*>("gibbon_arm_length");
    QVERIFY(arm);
    arm->setValue(0.85);
    emit arm->editingFinished();
    QCOMPARE(w.document()->scene().gibbon.arm_length, 0.85);
    QVERIFY(w.document()->animation().swings[2].duration > before);  // a longer pendulum swings slower
    w.action("undo")->trigger();
    QCOMPARE(w.document()->scene().gibbon.arm_length, 0.75);
    // A physics spring in the dock changes the physics-blended swings and undoes.
    w.document()->set_weights({2}, 1.0);
    const double physics_before = w.document()->animation().swings[2].duration;
    auto* bias = w.findChild<QDoubleSpinBox*>("physics_bias");
    QVERIFY(bias);
    bias->setValue(1.5);
    emit bias->editingFinished();
    QCOMPARE(w.document()->physics().bias, 1.5);
    QVERIFY(w.document()->animation().swings[2].duration != physics_before);
    w.action("undo")->trigger();
    QCOMPARE(w.document()->physics().bias, PhysicsSettings{}.bias);
    SamplingParams p;
    p.box = {{0, 0, 3}, {8, 3, 5}};
    p.seed = 3;
    const std::size_t n = w.document()->scene().handholds.size();
    w.document()->generate(p);
    QVERIFY(w.document()->scene().handholds.size() != n);
    QVERIFY(w.document()->plan().ok());
    w.action("undo")->trigger();
    QCOMPARE(w.document()->scene().handholds.size(), n);
  }

  void a_killed_editor_leaves_its_edits_for_the_next_start() {
    // The real program, started with the scene file as an artist starts it, edits (a script
    // moves a handhold), and is killed with SIGKILL; the next start with the same file has the edit.
    QTemporaryDir tmp;
    const QString rec = tmp.path() + "/recovery";
    const QString scene = tmp.path() + "/forest.json";
    QVERIFY(QFile::copy(kDefault, scene));
    const Vec3 moved = run_and_kill_editor(tmp.path(), rec, scene);
    QVERIFY2(moved.x != 0 || moved.z != 0, "no recovery file appeared");
    qputenv("BRACHIATE_RECOVERY_DIR", rec.toUtf8());
    {
      // Another scene file is not offered the edits of this one.
      const QString other = tmp.path() + "/other.json";
      QVERIFY(QFile::copy(kDefault, other));
      MainWindow w;
      editor::StartOptions o;
      o.scene = other;
      editor::start(w, o);
      QVERIFY(!w.document()->modified());
      QCOMPARE(w.document()->file(), other);
    }
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    editor::StartOptions o;
    o.scene = scene;
    editor::start(w, o);
    const HandholdId id = middle_of_path_of(kDefault);
    QVERIFY(glm::length(w.document()->scene().handhold(id).position - moved) < 1e-12);
    QCOMPARE(w.document()->file(), scene);  // still the artist's file, with unsaved edits
    QVERIFY(w.document()->modified());
    QVERIFY(w.isWindowModified());
    QVERIFY(w.windowTitle().startsWith("forest.json"));
    QVERIFY(w.last_message().contains("Recovered"));
    // The edits moved to this window's own recovery file; the dead editor's are gone.
    QCOMPARE(QDir(rec).entryList({"recovery-*.json"}).size(), 1);
    QVERIFY(QFileInfo::exists(w.recovery()->file()));
    // Saving makes them the file's; the recovery file goes, and a clean exit leaves nothing.
    QVERIFY(w.save_file(scene));
    QVERIFY(!QFileInfo::exists(w.recovery()->file()));
    QVERIFY(glm::length(load_scene(scene.toStdString()).handhold(id).position - moved) < 1e-12);
    w.close();
    QCOMPARE(QDir(rec).entryList({"recovery-*.json"}).size(), 0);
    qunsetenv("BRACHIATE_RECOVERY_DIR");
  }

  void started_without_a_file_recovery_shows_the_scene_under_its_name() {
    QTemporaryDir tmp;
    const QString rec = tmp.path() + "/recovery";
    const QString scene = tmp.path() + "/forest.json";
    QVERIFY(QFile::copy(kDefault, scene));
    const Vec3 moved = run_and_kill_editor(tmp.path(), rec, scene);
    QVERIFY2(moved.x != 0 || moved.z != 0, "no recovery file appeared");
    qputenv("BRACHIATE_RECOVERY_DIR", rec.toUtf8());
    MainWindow w;
    w.resize(1000, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    editor::start(w, editor::StartOptions{});
    QVERIFY(glm::length(w.document()->scene().handhold(middle_of_path_of(kDefault)).position - moved) < 1e-12);
    QCOMPARE(w.document()->file(), QFileInfo(scene).canonicalFilePath());
    QVERIFY(w.windowTitle().startsWith("forest.json"));
    QVERIFY(w.isWindowModified());
    // The viewport draws the recovered scene at once (not black until the first drag).
    QTest::qWait(300);
    auto* vp = w.viewport();
    const QPoint at = vp->mapToGlobal(QPoint(0, 0));
    const QImage img = w.screen()->grabWindow(0, at.x(), at.y(), vp->width(), vp->height()).toImage();
    int lit = 0;
    for (int y = 0; y < img.height(); y += 4)
      for (int x = 0; x < img.width(); x += 4) lit += qGray(img.pixel(x, y)) > 40;
    QVERIFY2(lit > img.width() * img.height() / 16 / 4, qPrintable(QString("%1 lit samples").arg(lit)));
    w.close();
    qunsetenv("BRACHIATE_RECOVERY_DIR");
  }

  void a_second_window_does_not_take_the_recovery_of_one_still_running() {
    QTemporaryDir tmp;
    MainWindow first;
    first.set_recovery(tmp.path(), 50);
    QVERIFY(first.open_file(kDefault));
    const HandholdId id = middle_of_path(first);
    first.document()->move_handhold(id, first.document()->scene().handhold(id).position + Vec3{0, 0, 0.2});
    QTRY_VERIFY(QFileInfo::exists(first.recovery()->file()));  // autosaved soon after the edit
    MainWindow second;
    second.set_recovery(tmp.path());
    QVERIFY(second.open_file(kDefault));
    QVERIFY(!second.offer_recovery(false));
    QVERIFY(!second.document()->modified());
    QVERIFY(QFileInfo::exists(first.recovery()->file()));  // still the first window's
    // Undone back to the saved state: nothing left to recover.
    first.action("undo")->trigger();
    QVERIFY(!QFileInfo::exists(first.recovery()->file()));
  }

  void the_whole_document_is_saved_and_opened_again() {
    QTemporaryDir tmp;
    const QString file = tmp.path() + "/tuned.json";
    PlanSettings tuned;
    CameraBookmark bookmark;
    {
      MainWindow w;
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.open_file(kDefault));
      w.document()->set_weights({1, 3}, 0.75);
      w.document()->set_preset("vigorous");
      PhysicsSettings p = w.document()->physics();
      p.bias = 0.9;
      w.document()->set_physics(p);
      w.document()->set_fps(24);
      w.action("camera_3")->trigger();
      w.add_bookmark("side view");
      QVERIFY(w.save_file(file));
      QVERIFY(w.windowTitle().startsWith("tuned.json"));
      QVERIFY(!w.isWindowModified());
      QVERIFY(w.last_message().startsWith("Saved"));
      tuned = w.document()->settings();
      bookmark = w.document()->editor_settings().cameras.at(0);
    }
    MainWindow again;
    again.show();
    QVERIFY(QTest::qWaitForWindowExposed(&again));
    QVERIFY(again.open_file(file));
    QVERIFY(again.document()->settings() == tuned);
    QCOMPARE(again.document()->weight(3), 0.75);
    QCOMPARE(again.document()->physics().bias, 0.9);
    QCOMPARE(again.document()->fps(), 24.0);
    QCOMPARE(again.document()->preset(), std::string("vigorous"));
    QVERIFY(again.windowTitle().startsWith("tuned.json"));
    // The bookmark is in View > Camera Bookmarks, and goes back to the saved view.
    QAction* go = again.action("bookmark_0");
    QVERIFY(go);
    QCOMPARE(go->text(), QString("side view"));
    go->trigger();
    QVERIFY(glm::length(camera_position(again.viewport()) - bookmark.position) < 1e-9);
    // The solver choice too: key-based everywhere, whatever the weights say.
    again.document()->set_solver("keyframe");
    QCOMPARE(again.document()->weight(3), 0.0);
    QVERIFY(again.save_file(file));
    QCOMPARE(load_scene_document(file.toStdString()).plan.solver, std::string("keyframe"));
  }

  void keys_go_to_the_view_after_a_field_and_after_a_menu() {
    MainWindow w;
    QVERIFY(show_active(w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    const HandholdId id = middle_of_path(w);
    const std::size_t n = w.document()->scene().handholds.size();
    QTest::mouseClick(vp->embeddedOpenGLWindow(), Qt::LeftButton, Qt::NoModifier, vp->screen_position(id));
    QTRY_COMPARE(vp->selected(), id);
    // Touch a field: it has the keys.
    QDoubleSpinBox* x = w.coordinate(0);
    QTest::mouseClick(x, Qt::LeftButton);
    QTRY_VERIFY(x->hasFocus());
    // A click in the view takes them back: Delete deletes the handhold, not a digit.
    QTest::mouseClick(vp->embeddedOpenGLWindow(), Qt::LeftButton, Qt::NoModifier, vp->screen_position(id));
    QTRY_VERIFY(vp->hasFocus());
    QTest::keyClick(&w, Qt::Key_Delete);
    QTRY_COMPARE(w.document()->scene().handholds.size(), n - 1);
    // Esc out of a menu: a letter is the view's shortcut, not a menu's mnemonic.
    QMenu* view_menu = nullptr;
    for (QAction* a : w.menuBar()->actions())
      if (a->text() == "&View") view_menu = a->menu();
    QVERIFY(view_menu);
    w.menuBar()->setActiveAction(view_menu->menuAction());
    QTRY_VERIFY(QApplication::activePopupWidget());
    QTest::keyClick(QApplication::activePopupWidget(), Qt::Key_Escape);
    QTRY_VERIFY(!QApplication::activePopupWidget());
    QTest::qWait(50);
    QVERIFY(!w.action("reach_edges")->isChecked());
    QTest::keyClick(QApplication::focusWidget() ? QApplication::focusWidget() : static_cast<QWidget*>(&w), Qt::Key_E);
    QTRY_VERIFY(w.action("reach_edges")->isChecked());
    QVERIFY(!QApplication::activePopupWidget());  // no Edit menu opened
  }

  void frame_selected_centres_the_view_on_the_handhold() {
    MainWindow w;
    QVERIFY(show_active(w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    const HandholdId id = middle_of_path(w);
    vp->select(id);
    vp->setFocus();
    auto focal = [&] {
      double f[3];
      vp->renderWindow()->GetRenderers()->GetFirstRenderer()->GetActiveCamera()->GetFocalPoint(f);
      return Vec3{f[0], f[1], f[2]};
    };
    const Vec3 p = w.document()->scene().handhold(id).position;
    QVERIFY(glm::length(focal() - p) > 0.5);
    QTest::keyClick(&w, Qt::Key_F);
    QTRY_VERIFY(glm::length(focal() - p) < 1e-6);
    // The handhold is in the middle of the view, and the view is a few reaches across.
    const QPoint at = vp->screen_position(id);
    QVERIFY(std::abs(at.x() - vp->width() / 2) <= 2 && std::abs(at.y() - vp->height() / 2) <= 2);
    w.action("camera_1")->trigger();  // frame all
    QVERIFY(glm::length(focal() - p) > 0.5);
    QTest::keyClick(&w, Qt::Key_Period, Qt::KeypadModifier);  // numpad '.', as in Blender
    QTRY_VERIFY(glm::length(focal() - p) < 1e-6);
  }

  void redo_answers_ctrl_y_and_ctrl_shift_z() {
    MainWindow w;
    QVERIFY(show_active(w));
    QVERIFY(w.open_file(kDefault));
    const HandholdId id = middle_of_path(w);
    const Vec3 p = w.document()->scene().handhold(id).position;
    w.document()->move_handhold(id, p + Vec3{0, 0, 0.3});
    for (const QKeySequence& redo : {QKeySequence("Ctrl+Y"), QKeySequence("Ctrl+Shift+Z")}) {
      QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
      QTRY_VERIFY(glm::length(w.document()->scene().handhold(id).position - p) < 1e-12);
      QTest::keySequence(&w, redo);
      QTRY_VERIFY(glm::length(w.document()->scene().handhold(id).position - p - Vec3{0, 0, 0.3}) < 1e-12);
    }
  }

  void a_click_on_empty_space_deselects_but_a_camera_turn_does_not() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    const HandholdId id = middle_of_path(w);
    vp->select(id);
    const QPoint sky(vp->width() / 2, 12);
    send_mouse(vp, QEvent::MouseButtonPress, sky, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 4; ++i) send_mouse(vp, QEvent::MouseMove, sky + QPoint(15 * i, 3 * i), Qt::NoButton, Qt::LeftButton);
    send_mouse(vp, QEvent::MouseButtonRelease, sky + QPoint(60, 12), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(vp->selected(), id);  // the camera turned; the selection stays
    send_mouse(vp, QEvent::MouseButtonPress, sky, Qt::LeftButton, Qt::LeftButton);
    send_mouse(vp, QEvent::MouseButtonRelease, sky, Qt::LeftButton, Qt::NoButton);
    QCOMPARE(vp->selected(), HandholdId{-1});
    QVERIFY(!w.coordinate(0)->isEnabled());
  }

  void messages_keep_every_diagnostic_in_full() {
    MainWindow w;
    w.resize(900, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    // The goal out of reach: the NoPath diagnostic, longer than the status bar.
    const HandholdId goal = w.document()->scene().goal;
    w.document()->move_handhold(goal, w.document()->scene().handhold(goal).position + Vec3{0, 0, 9});
    QVERIFY(!w.document()->plan().ok());
    const QString full = QString::fromStdString(w.document()->plan().no_path.message());
    QCOMPARE(w.messages()->text(0), full);
    // Hovering a menu item shows its status tip; the message is not lost.
    QStatusTipEvent tip("Open a scene file (.json)");
    QApplication::sendEvent(&w, &tip);
    QCOMPARE(w.findChild<QLabel*>("status_message")->toolTip(), full);
    // Newest first, and the earlier ones stay.
    w.message("a later message");
    QCOMPARE(w.messages()->text(0), QString("a later message"));
    QCOMPARE(w.messages()->text(1), full);
    // On screen, wrapped in the dock: the whole text is in the list's item.
    QVERIFY(w.messages()->list()->item(1)->text().endsWith(full));
  }

  void playback_keeps_real_time_by_dropping_frames() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    editor::TimelineDock* t = w.timeline_dock();
    for (double speed : {1.0, 2.0}) {
      t->speed()->setCurrentIndex(t->speed()->findData(speed));
      w.set_time(0.0);
      QElapsedTimer clock;
      // When the last two frames were shown: the last one was chosen between the two.
      double wall = 0.0, before = 0.0;
      const auto c = connect(t->slider(), &QSlider::valueChanged, [&] {
        before = wall;
        wall = clock.nsecsElapsed() * 1e-9;
      });
      // The clock starts as playback does (the click itself may wait for a repaint).
      const auto started = connect(t->play_button(), &QPushButton::clicked, [&] {
        if (t->playing()) clock.start();
      });
      QTest::mouseClick(t->play_button(), Qt::LeftButton);
      disconnect(started);
      QVERIFY(t->playing());
      QTest::qWait(1500);
      QTest::mouseClick(t->play_button(), Qt::LeftButton);
      disconnect(c);
      const double played = w.time();
      QVERIFY(!t->playing());
      QVERIFY(wall > 1.0);
      // The frame drawn last is the frame of the moment it was drawn, to two frames: real time,
      // however many frames drawing could not keep up with (at 0.1x, 1.5 s would play 0.15 s).
      const double frame = 1.0 / w.document()->fps();
      QVERIFY2(played > before * speed - 2 * frame && played < wall * speed + frame,
               qPrintable(QString("%1 s played, the frame chosen between %2 and %3 s of wall time at %4x")
                              .arg(played).arg(before).arg(wall).arg(speed)));
      QVERIFY(t->rate_label()->text().isEmpty());  // cleared when stopped
    }
    // While playing, the rate achieved is shown.
    QTest::mouseClick(t->play_button(), Qt::LeftButton);
    QTRY_VERIFY(t->rate_label()->text().startsWith("drawn "));
    QVERIFY(t->achieved_fps() > 0);
    QTest::mouseClick(t->play_button(), Qt::LeftButton);
  }

  void ctrl_click_adds_a_handhold_on_the_plane_shown_while_the_mouse_moves() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    QCOMPARE(vp->selected(), HandholdId{-1});
    // Near a path handhold on screen, with nothing selected.
    const HandholdId near = middle_of_path(w);
    const QPoint at = vp->screen_position(near) + QPoint(25, -20);
    send_mouse(vp, QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::ControlModifier);
    QVERIFY(vp->add_preview());  // drawn while Ctrl is held and the mouse moves
    const Vec3 shown = *vp->add_preview();
    send_mouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton, Qt::ControlModifier);
    send_mouse(vp, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton, Qt::ControlModifier);
    const HandholdId added = vp->selected();
    QVERIFY(added >= 0 && added != near);
    const Vec3 p = w.document()->scene().handhold(added).position;
    QVERIFY(glm::length(p - shown) < 1e-9);  // where the preview showed it
    // On the plane through the nearest path handhold, facing the camera.
    double dir[3];
    vp->renderWindow()->GetRenderers()->GetFirstRenderer()->GetActiveCamera()->GetDirectionOfProjection(dir);
    const Vec3 n{dir[0], dir[1], dir[2]};
    QVERIFY2(std::abs(glm::dot(p - w.document()->scene().handhold(near).position, n)) < 1e-6,
             qPrintable(QString("%1 m off the plane").arg(glm::dot(p - w.document()->scene().handhold(near).position, n))));
    const QPoint now = vp->screen_position(added);
    QVERIFY(std::abs(now.x() - at.x()) <= 1 && std::abs(now.y() - at.y()) <= 1);
    QVERIFY(!vp->add_preview());
    // Without Ctrl the preview goes.
    send_mouse(vp, QEvent::MouseMove, at + QPoint(5, 5), Qt::NoButton, Qt::NoButton, Qt::ControlModifier);
    QVERIFY(vp->add_preview());
    send_mouse(vp, QEvent::MouseMove, at + QPoint(9, 9), Qt::NoButton, Qt::NoButton);
    QVERIFY(!vp->add_preview());
  }

  void every_control_has_a_tooltip_and_parameters_have_units() {
    MainWindow w;
    w.show();
    QVERIFY(w.open_file(kDefault));
    QStringList missing;
    for (QWidget* c : w.findChildren<QWidget*>()) {
      const bool control = qobject_cast<QAbstractSpinBox*>(c) || qobject_cast<QComboBox*>(c) || qobject_cast<QAbstractButton*>(c) ||
                           qobject_cast<QSlider*>(c) || qobject_cast<QLineEdit*>(c);
      if (!control || qobject_cast<QLineEdit*>(c->parentWidget()) || qobject_cast<QAbstractSpinBox*>(c->parentWidget())) continue;
      if (c->inherits("QDockWidgetTitleButton") || c->inherits("QToolButton") || c->inherits("QTableCornerButton")) continue;  // Qt's own
      if (c->toolTip().isEmpty()) missing << (c->objectName().isEmpty() ? c->metaObject()->className() : c->objectName());
    }
    QVERIFY2(missing.isEmpty(), qPrintable("no tooltip: " + missing.join(", ")));
    const QStringList units = {"gibbon_arm_length:m", "gibbon_mass:kg", "physics_body_spring:1/s²", "physics_hand_damping:1/s",
                               "physics_bias:g", "physics_arrival_speed:m/s"};
    for (const QString& u : units) {
      auto* b = w.findChild<QDoubleSpinBox*>(u.section(':', 0, 0));
      QVERIFY(b);
      QVERIFY2(b->suffix().trimmed() == u.section(':', 1) && b->toolTip().contains(u.section(':', 1)), qPrintable(u));
    }
  }

  void help_shortcuts_lists_every_key_and_the_mouse() {
    MainWindow w;
    w.show();
    w.action("shortcuts")->trigger();
    QCOMPARE(w.shortcuts_shown(), static_cast<int>(editor::shortcut_table().size()));
    QStringList keys;
    for (const auto& [k, what] : editor::shortcut_table()) keys << k;
    const QString all = keys.join(" | ");
    for (const char* k : {"H", "E", "G", "F, numpad .", "Ctrl+Shift+Z, Ctrl+Y", "Delete", "Space", "Ctrl + left click",
                          "Left drag empty space", "Right drag / wheel", "Ctrl+B"})
      QVERIFY2(all.contains(k), k);
    // Every shortcut of a menu action is in the table.
    for (QAction* a : w.findChildren<QAction*>())
      for (const QKeySequence& s : a->shortcuts()) {
        const QString text = s.toString();
        bool found = false;
        for (const QString& k : keys) found = found || k.contains(text) || (text == "Ctrl+1" && k.contains("Ctrl+1 ..."));
        if (QString("Ctrl+2 Ctrl+3 Ctrl+4 Ctrl+5 Ctrl+Shift+S Ctrl+N Ctrl+O Ctrl+S").split(' ').contains(text)) found = true;
        if (text == "Del") found = all.contains("Delete");
        if (text == "Esc") found = all.contains("Esc");
        if (text == "F1") found = all.contains("F1");
        if (text.endsWith(".")) found = all.contains("numpad .");
        QVERIFY2(found, qPrintable(a->objectName() + ": " + text));
      }
  }

  void import_geometry_draws_the_mesh_and_blocks_the_swings_through_it() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTemporaryDir dir;
    QVERIFY(QFile::copy(kDefault, dir.filePath("scene.json")));
    QVERIFY(w.open_file(dir.filePath("scene.json")));
    QVERIFY(w.document()->plan().ok());
    // A post 0.3 m across under the middle of the path's third swing, from the ground to above the holds.
    const Path first = *w.document()->plan().path;
    const Scene& s = w.document()->scene();
    const Vec3 a = s.handhold(first.handholds[2]).position, b = s.handhold(first.handholds[3]).position;
    const Vec3 c = 0.5 * (a + b);
    {
      QFile obj(dir.filePath("post.obj"));
      QVERIFY(obj.open(QIODevice::WriteOnly));
      QTextStream out(&obj);
      for (int i = 0; i < 8; ++i)
        out << "v " << c.x + (i & 1 ? 0.15 : -0.15) << " " << c.y + (i & 2 ? 0.15 : -0.15) << " " << (i & 4 ? c.z + 3 : 0.0) << "\n";
      for (const char* f : {"1 3 2", "2 3 4", "5 6 7", "6 8 7", "1 2 5", "2 6 5", "3 7 4", "4 7 8", "1 5 3", "3 5 7", "2 4 6", "4 8 6"})
        out << "f " << f << "\n";
    }
    // File > Import Geometry..., the file picked in its dialog.
    bool picked = false;
    QTimer poll;  // until the dialog shows (a slow machine takes a while to list the folder)
    connect(&poll, &QTimer::timeout, [&] {
      auto* dlg = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      if (!dlg || dlg->objectName() != "import_geometry_dialog") return;
      poll.stop();
      // The dialog offers the mesh formats; the file itself is given below as its Open would (a
      // file dialog's own selection lags behind its folder listing under load).
      picked = dlg->nameFilters().join(" ").contains("*.obj") && dlg->fileMode() == QFileDialog::ExistingFile;
      dlg->reject();
    });
    poll.start(50);
    QTimer::singleShot(30000, [&] {  // never hang the suite
      if (auto* dlg = qobject_cast<QFileDialog*>(QApplication::activeModalWidget())) dlg->reject();
    });
    w.action("import_geometry")->trigger();
    QVERIFY(picked);
    QVERIFY(w.document()->scene().geometry.empty());  // cancelled: nothing imported
    QVERIFY(w.import_geometry(dir.filePath("post.obj")));
    QTRY_VERIFY(!w.document()->geometry().empty());
    QCOMPARE(w.document()->geometry().triangle_count(), std::size_t{12});
    QCOMPARE(QString::fromStdString(w.document()->scene().geometry.at(0).path), QString("post.obj"));  // beside the scene
    const auto blocked = w.document()->blocked_swings();
    QVERIFY(!blocked.empty());
    QVERIFY(w.last_message().contains("blocks"));
    // The new path takes no blocked swing, and the one through the post is blocked.
    auto is_blocked = [&](HandholdId x, HandholdId y) {
      for (const BlockedSwing& bs : blocked)
        if (bs.a == std::min(x, y) && bs.b == std::max(x, y)) return true;
      return false;
    };
    QVERIFY(is_blocked(first.handholds[2], first.handholds[3]));
    if (w.document()->plan().ok()) {
      const Path& p = *w.document()->plan().path;
      for (std::size_t i = 0; i + 1 < p.handholds.size(); ++i) QVERIFY(!is_blocked(p.handholds[i], p.handholds[i + 1]));
    }
    // View > Geometry: translucent, hidden, solid; blocked swings on and off.
    auto* vp = w.viewport();
    QCOMPARE(vp->mesh_style(), view::SceneView::MeshStyle::Solid);
    w.action("geometry_translucent")->trigger();
    QCOMPARE(vp->mesh_style(), view::SceneView::MeshStyle::Translucent);
    QVERIFY(w.action("geometry_translucent")->isChecked() && !w.action("geometry_solid")->isChecked());
    w.action("geometry_hidden")->trigger();
    QCOMPARE(vp->mesh_style(), view::SceneView::MeshStyle::Hidden);
    QVERIFY(!vp->blocked_swings_shown());
    w.action("blocked_swings")->trigger();
    QVERIFY(vp->blocked_swings_shown());
    // Saved and opened again, the scene keeps its mesh; undo takes the import back.
    QVERIFY(w.save_file(dir.filePath("with_post.json")));
    MainWindow again;
    QVERIFY(again.open_file(dir.filePath("with_post.json")));
    QCOMPARE(again.document()->geometry().triangle_count(), std::size_t{12});
    QCOMPARE(again.document()->blocked_swings().size(), blocked.size());
    w.action("undo")->trigger();
    QTRY_VERIFY(w.document()->geometry().empty());
    QVERIFY(w.document()->blocked_swings().empty());
    QCOMPARE(w.document()->plan().path->handholds, first.handholds);
    // A file that is not a mesh is refused; nothing changes.
    QVERIFY(!w.import_geometry(dir.filePath("scene.json")));
    QVERIFY(w.document()->scene().geometry.empty());
  }

  void opening_a_forest_plans_it_on_a_worker_and_shows_what_the_document_would() {
    // The reference: the document's own load, its meshes, graph and clear plan made on this thread.
    editor::Document reference;
    reference.load(kForest);
    QVERIFY(reference.plan().ok());
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // The window keeps being served while the file opens: a timer on this thread ticks meanwhile.
    int ticks = 0;
    QTimer tick;
    connect(&tick, &QTimer::timeout, [&] { ++ticks; });
    tick.start(10);
    const std::size_t hits_before = w.document()->memo_hits();
    QVERIFY(w.open_file(kForest));
    tick.stop();
    QVERIFY2(ticks >= 5, qPrintable(QString("%1 ticks while the forest opened").arg(ticks)));
    const editor::Document& d = *w.document();
    QVERIFY(!d.geometry().empty());
    QVERIFY(!d.modified());
    QVERIFY(w.windowTitle().startsWith("forest.json"));
    QVERIFY(d.plan().ok());
    QCOMPARE(d.plan().path->handholds, reference.plan().path->handholds);
    QCOMPARE(d.blocked_swings().size(), reference.blocked_swings().size());
    // The GUI thread solved none of the path's swings: each one came from those the worker solved.
    const std::size_t swings = d.plan().path->swing_count();
    QVERIFY(swings >= 3);
    QCOMPARE(d.memo_hits() - hits_before, swings);
    // And the animation is the document's own, frame for frame.
    QCOMPARE(d.animation().frames.size(), reference.animation().frames.size());
    const double worst = worst_joint_gap(d.animation(), reference.animation());
    QVERIFY2(worst < 1e-12, qPrintable(QString("frames differ by %1 m").arg(worst)));
  }

  void a_settings_edit_on_a_forest_clears_its_path_on_a_worker_and_settles_on_the_documents_plan() {
    // The reference: the same edit on a document whose rounds all run on this thread.
    editor::Document reference;
    reference.load(kForest);
    reference.set_fps(60);
    QVERIFY(!reference.busy());
    QVERIFY(reference.plan().ok());
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kForest));
    editor::Document& d = *w.document();
    QSignalSpy settled(&d, &editor::Document::settled);
    // A new frame rate drops the solver's blocks: the path's first round meets the mesh, is shown
    // at once, and the rounds that clear it go on on the worker.
    d.set_fps(60);
    QVERIFY(d.busy());
    QVERIFY(d.has_animation());
    QVERIFY(w.findChild<QLabel*>("plan_status")->text().contains("clearing the path of the mesh"));
    int ticks = 0;
    QTimer tick;
    connect(&tick, &QTimer::timeout, [&] { ++ticks; });
    tick.start(10);
    QVERIFY(settled.wait(300000));
    tick.stop();
    QVERIFY(!d.busy());
    QVERIFY2(ticks >= 5, qPrintable(QString("%1 ticks while the worker cleared the path").arg(ticks)));
    QVERIFY(!w.findChild<QLabel*>("plan_status")->text().contains("clearing"));
    QVERIFY(d.plan().ok());
    QCOMPARE(d.plan().path->handholds, reference.plan().path->handholds);
    QCOMPARE(d.blocked_swings().size(), reference.blocked_swings().size());
    QCOMPARE(d.animation().frames.size(), reference.animation().frames.size());
    const double worst = worst_joint_gap(d.animation(), reference.animation());
    QVERIFY2(worst < 1e-12, qPrintable(QString("frames differ by %1 m").arg(worst)));
    const MeshClearanceReport clear = mesh_clearance(d.animation(), d.geometry());
    QVERIFY2(clear.ok(), clear.summary().c_str());

    // An edit while the worker runs supersedes it: the document settles on the later edit's plan.
    reference.set_fps(120);
    d.set_fps(30);
    QVERIFY(d.busy());
    d.set_fps(120);
    QVERIFY(d.busy() || d.plan().ok());
    QTRY_VERIFY_WITH_TIMEOUT(!d.busy(), 300000);
    QCOMPARE(d.fps(), 120.0);
    QCOMPARE(d.plan().path->handholds, reference.plan().path->handholds);
    QCOMPARE(d.animation().frames.size(), reference.animation().frames.size());

    // An export waits for the clear path: what is written is what the document settles on.
    QTemporaryDir tmp;
    d.set_fps(60);
    QVERIFY(d.busy());
    w.export_to(tmp.path() + "/shot.csv");
    QVERIFY(!d.busy());
    QVERIFY(QFileInfo(tmp.path() + "/shot.csv").size() > 0);
    QCOMPARE(d.animation().fps, 60.0);
    const MeshClearanceReport exported = mesh_clearance(d.animation(), d.geometry());
    QVERIFY2(exported.ok(), exported.summary().c_str());
  }

  void cancelling_an_open_leaves_the_open_document_as_it_was() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    const Scene before = w.document()->scene();
    // Cancel as soon as the window is served again, before the worker's first swing is solved.
    QTimer::singleShot(0, &w, [&] {
      auto* progress = w.findChild<QProgressDialog*>("open_progress");
      QVERIFY(progress);
      auto* button = progress->findChild<QPushButton*>();
      QVERIFY(button && button->text() == "Cancel");
      button->click();
    });
    QVERIFY(!w.open_file(kForest));
    QVERIFY(w.last_message().contains("cancelled"));
    QVERIFY(w.document()->scene() == before);
    QVERIFY(w.document()->geometry().empty());
    QVERIFY(w.document()->plan().ok());
    QVERIFY(!w.windowTitle().startsWith("forest.json"));
    // The next open is not refused: nothing is left opening.
    QVERIFY(w.open_file(kForest));
    QVERIFY(!w.document()->geometry().empty());
  }

  void handholds_from_geometry_lie_on_the_mesh_and_undo_as_one_step() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kForest));
    QVERIFY(!w.document()->geometry().empty());
    const Scene before = w.document()->scene();
    const int steps = w.document()->undo_stack()->count();
    // Edit > Handholds from Geometry..., its dialog filled in and accepted.
    bool seen = false;
    QTimer poll;
    connect(&poll, &QTimer::timeout, [&] {
      auto* dlg = qobject_cast<QDialog*>(QApplication::activeModalWidget());
      if (!dlg || dlg->objectName() != "branch_holds_dialog") return;
      poll.stop();
      // The core's defaults: 0.5 m spacing, 1 to 15 cm across, seed 1.
      seen = std::abs(dlg->findChild<QDoubleSpinBox*>("branch_holds_spacing")->value() - 0.5) < 1e-9 &&
             std::abs(dlg->findChild<QDoubleSpinBox*>("branch_holds_min_diameter")->value() - 1.0) < 1e-9 &&
             std::abs(dlg->findChild<QDoubleSpinBox*>("branch_holds_max_diameter")->value() - 15.0) < 1e-9 &&
             dlg->findChild<QLabel*>("branch_holds_note")->text().contains("24,156 triangles");
      dlg->findChild<QDoubleSpinBox*>("branch_holds_spacing")->setValue(0.4);
      dlg->findChild<QSpinBox*>("branch_holds_seed")->setValue(7);
      dlg->findChild<QComboBox*>("branch_holds_mode")->setCurrentIndex(0);  // replace
      dlg->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->click();
    });
    poll.start(50);
    QTimer::singleShot(30000, [&] {  // never hang the suite
      if (auto* dlg = qobject_cast<QDialog*>(QApplication::activeModalWidget())) dlg->reject();
    });
    QSignalSpy done(&w, &MainWindow::branch_holds_finished);
    w.action("handholds_from_geometry")->trigger();
    QVERIFY(seen);
    QVERIFY(w.branch_holds_running());  // off the GUI thread: the trigger returned before the result
    QVERIFY(done.wait(120000));
    QCOMPARE(done.at(0).at(0).toBool(), true);
    const Scene s = w.document()->scene();
    const Geometry& mesh = w.document()->geometry();
    QVERIFY2(s.handholds.size() >= 40, qPrintable(QString("%1 handholds").arg(s.handholds.size())));
    QVERIFY(s.handholds != before.handholds);
    double worst = 0;
    for (const Handhold& h : s.handholds) {
      worst = std::max(worst, mesh.distance(h.position));
      QVERIFY(h.direction && std::abs(glm::length(*h.direction) - 1.0) < 1e-9);
      QVERIFY(h.branch.has_value());
      QVERIFY(h.radius >= 0.005 - 1e-12 && h.radius <= 0.075 + 1e-12);  // within the grasp range asked
    }
    QVERIFY2(worst < 1e-3, qPrintable(QString("a handhold %1 m from the mesh").arg(worst)));
    QVERIFY(w.document()->branches_known());
    QCOMPARE(w.document()->undo_stack()->count(), steps + 1);  // one undoable edit
    QVERIFY(w.last_message().contains("Placed"));
    // Undo takes every one of them back.
    w.action("undo")->trigger();
    QVERIFY(w.document()->scene().handholds == before.handholds);
    QCOMPARE(w.document()->scene().start, before.start);
    QCOMPARE(w.document()->scene().goal, before.goal);
    w.action("redo")->trigger();
    QVERIFY(w.document()->scene().handholds == s.handholds);
    // Add: beside the scene's, new ids, start and goal kept; the branches known, so no flow runs.
    const Scene replaced = w.document()->scene();
    editor::BranchHoldsRequest add;
    add.replace = false;
    add.sampling.seed = 8;
    w.handholds_from_geometry(add);
    QVERIFY(done.wait(60000));
    QCOMPARE(done.at(1).at(0).toBool(), true);
    const Scene& both = w.document()->scene();
    QVERIFY(both.handholds.size() > replaced.handholds.size());
    QCOMPARE(both.start, replaced.start);
    QCOMPARE(both.goal, replaced.goal);
    for (std::size_t i = 0; i < replaced.handholds.size(); ++i) QVERIFY(both.handholds[i] == replaced.handholds[i]);
    for (std::size_t i = replaced.handholds.size(); i < both.handholds.size(); ++i) {
      QVERIFY(mesh.distance(both.handholds[i].position) < 1e-3);
      for (const Handhold& k : replaced.handholds) QVERIFY(glm::length(k.position - both.handholds[i].position) >= 0.15);
    }
    // From the Python console: the same placement, one undo step.
    w.action("undo")->trigger();
    const std::size_t kept = w.document()->scene().handholds.size();
    bool ok = false;
    const QString out = w.console()->run("print(doc.handholds_from_geometry(spacing=0.4, seed=7))", &ok);
    QVERIFY2(ok, qPrintable(out));
    QCOMPARE(out.trimmed().toULongLong(), static_cast<qulonglong>(s.handholds.size()));  // as the dialog's run
    QCOMPARE(kept, replaced.handholds.size());
    QVERIFY(w.document()->scene().handholds == s.handholds);  // the same branches, spacing and seed
    w.action("undo")->trigger();
    QCOMPARE(w.document()->scene().handholds.size(), kept);
    // Without a mesh the dialog says to import one; nothing changes.
    MainWindow plain;
    QVERIFY(plain.open_file(kDefault));
    const int n = static_cast<int>(plain.document()->scene().handholds.size());
    plain.action("handholds_from_geometry")->trigger();
    QVERIFY(plain.last_message().contains("Import Geometry"));
    QCOMPARE(static_cast<int>(plain.document()->scene().handholds.size()), n);
  }

  void the_replan_after_handholds_from_geometry_runs_off_the_gui_thread_and_its_plan_clears_the_mesh() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kForest));
    // With a mesh the document's plan is a clear plan: the path as its solver animates it keeps
    // the body sphere, the rig and the arms (but the hands and the forearm beside them) outside.
    const Geometry& mesh = w.document()->geometry();
    QVERIFY(w.document()->plan().ok());
    const MeshClearanceReport opened = mesh_clearance(w.document()->animation(), mesh);
    QVERIFY2(opened.ok() && opened.total.arm_penetrations == 0, opened.summary().c_str());
    // Add handholds every 0.25 m of branch beside the scene's: the new scene's obstacle-aware graph
    // (some 400 holds; 8.3 s on the GUI thread before) and its clear plan are built on the worker.
    // The GUI thread's longest stall while it runs is what the user sees as a freeze.
    QElapsedTimer clock;
    qint64 last = 0, worst = 0;
    QTimer tick;
    connect(&tick, &QTimer::timeout, [&] {
      const qint64 t = clock.elapsed();
      worst = std::max(worst, t - last);
      last = t;
    });
    editor::BranchHoldsRequest add;
    add.replace = false;
    add.sampling.spacing = 0.25;
    add.sampling.seed = 8;
    QSignalSpy done(&w, &MainWindow::branch_holds_finished);
    const std::size_t hits_before = w.document()->memo_hits();
    clock.start();
    tick.start(10);
    w.handholds_from_geometry(add);
    QVERIFY(done.wait(300000));
    QTest::qWait(50);  // the finish's own work on the GUI thread is measured too
    tick.stop();
    const qint64 total = clock.elapsed();
    QCOMPARE(done.at(0).at(0).toBool(), true);
    const Scene& s = w.document()->scene();
    QVERIFY2(s.handholds.size() >= 300, qPrintable(QString("%1 handholds").arg(s.handholds.size())));
    qInfo("Handholds from Geometry, Add (%zu holds): %lld ms in all, the GUI thread's longest stall %lld ms",
          s.handholds.size(), static_cast<long long>(total), static_cast<long long>(worst));
    QVERIFY(w.document()->plan().ok());
    // The GUI thread solved none of the path's swings: its animation took every one from the
    // swings the worker solved for the clear plan (a re-solve there was a 1.8 s freeze at 531 holds).
    const std::size_t swings = w.document()->plan().path->swing_count();
    QVERIFY(swings >= 3);
    QCOMPARE(w.document()->memo_hits() - hits_before, swings);
    // And the GUI thread was free for most of the job: its longest stall a small part of the whole
    // (relative, so that a loaded machine slows both alike).
    QVERIFY2(worst * 4 < total, qPrintable(QString("the GUI thread stalled %1 ms (of %2 ms)").arg(worst).arg(total)));
    const MeshClearanceReport added = mesh_clearance(w.document()->animation(), mesh);
    QVERIFY2(added.ok() && added.total.arm_penetrations == 0, added.summary().c_str());
    // The plan took the worker's graph: its blocks are there.
    QVERIFY(!w.document()->blocked_swings().empty());
  }

  void cancelled_handholds_from_geometry_leave_the_scene_unchanged() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kForest));
    const Scene before = w.document()->scene();
    QVERIFY(!w.document()->branches_known());
    QSignalSpy done(&w, &MainWindow::branch_holds_finished);
    w.handholds_from_geometry({});
    auto* progress = w.findChild<QProgressDialog*>("branch_holds_progress");
    QVERIFY(progress);
    QTest::qWait(30);  // the flow under way (it takes about 0.6 s)
    QVERIFY(w.branch_holds_running());
    auto* cancel = progress->findChild<QPushButton*>();
    QVERIFY(cancel && cancel->text().contains("Cancel"));
    cancel->click();
    QVERIFY(done.wait(60000));
    QCOMPARE(done.at(0).at(0).toBool(), false);
    QVERIFY(w.document()->scene() == before);
    QVERIFY(!w.document()->modified());
    QCOMPARE(w.document()->undo_stack()->count(), 0);
    QVERIFY(!w.document()->branches_known());  // stopped inside the flow, not after it
    QVERIFY(w.last_message().contains("cancelled"));
    QVERIFY(!w.branch_holds_running());
    QVERIFY(!w.findChild<QProgressDialog*>("branch_holds_progress"));
    // The Python console's Stop interrupts the flow too: KeyboardInterrupt, nothing placed.
    QSignalSpy ended(w.console(), &editor::PythonConsole::finished);
    QVERIFY(w.console()->start("n = doc.handholds_from_geometry()"));
    QTest::qWait(30);
    w.console()->interrupt();
    QVERIFY(ended.wait(60000));
    QCOMPARE(ended.at(0).at(0).toBool(), false);
    QVERIFY2(ended.at(0).at(1).toString().contains("KeyboardInterrupt"), qPrintable(ended.at(0).at(1).toString()));
    QVERIFY(w.document()->scene() == before);
    QVERIFY(!w.document()->branches_known());
  }

  void a_drag_with_snap_to_branches_ends_on_the_branch() {
    QSettings("brachiate", "editor").setValue("snap_to_branches", false);  // as a first start (a failed run may have left it on)
    MainWindow w;
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kForest));
    const Geometry& mesh = w.document()->geometry();
    auto* vp = w.viewport();
    QVERIFY(!vp->branch_snap());
    // A handhold on screen, away from the others (so the press picks it).
    HandholdId id = -1;
    QPoint at;
    for (const Handhold& h : w.document()->scene().handholds) {
      const QPoint q = vp->screen_position(h.id);
      if (q.x() < 100 || q.y() < 100 || q.x() > vp->width() - 100 || q.y() > vp->height() - 100) continue;
      if (vp->pick(q) != h.id) continue;
      id = h.id, at = q;
      break;
    }
    QVERIFY(id >= 0);
    const Handhold start = w.document()->scene().handhold(id);
    QVERIFY(mesh.distance(start.position) < 1e-6);  // the bundled scene's holds are on the bark
    auto drag = [&](QPoint by) {
      const QPoint from = vp->screen_position(id);
      send_mouse(vp, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
      for (int i = 1; i <= 4; ++i) send_mouse(vp, QEvent::MouseMove, from + by * i / 4, Qt::NoButton, Qt::LeftButton);
      send_mouse(vp, QEvent::MouseButtonRelease, from + by, Qt::LeftButton, Qt::NoButton);
    };
    // Snapping off: the drag leaves the bark (the view plane is not the branch's).
    drag(QPoint(40, -20));
    const double off = mesh.distance(w.document()->scene().handhold(id).position);
    QVERIFY2(off > 0.01, qPrintable(QString("%1 m").arg(off)));
    w.action("undo")->trigger();
    QVERIFY(w.document()->scene().handhold(id) == start);
    // Snapping on: persisted, the mesh's branches found in the background.
    w.action("snap_to_branches")->trigger();
    QVERIFY(vp->branch_snap());
    QVERIFY(QSettings("brachiate", "editor").value("snap_to_branches").toBool());
    QTRY_VERIFY_WITH_TIMEOUT(w.document()->branches_known(), 60000);
    QVERIFY(w.last_message().contains("branches found"));
    const int steps = w.document()->undo_stack()->index();
    drag(QPoint(40, -20));
    const Handhold snapped = w.document()->scene().handhold(id);
    QVERIFY2(mesh.distance(snapped.position) < 1e-3, qPrintable(QString("%1 m").arg(mesh.distance(snapped.position))));
    QVERIFY(glm::length(snapped.position - start.position) > 0.01);  // it moved
    QVERIFY(snapped.direction && std::abs(glm::length(*snapped.direction) - 1.0) < 1e-9);
    QVERIFY(snapped.branch.has_value());
    // The direction and radius are those of the skeleton's branch the hold went onto.
    const auto& branches = w.document()->branches();
    const auto b = std::find_if(branches.begin(), branches.end(), [&](const Branch& x) { return x.id == *snapped.branch; });
    QVERIFY(b != branches.end());
    const auto [lo, hi] = std::minmax_element(b->radii.begin(), b->radii.end());
    QVERIFY(snapped.radius >= *lo - 1e-12 && snapped.radius <= *hi + 1e-12);
    QCOMPARE(w.document()->undo_stack()->index(), steps + 1);  // the drag is one step
    w.action("undo")->trigger();
    QVERIFY(w.document()->scene().handhold(id) == start);  // position, radius, branch, direction
    // A second window reads the setting; switching it off is remembered too.
    {
      MainWindow again;
      QVERIFY(again.viewport()->branch_snap());
      again.action("snap_to_branches")->trigger();
    }
    QVERIFY(!QSettings("brachiate", "editor").value("snap_to_branches").toBool());
    MainWindow third;
    QVERIFY(!third.viewport()->branch_snap());
  }

  void the_smaller_things() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // No document: nothing to edit, so no field is enabled (and no error dialogs).
    QVERIFY(!w.parameters()->widget()->isEnabled());
    QVERIFY(!w.coordinate(0)->isEnabled());
    QVERIFY(w.windowTitle().startsWith("untitled"));
    QVERIFY(w.open_file(kDefault));
    QVERIFY(w.parameters()->widget()->isEnabled());
    // Reach edges draw at once, not at the next edit.
    const int builds = w.viewport()->reach_edge_builds();
    w.action("reach_edges")->trigger();
    QCOMPARE(w.viewport()->reach_edge_builds(), builds + 1);
    // The Swings dock shows five rows at least.
    QTableWidget* t = w.swings_table();
    QVERIFY2(t->viewport()->height() >= 5 * t->rowHeight(0),
             qPrintable(QString("%1 px for rows of %2 px").arg(t->viewport()->height()).arg(t->rowHeight(0))));
    // The quality column waits for the core's report.
    QCOMPARE(t->horizontalHeaderItem(editor::SwingsDock::Quality)->text(), QString("quality"));
    // Setting the weight of the selected swings is a plain button (no dialog), undoable.
    auto* dock = w.swings();
    t->selectRow(2);
    dock->weight_of_selected()->setValue(0.4);
    QTest::mouseClick(dock->apply_weight(), Qt::LeftButton);
    QCOMPARE(w.document()->weight(2), 0.4);
    QCOMPARE(w.document()->weight(1), 0.0);
    QVERIFY(!dock->apply_weight()->text().endsWith("..."));
  }

  void help_and_version_answer_without_a_window() {
    // As a command-line tool answers: printed, exit 0, no display needed (none is given).
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove("DISPLAY");
    env.remove("QT_QPA_PLATFORM");
    for (const QString& arg : {QString("--help"), QString("--version")}) {
      QProcess p;
      p.setProcessEnvironment(env);
      p.start(BRACHIATE_EDITOR_EXE, {arg});
      QVERIFY(p.waitForFinished(10000));
      QCOMPARE(p.exitStatus(), QProcess::NormalExit);
      QCOMPARE(p.exitCode(), 0);
      const QString out = QString::fromUtf8(p.readAllStandardOutput());
      QVERIFY2(arg == "--help" ? out.startsWith("usage: brachiate-editor") : out.startsWith("brachiate-editor "),
               qPrintable(out + QString::fromUtf8(p.readAllStandardError())));
    }
  }

  void a_selected_start_or_goal_keeps_its_colour() {
    MainWindow w;
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    auto green = [](const QColor& c) { return c.green() > c.red() + 40 && c.green() > c.blue() + 40; };
    auto red = [](const QColor& c) { return c.red() > c.green() + 60 && c.red() > c.blue() + 60; };
    auto cyan = [](const QColor& c) { return c.blue() > 180 && c.green() > 150 && c.red() < 120; };
    const Scene& s = w.document()->scene();
    for (auto [id, colour] : {std::pair{s.start, std::function<bool(const QColor&)>(green)},
                              std::pair{s.goal, std::function<bool(const QColor&)>(red)}}) {
      vp->select(-1);
      const QPoint at = vp->screen_position(id);
      const int plain = count_pixels(grab_viewport(w), at, 4, colour);
      QVERIFY2(plain >= 9, qPrintable(QString("%1 marker pixels unselected").arg(plain)));
      // Selected by a click, as an artist selects it: the marker keeps its colour inside the ring.
      QTest::mouseClick(vp->embeddedOpenGLWindow(), Qt::LeftButton, Qt::NoModifier, at);
      QTRY_COMPARE(vp->selected(), id);
      const QImage img = grab_viewport(w);
      const int selected = count_pixels(img, at, 4, colour);
      QVERIFY2(selected >= plain * 8 / 10, qPrintable(QString("%1 of %2 marker pixels left").arg(selected).arg(plain)));
      QVERIFY(count_pixels(img, at, 16, cyan) > 20);  // and the ring is round it
    }
  }

  void the_path_shows_among_10000_handholds_at_frame_all() {
    // The drag bench's forest: 40 x 76 m, about 10,000 handholds.
    SamplingParams p;
    p.box = {{0, 0, 3}, {40, 76, 6}};
    p.cell_size = 0.9;
    p.empty_probability = 0.1;
    p.seed = 5;
    const RegenerateResult r = sample_until_path(p, {}, 20);
    QVERIFY(r.ok() && r.scene.handholds.size() > 9000);
    MainWindow w;
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.document()->set_scene(r.scene);
    auto* vp = w.viewport();
    const QImage img = grab_viewport(w);
    // Every handhold is a few pixels at most here: drawn as a point, not a shaded sphere.
    const auto all = vp->holds_drawn();
    QCOMPARE(all.points + all.spheres + all.culled, r.scene.handholds.size());
    QVERIFY2(all.spheres < 50, qPrintable(QString("%1 spheres").arg(all.spheres)));
    // The path is a line of a few pixels whatever the distance, with its start and goal.
    auto amber = [](const QColor& c) { return c.red() > 200 && c.green() > 130 && c.green() < 210 && c.blue() < 90; };
    const int path_px = count_pixels(img, QPoint(img.width() / 2, img.height() / 2), std::max(img.width(), img.height()), amber);
    QVERIFY2(path_px > 800, qPrintable(QString("%1 path pixels").arg(path_px)));
    const QPoint start = vp->screen_position(r.scene.start), goal = vp->screen_position(r.scene.goal);
    QVERIFY(count_pixels(img, start, 4, [](const QColor& c) { return c.green() > c.red() + 40 && c.green() > c.blue() + 40; }) >= 9);
    QVERIFY(count_pixels(img, goal, 4, [](const QColor& c) { return c.red() > c.green() + 60 && c.red() > c.blue() + 60; }) >= 9);
    // Framed on a handhold: the near ones are spheres, those out of view are not drawn, and a
    // handhold drawn as a point is picked as before.
    const HandholdId id = middle_of_path(w);
    vp->select(id);
    vp->frame_selected();
    vp->renderWindow()->Render();
    const auto near = vp->holds_drawn();
    QVERIFY2(near.spheres > 20 && near.culled > r.scene.handholds.size() / 2,
             qPrintable(QString("%1 spheres, %2 points, %3 culled").arg(near.spheres).arg(near.points).arg(near.culled)));
    vp->set_camera(view::Camera::FrameAll);
    QCOMPARE(vp->pick(vp->screen_position(id), 1.0), id);
  }

  void generate_handholds_fits_its_title_and_keeps_the_seed() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    QSignalSpy generated(&w, &MainWindow::generated);
    bool seen = false;
    int width = 0, title = 0;
    // Polled until the dialog is up (a single shot at 200 ms missed it on a loaded machine).
    QTimer poll;
    connect(&poll, &QTimer::timeout, [&] {
      // By name among the window's children: a modal widget an earlier test left open would be
      // the active one.
      auto* dlg = w.findChild<QDialog*>("generate_dialog");
      if (!dlg || !dlg->isVisible()) return;
      poll.stop();
      seen = true;
      width = dlg->width();
      title = QFontMetrics(dlg->font()).horizontalAdvance(dlg->windowTitle());
      dlg->findChild<QDoubleSpinBox*>("generate_length")->setValue(8);
      dlg->findChild<QDoubleSpinBox*>("generate_width")->setValue(3);
      auto* seed = dlg->findChild<QSpinBox*>("generate_seed");
      seed->setValue(1);
      QCOMPARE(seed->value(), 1);
      QTest::mouseClick(dlg->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok), Qt::LeftButton);
    });
    poll.start(50);
    w.action("generate")->trigger();  // File > Generate Handholds...
    poll.stop();
    QVERIFY(seen);
    QVERIFY2(width >= title + 200, qPrintable(QString("%1 px wide for a %2 px title").arg(width).arg(title)));
    QTRY_COMPARE_WITH_TIMEOUT(generated.count(), 1, 30000);
    // Seed 1 is used, or the message says why another one was.
    const QString m = w.last_message();
    QVERIFY2(m.contains("with seed 1") || m.contains("seed 1 gave no path"), qPrintable(m));
    QVERIFY(w.document()->undo_stack()->undoText().contains("seed"));
  }

  void keys_go_to_the_view_under_the_mouse() {
    MainWindow w;
    QVERIFY(show_active(w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    const HandholdId id = middle_of_path(w);
    vp->select(id);
    const std::size_t n = w.document()->scene().handholds.size();
    QDoubleSpinBox* x = w.coordinate(0);
    QTest::mouseClick(x, Qt::LeftButton);
    QTRY_VERIFY(x->hasFocus());
    // The mouse comes over the view (no click): Delete deletes the handhold.
    QCursor::setPos(vp->mapToGlobal(QPoint(vp->width() / 2, vp->height() / 2)));  // the pointer itself
    QTRY_VERIFY(vp->hasFocus());
    QTest::keyClick(QApplication::focusWidget(), Qt::Key_Delete);
    QTRY_COMPARE(w.document()->scene().handholds.size(), n - 1);
    // Typing in the console is not taken away by the mouse passing over the view.
    w.console()->input()->setFocus();
    QTRY_VERIFY(w.console()->input()->hasFocus());
    QCursor::setPos(w.mapToGlobal(QPoint(w.width() - 5, w.height() - 5)));
    QTest::qWait(50);
    QCursor::setPos(vp->mapToGlobal(QPoint(vp->width() / 3, vp->height() / 3)));
    QTest::qWait(150);
    QVERIFY(w.console()->input()->hasFocus());
  }

  void ctrl_click_adds_on_the_plane_through_the_selected_handhold() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.open_file(kDefault));
    auto* vp = w.viewport();
    const HandholdId sel = middle_of_path(w);
    vp->select(sel);
    const Vec3 anchor = w.document()->scene().handhold(sel).position;
    // Far from the selected one on screen, near another path handhold: the selection decides.
    const Path& path = *w.document()->plan().path;
    const HandholdId other = path.handholds[1];
    const QPoint at = vp->screen_position(other) + QPoint(10, -10);
    send_mouse(vp, QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::ControlModifier);
    QVERIFY(vp->add_preview());
    send_mouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton, Qt::ControlModifier);
    send_mouse(vp, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton, Qt::ControlModifier);
    const HandholdId added = vp->selected();
    QVERIFY(added >= 0 && added != sel);
    double dir[3];
    vp->renderWindow()->GetRenderers()->GetFirstRenderer()->GetActiveCamera()->GetDirectionOfProjection(dir);
    const Vec3 p = w.document()->scene().handhold(added).position;
    QVERIFY(std::abs(glm::dot(p - anchor, Vec3{dir[0], dir[1], dir[2]})) < 1e-6);
    QVERIFY(std::abs(glm::dot(p - w.document()->scene().handhold(other).position, Vec3{dir[0], dir[1], dir[2]})) > 1e-3);
  }

  // ---- flight (issue 14): gaits and flight arcs.
  void the_gait_auto_flies_a_leap_drawn_as_its_arc_and_undoes() {
    MainWindow w;
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // Swing, swing, a 2.2 m leap (beyond two reaches of 0.75 m), swing.
    Scene s;
    const double xs[] = {0.0, 1.2, 2.3, 4.5, 5.7};
    for (int i = 0; i < 5; ++i) s.handholds.push_back({i, {xs[i], 0.0, 5.0}});
    s.start = 0;
    s.goal = 4;
    w.document()->set_scene(s);
    QVERIFY(!w.document()->plan().ok());  // continuous: no swing spans the gap
    auto* vp = w.viewport();
    QCOMPARE(vp->flight_arcs(), std::size_t{0});
    QComboBox* gait = w.parameters()->gait_box();
    QVERIFY(gait && !gait->toolTip().isEmpty());
    gait->setCurrentIndex(gait->findData("auto"));
    emit gait->activated(gait->currentIndex());
    QVERIFY(w.document()->plan().ok());
    QCOMPARE(w.document()->plan_gait(), Gait::Auto);
    const Animation& a = w.document()->animation();
    QVERIFY(complete(a));
    QCOMPARE(a.swings.size(), std::size_t{4});
    QCOMPARE(w.document()->gait(2), Gait::Ricochetal);
    QCOMPARE(w.document()->gait(1), Gait::Continuous);
    // The Swings dock's gait column says so.
    QTableWidget* t = w.swings_table();
    QCOMPARE(t->horizontalHeaderItem(editor::SwingsDock::Gait)->text(), QString("gait"));
    auto* g2 = qobject_cast<QComboBox*>(t->cellWidget(2, editor::SwingsDock::Gait));
    auto* g1 = qobject_cast<QComboBox*>(t->cellWidget(1, editor::SwingsDock::Gait));
    QVERIFY(g1 && g2);
    QCOMPARE(g2->currentData().toString(), QString("ricochetal"));
    QCOMPARE(g1->currentData().toString(), QString("continuous"));
    // One arc, the leap's parabola: from one reach of hold 2 to one reach of hold 3, under gravity.
    QCOMPARE(vp->flight_arcs(), std::size_t{1});
    const std::vector<Vec3>& arc = vp->flight_arc_points().front();
    QVERIFY(std::abs(glm::length(arc.front() - s.handholds[2].position) - 0.75) < 1e-6);
    QVERIFY(std::abs(glm::length(arc.back() - s.handholds[3].position) - 0.75) < 1e-6);
    // Drawn: the arc's highest point (off the holds' line and the body) is sky blue on screen.
    auto sky = [](const QColor& c) { return c.red() < 80 && c.blue() > 190 && c.blue() > c.green() + 50; };
    const Vec3 top = *std::max_element(arc.begin(), arc.end(), [](const Vec3& p, const Vec3& q) { return p.z < q.z; });
    QVERIFY(top.z > s.handholds[2].position.z - 0.75);
    const QImage with = grab_viewport(w);
    const QPoint at = vp->screen_position(top);
    const int drawn = count_pixels(with, at, 3, sky);
    QVERIFY2(drawn >= 6, qPrintable(QString("%1 arc pixels at (%2, %3)").arg(drawn).arg(at.x()).arg(at.y())));
    // Undo: continuous again, no path, nothing drawn there.
    w.action("undo")->trigger();
    QCOMPARE(w.document()->plan_gait(), Gait::Continuous);
    QVERIFY(!w.document()->plan().ok());
    QCOMPARE(vp->flight_arcs(), std::size_t{0});
    QCOMPARE(count_pixels(grab_viewport(w), at, 3, sky), 0);
    w.action("redo")->trigger();
    QCOMPARE(vp->flight_arcs(), std::size_t{1});
  }

  void a_swing_set_ricochetal_in_the_swings_dock_flies_saves_and_undoes() {
    MainWindow w;
    w.show();
    Scene s;
    const double xs[] = {0.0, 1.2, 2.5, 3.7};  // 1.3 m: within two reaches, flyable
    for (int i = 0; i < 4; ++i) s.handholds.push_back({i, {xs[i], 0.0, 5.0}});
    s.start = 0;
    s.goal = 3;
    w.document()->set_scene(s);
    QVERIFY(w.document()->plan().ok());
    QCOMPARE(w.document()->gait(1), Gait::Continuous);
    QCOMPARE(w.viewport()->flight_arcs(), std::size_t{0});
    auto* g = qobject_cast<QComboBox*>(w.swings_table()->cellWidget(1, editor::SwingsDock::Gait));
    QVERIFY(g);
    g->setCurrentIndex(g->findData("ricochetal"));
    emit g->activated(g->currentIndex());
    QCOMPARE(w.document()->gait(1), Gait::Ricochetal);
    QCOMPARE(w.document()->gait(0), Gait::Continuous);
    QVERIFY(w.document()->animation().swings[1].diagnostics.flight_time > 0.1);
    QVERIFY(complete(w.document()->animation()));
    QCOMPARE(w.viewport()->flight_arcs(), std::size_t{1});
    QCOMPARE(w.document()->settings().gaits.size(), std::size_t{3});
    // Saved and opened again: the swing still flies (scene format version 5).
    QTemporaryDir dir;
    const QString file = dir.path() + "/leap.json";
    w.document()->save(file);
    const SceneDocument back = load_scene_document(file.toStdString());
    QCOMPARE(back.plan.gaits.size(), std::size_t{3});
    QVERIFY(back.plan.gaits[1] == Gait::Ricochetal && back.plan.gaits[0] == Gait::Auto);
    MainWindow w2;
    QVERIFY(w2.open_file(file));
    QCOMPARE(w2.document()->gait(1), Gait::Ricochetal);
    QCOMPARE(qobject_cast<QComboBox*>(w2.swings_table()->cellWidget(1, editor::SwingsDock::Gait))->currentData().toString(),
             QString("ricochetal"));
    // One undo step, back to continuous.
    w.action("undo")->trigger();
    QCOMPARE(w.document()->gait(1), Gait::Continuous);
    QCOMPARE(w.viewport()->flight_arcs(), std::size_t{0});
    QCOMPARE(g->currentData().toString(), QString("continuous"));
    // The leap limit in the Parameters dock, with its unit, undoable.
    auto* leap = w.findChild<QDoubleSpinBox*>("gibbon_leap_limit");
    QVERIFY(leap && leap->suffix().trimmed() == "m");
    leap->setValue(2.5);
    emit leap->editingFinished();
    QCOMPARE(w.document()->scene().gibbon.leap_limit, 2.5);
    w.action("undo")->trigger();
    QCOMPARE(w.document()->scene().gibbon.leap_limit, GibbonParams{}.leap_limit);
  }
  // ---- end flight

  void main_window_screenshot_matches_its_baseline() {
    MainWindow w;
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // Opened from the same path on every machine: the status bar and the Messages dock show it.
    const QString fixed = QDir::tempPath() + "/brachiate-editor-screenshot/default.json";
    QDir().mkpath(QFileInfo(fixed).path());
    QFile::remove(fixed);
    QVERIFY(QFile::copy(kDefault, fixed));
    QVERIFY(w.open_file(fixed));
    w.set_time(3.2);
    // The swings and their quality come from the animation worker: on a loaded machine 0.5 s was
    // not enough and the Swings table was still empty in the shot.
    QTableWidget* table = w.swings()->table();
    QTRY_VERIFY_WITH_TIMEOUT(table->rowCount() > 0 && table->item(0, editor::SwingsDock::Quality) &&
                                 !table->item(0, editor::SwingsDock::Quality)->text().isEmpty(),
                             60000);
    // ---- flight (issue 14): and the cell widgets laid out in their cells (under load the gait
    // column's combo boxes were still at the table's corner in the shot, the rows unpainted).
    QTRY_VERIFY_WITH_TIMEOUT(table->cellWidget(0, editor::SwingsDock::Gait) &&
                                 std::abs(table->cellWidget(0, editor::SwingsDock::Gait)->x() -
                                          table->columnViewportPosition(editor::SwingsDock::Gait)) <= 2,
                             60000);
    // ---- end flight
    QTest::qWait(500);
    const QImage shot = w.screen()->grabWindow(w.winId()).toImage().convertToFormat(QImage::Format_RGB888);
    view::Image img;
    img.width = shot.width();
    img.height = shot.height();
    img.rgb.resize(static_cast<std::size_t>(img.width * img.height * 3));
    for (int y = 0; y < img.height; ++y)
      std::memcpy(&img.rgb[static_cast<std::size_t>(y * img.width * 3)], shot.constScanLine(y), static_cast<std::size_t>(img.width * 3));
    const QString baseline = QString(BRACHIATE_SOURCE_DIR) + "/tests/baselines/editor_main.png";
    if (qEnvironmentVariableIsSet("BRACHIATE_RESET_BASELINES") || !QFileInfo::exists(baseline)) {
      const bool missing = !QFileInfo::exists(baseline);
      img.save_png(baseline.toStdString());
      QVERIFY2(!missing, "no baseline tests/baselines/editor_main.png: wrote the screenshot there; check and commit it");
      return;
    }
    view::Image expected = view::Image::load_png(baseline.toStdString());
    // The status bar names the scene's absolute path, which differs from checkout to checkout:
    // both images are compared without their bottom 30 rows.
    for (view::Image* im : {&img, &expected}) {
      if (im->height > 30) {
        im->height -= 30;
        im->rgb.resize(static_cast<std::size_t>(im->width * im->height * 3));
      }
    }
    QCOMPARE(img.width, expected.width);
    QCOMPARE(img.height, expected.height);
    const auto c = view::compare(img, expected);
    if (c.error > 0.05) img.save_png((QDir::tempPath() + "/editor_main.actual.png").toStdString());
    QVERIFY2(c.error <= 0.05, qPrintable(QString("screenshot error %1").arg(c.error)));  // loose: fonts and widgets
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  QApplication app(argc, argv);
  // Settings of this run alone: test mode shares ~/.qttest among every test process of the user,
  // and two runs at once (CI beside a developer's) switched Snap to Branches under each other.
  QTemporaryDir settings;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings.path());
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings.path());
  EditorTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_editor.moc"
