#include "viewport.hpp"

#include <QMouseEvent>
#include <brachiate/view_vtk.hpp>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>

#include <algorithm>
#include <cmath>

#include "document.hpp"

namespace brachiate::editor {

Viewport::Viewport(Document* doc, QWidget* parent) : QVTKOpenGLStereoWidget(parent), doc_(doc) {
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  setRenderWindow(window);
  embeddedOpenGLWindow()->installEventFilter(this);
  // The embedded window never takes the keyboard focus: the main window's shortcuts (Delete,
  // Ctrl+Z, Space ...) keep working after a click in the view.
  embeddedOpenGLWindow()->setFlag(Qt::WindowDoesNotAcceptFocus, true);
  still_samples_ = window->GetMultiSamples();
  connect(doc_, &Document::changed, this, [this] { rebuild(); });
  rebuild();
}

Viewport::~Viewport() = default;

void Viewport::rebuild() {
  // A moved handhold only updates the view in place; anything else builds it anew.
  if (view_ && renderer_) {
    std::optional<Path> path;
    if (doc_->plan().ok()) path = doc_->plan().path;
    const Scene& s = doc_->scene();
    if (s.index_of(s.start) >= 0 && view_->update(s, path, doc_->has_animation() ? &doc_->animation() : nullptr)) {
      view_->set_time(time_);
      pose_ghost();
      view_->set_selection(selected_);
      if (!doc_->plan().ok() && s.index_of(doc_->plan().no_path.closest_reachable) >= 0)
        view_->set_gap(std::make_pair(s.handhold(doc_->plan().no_path.closest_reachable).position, s.handhold(s.goal).position));
      renderWindow()->Render();
      update();
      return;
    }
  }
  // Keep the artist's camera across edits.
  vtkNew<vtkCamera> kept;
  const bool keep = renderer_ && camera_set_;
  if (keep) kept->DeepCopy(renderer_->GetActiveCamera());
  if (renderer_) renderWindow()->RemoveRenderer(renderer_);
  renderer_ = nullptr;
  view_.reset();
  const Scene& s = doc_->scene();
  if (s.index_of(s.start) < 0) {
    renderWindow()->Render();
    return;
  }
  view::ViewOptions o;
  o.own_window = false;
  o.reach_edges = reach_edges_;
  o.camera = camera_;
  o.width = std::max(16, width());
  o.height = std::max(16, height());
  std::optional<Path> path;
  if (doc_->plan().ok()) path = doc_->plan().path;
  view_ = std::make_unique<view::SceneView>(s, path, doc_->has_animation() ? &doc_->animation() : nullptr, o);
  renderer_ = view::renderer_of(*view_);
  renderWindow()->AddRenderer(renderer_);
  if (keep) renderer_->GetActiveCamera()->DeepCopy(kept);
  camera_set_ = true;
  view_->set_time(time_);
  pose_ghost();
  view_->set_selection(selected_);
  if (!doc_->plan().ok() && s.index_of(doc_->plan().no_path.closest_reachable) >= 0)
    view_->set_gap(std::make_pair(s.handhold(doc_->plan().no_path.closest_reachable).position, s.handhold(s.goal).position));
  update();
}

void Viewport::set_interactive(bool on) {
  // While a handhold is dragged the viewport draws without multisampling: under a software
  // rasteriser 4x MSAA makes a frame about four times as costly, and edges that shimmer for a
  // gesture are what DCC viewports trade for a live update. Letting go redraws at full quality,
  // after the document has solved the physics the drag put off.
  auto* w = renderWindow();
  w->SetMultiSamples(on ? 0 : still_samples_);
  const bool solves = !on && doc_->previewing();
  doc_->set_interactive(on);  // when it solves, changed() redraws the view
  if (!on && !solves && view_) {
    w->Render();
    update();
  }
}

void Viewport::set_time(double t) {
  if (t == time_ && view_) return;  // already posed (a rebuild poses at time_): no second render
  time_ = t;
  if (view_) {
    view_->set_time(t);
    pose_ghost();
    renderWindow()->Render();
    update();
  }
}

void Viewport::set_camera(view::Camera c) {
  camera_ = c;
  if (view_) {
    view_->set_camera(c);
    renderWindow()->Render();
    update();
  }
}

void Viewport::set_ghost(bool on) {
  ghost_ = on;
  pose_ghost();
  if (view_) {
    renderWindow()->Render();
    update();
  }
}

void Viewport::set_ghost_swings(std::vector<std::size_t> swings) {
  ghost_swings_ = std::move(swings);
  if (!ghost_) return;
  pose_ghost();
  if (view_) {
    renderWindow()->Render();
    update();
  }
}

void Viewport::pose_ghost() {
  ghost_pose_[0].reset();
  ghost_pose_[1].reset();
  if (ghost_ && doc_->has_animation()) {
    const Animation& a = doc_->animation();
    std::size_t k = 0;
    for (std::size_t i = 0; i < a.swings.size(); ++i)
      if (a.swings[i].start_time <= time_) k = i;
    const bool shown = ghost_swings_.empty() ||
                       std::find(ghost_swings_.begin(), ghost_swings_.end(), k) != ghost_swings_.end();
    const double w = doc_->weight(k);
    // The same moment of the swing in each solver's own animation (their swings start at other
    // times, and last as long as that solver makes them).
    const double local = time_ - a.swings[k].start_time;
    for (int g = 0; g < 2 && shown; ++g) {
      const bool physics = g == 1;
      if (physics ? !(w < 1.0) : !(w > 0.0)) continue;  // the blend already is this solver
      const Animation& pure = doc_->pure_animation(physics);
      if (k >= pure.swings.size() || pure.frames.empty()) continue;
      const SwingRecord& s = pure.swings[k];
      ghost_pose_[g] = pure.sample(s.start_time + std::clamp(local, 0.0, s.duration));
    }
  }
  if (view_) {
    view_->set_ghost(view::SceneView::Ghost::KeyBased, ghost_pose_[0]);
    view_->set_ghost(view::SceneView::Ghost::Physics, ghost_pose_[1]);
  }
}

void Viewport::set_reach_edges(bool on) {
  reach_edges_ = on;
  rebuild();
}

int Viewport::multisamples() { return renderWindow()->GetMultiSamples(); }

void Viewport::set_snap(double grid) { snap_ = grid; }

void Viewport::select(HandholdId id) {
  selected_ = id;
  if (view_) {
    view_->set_selection(id);
    renderWindow()->Render();
    update();
  }
  emit selection_changed(id);
}

QPoint Viewport::screen_position(HandholdId id) {
  const Scene& s = doc_->scene();
  if (!renderer_ || s.index_of(id) < 0) return {-1, -1};
  const Vec3 p = s.handhold(id).position;
  renderer_->SetWorldPoint(p.x, p.y, p.z, 1.0);
  renderer_->WorldToDisplay();
  double d[3];
  renderer_->GetDisplayPoint(d);
  const double ratio = effectiveDevicePixelRatio();
  return {static_cast<int>(std::lround(d[0] / ratio)), static_cast<int>(std::lround(height() - d[1] / ratio))};
}

HandholdId Viewport::pick(const QPoint& p, double radius) {
  HandholdId best = -1;
  double best_d = radius;
  for (const Handhold& h : doc_->scene().handholds) {
    const QPoint q = screen_position(h.id);
    const double d = std::hypot(q.x() - p.x(), q.y() - p.y());
    if (d < best_d) best_d = d, best = h.id;
  }
  return best;
}

Vec3 Viewport::world_at(const QPoint& p, const Vec3& depth_of) {
  // The point under the cursor at the depth of `depth_of`: dragging moves in the view plane.
  renderer_->SetWorldPoint(depth_of.x, depth_of.y, depth_of.z, 1.0);
  renderer_->WorldToDisplay();
  double d[3];
  renderer_->GetDisplayPoint(d);
  const double ratio = effectiveDevicePixelRatio();
  renderer_->SetDisplayPoint(p.x() * ratio, (height() - p.y()) * ratio, d[2]);
  renderer_->DisplayToWorld();
  double w[4];
  renderer_->GetWorldPoint(w);
  Vec3 out{w[0] / w[3], w[1] / w[3], w[2] / w[3]};
  if (snap_ > 0)
    for (int k = 0; k < 3; ++k) out[k] = std::round(out[k] / snap_) * snap_;
  return out;
}

bool Viewport::eventFilter(QObject* watched, QEvent* e) {
  // VTK's camera interactor sees whatever this does not take: a drag that starts on a handhold
  // (or a Ctrl+click) belongs to the editor only; passed on, it would also turn the camera.
  if (watched == embeddedOpenGLWindow()) {
    switch (e->type()) {
      case QEvent::MouseButtonPress: return press(static_cast<QMouseEvent*>(e));
      case QEvent::MouseMove: return move(static_cast<QMouseEvent*>(e));
      case QEvent::MouseButtonRelease: return release(static_cast<QMouseEvent*>(e));
      case QEvent::MouseButtonDblClick: return dragging_;
      default: break;
    }
  }
  return QVTKOpenGLStereoWidget::eventFilter(watched, e);
}

bool Viewport::press(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || !renderer_) return false;
  if ((e->modifiers() & Qt::ControlModifier) && editable_) {
    // Ctrl-click adds a handhold at the depth of the selected one (or the scene's focal point).
    double f[3];
    renderer_->GetActiveCamera()->GetFocalPoint(f);
    Vec3 depth{f[0], f[1], f[2]};
    if (doc_->scene().index_of(selected_) >= 0) depth = doc_->scene().handhold(selected_).position;
    select(doc_->add_handhold(world_at(e->pos(), depth)));
    return true;
  }
  const HandholdId hit = pick(e->pos());
  if (hit < 0) return false;
  select(hit);
  if (!editable_) return true;
  dragging_ = true;
  set_interactive(true);
  ++gesture_;
  return true;
}

bool Viewport::move(QMouseEvent* e) {
  if (!dragging_) return false;
  if (doc_->scene().index_of(selected_) >= 0) {
    const Vec3 now = doc_->scene().handhold(selected_).position;
    Vec3 to = world_at(e->pos(), now);
    if (e->modifiers() & Qt::ShiftModifier) to = Vec3{now.x, now.y, to.z};  // along the vertical axis only
    doc_->move_handhold(selected_, to, gesture_);
  }
  return true;
}

bool Viewport::release(QMouseEvent*) {
  if (!dragging_) return false;
  dragging_ = false;
  set_interactive(false);
  return true;
}

}  // namespace brachiate::editor
