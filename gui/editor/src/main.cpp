// brachiate-editor: the desktop path-authoring tool.
#include <QApplication>
#include <QScreen>
#include <QSurfaceFormat>
#include <QAction>
#include <QTimer>
#include <QVTKOpenGLStereoWidget.h>

#include <cstdio>

#include "main_window.hpp"
#include "viewport.hpp"

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setApplicationName("brachiate");
  brachiate::editor::MainWindow w;
  w.show();
  w.offer_recovery(true);
  QStringList args = app.arguments();
  args.removeFirst();
  QString screenshot;
  double at = 0.0;
  long long select = -1;
  for (int i = 0; i < args.size(); ++i) {
    if (args[i] == "--screenshot" && i + 1 < args.size()) {
      screenshot = args[++i];
    } else if (args[i] == "--time" && i + 1 < args.size()) {
      at = args[++i].toDouble();
    } else if (args[i] == "--select" && i + 1 < args.size()) {
      select = args[++i].toLongLong();
    } else if (args[i] == "--ghost") {
      w.action("ghost")->setChecked(true);
    } else if (args[i] == "--follow") {
      w.action("camera_2")->trigger();
    } else if (args[i] == "--help") {
      std::puts("usage: brachiate-editor [SCENE.json] [--time SECONDS] [--follow] [--ghost] [--select HANDHOLD_ID] [--screenshot FILE.png]");
      return 0;
    } else {
      w.open_file(args[i]);
    }
  }
  if (select >= 0) w.viewport()->select(static_cast<brachiate::HandholdId>(select));
  if (!screenshot.isEmpty()) {
    // Draw, then grab the screen (the viewport's OpenGL pixels included) and quit.
    QTimer::singleShot(1500, [&] {
      w.set_time(at);
      QTimer::singleShot(1000, [&] {
        const QPixmap shot = w.screen()->grabWindow(0, w.geometry().x(), w.geometry().y(), w.width(), w.height());
        shot.save(screenshot);
        app.quit();
      });
    });
  }
  return app.exec();
}
