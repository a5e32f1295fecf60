// Editor responsiveness: dragging one handhold of a sampled forest with a 30-odd-swing path, at
// about 840 and at about 10,000 handholds in the same run (the larger forest is the same strip,
// twelve times as wide, with the same start and goal, so the path is as long and the difference
// is the scene's size).
// The drag is driven with real mouse events on the viewport (press on the handhold, moves,
// release), so it measures what an artist gets: each move re-plans, re-animates and redraws,
// with the viewport in its interactive mode. The target is one 60 Hz frame (16.7 ms). The peer
// figure, measured in the same run, is the same edit applied outside a gesture (the inspector's
// path: still quality, 4x multisampling). Also timed: the parts of a step, and the drag with the
// physics blend on every swing. Runs under xvfb-run (make bench does that). Prints a table and
// writes bench/results/editor_drag.json.
#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QMouseEvent>
#include <QSurfaceFormat>
#include <QVTKOpenGLStereoWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <brachiate/brachiate.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "document.hpp"
#include "main_window.hpp"
#include "viewport.hpp"

using namespace brachiate;

namespace {

struct Stats {
  double median = 0, p90 = 0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)]};
}

double ms_since(const QElapsedTimer& t) { return static_cast<double>(t.nsecsElapsed()) * 1e-6; }

