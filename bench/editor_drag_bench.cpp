// Editor responsiveness: dragging one handhold of a 1,000-handhold scene with a 30-swing path.
// Each drag step re-plans, re-animates and redraws the viewport; the target is one 60 Hz frame
// (16.7 ms), the budget an artist feels as "live". Also timed: the same update with the physics
// blend on every swing. Runs under xvfb-run (make bench does that). Prints a table and writes
// bench/results/editor_drag.json.
#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <brachiate/brachiate.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "main_window.hpp"
#include "viewport.hpp"

using namespace brachiate;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  qputenv("BRACHIATE_NO_DIALOGS", "1");
  QApplication app(argc, argv);
  SamplingParams p;
  p.box = {{0, 0, 3}, {40, 6, 6}};
  p.cell_size = 0.9;
  p.empty_probability = 0.1;
  p.seed = 5;
  const RegenerateResult r = sample_until_path(p, {}, 20);
  editor::MainWindow w;
  w.resize(1280, 800);
  w.show();
  QApplication::processEvents();
  w.document()->set_scene(r.scene);
  QApplication::processEvents();
  const Path path = *w.document()->plan().path;
  const HandholdId id = path.handholds[path.handholds.size() / 2];
  const Vec3 home = w.document()->scene().handhold(id).position;

  auto run = [&](int steps) {
    std::vector<double> total, core;
    for (int i = 0; i < steps; ++i) {
      const Vec3 to = home + Vec3{0.02 * (i % 10), 0.01 * (i % 7), -0.01 * (i % 5)};
      QElapsedTimer t;
      t.start();
      w.document()->move_handhold(id, to, 1);  // re-plan, re-animate, viewport rebuild and redraw
      QApplication::processEvents();
      total.push_back(t.nsecsElapsed() * 1e-6);
      QElapsedTimer c;
      c.start();
      (void)animate(w.document()->scene(), *plan(w.document()->scene()).path, KeyframeSolver{}, {w.document()->fps()});
      core.push_back(c.nsecsElapsed() * 1e-6);
    }
    return std::make_pair(median(total), median(core));
  };
  const auto key = run(60);
  std::vector<double> redraw;
  for (int i = 0; i < 20; ++i) {
    QElapsedTimer t;
    t.start();
    w.viewport()->renderWindow()->Render();
    redraw.push_back(t.nsecsElapsed() * 1e-6);
  }
  const double redraw_ms = median(redraw);
  w.document()->set_weights([&] {
    std::vector<std::size_t> all(w.document()->animation().swings.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }(), 0.5);
  const auto blend = run(30);
  const std::size_t holds = w.document()->scene().handholds.size();
  const std::size_t swings = w.document()->animation().swings.size();
  std::printf("Editor drag step, %zu handholds, %zu-swing path, 1280x800 window (Mesa software rendering); medians\n",
              holds, swings);
  std::printf("  %-44s %10s %14s %7s\n", "what", "ms", "60 Hz budget", "ratio");
  std::printf("  %-44s %10.2f %14.2f %6.2fx\n", "drag step, key-based (plan+animate+redraw)", key.first, 16.67, 16.67 / key.first);
  std::printf("  %-44s %10.2f %14s %7s\n", "  of which plan + animate", key.second, "-", "-");
  std::printf("  %-44s %10.2f %14s %7s\n", "  of which one viewport redraw", redraw_ms, "-", "-");
  std::printf("  %-44s %10.2f %14.2f %6.2fx\n", "drag step, 0.5 physics blend on every swing", blend.first, 16.67, 16.67 / blend.first);
  std::printf("  %-44s %10.2f %14s %7s\n", "  of which plan + animate (key-based)", blend.second, "-", "-");
  QFile f(QString(BRACHIATE_SOURCE_DIR) + "/bench/results/editor_drag.json");
  if (f.open(QIODevice::WriteOnly)) {
    f.write(QString("{\"benchmark\": \"editor_drag\", \"handholds\": %1, \"swings\": %2, \"drag_ms_keyframe\": %3, "
                    "\"core_ms_keyframe\": %4, \"drag_ms_blend\": %5, \"redraw_ms\": %6, \"budget_ms\": 16.67}\n")
                .arg(holds).arg(swings).arg(key.first).arg(key.second).arg(blend.first).arg(redraw_ms).toUtf8());
  }
  return 0;
}
