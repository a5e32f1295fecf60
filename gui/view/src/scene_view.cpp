#include <brachiate/error.hpp>
#include <brachiate/view.hpp>
#include <brachiate/view_vtk.hpp>
#include <vtkLineSource.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCullerCollection.h>
#include <vtkCylinderSource.h>
#include <vtkGlyph3D.h>
#include <vtkImageData.h>
#include <vtkLightKit.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPlaneSource.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>

#include "vtk_image.hpp"

namespace brachiate::view {

namespace {

constexpr double kFur[3] = {0.36, 0.26, 0.18};
constexpr double kSkin[3] = {0.55, 0.43, 0.33};

vtkSmartPointer<vtkActor> actor_for(vtkAlgorithmOutput* port, const double rgb[3]) {
  vtkNew<vtkPolyDataMapper> m;
  m->SetInputConnection(port);
  auto a = vtkSmartPointer<vtkActor>::New();
  a->SetMapper(m);
  a->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  a->GetProperty()->SetSpecular(0.15);
  a->GetProperty()->SetSpecularPower(20);
  return a;
}

// Part radii, metres: a slim, long-armed primate.
double bone_radius(Joint child, double k) {
  switch (child) {
    case Joint::LeftForeArm: case Joint::RightForeArm: return 0.032 * k;  // upper arm
    case Joint::LeftHand: case Joint::RightHand: return 0.026 * k;        // forearm
    case Joint::LeftLeg: case Joint::RightLeg: return 0.038 * k;          // thigh
    case Joint::LeftFoot: case Joint::RightFoot: return 0.028 * k;        // shin
    case Joint::Head: return 0.03 * k;                                     // neck
    default: return 0.0;  // torso and clavicles are drawn as the body
  }
}

}  // namespace

Camera camera_from_name(const std::string& n) {
  if (n == "frame" || n == "frame-all" || n == "all") return Camera::FrameAll;
  if (n == "follow") return Camera::Follow;
  if (n == "side") return Camera::Side;
  if (n == "top") return Camera::Top;
  if (n == "perspective") return Camera::Perspective;
  throw InvalidArgument("camera \"" + n + "\" is unknown; use frame, follow, side, top or perspective");
}

struct SceneView::Impl {
  ViewOptions options;
  const Animation* animation = nullptr;
  double bounds[6] = {0, 1, 0, 1, 0, 1};
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  struct Bone {
    int parent, child;
    vtkSmartPointer<vtkActor> actor;
  };
  // A gibbon figure: capsule limbs, round joints, a body ellipsoid and a head.
  struct Figure {
    std::vector<Bone> bones;
    std::vector<std::pair<int, vtkSmartPointer<vtkActor>>> joints;
    vtkSmartPointer<vtkActor> torso, head;
    void build(Impl& m, const double fur[3], const double skin[3], double opacity);
    void pose(Impl& m, const RigPose& p);
    void show(bool on);
  };
  Figure gibbon, ghost[2];
  vtkSmartPointer<vtkActor> selection, gap;
  vtkNew<vtkPolyData> cloud, path_line, path_holds;
  vtkNew<vtkSphereSource> start_src, goal_src;

  void set_markers(const Scene& s, const std::optional<Path>& path) {
    const Vec3 a = s.handhold(s.start).position, b = s.handhold(s.goal).position;
    start_src->SetCenter(a.x, a.y, a.z);
    goal_src->SetCenter(b.x, b.y, b.z);
    vtkNew<vtkPoints> pp, inner;
    vtkNew<vtkCellArray> cells;
    if (path && path->positions.size() >= 2) {
      for (const Vec3& p : path->positions) pp->InsertNextPoint(p.x, p.y, p.z);
      vtkNew<vtkPolyLine> line;
      line->GetPointIds()->SetNumberOfIds(static_cast<vtkIdType>(path->positions.size()));
      for (vtkIdType i = 0; i < static_cast<vtkIdType>(path->positions.size()); ++i) line->GetPointIds()->SetId(i, i);
      cells->InsertNextCell(line);
      for (std::size_t i = 1; i + 1 < path->positions.size(); ++i)
        inner->InsertNextPoint(path->positions[i].x, path->positions[i].y, path->positions[i].z);
    }
    path_line->SetPoints(pp);
    path_line->SetLines(cells);
    path_holds->SetPoints(inner);
  }
  vtkNew<vtkLineSource> gap_line;
  const Scene* scene = nullptr;
  Vec3 body{0.0};
  double k = 1.0;
  double torso_radius = 0.075;

