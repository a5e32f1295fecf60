// brachiate-editor: the desktop path-authoring tool.
#include <QApplication>
#include <QScreen>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLStereoWidget.h>

#include "interrupt.hpp"
#include "main_window.hpp"
#include "startup.hpp"

int main(int argc, char** argv) {
  using namespace brachiate::editor;
  // --help and --version answer without a display.
  StartOptions o;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h" || std::string(argv[i]) == "--version")
      return parse_arguments(argc, argv, &o);
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  QApplication app(argc, argv);  // takes Qt's own options out of argv
  QApplication::setApplicationName("brachiate");
  QApplication::setApplicationVersion(BRACHIATE_VERSION);
  if (const int code = parse_arguments(argc, argv, &o); code >= 0) return code;
  MainWindow w;
  install_interrupt_handler(&w);  // SIGINT stops a running Python script
  w.show();
  start(w, o);
  if (!o.screenshot.isEmpty()) {
    // Draw, then grab the screen (the viewport's OpenGL pixels included) and quit.
    QTimer::singleShot(1500, [&] {
      w.set_time(o.time);
      QTimer::singleShot(1000, [&] {
        const QPixmap shot = w.screen()->grabWindow(0, w.geometry().x(), w.geometry().y(), w.width(), w.height());
        shot.save(o.screenshot);
        app.quit();
      });
    });
  } else if (o.time > 0) {
    w.set_time(o.time);
  }
  return app.exec();
}
