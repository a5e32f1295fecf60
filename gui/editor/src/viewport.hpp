#pragma once
// The 3D viewport: the view library's scene in a Qt widget, with handhold picking and dragging.
#include <QVTKOpenGLStereoWidget.h>
#include <brachiate/view.hpp>

#include <memory>

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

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
  void set_reach_edges(bool on);
  void set_snap(double grid);  // 0: off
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
  HandholdId pick(const QPoint& p, double radius_px = 12.0);
  // Multisamples of the window now: 0 while a handhold is dragged, the still quality otherwise.
  int multisamples();

 signals:
  void selection_changed(HandholdId id);

 protected:
  bool eventFilter(QObject* watched, QEvent* e) override;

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
  bool ghost_ = false;
  std::vector<std::size_t> ghost_swings_;
  std::optional<RigPose> ghost_pose_[2];
  void pose_ghost();
  double snap_ = 0.0;
  double time_ = 0.0;
  HandholdId selected_ = -1;
  bool dragging_ = false;
  bool editable_ = true;
  int gesture_ = 0;
};

}  // namespace brachiate::editor
