// Editor responsiveness: dragging one handhold of a sampled forest with a 30-odd-swing path, at
// about 840 and at about 10,000 handholds in the same run (the larger forest is the same strip,
// twelve times as wide, with the same start and goal, so the path is as long and the difference
// is the scene's size).
// The drag is driven with real mouse events on the viewport (press on the handhold, moves,
// release), so it measures what an artist gets: each move re-plans, re-animates and redraws,
// with the viewport in its interactive mode. The main drag is framed on the handhold (F) and keeps
// it on the path, so every step re-animates the swings after it; the same drag at Frame All draws
// the whole forest, but there the handhold leaves the path after a step or two. The target is one 60 Hz frame (16.7 ms). The peer
// figure, measured in the same run, is the same edit applied outside a gesture (the inspector's
// path: still quality, 4x multisampling). Also timed: the parts of a step, and the drag with the
// physics blend on every swing. Runs under xvfb-run (make bench does that). Prints a table and
// writes bench/results/editor_drag.json.
#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QDir>
#include <QFile>
#include <QPointF>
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
  Stats key_drag, key_all, key_still, key_doc, render_still, render_live, repaint, blend_drag, blend_still, blend_doc;
  double key_release = 0, blend_release = 0;
  int vw = 0, vh = 0;
  int key_on_path = 0, key_steps = 0, all_on_path = 0, all_steps = 0, blend_on_path = 0, blend_steps = 0;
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
  // With `on_path`, the view is first framed on the handhold (F) and the moves go towards the
  // midpoint of its neighbours on the path, which shortens the path through it: the handhold stays
  // on the path, so every step re-plans through it and animates again the swings after it (at Frame
  // All a pixel is 5-8 cm, and a handhold of these dense forests leaves the shortest path after a
  // step or two, after which a step re-animates nothing). Only the steps with the handhold on the
  // path count then; `moved` gets each step's position, to replay on a document without a view.
  double release_ms = 0.0;
  int gestures = 0, counted = 0;
  std::vector<Vec3> moved;
  auto on_the_path = [&] {
    const auto& hs = w.document()->plan().path->handholds;
    return std::find(hs.begin(), hs.end(), id) != hs.end();
  };
  auto drag = [&](int steps, bool on_path, int aside = 0) {
    const int dir = (gestures++ % 2) ? -1 : 1;  // back and forth over the Frame All gestures
    if (on_path) {
      vp->select(id);
      vp->frame_selected();
    } else {
      vp->set_camera(view::Camera::FrameAll);
    }
    QApplication::processEvents();
    const QPoint at = vp->screen_position(id);
    // Towards the neighbours' midpoint: one pixel a step along the major axis (Bresenham).
    QPoint d(dir, -dir);
    double slope = 1.0;
    if (on_path) {
      const auto& hs = w.document()->plan().path->handholds;
      const auto k = std::find(hs.begin(), hs.end(), id) - hs.begin();
      const QPoint a = vp->screen_position(hs[static_cast<std::size_t>(k - 1)]), b = vp->screen_position(hs[static_cast<std::size_t>(k + 1)]);
      const QPointF to = QPointF(a + b) / 2.0 - QPointF(at);
      const bool x_major = std::abs(to.x()) >= std::abs(to.y());
      d = x_major ? QPoint(to.x() >= 0 ? 1 : -1, 0) : QPoint(0, to.y() >= 0 ? 1 : -1);
      slope = x_major ? (std::abs(to.x()) > 0 ? to.y() / std::abs(to.x()) : 0.0) : (std::abs(to.y()) > 0 ? to.x() / std::abs(to.y()) : 0.0);
    }
    auto offset = [&](int i) {
      if (!on_path) return QPoint(dir * ((i + 1) / 2), -dir * (i / 2));
      const int minor = static_cast<int>(std::lround(i * slope)) + (i > 0 ? aside : 0);
      return d.x() != 0 ? QPoint(d.x() * i, minor) : QPoint(minor, d.y() * i);
    };
    send_mouse(vp, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    QApplication::processEvents();
    std::vector<double> step;
    counted = 0;
    for (int i = 1; i <= steps; ++i) {
      QElapsedTimer t;
      t.start();
      send_mouse(vp, QEvent::MouseMove, at + offset(i), Qt::NoButton, Qt::LeftButton);
      QApplication::processEvents();  // the repaint
      const double ms = ms_since(t);
      const bool kept = on_the_path();
      counted += kept;
      if (kept || !on_path) step.push_back(ms);
      if (kept) moved.push_back(w.document()->scene().handhold(id).position);
    }
    QElapsedTimer t;
    t.start();
    send_mouse(vp, QEvent::MouseButtonRelease, at + offset(steps), Qt::LeftButton, Qt::NoButton);
    QApplication::processEvents();
    release_ms = ms_since(t);
    if (step.empty()) {
      std::fprintf(stderr, "editor_drag_bench: the handhold left the path at the first step\n");
      std::exit(1);
    }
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
  // The document's own work: a document with no views, the same moves as the drag on the path.
  auto document_only = [&](const std::vector<Vec3>& to) {
    editor::Document d;
    d.set_scene(r.scene);  // the forest as generated: the same path on every run
    d.set_weights([&] {
      std::vector<std::size_t> all(d.animation().swings.size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
      return all;
    }(), w.document()->weight(0));
    std::vector<double> step;
    for (const Vec3& p : to) {
      QElapsedTimer t;
      t.start();
      d.move_handhold(id, p, 1);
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
  Result out;
  // Each gesture on the path is undone after it, so the next starts with the handhold on the path.
  auto undo = [&] {
    w.action("undo")->trigger();
    QApplication::processEvents();
  };
  drag(4, true);  // warm-up: shaders for both qualities
  undo();
  moved.clear();
  const Stats key_drag = drag(60, true, 1);
  out.key_on_path = counted, out.key_steps = 60;
  const std::vector<Vec3> key_moves = moved;
  const double key_release = release_ms;
  undo();
  // Frame All afterwards (the handhold leaves the path there), then back to where it was.
  drag(4, false);
  const Stats key_all = drag(60, false);
  out.all_on_path = counted, out.all_steps = 60;
  undo();
  undo();
  vp->set_camera(view::Camera::FrameAll);
  QApplication::processEvents();
  const Stats key_still = edits(60);
  undo();  // the 60 edits are one step (one gesture id)
  const Stats key_doc = document_only(key_moves);
  const Stats render_still = renders(still_samples);
  const Stats render_live = renders(0);
  const Stats repaint = repaints();
  w.document()->set_weights([&] {
    std::vector<std::size_t> all(w.document()->animation().swings.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }(), 0.5);
  QApplication::processEvents();
  drag(4, true, 2);  // warm-up
  undo();
  moved.clear();
  const Stats blend_drag = drag(30, true, 3);  // a line of its own: no step is remembered from the key-based drags
  out.blend_on_path = counted, out.blend_steps = 30;
  const std::vector<Vec3> blend_moves = moved;
  const double blend_release = release_ms;
  vp->set_camera(view::Camera::FrameAll);
  QApplication::processEvents();
  const Stats blend_still = edits(30);
  const Stats blend_doc = document_only(blend_moves);

  out.holds = w.document()->scene().handholds.size();
  out.swings = w.document()->animation().swings.size();
  out.vw = vp->renderWindow()->GetSize()[0];
  out.vh = vp->renderWindow()->GetSize()[1];
  out.key_drag = key_drag;
  out.key_all = key_all;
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
  std::printf("    (framed on the handhold, moved towards its neighbours: on the path %d of %d steps)\n", a.key_on_path,
              a.key_steps);
  part("  the same at Frame All (whole forest drawn)", a.key_all);
  std::printf("    (on the path %d of %d steps: off it a step re-animates nothing)\n", a.all_on_path, a.all_steps);
  part("  of which the document (re-plan + re-animate)", a.key_doc);
  row("  one viewport render at Frame All, interactive vs still", a.render_live, a.render_still);
  part("  one repaint (blit + Qt composition)", a.repaint);
  part("  release (full quality redraw)", Stats{a.key_release, a.key_release});
  row("drag step, 0.5 physics blend on every swing (preview)", a.blend_drag, a.blend_still);
  std::printf("    (on the path %d of %d steps)\n", a.blend_on_path, a.blend_steps);
  part("  of which the document, outside a drag (physics)", a.blend_doc);
  part("  release (solves the previewed physics, redraws)", Stats{a.blend_release, a.blend_release});
  std::printf("  60 Hz budget: 16.67 ms; key-based drag step %.2fx of budget\n", 16.67 / a.key_drag.median);
}

QString json(const Result& a) {
  return QString("{\"handholds\": %1, \"swings\": %2, \"drag_ms_keyframe\": %3, "
                 "\"drag_p90_ms_keyframe\": %4, \"still_edit_ms_keyframe\": %5, \"document_ms_keyframe\": %6, "
                 "\"render_ms_interactive\": %7, \"render_ms_still\": %8, \"repaint_ms\": %9, "
                 "\"drag_ms_blend\": %10, \"still_edit_ms_blend\": %11, \"document_ms_blend\": %12, \"release_ms_keyframe\": %13, "
                 "\"release_ms_blend\": %14, \"drag_ms_keyframe_frame_all\": %15, \"on_path_steps\": [%16, %17, %18], "
                 "\"steps\": [%19, %20, %21]}")
      .arg(a.holds).arg(a.swings).arg(a.key_drag.median).arg(a.key_drag.p90).arg(a.key_still.median).arg(a.key_doc.median)
      .arg(a.render_live.median).arg(a.render_still.median).arg(a.repaint.median)
      .arg(a.blend_drag.median).arg(a.blend_still.median).arg(a.blend_doc.median).arg(a.key_release).arg(a.blend_release)
      .arg(a.key_all.median).arg(a.key_on_path).arg(a.all_on_path).arg(a.blend_on_path).arg(a.key_steps).arg(a.all_steps)
      .arg(a.blend_steps);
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
  const double ratio_all = large.key_all.median / small.key_all.median;
  std::printf("Drag step at %zu vs %zu handholds: %.2f vs %.2f ms key-based on the path (%.2fx; target within 1.5x), "
              "%.2f vs %.2f ms at Frame All (%.2fx), %.2f vs %.2f ms blended (%.2fx)\n",
              large.holds, small.holds, large.key_drag.median, small.key_drag.median, ratio, large.key_all.median,
              small.key_all.median, ratio_all, large.blend_drag.median, small.blend_drag.median,
              large.blend_drag.median / small.blend_drag.median);
  QDir().mkpath(QString(BRACHIATE_SOURCE_DIR) + "/bench/results");
  QFile f(QString(BRACHIATE_SOURCE_DIR) + "/bench/results/editor_drag.json");
  if (f.open(QIODevice::WriteOnly))
    f.write(("{\"benchmark\": \"editor_drag\", \"budget_ms\": 16.67, \"small\": " + json(small) + ", \"large\": " +
             json(large) + QString(", \"large_over_small_keyframe\": %1, \"large_over_small_frame_all\": %2}\n").arg(ratio).arg(ratio_all)).toUtf8());
  return 0;
}