// Where the window system delivers them: the viewport's embedded OpenGL window.
void send_mouse(editor::Viewport* vp, QEvent::Type type, QPoint p, Qt::MouseButton button, Qt::MouseButtons buttons) {
  QMouseEvent e(type, p, vp->mapToGlobal(p), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(vp->embeddedOpenGLWindow(), &e);
}


struct Result {
  std::size_t holds = 0, swings = 0;
  Stats key_drag, key_still, key_doc, render_still, render_live, repaint, blend_drag, blend_still, blend_doc;
  double key_release = 0, blend_release = 0;
  int vw = 0, vh = 0;
};

Result run(const RegenerateResult& r) {
  editor::MainWindow w;
  w.resize(1280, 800);
  w.show();
  QApplication::processEvents();
  w.document()->set_scene(r.scene);
  QApplication::processEvents();
  editor::Viewport* vp = w.viewport();
  const Path path = *w.document()->plan().path;
  const HandholdId id = path.handholds[path.handholds.size() / 2];
  const Vec3 home = w.document()->scene().handhold(id).position;

  // One gesture: press on the handhold, `steps` moves of a pixel each (never back to a place the
  // handhold has been, so no step is served from the document's swing memo), release. Also
  // timed: the release, which solves the physics a drag previews key-based.
  double release_ms = 0.0;
  int gestures = 0;
  auto drag = [&](int steps) {
    const int dir = (gestures++ % 2) ? -1 : 1;  // back and forth over the gestures
    const QPoint at = vp->screen_position(id);
    send_mouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    QApplication::processEvents();
    std::vector<double> step;
    for (int i = 1; i <= steps; ++i) {
      QElapsedTimer t;
      t.start();
      send_mouse(vp, QEvent::MouseMove, at + QPoint(dir * ((i + 1) / 2), -dir * (i / 2)), Qt::NoButton, Qt::LeftButton);
      QApplication::processEvents();  // the repaint
      step.push_back(ms_since(t));
    }
    QElapsedTimer t;
    t.start();
    send_mouse(vp, QEvent::MouseButtonRelease, at + QPoint(dir * ((steps + 1) / 2), -dir * (steps / 2)), Qt::LeftButton,
               Qt::NoButton);
    QApplication::processEvents();
    release_ms = ms_since(t);
    return stats(step);
  };
  // The same edits outside a gesture: still quality.
  auto edits = [&](int steps) {
    std::vector<double> step;
    for (int i = 1; i <= steps; ++i) {
      QElapsedTimer t;
      t.start();
      w.document()->move_handhold(id, home + Vec3{0.001 * i, 0.0, 0.0005 * i}, 1);
      QApplication::processEvents();
      step.push_back(ms_since(t));
    }
    return stats(step);
  };
  // The document's own work: a document with no views, the same moves.
  auto document_only = [&](int steps) {
    editor::Document d;
    d.set_scene(r.scene);  // the forest as generated: the same path on every run
    d.set_weights([&] {
      std::vector<std::size_t> all(w.document()->animation().swings.size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
      return all;
    }(), w.document()->weight(0));
    std::vector<double> step;
    for (int i = 1; i <= steps; ++i) {
      QElapsedTimer t;
      t.start();
      d.move_handhold(id, home + Vec3{0.001 * i, 0.0, 0.0005 * i}, 1);
      step.push_back(ms_since(t));
    }
    return stats(step);
  };
  auto renders = [&](int samples) {
    vtkRenderWindow* rw = vp->renderWindow();
    const int kept = rw->GetMultiSamples();
    rw->SetMultiSamples(samples);
    rw->Render();
    std::vector<double> v;
    for (int i = 0; i < 20; ++i) {
      QElapsedTimer t;
      t.start();
      rw->Render();
      v.push_back(ms_since(t));
    }
    rw->SetMultiSamples(kept);
    return stats(v);
  };
  auto repaints = [&] {
    std::vector<double> v;
    for (int i = 0; i < 20; ++i) {
      QElapsedTimer t;
      t.start();
      vp->update();
      QApplication::processEvents();
      v.push_back(ms_since(t));
    }
    return stats(v);
  };

  const int still_samples = vp->multisamples();
  drag(10);  // warm-up: shaders for both qualities
  const Stats key_drag = drag(60);
  const double key_release = release_ms;
  const Stats key_still = edits(60);
  const Stats key_doc = document_only(60);
  const Stats render_still = renders(still_samples);
  const Stats render_live = renders(0);
  const Stats repaint = repaints();
  w.document()->set_weights([&] {
    std::vector<std::size_t> all(w.document()->animation().swings.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }(), 0.5);
  QApplication::processEvents();
  drag(4);  // warm-up
  const Stats blend_drag = drag(30);
  const double blend_release = release_ms;
  const Stats blend_still = edits(30);
  const Stats blend_doc = document_only(30);

  Result out;
  out.holds = w.document()->scene().handholds.size();
  out.swings = w.document()->animation().swings.size();
  out.vw = vp->renderWindow()->GetSize()[0];
  out.vh = vp->renderWindow()->GetSize()[1];
  out.key_drag = key_drag;
  out.key_still = key_still;
  out.key_doc = key_doc;
  out.render_still = render_still;
  out.render_live = render_live;
  out.repaint = repaint;
  out.blend_drag = blend_drag;
  out.blend_still = blend_still;
  out.blend_doc = blend_doc;
  out.key_release = key_release;
  out.blend_release = blend_release;
  return out;
}

constexpr double kStripWidth = 6.0;

// A strip of forest 40 m long and `width` wide. A wider one keeps the narrow strip's start and
// goal (its goal is the handhold nearest the narrow strip's far corner), so that both paths cross
// the same 40 x 6 m and are about as long: the two drags then differ in the scene's size alone,
// not in how many swings follow the dragged handhold (each of which a drag step animates again).
RegenerateResult forest(double width) {
  SamplingParams p;
  p.box = {{0, 0, 3}, {40, width, 6}};
  p.cell_size = 0.9;
  p.empty_probability = 0.1;
  p.seed = 5;
  RegenerateResult r = sample_until_path(p, {}, 20);
  if (width > kStripWidth) {
    const Vec3 corner{40, kStripWidth, 6};
    double best = std::numeric_limits<double>::infinity();
    for (const Handhold& h : r.scene.handholds)
      if (glm::length(h.position - corner) < best) best = glm::length(h.position - corner), r.scene.goal = h.id;
    r.result = plan(r.scene);
  }
  if (!r.ok()) {
    std::fprintf(stderr, "editor_drag_bench: no path in the %g m wide forest\n", width);
    std::exit(1);
  }
  return r;
}

void print(const Result& a) {
  std::printf("Editor drag step, %zu handholds, %zu-swing path, 1280x800 window, %dx%d viewport "
              "(Mesa software rendering); medians (p90)\n", a.holds, a.swings, a.vw, a.vh);
  std::printf("  %-52s %16s %22s %7s\n", "what", "ms", "peer: outside a drag", "ratio");
  auto row = [](const char* what, Stats x, Stats y) {
    std::printf("  %-52s %7.2f (%6.2f) %12.2f (%6.2f) %6.2fx\n", what, x.median, x.p90, y.median, y.p90, y.median / x.median);
  };
  auto part = [](const char* what, Stats x) { std::printf("  %-52s %7.2f (%6.2f) %22s %7s\n", what, x.median, x.p90, "-", "-"); };
  row("drag step, key-based (plan+animate+redraw+repaint)", a.key_drag, a.key_still);
  part("  of which the document (re-plan + re-animate)", a.key_doc);
  row("  one viewport render, interactive vs still quality", a.render_live, a.render_still);
  part("  one repaint (blit + Qt composition)", a.repaint);
  part("  release (full quality redraw)", Stats{a.key_release, a.key_release});
  row("drag step, 0.5 physics blend on every swing (preview)", a.blend_drag, a.blend_still);
  part("  of which the document, outside a drag (physics)", a.blend_doc);
  part("  release (solves the previewed physics, redraws)", Stats{a.blend_release, a.blend_release});
  std::printf("  60 Hz budget: 16.67 ms; key-based drag step %.2fx of budget\n", 16.67 / a.key_drag.median);
}

QString json(const Result& a) {
  return QString("{\"handholds\": %1, \"swings\": %2, \"drag_ms_keyframe\": %3, "
                 "\"drag_p90_ms_keyframe\": %4, \"still_edit_ms_keyframe\": %5, \"document_ms_keyframe\": %6, "
                 "\"render_ms_interactive\": %7, \"render_ms_still\": %8, \"repaint_ms\": %9, "
                 "\"drag_ms_blend\": %10, \"still_edit_ms_blend\": %11, \"document_ms_blend\": %12, \"release_ms_keyframe\": %13, "
                 "\"release_ms_blend\": %14}")
      .arg(a.holds).arg(a.swings).arg(a.key_drag.median).arg(a.key_drag.p90).arg(a.key_still.median).arg(a.key_doc.median)
      .arg(a.render_live.median).arg(a.render_still.median).arg(a.repaint.median)
      .arg(a.blend_drag.median).arg(a.blend_still.median).arg(a.blend_doc.median).arg(a.key_release).arg(a.blend_release);
}

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  qputenv("BRACHIATE_NO_DIALOGS", "1");
  QApplication app(argc, argv);
  const Result small = run(forest(kStripWidth));
  const Result large = run(forest(76.0));
  print(small);
  print(large);
  const double ratio = large.key_drag.median / small.key_drag.median;
  std::printf("Drag step at %zu vs %zu handholds: %.2f vs %.2f ms key-based (%.2fx; target within 1.5x), "
              "%.2f vs %.2f ms blended (%.2fx)\n",
              large.holds, small.holds, large.key_drag.median, small.key_drag.median, ratio, large.blend_drag.median,
              small.blend_drag.median, large.blend_drag.median / small.blend_drag.median);
  QFile f(QString(BRACHIATE_SOURCE_DIR) + "/bench/results/editor_drag.json");
  if (f.open(QIODevice::WriteOnly))
    f.write(("{\"benchmark\": \"editor_drag\", \"budget_ms\": 16.67, \"small\": " + json(small) + ", \"large\": " +
             json(large) + QString(", \"large_over_small_keyframe\": %1}\n").arg(ratio)).toUtf8());
  return 0;
}