  void set_transform(vtkActor* a, const Vec3& from, const Vec3& to, double radius_scale_x, double radius_scale_z) {
    const Vec3 d = to - from;
    const double len = std::max(glm::length(d), 1e-6);
    const Vec3 y = d / len;
    const Vec3 helper = std::abs(y.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    const Vec3 x = glm::normalize(glm::cross(y, helper));
    const Vec3 z = glm::cross(x, y);
    const Vec3 c = 0.5 * (from + to);
    vtkNew<vtkMatrix4x4> m;
    for (int r = 0; r < 3; ++r) {
      m->SetElement(r, 0, x[r] * radius_scale_x);
      m->SetElement(r, 1, y[r] * len);
      m->SetElement(r, 2, z[r] * radius_scale_z);
      m->SetElement(r, 3, c[r]);
    }
    a->SetUserMatrix(m);
  }
};

SceneView::SceneView(const Scene& scene, std::optional<Path> path, const Animation* animation, ViewOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.animation = animation;
  m.k = scene.gibbon.arm_length / 0.75;

  // Sky above, a soft key/fill/back light kit.
  // A few dozen props, all usually in view: the frustum culler's per-prop bounds cost more than
  // the drawing it could save.
  m.renderer->GetCullers()->RemoveAllItems();
  m.renderer->GradientBackgroundOn();
  m.renderer->SetBackground(0.80, 0.86, 0.90);
  m.renderer->SetBackground2(0.42, 0.60, 0.80);
  vtkNew<vtkLightKit> lights;
  lights->SetKeyLightIntensity(0.85);
  lights->AddLightsToRenderer(m.renderer);
  if (options.own_window) {
    m.window->SetOffScreenRendering(1);
    m.window->SetMultiSamples(0);
    m.window->SetSize(options.width, options.height);
    m.window->AddRenderer(m.renderer);
  }
  m.scene = &scene;

  // Handholds as spheres; start green, goal red, the path's holds warm.
  vtkNew<vtkPoints> pts;
  Vec3 lo{1e300}, hi{-1e300};
  for (const Handhold& h : scene.handholds) {
    pts->InsertNextPoint(h.position.x, h.position.y, h.position.z);
    lo = glm::min(lo, h.position);
    hi = glm::max(hi, h.position);
  }
  lo -= Vec3{0.3, 0.3, scene.gibbon.arm_length + 0.6};
  hi += Vec3{0.3, 0.3, 0.3};
  m.bounds[0] = lo.x, m.bounds[1] = hi.x, m.bounds[2] = lo.y, m.bounds[3] = hi.y, m.bounds[4] = lo.z, m.bounds[5] = hi.z;
  m.cloud->SetPoints(pts);
  {
    vtkNew<vtkCellArray> verts;
    for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) verts->InsertNextCell(1, &i);
    m.cloud->SetVerts(verts);
  }
  // Handholds as sphere impostors: one screen-facing triangle each, shaded and depth-correct in
  // the fragment shader, so a drag re-uploads 840 points instead of 840 tessellated spheres and
  // the rasteriser sees 1 triangle a hold instead of about 80.
  vtkNew<vtkOpenGLSphereMapper> holds_mapper;
  holds_mapper->SetInputData(m.cloud);
  holds_mapper->SetRadius(0.045f);
  const double wood[3] = {0.45, 0.36, 0.24};
  {
    vtkNew<vtkActor> a;
    a->SetMapper(holds_mapper);
    a->GetProperty()->SetColor(wood[0], wood[1], wood[2]);
    a->GetProperty()->SetSpecular(0.15);
    a->GetProperty()->SetSpecularPower(20);
    m.renderer->AddActor(a);
  }
  const double green[3] = {0.20, 0.70, 0.25}, red[3] = {0.85, 0.22, 0.18}, amber[3] = {0.95, 0.70, 0.20};
  for (auto* src : {m.start_src.Get(), m.goal_src.Get()}) {
    src->SetRadius(0.09);
    src->SetThetaResolution(20);
    src->SetPhiResolution(14);
  }
  m.renderer->AddActor(actor_for(m.start_src->GetOutputPort(), green));
  m.renderer->AddActor(actor_for(m.goal_src->GetOutputPort(), red));
  // The path: a tube through its holds, and amber spheres on them.
  vtkNew<vtkTubeFilter> tube;
  tube->SetInputData(m.path_line);
  tube->SetRadius(0.018);
  tube->SetNumberOfSides(10);
  m.renderer->AddActor(actor_for(tube->GetOutputPort(), amber));  // opaque: see the selection
  vtkNew<vtkSphereSource> amber_ball;
  amber_ball->SetRadius(0.06);
  amber_ball->SetThetaResolution(16);
  amber_ball->SetPhiResolution(10);
  vtkNew<vtkGlyph3D> path_glyphs;
  path_glyphs->SetInputData(m.path_holds);
  path_glyphs->SetSourceConnection(amber_ball->GetOutputPort());
  path_glyphs->ScalingOff();
  m.renderer->AddActor(actor_for(path_glyphs->GetOutputPort(), amber));
  m.set_markers(scene, path);

