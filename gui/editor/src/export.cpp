// File > Export: glTF, BVH, CSV, JSON, USD (through the embedded Python) and PNG at once; an MP4 on a
// worker thread.
#include <QCoreApplication>
#include <QFileInfo>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>
#include <brachiate/view.hpp>

#include "main_window.hpp"
#include "python_console.hpp"

namespace brachiate::editor {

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
  if (!wait_for_clear_plan("Export " + QFileInfo(file).fileName()))
    throw Error("export: cancelled while the path was being cleared of the mesh; nothing was written");
  if (!doc_.has_animation()) throw Error("export: there is no animation (the scene has no path)");
  const std::string f = file.toStdString();
  const QString ext = QFileInfo(file).suffix().toLower();
  if (ext == "glb" || ext == "gltf") export_gltf(doc_.animation(), f, &doc_.scene());
  else if (ext == "bvh") export_bvh(doc_.animation(), f);
  else if (ext == "csv") export_csv(doc_.animation(), f);
  else if (ext == "json") export_json(doc_.animation(), f);
  else if (ext == "usdc" || ext == "usda" || ext == "usdz" || ext == "usd")
    export_usd_in_python(doc_.animation(), doc_.scene(), f);
  else if (ext == "png") view::render_still(doc_.scene(), &doc_.animation(), time_, {1280, 720}).save_png(f);
  else if (ext == "mp4") return start_video(file);  // reports when it is written
  else throw Error("export: " + f + " has no known extension; use .glb, .gltf, .bvh, .csv, .json, .usdc, .usda, "
                   ".usdz, .png or .mp4");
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

}  // namespace brachiate::editor
