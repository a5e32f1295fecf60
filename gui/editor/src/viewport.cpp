#include "viewport.hpp"

#include "branch_holds.hpp"

#include <QApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPlainTextEdit>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkSphereSource.h>
#include <brachiate/view_vtk.hpp>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>

#include <algorithm>
#include <cmath>

#include "document.hpp"

#include <brachiate/flight.hpp>

namespace brachiate::editor {

Viewport::Viewport(Document* doc, QWidget* parent) : QVTKOpenGLStereoWidget(parent), doc_(doc) {
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  setRenderWindow(window);
  embeddedOpenGLWindow()->installEventFilter(this);
  // The embedded window never takes the keyboard focus: the main window's shortcuts (Delete,
  // Ctrl+Z, Space ...) keep working after a click in the view.
  embeddedOpenGLWindow()->setFlag(Qt::WindowDoesNotAcceptFocus, true);
  still_samples_ = window->GetMultiSamples();
  // The container takes the keyboard focus on a click (and when the mouse comes over it), so
  // Delete, F and the other keys act on the view rather than on a field touched before.
  setFocusPolicy(Qt::StrongFocus);
  plane_ = vtkSmartPointer<vtkPlaneSource>::New();
  marker_ = vtkSmartPointer<vtkSphereSource>::New();
  marker_->SetThetaResolution(16);
  marker_->SetPhiResolution(12);
  auto actor = [](vtkPolyDataAlgorithm* src, double r, double g, double b, double opacity) {
    vtkNew<vtkPolyDataMapper> m;
    m->SetInputConnection(src->GetOutputPort());
    auto a = vtkSmartPointer<vtkActor>::New();
    a->SetMapper(m);
    a->GetProperty()->SetColor(r, g, b);
    a->GetProperty()->SetOpacity(opacity);
    a->GetProperty()->LightingOff();
    a->PickableOff();
    a->VisibilityOff();
    return a;
  };
  plane_actor_ = actor(plane_, 0.35, 0.6, 0.95, 0.18);
  marker_actor_ = actor(marker_, 0.35, 0.75, 1.0, 0.9);
  // ---- flight (issue 14): the flight arcs, lines of a few pixels over the scene.
  flight_lines_ = vtkSmartPointer<vtkPolyData>::New();
  {
    vtkNew<vtkPolyDataMapper> m;
    m->SetInputData(flight_lines_);
    flight_actor_ = vtkSmartPointer<vtkActor>::New();
    flight_actor_->SetMapper(m);
    flight_actor_->GetProperty()->SetColor(0.1, 0.5, 1.0);  // sky blue: apart from the path's amber
    flight_actor_->GetProperty()->SetLineWidth(4.0);
    flight_actor_->GetProperty()->LightingOff();
    flight_actor_->PickableOff();
  }
  // ---- end flight
  connect(doc_, &Document::changed, this, [this] { rebuild(); });
  rebuild();
}

Viewport::~Viewport() = default;

void Viewport::rebuild() {
  // A moved handhold only updates the view in place; anything else builds it anew.
  if (view_ && renderer_ && !force_rebuild_) {
    std::optional<Path> path;
    if (doc_->plan().ok()) path = doc_->plan().path;
    const Scene& s = doc_->scene();
    if (s.index_of(s.start) >= 0 && view_->update(s, path, doc_->has_animation() ? &doc_->animation() : nullptr)) {
      view_->set_time(time_);
      pose_ghost();
      view_->set_selection(selected_);
      if (!doc_->plan().ok() && s.index_of(doc_->plan().no_path.closest_reachable) >= 0)
        view_->set_gap(std::make_pair(s.handhold(doc_->plan().no_path.closest_reachable).position, s.handhold(s.goal).position));
      apply_geometry(false);
      update_flights();  // flight (issue 14)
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
  force_rebuild_ = false;
  if (s.index_of(s.start) < 0) {
    renderWindow()->Render();
    return;
  }
  if (reach_edges_) ++edge_builds_;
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
  apply_geometry(true);
  attach_overlays();
  update_flights();  // flight (issue 14)
  // Drawn now: a new scene (opened, recovered) shows before any other event asks for a frame.
  if (isVisible()) renderWindow()->Render();
  update();
}

void Viewport::attach_overlays() {
  if (!renderer_) return;
  if (!renderer_->HasViewProp(plane_actor_)) renderer_->AddActor(plane_actor_);
  if (!renderer_->HasViewProp(marker_actor_)) renderer_->AddActor(marker_actor_);
  if (!renderer_->HasViewProp(flight_actor_)) renderer_->AddActor(flight_actor_);  // flight (issue 14)
}

// ---- flight (issue 14): each flight swing's parabola as the animation flew it (flown_flight).
void Viewport::update_flights() {
  flight_arcs_.clear();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  if (doc_->has_animation()) {
    const Animation& a = doc_->animation();
    for (std::size_t i = 0; i < a.swings.size(); ++i) {
      const std::optional<FlightArc> arc = flown_flight(doc_->scene(), a, i);
      if (!arc) continue;
      constexpr int kSegments = 48;
      std::vector<Vec3> pts;
      vtkNew<vtkPolyLine> line;
      line->GetPointIds()->SetNumberOfIds(kSegments + 1);
      for (int k = 0; k <= kSegments; ++k) {
        const Vec3 p = arc->position(arc->duration * k / kSegments);
        pts.push_back(p);
        line->GetPointIds()->SetId(k, points->InsertNextPoint(p.x, p.y, p.z));
      }
      lines->InsertNextCell(line);
      flight_arcs_.push_back(std::move(pts));
    }
  }
  flight_lines_->SetPoints(points);
  flight_lines_->SetLines(lines);
  flight_lines_->Modified();
  flight_actor_->SetVisibility(!flight_arcs_.empty());
}

QPoint Viewport::screen_position(const Vec3& p) {
  if (!renderer_) return {-1, -1};
  renderer_->SetWorldPoint(p.x, p.y, p.z, 1.0);
  renderer_->WorldToDisplay();
  double d[3];
  renderer_->GetDisplayPoint(d);
  const double ratio = effectiveDevicePixelRatio();
  return {static_cast<int>(std::lround(d[0] / ratio)), static_cast<int>(std::lround(height() - d[1] / ratio))};
}
// ---- end flight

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
  force_rebuild_ = true;  // the edges are built with the view: drawn now, not at the next edit
  rebuild();
  renderWindow()->Render();
}

void Viewport::apply_geometry(bool fresh) {
  if (!view_) return;
  const Geometry& g = doc_->geometry();
  const void* id = g.empty() ? nullptr : static_cast<const void*>(g.vertices().data());
  if (fresh || id != mesh_drawn_) {
    view_->set_geometry(g, mesh_style_);
    mesh_drawn_ = id;
  }
  view_->set_blocked_swings(doc_->scene(), show_blocked_ ? doc_->blocked_swings() : std::vector<BlockedSwing>{});
}

void Viewport::set_mesh_style(view::SceneView::MeshStyle style) {
  mesh_style_ = style;
  if (view_) view_->set_mesh_style(style);
  renderWindow()->Render();
  update();
}

void Viewport::set_blocked_swings_shown(bool on) {
  show_blocked_ = on;
  apply_geometry(false);
  renderWindow()->Render();
  update();
}

void Viewport::frame_selected() {
  if (!renderer_) return;
  const Scene& s = doc_->scene();
  double b[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  auto grow = [&b](const Vec3& p, double r) {
    for (int k = 0; k < 3; ++k) {
      b[2 * k] = std::min(b[2 * k], p[k] - r);
      b[2 * k + 1] = std::max(b[2 * k + 1], p[k] + r);
    }
  };
  const double reach = s.gibbon.arm_length;
  QString what;
  if (s.index_of(selected_) >= 0) {
    grow(s.handhold(selected_).position, 2.0 * reach);  // the hold and the swings around it
    what = QString("handhold %1").arg(selected_);
  } else if (doc_->plan().ok()) {
    for (HandholdId id : doc_->plan().path->handholds) grow(s.handhold(id).position, reach);
    what = "the path";
  } else {
    for (const Handhold& h : s.handholds) grow(h.position, 0.0);
    what = "all handholds";
  }
  if (b[0] > b[1]) return;
  renderer_->ResetCamera(b);
  renderWindow()->Render();
  update();
  emit message("Framed " + what);
}

CameraBookmark Viewport::camera_bookmark() {
  CameraBookmark b;
  if (!renderer_) return b;
  vtkCamera* c = renderer_->GetActiveCamera();
  double v[3];
  c->GetPosition(v);
  b.position = {v[0], v[1], v[2]};
  c->GetFocalPoint(v);
  b.focal_point = {v[0], v[1], v[2]};
  c->GetViewUp(v);
  b.view_up = {v[0], v[1], v[2]};
  b.view_angle = c->GetViewAngle();
  return b;
}

void Viewport::set_camera_bookmark(const CameraBookmark& b) {
  if (!renderer_) return;
  vtkCamera* c = renderer_->GetActiveCamera();
  c->SetPosition(b.position.x, b.position.y, b.position.z);
  c->SetFocalPoint(b.focal_point.x, b.focal_point.y, b.focal_point.z);
  c->SetViewUp(b.view_up.x, b.view_up.y, b.view_up.z);
  c->SetViewAngle(b.view_angle);
  renderer_->ResetCameraClippingRange();
  renderWindow()->Render();
  update();
}

std::optional<Vec3> Viewport::add_point(const QPoint& p) {
  if (!renderer_) return std::nullopt;
  const Scene& s = doc_->scene();
  Vec3 anchor;
  if (s.index_of(selected_) >= 0) {
    anchor = s.handhold(selected_).position;
  } else if (doc_->plan().ok()) {
    double best = 1e300;
    for (HandholdId id : doc_->plan().path->handholds) {
      const QPoint q = screen_position(id);
      const double d = std::hypot(q.x() - p.x(), q.y() - p.y());
      if (d < best) best = d, anchor = s.handhold(id).position;
    }
  } else {
    double f[3];
    renderer_->GetActiveCamera()->GetFocalPoint(f);
    anchor = {f[0], f[1], f[2]};
  }
  // A constant display depth is a plane facing the camera: the one through the anchor.
  const Vec3 at = world_at(p, anchor);
  show_add_preview(at, anchor);
  return at;
}

void Viewport::show_add_preview(const std::optional<Vec3>& at, const Vec3& anchor) {
  preview_ = at;
  if (!at) {
    if (plane_actor_->GetVisibility()) {
      plane_actor_->VisibilityOff();
      marker_actor_->VisibilityOff();
      renderWindow()->Render();
      update();
    }
    return;
  }
  attach_overlays();
  // A square of four reaches around the anchor, in the plane facing the camera.
  double dir[3], up[3];
  vtkCamera* c = renderer_->GetActiveCamera();
  c->GetDirectionOfProjection(dir);
  c->GetViewUp(up);
  const Vec3 n{dir[0], dir[1], dir[2]};
  Vec3 u{up[0], up[1], up[2]};
  u = glm::normalize(u - glm::dot(u, n) * n);
  const Vec3 r = glm::normalize(glm::cross(n, u));
  const double half = 2.0 * doc_->scene().gibbon.arm_length;
  const Vec3 o = anchor - half * r - half * u, p1 = anchor + half * r - half * u, p2 = anchor - half * r + half * u;
  plane_->SetOrigin(o.x, o.y, o.z);
  plane_->SetPoint1(p1.x, p1.y, p1.z);
  plane_->SetPoint2(p2.x, p2.y, p2.z);
  marker_->SetCenter(at->x, at->y, at->z);
  marker_->SetRadius(0.06);
  plane_actor_->VisibilityOn();
  marker_actor_->VisibilityOn();
  renderWindow()->Render();
  update();
}

void Viewport::keyReleaseEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Control) show_add_preview(std::nullopt, {});
  QVTKOpenGLStereoWidget::keyReleaseEvent(e);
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
  return screen_position(s.handhold(id).position);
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
      case QEvent::Enter: {
        // Keys go to the view under the mouse, except while text is being typed elsewhere.
        QWidget* f = QApplication::focusWidget();
        if (!qobject_cast<QLineEdit*>(f) && !qobject_cast<QPlainTextEdit*>(f)) setFocus(Qt::MouseFocusReason);
        break;
      }
      case QEvent::Leave: show_add_preview(std::nullopt, {}); break;
      default: break;
    }
  }
  return QVTKOpenGLStereoWidget::eventFilter(watched, e);
}