  if (options.reach_edges) {
    const ReachGraph g(scene);
    vtkNew<vtkCellArray> lines;
    for (const auto& [a, b] : g.edges()) {
      const vtkIdType ids[2] = {scene.index_of(a), scene.index_of(b)};
      lines->InsertNextCell(2, ids);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetLines(lines);
    vtkNew<vtkPolyDataMapper> mp;
    mp->SetInputData(pd);
    vtkNew<vtkActor> a;
    a->SetMapper(mp);
    a->GetProperty()->SetColor(0.5, 0.5, 0.5);
    a->GetProperty()->SetOpacity(0.25);
    m.renderer->AddActor(a);
  }

  if (options.ground) {
    vtkNew<vtkPlaneSource> plane;
    const double gz = lo.z - 1.0;
    const double mx = 0.5 * (hi.x - lo.x) + 2, my = 0.5 * (hi.y - lo.y) + 2;
    const double cx = 0.5 * (hi.x + lo.x), cy = 0.5 * (hi.y + lo.y);
    plane->SetOrigin(cx - mx, cy - my, gz);
    plane->SetPoint1(cx + mx, cy - my, gz);
    plane->SetPoint2(cx - mx, cy + my, gz);
    const double moss[3] = {0.36, 0.47, 0.30};
    auto a = actor_for(plane->GetOutputPort(), moss);
    a->GetProperty()->SetSpecular(0.0);
    m.renderer->AddActor(a);
  }

  m.gibbon.build(m, kFur, kSkin, 1.0);
  const double key_rgb[3] = {0.55, 0.75, 0.95}, physics_rgb[3] = {0.95, 0.45, 0.80};
  m.ghost[0].build(m, key_rgb, key_rgb, 0.35);
  m.ghost[1].build(m, physics_rgb, physics_rgb, 0.35);
  m.ghost[0].show(false);
  m.ghost[1].show(false);

  {
    // The selection: an opaque wire cage round the handhold (a translucent shell would send every
    // frame of a drag through the order-independent transparency passes, which cost more than
    // the rest of the scene under a software rasteriser).
    vtkNew<vtkSphereSource> ring;
    ring->SetRadius(0.11);
    ring->SetThetaResolution(12);
    ring->SetPhiResolution(7);
    const double cyan[3] = {0.2, 0.85, 0.95};
    m.selection = actor_for(ring->GetOutputPort(), cyan);
    m.selection->GetProperty()->SetRepresentationToWireframe();
    m.selection->GetProperty()->SetLineWidth(2);
    m.selection->GetProperty()->LightingOff();
    m.selection->VisibilityOff();
    m.renderer->AddActor(m.selection);
    const double redline[3] = {0.95, 0.1, 0.1};
    m.gap = actor_for(m.gap_line->GetOutputPort(), redline);
    m.gap->GetProperty()->SetLineWidth(4);
    m.gap->GetProperty()->SetLineStipplePattern(0xf0f0);
    m.gap->VisibilityOff();
    m.renderer->AddActor(m.gap);
  }
  if (animation && !animation->frames.empty()) set_pose(animation->frames.front());
  else set_pose(pose_rig(make_rig(scene.gibbon), scene.handhold(scene.start).position - Vec3{0, 0, scene.gibbon.arm_length},
                         Quat(1, 0, 0, 0), {scene.handhold(scene.start).position, scene.handhold(scene.start).position - Vec3{0.1, 0, 0.6}}));
  set_camera(options.camera);
}

SceneView::~SceneView() = default;

vtkRenderer* renderer_of(SceneView& v) { return v.impl_renderer(); }

bool SceneView::update(const Scene& scene, const std::optional<Path>& path, const Animation* animation) {
  Impl& m = *impl_;
  vtkPoints* pts = m.cloud->GetPoints();
  if (m.options.reach_edges || !pts || pts->GetNumberOfPoints() != static_cast<vtkIdType>(scene.handholds.size()))
    return false;  // the caller builds a new view
  for (std::size_t i = 0; i < scene.handholds.size(); ++i) {
    const Vec3& p = scene.handholds[i].position;
    pts->SetPoint(static_cast<vtkIdType>(i), p.x, p.y, p.z);
  }
  pts->Modified();
  m.cloud->Modified();
  m.scene = &scene;
  m.animation = animation;
  m.set_markers(scene, path);
  m.gap->VisibilityOff();
  return true;
}

void SceneView::set_selection(HandholdId id) {
  Impl& m = *impl_;
  const std::ptrdiff_t i = m.scene->index_of(id);
  if (id < 0 || i < 0) {
    m.selection->VisibilityOff();
    return;
  }
  const Vec3 p = m.scene->handholds[static_cast<std::size_t>(i)].position;
  m.selection->SetPosition(p.x, p.y, p.z);
  m.selection->VisibilityOn();
}

void SceneView::set_gap(const std::optional<std::pair<Vec3, Vec3>>& gap) {
  Impl& m = *impl_;
  if (!gap) {
    m.gap->VisibilityOff();
    return;
  }
  m.gap_line->SetPoint1(gap->first.x, gap->first.y, gap->first.z);
  m.gap_line->SetPoint2(gap->second.x, gap->second.y, gap->second.z);
  m.gap->VisibilityOn();
}
const ViewOptions& SceneView::options() const { return impl_->options; }

void SceneView::set_time(double t) {
  if (impl_->animation && !impl_->animation->frames.empty()) set_pose(impl_->animation->sample(t));
}

void SceneView::Impl::Figure::build(Impl& m, const double fur[3], const double skin[3], double opacity) {
  vtkNew<vtkCylinderSource> cyl;
  cyl->SetRadius(1.0);
  cyl->SetHeight(1.0);
  cyl->SetResolution(16);
  vtkNew<vtkSphereSource> unit;
  unit->SetRadius(1.0);
  unit->SetThetaResolution(18);
  unit->SetPhiResolution(12);
  auto add = [&](vtkSmartPointer<vtkActor> a) {
    a->GetProperty()->SetOpacity(opacity);
    m.renderer->AddActor(a);
    return a;
  };
  for (std::size_t j = 1; j < kJointCount; ++j) {
    const double r = bone_radius(static_cast<Joint>(j), m.k);
    if (r <= 0) continue;
    bones.push_back({joint_parent(static_cast<Joint>(j)), static_cast<int>(j), add(actor_for(cyl->GetOutputPort(), fur))});
    for (int end : {joint_parent(static_cast<Joint>(j)), static_cast<int>(j)}) {
      const bool hand = end == static_cast<int>(Joint::LeftHand) || end == static_cast<int>(Joint::RightHand) ||
                        end == static_cast<int>(Joint::LeftFoot) || end == static_cast<int>(Joint::RightFoot);
      auto sph = add(actor_for(unit->GetOutputPort(), hand ? skin : fur));
      sph->SetScale(hand ? 1.15 * r : r);
      joints.emplace_back(end, sph);
    }
  }
  torso = add(actor_for(unit->GetOutputPort(), fur));
  head = add(actor_for(unit->GetOutputPort(), fur));
  head->SetScale(0.058 * m.k);
}

void SceneView::Impl::Figure::show(bool on) {
  for (auto& b : bones) b.actor->SetVisibility(on);
  for (auto& [j, a] : joints) a->SetVisibility(on);
  torso->SetVisibility(on);
  head->SetVisibility(on);
}

void SceneView::Impl::Figure::pose(Impl& m, const RigPose& p) {
  for (auto& b : bones) {
    const double r = bone_radius(static_cast<Joint>(b.child), m.k);
    m.set_transform(b.actor, p.position[static_cast<std::size_t>(b.parent)], p.position[static_cast<std::size_t>(b.child)], r, r);
  }
  for (auto& [j, a] : joints) {
    const Vec3& x = p.position[static_cast<std::size_t>(j)];
    a->SetPosition(x.x, x.y, x.z);
  }
  const Vec3 hips = 0.5 * (p.at(Joint::LeftUpLeg) + p.at(Joint::RightUpLeg));
  const Vec3 neck = p.at(Joint::Neck);
  // The torso ellipsoid spans hips to neck.
  const double len = glm::length(neck - hips) + 0.06 * m.k;
  const Vec3 dir = glm::normalize(neck - hips);
  m.set_transform(torso, 0.5 * (hips + neck) - 0.5 * len * dir, 0.5 * (hips + neck) + 0.5 * len * dir, 0.085 * m.k, 0.07 * m.k);
  // vtkSphereSource has radius 1 along y too: halve the user matrix's y scale.
  vtkMatrix4x4* um = torso->GetUserMatrix();
  for (int r = 0; r < 3; ++r) um->SetElement(r, 1, um->GetElement(r, 1) * 0.5);
  const Vec3 h = p.at(Joint::Head);
  head->SetPosition(h.x, h.y, h.z);
}

void SceneView::set_pose(const RigPose& p) {
  Impl& m = *impl_;
  m.gibbon.pose(m, p);
  m.body = p.body();
  if (m.options.camera == Camera::Follow) set_camera(Camera::Follow);
}

void SceneView::set_ghost(Ghost which, const std::optional<RigPose>& p) {
  Impl& m = *impl_;
  Impl::Figure& g = m.ghost[static_cast<int>(which)];
  g.show(p.has_value());
  if (p) g.pose(m, *p);
}

void SceneView::set_camera(Camera c) {
  Impl& m = *impl_;
  m.options.camera = c;
  vtkCamera* cam = m.renderer->GetActiveCamera();
  const double* b = m.bounds;
  const Vec3 centre{0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
  const double size = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
  cam->SetViewUp(0, 0, 1);
  switch (c) {
    case Camera::FrameAll:
      cam->SetFocalPoint(centre.x, centre.y, centre.z);
      cam->SetPosition(centre.x - 0.1 * size, centre.y - 1.1 * size, centre.z + 0.25 * size);
      break;
    case Camera::Side:
      cam->SetFocalPoint(centre.x, centre.y, centre.z);
      cam->SetPosition(centre.x, centre.y - 1.6 * size, centre.z);
      break;
    case Camera::Top:
      cam->SetFocalPoint(centre.x, centre.y, centre.z);
      cam->SetPosition(centre.x, centre.y, centre.z + 1.6 * size);
      cam->SetViewUp(0, 1, 0);
      break;
    case Camera::Perspective:
      cam->SetFocalPoint(centre.x, centre.y, centre.z);
      cam->SetPosition(centre.x - 0.8 * size, centre.y - 0.9 * size, centre.z + 0.6 * size);
      break;
    case Camera::Follow: {
      const Vec3 f = m.body + Vec3{0, 0, 0.25};
      cam->SetFocalPoint(f.x, f.y, f.z);
      cam->SetPosition(f.x - 0.9, f.y - 3.2, f.z + 0.6);
      break;
    }
  }
  cam->SetViewAngle(30);
  if (c != Camera::Follow) {
    m.renderer->ResetCamera(m.bounds);
    // ResetCamera fits the bounds' sphere; a long forest fills a wide frame better.
    cam->Zoom(std::clamp(0.9 * m.options.width / std::max(1, m.options.height), 1.0, 1.8));
  }
  m.renderer->ResetCameraClippingRange();
}

vtkRenderer* SceneView::impl_renderer() { return impl_->renderer; }

Image SceneView::render() {
  Impl& m = *impl_;
  if (!m.options.own_window) throw InvalidArgument("render: this view draws into its caller's window");
  m.window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(m.window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  return image_from_vtk(grab->GetOutput());
}

Image render_still(const Scene& scene, const Animation* animation, double t, const ViewOptions& options) {
  std::optional<Path> path;
  if (scene.path) {
    Path p;
    for (HandholdId id : *scene.path) {
      p.handholds.push_back(id);
      p.positions.push_back(scene.handhold(id).position);
    }
    path = p;
  } else {
    const PlanResult r = plan(scene);
    if (r.ok()) path = r.path;
  }
  SceneView v(scene, path, animation, options);
  v.set_time(t);
  return v.render();
}

}  // namespace brachiate::view
