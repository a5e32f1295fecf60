#pragma once
// The 3D viewport: the view library's scene in a Qt widget, with handhold picking and dragging.
#include <QVTKOpenGLStereoWidget.h>
#include <brachiate/view.hpp>

#include <brachiate/scene_document.hpp>
#include <memory>
#include <optional>
#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;
class vtkActor;
class vtkPlaneSource;
class vtkSphereSource;
class vtkPolyData;

namespace brachiate::editor {

class Document;

// A window container (QVTKOpenGLStereoWidget), not a QOpenGLWidget: with no QOpenGLWidget in the
// main window Qt keeps it a plain raster window, so a viewport frame is one native swap and a
// changed table cell a small copy, instead of an OpenGL composition of the whole window for
// either (three times the cost of a drag step under software OpenGL). Mouse events arrive at the
// embedded QWindow; an event filter takes those of a handhold drag before VTK's interactor.
class Viewport : public QVTKOpenGLStereoWidget {
  Q_OBJECT
 public:
  explicit Viewport(Document* doc, QWidget* parent = nullptr);
  ~Viewport() override;

  void set_time(double t);
  void set_camera(view::Camera c);
  // Centres the view on the selected handhold, a few reaches across (on the path when none is
  // selected), keeping the viewing direction.
  void frame_selected();
  CameraBookmark camera_bookmark();  // the camera now (no name)
  void set_camera_bookmark(const CameraBookmark& b);
  void set_reach_edges(bool on);
  // The scene's mesh solid, translucent or hidden, and the swings it blocks drawn or not.
  void set_mesh_style(view::SceneView::MeshStyle style);
  view::SceneView::MeshStyle mesh_style() const { return mesh_style_; }
  void set_blocked_swings_shown(bool on);
  bool blocked_swings_shown() const { return show_blocked_; }
  void set_snap(double grid);  // 0: off
  // On: a dragged handhold stays on top of the branch nearest the cursor (the document's branches;
  // the nearest point of the mesh while they are not known), its direction and radius updated.
  void set_branch_snap(bool on) { branch_snap_ = on; }
  bool branch_snap() const { return branch_snap_; }
  // Off: clicks select and the camera turns, but nothing is moved, added or deleted.
  void set_editable(bool on) { editable_ = on; }
  bool editable() const { return editable_; }
  // Translucent ghosts of the poses the key-based and the physics solver give for the current
  // moment of the swing: the one(s) the swing's blend is not already all of (weight 0 shows the
  // physics ghost, 1 the key-based one, between both). Only during `swings` when it is not empty
  // (the Swings dock's selection).
  void set_ghost(bool on);
  void set_ghost_swings(std::vector<std::size_t> swings);
  // What the ghosts show now, for the tests: none when hidden.
  const std::optional<RigPose>& ghost_pose(view::SceneView::Ghost which) const { return ghost_pose_[static_cast<int>(which)]; }
  void select(HandholdId id);
  HandholdId selected() const { return selected_; }
  // Where a handhold appears in the widget, in Qt pixels (for picking and for the tests).
  QPoint screen_position(HandholdId id);
  QPoint screen_position(const Vec3& p);  // of a point in the world
  // ---- flight (issue 14): the flight arcs drawn (each flight swing's parabola, from the
  // release to the catch, sky blue over the scene): their number and their points, for the tests.
  std::size_t flight_arcs() const { return flight_arcs_.size(); }
  const std::vector<std::vector<Vec3>>& flight_arc_points() const { return flight_arcs_; }
  // ---- end flight
  HandholdId pick(const QPoint& p, double radius_px = 12.0);
  // Multisamples of the window now: 0 while a handhold is dragged, the still quality otherwise.
  int multisamples();
  // Where a Ctrl+click at `p` adds a handhold: on the plane facing the camera through the
  // selected handhold, else through the path handhold nearest the cursor on screen.
  std::optional<Vec3> add_point(const QPoint& p);
  // The Ctrl+click preview (the plane and the new hold, drawn while the mouse moves with Ctrl
  // held): where it is, or nothing when hidden.
  std::optional<Vec3> add_preview() const { return preview_; }
  int reach_edge_builds() const { return edge_builds_; }  // full rebuilds with reach edges on
  // How the handholds were drawn at the last render (spheres near, points far, none out of view).
  view::SceneView::HoldsDrawn holds_drawn() const { return view_ ? view_->holds_drawn() : view::SceneView::HoldsDrawn{}; }

 signals:
  void selection_changed(HandholdId id);
  void message(const QString& text);

 protected:
  bool eventFilter(QObject* watched, QEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;

 private:
  // Each returns whether the editor took the event (else VTK's camera interactor gets it).
  bool press(QMouseEvent* e);
  bool move(QMouseEvent* e);
  bool release(QMouseEvent* e);
  void rebuild();
  void set_interactive(bool on);
  int still_samples_ = 0;
  Vec3 world_at(const QPoint& p, const Vec3& depth_of);
  Document* doc_;
  std::unique_ptr<view::SceneView> view_;
  vtkRenderer* renderer_ = nullptr;
  view::Camera camera_ = view::Camera::FrameAll;
  bool camera_set_ = false;
  bool reach_edges_ = false;
  view::SceneView::MeshStyle mesh_style_ = view::SceneView::MeshStyle::Solid;
  bool show_blocked_ = false;
  const void* mesh_drawn_ = nullptr;  // the mesh the view has (its vertex storage), to upload it once
  void apply_geometry(bool fresh);
  bool ghost_ = false;
  std::vector<std::size_t> ghost_swings_;
  std::optional<RigPose> ghost_pose_[2];
  void pose_ghost();
  double snap_ = 0.0;
  bool branch_snap_ = false;
  double time_ = 0.0;
  HandholdId selected_ = -1;
  bool dragging_ = false;
  // A press on empty space: deselects on release unless the mouse moved (a camera turn).
  std::optional<QPoint> empty_press_;
  bool force_rebuild_ = false;
  int edge_builds_ = 0;
  void show_add_preview(const std::optional<Vec3>& at, const Vec3& anchor);
  void attach_overlays();
  std::optional<Vec3> preview_;
  vtkSmartPointer<vtkPlaneSource> plane_;
  vtkSmartPointer<vtkSphereSource> marker_;
  vtkSmartPointer<vtkActor> plane_actor_, marker_actor_;
  // ---- flight (issue 14)
  void update_flights();
  std::vector<std::vector<Vec3>> flight_arcs_;
  vtkSmartPointer<vtkPolyData> flight_lines_;
  vtkSmartPointer<vtkActor> flight_actor_;
  // ---- end flight
  bool editable_ = true;
  int gesture_ = 0;
};

}  // namespace brachiate::editor