bool Viewport::press(QMouseEvent* e) {
  setFocus(Qt::MouseFocusReason);  // a click in the view takes the keys from any field
  empty_press_.reset();
  if (e->button() != Qt::LeftButton || !renderer_) return false;
  if ((e->modifiers() & Qt::ControlModifier) && editable_) {
    // Ctrl+click adds a handhold where the preview shows it: on the plane facing the camera
    // through the selected (or nearest path) handhold.
    if (const std::optional<Vec3> at = add_point(e->pos())) {
      try {
        const HandholdId id = doc_->add_handhold(*at);
        show_add_preview(std::nullopt, {});
        select(id);
        emit message(QString("Added handhold %1 at (%2, %3, %4) m").arg(id).arg(at->x, 0, 'f', 2).arg(at->y, 0, 'f', 2).arg(at->z, 0, 'f', 2));
      } catch (const std::exception& ex) {
        emit message(ex.what());
      }
    }
    return true;
  }
  const HandholdId hit = pick(e->pos());
  if (hit < 0) {
    empty_press_ = e->pos();
    return false;  // the camera turns
  }
  select(hit);
  if (!editable_) return true;
  dragging_ = true;
  set_interactive(true);
  ++gesture_;
  return true;
}

bool Viewport::move(QMouseEvent* e) {
  if (!dragging_) {
    if ((e->modifiers() & Qt::ControlModifier) && editable_ && !(e->buttons() & Qt::LeftButton)) add_point(e->pos());
    else if (preview_) show_add_preview(std::nullopt, {});
    return false;
  }
  if (doc_->scene().index_of(selected_) >= 0) {
    const Vec3 now = doc_->scene().handhold(selected_).position;
    Vec3 to = world_at(e->pos(), now);
    if (e->modifiers() & Qt::ShiftModifier) to = Vec3{now.x, now.y, to.z};  // along the vertical axis only
    const Geometry& mesh = doc_->geometry();
    if (branch_snap_ && !mesh.empty()) {
      if (const std::optional<Handhold> h = on_branch(doc_->scene().handhold(selected_), to, doc_->branches(), mesh)) {
        try {
          doc_->set_handhold(*h, gesture_);
        } catch (const std::exception& ex) {
          emit message(ex.what());
        }
        return true;
      }
    }
    doc_->move_handhold(selected_, to, gesture_);
  }
  return true;
}

bool Viewport::release(QMouseEvent* e) {
  if (empty_press_) {
    // A click on empty space (not a camera turn) deselects, as in Blender, Maya and ParaView.
    const QPoint d = e->pos() - *empty_press_;
    if (e->button() == Qt::LeftButton && d.manhattanLength() <= 3 && selected_ >= 0) select(-1);
    empty_press_.reset();
    return false;
  }
  if (!dragging_) return false;
  dragging_ = false;
  set_interactive(false);
  return true;
}

}  // namespace brachiate::editor
