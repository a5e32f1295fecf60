#include <brachiate/body_mesh.hpp>
#include <brachiate/error.hpp>
#include <brachiate/view.hpp>
#include <brachiate/view_vtk.hpp>
#include <vtkLineSource.h>
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCallbackCommand.h>
#include <vtkCoordinate.h>
#include <vtkDiskSource.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCullerCollection.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3D.h>
#include <vtkImageData.h>
#include <vtkLightKit.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include <brachiate/compliance.hpp>
#include <brachiate/geometry.hpp>

#include "hold_sway.hpp"
#include "vtk_image.hpp"

namespace brachiate::view {

namespace {

constexpr double kFur[3] = {0.36, 0.26, 0.18};
constexpr double kHoldRadius = 0.045, kPathHoldRadius = 0.06, kEndRadius = 0.09;  // metres
// A handhold less than 4 pixels across on screen is drawn as a flat point of about its size (3, 2
// or 1 pixels) instead of a shaded sphere impostor: at that size the two look alike, and the
// point costs a tenth as much under a software rasteriser (at 10,000 handholds the impostors
// were half of a frame). kPointSizes[k] is drawn for diameters from kPointMinPx[k].
constexpr double kSphereMinPx = 4.0;
constexpr float kPointSizes[3] = {3.0f, 2.0f, 1.0f};
constexpr double kPointMinPx[3] = {2.5, 1.5, 0.0};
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
  // The gibbon: the rig's one skinned body mesh (core/body_mesh.hpp), the bind mesh built once
  // per rig and skinned on the CPU each frame; only its points and normals change.
  Rig rig;
  BodyMesh mesh;
  struct Figure {
    SkinnedMesh skinned;  // the vtk arrays below wrap its storage (no copy)
    vtkNew<vtkPolyData> poly;
    vtkNew<vtkDoubleArray> points, normals;
    vtkSmartPointer<vtkActor> actor;
    void build(Impl& m, const double rgb[3], double opacity);
    void set_mesh(Impl& m);  // new topology: after the rig (and so its mesh) changed
    void pose(Impl& m, const RigPose& p);
    void show(bool on);
  };
  Figure gibbon, ghost[2];
  vtkSmartPointer<vtkActor> gap;
  // The scene's mesh, and the swings it blocks (lines between their holds, ticks to the mesh).
  vtkNew<vtkPolyData> mesh_poly, blocked_lines, blocked_ticks;
  vtkSmartPointer<vtkActor> mesh_actor, blocked_actor, tick_actor;
  double hold_bounds[6] = {0, 1, 0, 1, 0, 1};
  // The ground: 1 m below the lowest body of the handholds, or at the foot of the mesh's trees.
  vtkNew<vtkPlaneSource> ground;
  Vec3 ground_lo{0.0}, ground_hi{0.0};
  double ground_z = 0.0;
  void place_ground(const Vec3& lo, const Vec3& hi, double z) {
    ground_lo = lo, ground_hi = hi, ground_z = z;
    const double mx = 0.5 * (hi.x - lo.x) + 2, my = 0.5 * (hi.y - lo.y) + 2;
    const double cx = 0.5 * (hi.x + lo.x), cy = 0.5 * (hi.y + lo.y);
    ground->SetOrigin(cx - mx, cy - my, z);
    ground->SetPoint1(cx + mx, cy - my, z);
    ground->SetPoint2(cx - mx, cy + my, z);
  }
  // The selection: two rings drawn over the scene in screen space round the selected handhold
  // (cyan, a dark edge outside), never over its colour: a selected start stays green.
  vtkNew<vtkDiskSource> ring, ring_edge;
  vtkNew<vtkActor2D> selection, selection_edge;
  Vec3 selected_at{0.0};
  double selected_radius = kHoldRadius;
  vtkNew<vtkPolyData> cloud, path_line, path_holds;
  // The handholds by level of detail, chosen before each render from their size on screen:
  // shaded sphere impostors and three sizes of flat points, each its own copy of its points.
  // Those out of view are drawn by none. The selected handhold (the one a drag moves) is drawn
  // by an actor of its own, so a drag step hands VTK one point instead of the whole forest.
  vtkNew<vtkPolyData> near_holds, far_holds[3], sel_hold;
  vtkSmartPointer<vtkActor> near_actor, far_actor[3], sel_sphere, sel_point;
  std::vector<vtkIdType> lod_near, lod_far[3];
  vtkIdType sel_index = -1;
  bool others_moved = true, sel_moved = true;  // since the last choice
  // The path, its holds and the start and goal also as points and a line of a few pixels,
  // hidden inside their spheres and tube when near, their least size on screen when far: the
  // path stays in sight among 10,000 handholds.
  vtkNew<vtkPolyData> ends;
  vtkMTimeType lod_camera = 0;
  int lod_size[2] = {0, 0};
  vtkNew<vtkCallbackCommand> before_render;
  unsigned long observer = 0;
  HoldsDrawn drawn;
  void choose_detail();
  void place_selection();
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
    vtkNew<vtkCellArray> verts;
    for (vtkIdType i = 0; i < inner->GetNumberOfPoints(); ++i) verts->InsertNextCell(1, &i);
    path_holds->SetVerts(verts);
    vtkNew<vtkPoints> ep;
    ep->InsertNextPoint(a.x, a.y, a.z);
    ep->InsertNextPoint(b.x, b.y, b.z);
    ends->SetPoints(ep);
  }
  vtkNew<vtkLineSource> gap_line;
  const Scene* scene = nullptr;
  Vec3 body{0.0};
  std::unique_ptr<detail::HoldSway> sway;  // compliant holds where their tracks have them (issue 16)
  // --- bark bending (issue 16): the mesh near each compliant hold bends with it (branch_bend
  // along each hold's direction: the view has no branch centre lines); only its points change.
  Geometry bark;
  BranchBend bend;
  std::vector<std::uint32_t> bent;  // the vertices moved off rest at the last bend_bark
  double time = 0.0;
  void rebend() { bend = bark.empty() || !scene ? BranchBend{} : branch_bend(bark, *scene); }
  void bend_bark(double t) {
    vtkPoints* pts = mesh_poly->GetPoints();
    if (!pts || (bent.empty() && bend.empty())) return;
    const std::vector<Vec3>& rest = bark.vertices();
    for (std::uint32_t v : bent) pts->SetPoint(v, rest[v].x, rest[v].y, rest[v].z);
    bent.clear();
    if (!bend.empty()) {
      std::vector<Vec3> moved(bend.holds.size(), Vec3{0.0});
      for (const auto& [id, d] : sway->offsets(t))
        for (std::size_t i = 0; i < bend.holds.size(); ++i)
          if (bend.holds[i] == id) moved[i] = d;
      for (std::size_t k = 0; k < bend.vertices.size(); ++k) {
        Vec3 p = rest[bend.vertices[k]];
        for (std::size_t j = 0; j < 3; ++j) p += static_cast<double>(bend.weights[k][j]) * moved[bend.joints[k][j]];
        pts->SetPoint(bend.vertices[k], p.x, p.y, p.z);
        bent.push_back(bend.vertices[k]);
      }
    }
    pts->Modified();
    mesh_poly->Modified();
  }
  // --- end bark bending
};

SceneView::SceneView(const Scene& scene, std::optional<Path> path, const Animation* animation, ViewOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.animation = animation;
  m.rig = make_rig(scene.gibbon);
  m.mesh = make_body_mesh(m.rig);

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
  std::copy(m.bounds, m.bounds + 6, m.hold_bounds);
  m.cloud->SetPoints(pts);
  // Near handholds as sphere impostors: one screen-facing triangle each, shaded and depth-correct
  // in the fragment shader (1 triangle a hold instead of about 80 for a tessellated sphere).
  const double wood[3] = {0.45, 0.36, 0.24};
  auto sphere_actor = [&](vtkPolyData* input) {
    vtkNew<vtkOpenGLSphereMapper> sm;
    sm->SetInputData(input);
    sm->SetRadius(static_cast<float>(kHoldRadius));
    auto a = vtkSmartPointer<vtkActor>::New();
    a->SetMapper(sm);
    a->GetProperty()->SetColor(wood[0], wood[1], wood[2]);
    a->GetProperty()->SetSpecular(0.15);
    a->GetProperty()->SetSpecularPower(20);
    m.renderer->AddActor(a);
    return a;
  };
  m.near_actor = sphere_actor(m.near_holds);
  m.sel_sphere = sphere_actor(m.sel_hold);
  // Far ones as flat points in the colour a small lit sphere averages to.
  auto point_actor = [&](vtkPolyData* input, float size) {
    vtkNew<vtkPolyDataMapper> pm;
    pm->SetInputData(input);
    auto a = vtkSmartPointer<vtkActor>::New();
    a->SetMapper(pm);
    a->GetProperty()->SetColor(0.38, 0.31, 0.22);
    a->GetProperty()->LightingOff();
    a->GetProperty()->SetPointSize(size);
    m.renderer->AddActor(a);
    return a;
  };
  for (int k = 0; k < 3; ++k) m.far_actor[k] = point_actor(m.far_holds[k], kPointSizes[k]);
  m.sel_point = point_actor(m.sel_hold, kPointSizes[0]);
  m.sel_sphere->VisibilityOff();
  m.sel_point->VisibilityOff();
  const double green[3] = {0.20, 0.70, 0.25}, red[3] = {0.85, 0.22, 0.18}, amber[3] = {0.95, 0.70, 0.20};
  for (auto* src : {m.start_src.Get(), m.goal_src.Get()}) {
    src->SetRadius(kEndRadius);
    src->SetThetaResolution(20);
    src->SetPhiResolution(14);
  }
  m.renderer->AddActor(actor_for(m.start_src->GetOutputPort(), green));
  m.renderer->AddActor(actor_for(m.goal_src->GetOutputPort(), red));
  {
    vtkNew<vtkCellArray> two;
    for (vtkIdType i = 0; i < 2; ++i) two->InsertNextCell(1, &i);
    m.ends->SetVerts(two);
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetNumberOfComponents(3);
    rgb->InsertNextTuple3(255 * green[0], 255 * green[1], 255 * green[2]);
    rgb->InsertNextTuple3(255 * red[0], 255 * red[1], 255 * red[2]);
    m.ends->GetCellData()->SetScalars(rgb);
    vtkNew<vtkPolyDataMapper> em;
    em->SetInputData(m.ends);
    vtkNew<vtkActor> a;
    a->SetMapper(em);
    a->GetProperty()->SetRenderPointsAsSpheres(true);
    a->GetProperty()->SetPointSize(8);
    m.renderer->AddActor(a);
  }
  // The path: a tube through its holds, and amber spheres on them.
  vtkNew<vtkTubeFilter> tube;
  tube->SetInputData(m.path_line);
  tube->SetRadius(0.018);
  tube->SetNumberOfSides(10);
  m.renderer->AddActor(actor_for(tube->GetOutputPort(), amber));  // opaque: see the selection
  vtkNew<vtkSphereSource> amber_ball;
  amber_ball->SetRadius(kPathHoldRadius);
  amber_ball->SetThetaResolution(16);
  amber_ball->SetPhiResolution(10);
  vtkNew<vtkGlyph3D> path_glyphs;
  path_glyphs->SetInputData(m.path_holds);
  path_glyphs->SetSourceConnection(amber_ball->GetOutputPort());
  path_glyphs->ScalingOff();
  m.renderer->AddActor(actor_for(path_glyphs->GetOutputPort(), amber));
  {
    vtkNew<vtkPolyDataMapper> lm, hm;
    lm->SetInputData(m.path_line);
    hm->SetInputData(m.path_holds);
    vtkNew<vtkActor> line, holds;
    line->SetMapper(lm);
    line->GetProperty()->SetColor(amber[0], amber[1], amber[2]);
    line->GetProperty()->SetLineWidth(3);
    line->GetProperty()->LightingOff();
    holds->SetMapper(hm);
    holds->GetProperty()->SetColor(amber[0], amber[1], amber[2]);
    holds->GetProperty()->SetRenderPointsAsSpheres(true);
    holds->GetProperty()->SetPointSize(5);
    m.renderer->AddActor(line);
    m.renderer->AddActor(holds);
  }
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
    vtkPlaneSource* plane = m.ground;
    m.place_ground(lo, hi, lo.z - 1.0);
    const double moss[3] = {0.36, 0.47, 0.30};
    auto a = actor_for(plane->GetOutputPort(), moss);
    a->GetProperty()->SetSpecular(0.0);
    m.renderer->AddActor(a);
  }

  m.gibbon.build(m, kFur, 1.0);
  const double key_rgb[3] = {0.55, 0.75, 0.95}, physics_rgb[3] = {0.95, 0.45, 0.80};
  m.ghost[0].build(m, key_rgb, 0.35);
  m.ghost[1].build(m, physics_rgb, 0.35);
  m.ghost[0].show(false);
  m.ghost[1].show(false);

  {
    // The selection rings are opaque (a translucent shell would send every frame of a drag
    // through the order-independent transparency passes, which cost more than the rest of the
    // scene under a software rasteriser).
    const double cyan[3] = {0.2, 0.85, 0.95}, dark[3] = {0.05, 0.12, 0.16};
    for (auto [src, actor, rgb] : {std::tuple{m.ring.Get(), m.selection.Get(), cyan}, std::tuple{m.ring_edge.Get(), m.selection_edge.Get(), dark}}) {
      src->SetCircumferentialResolution(40);
      src->SetRadialResolution(1);
      vtkNew<vtkPolyDataMapper2D> mapper;
      mapper->SetInputConnection(src->GetOutputPort());
      actor->SetMapper(mapper);
      actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
      actor->GetPositionCoordinate()->SetCoordinateSystemToWorld();
      actor->VisibilityOff();
      m.renderer->AddActor2D(actor);
    }
    // The mesh: bark with a faint sheen (the handholds on it drawn pale). Normals split at
    // sharp edges, so a post's faces stay flat and a branch's tube round.
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(m.mesh_poly);
    normals->SetFeatureAngle(50);
    const double bark[3] = {0.40, 0.31, 0.23};
    m.mesh_actor = actor_for(normals->GetOutputPort(), bark);
    m.mesh_actor->GetProperty()->SetSpecular(0.08);
    m.mesh_actor->GetProperty()->SetDiffuse(0.9);
    m.mesh_actor->GetProperty()->SetAmbient(0.15);
    m.mesh_actor->PickableOff();
    m.mesh_actor->VisibilityOff();
    m.renderer->AddActor(m.mesh_actor);
    auto line_actor = [&](vtkPolyData* pd, const double rgb[3], float width, int stipple) {
      vtkNew<vtkPolyDataMapper> lm;
      lm->SetInputData(pd);
      auto a = vtkSmartPointer<vtkActor>::New();
      a->SetMapper(lm);
      a->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
      a->GetProperty()->SetLineWidth(width);
      a->GetProperty()->LightingOff();
      if (stipple) a->GetProperty()->SetLineStipplePattern(stipple);
      a->PickableOff();
      a->VisibilityOff();
      m.renderer->AddActor(a);
      return a;
    };
    // Violet, apart from the path's amber, the goal's and the gap's red and the selection's cyan.
    const double violet[3] = {0.72, 0.30, 0.95}, tick[3] = {0.95, 0.12, 0.45};
    m.blocked_actor = line_actor(m.blocked_lines, violet, 2.5f, 0xff00);
    m.tick_actor = line_actor(m.blocked_ticks, tick, 3.0f, 0);
    m.tick_actor->GetProperty()->SetPointSize(6);
    m.tick_actor->GetProperty()->SetRenderPointsAsSpheres(true);
    const double redline[3] = {0.95, 0.1, 0.1};
    m.gap = actor_for(m.gap_line->GetOutputPort(), redline);
    m.gap->GetProperty()->SetLineWidth(4);
    m.gap->GetProperty()->SetLineStipplePattern(0xf0f0);
    m.gap->VisibilityOff();
    m.renderer->AddActor(m.gap);
  }
  m.sway = std::make_unique<detail::HoldSway>(m.renderer);
  m.sway->set(scene, animation);
  if (animation && !animation->frames.empty()) set_pose(animation->frames.front());
  else set_pose(pose_rig(m.rig, scene.handhold(scene.start).position - Vec3{0, 0, scene.gibbon.arm_length},
                         Quat(1, 0, 0, 0), {scene.handhold(scene.start).position, scene.handhold(scene.start).position - Vec3{0.1, 0, 0.6}}));
  set_camera(options.camera);
  // The level of detail and the selection ring's size follow the camera: chosen as each render starts.
  m.before_render->SetClientData(&m);
  m.before_render->SetCallback([](vtkObject*, unsigned long, void* impl, void*) {
    auto* i = static_cast<Impl*>(impl);
    i->choose_detail();
    i->place_selection();
  });
  m.observer = m.renderer->AddObserver(vtkCommand::StartEvent, m.before_render);
}

void SceneView::Impl::choose_detail() {
  vtkCamera* cam = renderer->GetActiveCamera();
  const int* size = renderer->GetSize();
  const bool view_changed = cam->GetMTime() != lod_camera || size[0] != lod_size[0] || size[1] != lod_size[1];
  if (!view_changed && !others_moved && !sel_moved) return;
  lod_camera = cam->GetMTime();
  lod_size[0] = size[0], lod_size[1] = size[1];
  const double aspect = size[1] > 0 ? static_cast<double>(size[0]) / size[1] : 1.0;
  double m[16];
  vtkMatrix4x4::DeepCopy(m, cam->GetCompositeProjectionTransformMatrix(aspect, -1, 1));
  const double focal = cam->GetProjectionTransformMatrix(aspect, -1, 1)->GetElement(1, 1);
  // A handhold's radius on screen in pixels is r * focal * (height / 2) / w, w its clip coordinate.
  const double px = kHoldRadius * focal * 0.5 * size[1];
  const double rx = kHoldRadius * focal / std::max(aspect, 1e-9), ry = kHoldRadius * focal;  // in clip units
  vtkPoints* pts = cloud->GetPoints();
  // -1: out of view; 0: a sphere; 1 + k: a point of kPointSizes[k].
  auto level = [&](const double* p) {
    const double x = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3];
    const double y = m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7];
    const double w = m[12] * p[0] + m[13] * p[1] + m[14] * p[2] + m[15];
    // Out of view: behind the camera, or beyond the frustum's sides by more than the radius.
    if (w <= 1e-9 || std::abs(x) > w + rx || std::abs(y) > w + ry) return -1;
    const double d = 2.0 * px / w;  // across on screen, pixels
    return d >= kSphereMinPx ? 0 : d >= kPointMinPx[0] ? 1 : d >= kPointMinPx[1] ? 2 : 3;
  };
  drawn = {};
  auto count = [this](int l) { (l < 0 ? drawn.culled : l == 0 ? drawn.spheres : drawn.points) += 1; };
  if (view_changed || others_moved) {
    std::vector<vtkIdType> near, far[3];
    const vtkIdType n = pts->GetNumberOfPoints();
    for (vtkIdType i = 0; i < n; ++i) {
      if (i == sel_index) continue;
      const int l = level(pts->GetPoint(i));
      count(l);
      if (l == 0) near.push_back(i);
      else if (l > 0) far[l - 1].push_back(i);
    }
    // Only what changed is handed to VTK (each hand-over re-uploads that actor's buffers).
    auto hand_over = [&](std::vector<vtkIdType>& ids, std::vector<vtkIdType>& kept, vtkPolyData* pd, vtkActor* a) {
      if (ids == kept && !others_moved) return;
      vtkNew<vtkPoints> own;
      own->SetDataTypeToFloat();
      own->SetNumberOfPoints(static_cast<vtkIdType>(ids.size()));
      vtkNew<vtkCellArray> verts;
      verts->AllocateExact(static_cast<vtkIdType>(ids.size()), static_cast<vtkIdType>(ids.size()));
      for (vtkIdType k = 0; k < static_cast<vtkIdType>(ids.size()); ++k) {
        own->SetPoint(k, pts->GetPoint(ids[static_cast<std::size_t>(k)]));
        verts->InsertNextCell(1, &k);
      }
      pd->SetPoints(own);
      pd->SetVerts(verts);
      a->SetVisibility(!ids.empty());
      kept = std::move(ids);
    };
    hand_over(near, lod_near, near_holds, near_actor);
    for (int k = 0; k < 3; ++k) hand_over(far[k], lod_far[k], far_holds[k], far_actor[k]);
  } else {
    drawn.spheres = lod_near.size();
    drawn.points = lod_far[0].size() + lod_far[1].size() + lod_far[2].size();
    drawn.culled = static_cast<std::size_t>(pts->GetNumberOfPoints()) - drawn.spheres - drawn.points - (sel_index >= 0 ? 1 : 0);
  }
  others_moved = false;
  sel_moved = false;
  sel_sphere->VisibilityOff();
  sel_point->VisibilityOff();
  if (sel_index < 0 || sel_index >= pts->GetNumberOfPoints()) return;
  const int l = level(pts->GetPoint(sel_index));
  count(l);
  if (l < 0) return;
  vtkNew<vtkPoints> one;
  one->SetDataTypeToFloat();
  one->InsertNextPoint(pts->GetPoint(sel_index));
  vtkNew<vtkCellArray> vert;
  const vtkIdType zero = 0;
  vert->InsertNextCell(1, &zero);
  sel_hold->SetPoints(one);
  sel_hold->SetVerts(vert);
  (l == 0 ? sel_sphere : sel_point)->VisibilityOn();
  if (l > 0) sel_point->GetProperty()->SetPointSize(kPointSizes[l - 1]);
}

void SceneView::Impl::place_selection() {
  if (!selection->GetVisibility()) return;
  // The ring hugs the handhold's sphere as drawn, and never shrinks below 7 pixels.
  vtkCamera* cam = renderer->GetActiveCamera();
  const int* size = renderer->GetSize();
  const double aspect = size[1] > 0 ? static_cast<double>(size[0]) / size[1] : 1.0;
  vtkMatrix4x4* c = cam->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
  const double w = c->GetElement(3, 0) * selected_at.x + c->GetElement(3, 1) * selected_at.y +
                   c->GetElement(3, 2) * selected_at.z + c->GetElement(3, 3);
  const double focal = cam->GetProjectionTransformMatrix(aspect, -1, 1)->GetElement(1, 1);
  const double r = w > 1e-9 ? selected_radius * focal * 0.5 * size[1] / w : 0.0;
  const double inner = std::max(7.0, r + 2.5);
  ring->SetInnerRadius(inner);
  ring->SetOuterRadius(inner + 2.5);
  ring_edge->SetInnerRadius(inner + 2.5);
  ring_edge->SetOuterRadius(inner + 3.5);
}

SceneView::HoldsDrawn SceneView::holds_drawn() const { return impl_->drawn; }

SceneView::~SceneView() {
  // The renderer may outlive the view in its caller's window (the editor's): it must not call back.
  impl_->renderer->RemoveObserver(impl_->observer);
}

vtkRenderer* renderer_of(SceneView& v) { return v.impl_renderer(); }

bool SceneView::update(const Scene& scene, const std::optional<Path>& path, const Animation* animation) {
  Impl& m = *impl_;
  vtkPoints* pts = m.cloud->GetPoints();
  if (m.options.reach_edges || !pts || pts->GetNumberOfPoints() != static_cast<vtkIdType>(scene.handholds.size()))
    return false;  // the caller builds a new view
  // A drag step moves one handhold: write only the points that changed, and mark the cloud modified
  // (which re-uploads its buffers) only when one did. Playback and selection edits change none.
  bool moved = false;
  auto changed = [&](std::size_t i) {
    moved = true;
    (static_cast<vtkIdType>(i) == m.sel_index ? m.sel_moved : m.others_moved) = true;
  };
  if (pts->GetDataType() == VTK_FLOAT) {
    auto* xyz = static_cast<float*>(pts->GetVoidPointer(0));
    for (std::size_t i = 0; i < scene.handholds.size(); ++i, xyz += 3) {
      const Vec3& p = scene.handholds[i].position;
      const float v[3] = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
      if (xyz[0] != v[0] || xyz[1] != v[1] || xyz[2] != v[2]) xyz[0] = v[0], xyz[1] = v[1], xyz[2] = v[2], changed(i);
    }
  } else {
    for (std::size_t i = 0; i < scene.handholds.size(); ++i) {
      const Vec3& p = scene.handholds[i].position;
      double q[3];
      pts->GetPoint(static_cast<vtkIdType>(i), q);
      if (q[0] != p.x || q[1] != p.y || q[2] != p.z) pts->SetPoint(static_cast<vtkIdType>(i), p.x, p.y, p.z), changed(i);
    }
  }
  if (moved) {
    pts->GetData()->Modified();
    pts->Modified();
    m.cloud->Modified();
  }
  m.scene = &scene;
  m.animation = animation;
  if (!(scene.gibbon == m.rig.params)) {  // a new build: a new body mesh (cached by the core)
    m.rig = make_rig(scene.gibbon);
    m.mesh = make_body_mesh(m.rig);
    for (Impl::Figure* f : {&m.gibbon, &m.ghost[0], &m.ghost[1]}) f->set_mesh(m);
  }
  m.set_markers(scene, path);
  m.gap->VisibilityOff();
  m.sway->set(scene, animation);
  m.rebend();  // bark bending (issue 16): the holds may have changed
  m.bend_bark(m.time);
  return true;
}

void SceneView::set_selection(HandholdId id) {
  Impl& m = *impl_;
  const std::ptrdiff_t i = m.scene->index_of(id);
  if (i != m.sel_index) {  // the old one goes back into the forest, the new one comes out of it
    m.sel_index = i;
    m.others_moved = true;
  }
  if (id < 0 || i < 0) {
    m.selection->VisibilityOff();
    m.selection_edge->VisibilityOff();
    return;
  }
  const Vec3 p = m.scene->handholds[static_cast<std::size_t>(i)].position;
  m.selected_at = p;
  bool on_path = false;
  for (vtkIdType k = 0; k < m.path_holds->GetNumberOfPoints() && !on_path; ++k) {
    double q[3];
    m.path_holds->GetPoint(k, q);
    on_path = q[0] == p.x && q[1] == p.y && q[2] == p.z;
  }
  m.selected_radius = (id == m.scene->start || id == m.scene->goal) ? kEndRadius : on_path ? kPathHoldRadius : kHoldRadius;
  for (vtkActor2D* a : {m.selection.Get(), m.selection_edge.Get()}) {
    a->GetPositionCoordinate()->SetValue(p.x, p.y, p.z);
    a->VisibilityOn();
  }
  m.place_selection();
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
void SceneView::set_geometry(const Geometry& mesh, MeshStyle style) {
  Impl& m = *impl_;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (const Vec3& v : mesh.vertices()) pts->InsertNextPoint(v.x, v.y, v.z);
  vtkNew<vtkCellArray> tris;
  for (const Triangle& t : mesh.triangles()) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    tris->InsertNextCell(3, ids);
  }
  m.mesh_poly->Initialize();
  m.mesh_poly->SetPoints(pts);
  m.mesh_poly->SetPolys(tris);
  m.mesh_poly->Modified();
  m.bark = mesh;  // bark bending (issue 16)
  m.bent.clear();
  m.rebend();
  m.bend_bark(m.time);
  std::copy(m.hold_bounds, m.hold_bounds + 6, m.bounds);
  const double* hb = m.hold_bounds;
  const Vec3 hlo{hb[0], hb[2], hb[4]}, hhi{hb[1], hb[3], hb[5]};
  if (!mesh.empty()) {
    const Bounds b = mesh.bounds();
    m.bounds[0] = std::min(m.bounds[0], b.min.x), m.bounds[1] = std::max(m.bounds[1], b.max.x);
    m.bounds[2] = std::min(m.bounds[2], b.min.y), m.bounds[3] = std::max(m.bounds[3], b.max.y);
    m.bounds[4] = std::min(m.bounds[4], b.min.z), m.bounds[5] = std::max(m.bounds[5], b.max.z);
    // The trees stand on the ground rather than through it.
    m.place_ground(glm::min(hlo, b.min), glm::max(hhi, b.max), std::min(hlo.z - 1.0, b.min.z));
  } else {
    m.place_ground(hlo, hhi, hlo.z - 1.0);
  }
  set_mesh_style(mesh.empty() ? MeshStyle::Hidden : style);
}

void SceneView::set_mesh_style(MeshStyle style) {
  Impl& m = *impl_;
  const bool any = m.mesh_poly->GetNumberOfPolys() > 0;
  m.mesh_actor->SetVisibility(any && style != MeshStyle::Hidden);
  // Translucent: the back faces are culled, so a trunk reads as one veil, not two.
  m.mesh_actor->GetProperty()->SetOpacity(style == MeshStyle::Translucent ? 0.3 : 1.0);
  m.mesh_actor->GetProperty()->SetBackfaceCulling(style == MeshStyle::Translucent);
  // Among drawn bark the handholds are pale, grip-worn wood: wood-coloured holds on bark vanish.
  const bool bark = any && style != MeshStyle::Hidden;
  const Vec3 sphere = bark ? Vec3{0.93, 0.89, 0.76} : Vec3{0.45, 0.36, 0.24};  // bone, apart from the amber path
  const Vec3 point = bark ? Vec3{0.84, 0.80, 0.68} : Vec3{0.38, 0.31, 0.22};  // what a small lit sphere averages to
  for (vtkActor* a : {m.near_actor.Get(), m.sel_sphere.Get()}) a->GetProperty()->SetColor(sphere.x, sphere.y, sphere.z);
  for (vtkActor* a : {m.far_actor[0].Get(), m.far_actor[1].Get(), m.far_actor[2].Get(), m.sel_point.Get()})
    a->GetProperty()->SetColor(point.x, point.y, point.z);
}

void SceneView::set_blocked_swings(const Scene& scene, const std::vector<BlockedSwing>& blocked) {
  Impl& m = *impl_;
  vtkNew<vtkPoints> lp, tp;
  vtkNew<vtkCellArray> lines, ticks, verts;  // verts: a dot where each swing meets the mesh
  for (const BlockedSwing& b : blocked) {
    const auto ia = scene.index_of(b.a), ib = scene.index_of(b.b);
    if (ia < 0 || ib < 0) continue;
    const Vec3 pa = scene.handholds[static_cast<std::size_t>(ia)].position;
    const Vec3 pb = scene.handholds[static_cast<std::size_t>(ib)].position;
    const vtkIdType l[2] = {lp->InsertNextPoint(pa.x, pa.y, pa.z), lp->InsertNextPoint(pb.x, pb.y, pb.z)};
    lines->InsertNextCell(2, l);
    const vtkIdType t[2] = {tp->InsertNextPoint(b.on_path.x, b.on_path.y, b.on_path.z),
                            tp->InsertNextPoint(b.on_mesh.x, b.on_mesh.y, b.on_mesh.z)};
    ticks->InsertNextCell(2, t);
    verts->InsertNextCell(1, &t[1]);
  }
  m.blocked_lines->Initialize();
  m.blocked_lines->SetPoints(lp);
  m.blocked_lines->SetLines(lines);
  m.blocked_lines->Modified();
  m.blocked_ticks->Initialize();
  m.blocked_ticks->SetPoints(tp);
  m.blocked_ticks->SetLines(ticks);
  m.blocked_ticks->SetVerts(verts);
  m.blocked_ticks->Modified();
  const bool on = lines->GetNumberOfCells() > 0;
  m.blocked_actor->SetVisibility(on);
  m.tick_actor->SetVisibility(on);
}

const ViewOptions& SceneView::options() const { return impl_->options; }

void SceneView::set_time(double t) {
  if (impl_->animation && !impl_->animation->frames.empty()) set_pose(impl_->animation->sample(t));
  impl_->sway->set_time(t);
  impl_->time = t;  // bark bending (issue 16)
  impl_->bend_bark(t);
}

void SceneView::Impl::Figure::build(Impl& m, const double rgb[3], double opacity) {
  points->SetNumberOfComponents(3);
  normals->SetNumberOfComponents(3);
  normals->SetName("Normals");
  set_mesh(m);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();
  actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  // Soft fur: one colour, smooth (Gouraud) shading from the mesh's own normals, a faint sheen.
  vtkProperty* prop = actor->GetProperty();
  prop->SetColor(rgb[0], rgb[1], rgb[2]);
  prop->SetInterpolationToGouraud();
  prop->SetAmbient(0.12);
  prop->SetDiffuse(0.85);
  prop->SetSpecular(0.08);
  prop->SetSpecularPower(12);
  prop->SetOpacity(opacity);
  prop->BackfaceCullingOn();  // the mesh is closed: its back faces are never seen
  m.renderer->AddActor(actor);
}

void SceneView::Impl::Figure::set_mesh(Impl& m) {
  const BodyMesh& b = m.mesh;
  skinned.positions = b.positions;
  skinned.normals = b.normals;
  const auto n = static_cast<vtkIdType>(b.positions.size());
  // Vec3 is three contiguous doubles: the arrays point into `skinned` (save = 1: VTK never frees).
  points->SetArray(&skinned.positions[0].x, 3 * n, 1);
  normals->SetArray(&skinned.normals[0].x, 3 * n, 1);
  vtkNew<vtkPoints> pts;
  pts->SetData(points);
  poly->SetPoints(pts);
  poly->GetPointData()->SetNormals(normals);
  vtkNew<vtkTypeInt32Array> connectivity;
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(3 * b.triangles.size()));
  vtkIdType k = 0;
  for (const auto& t : b.triangles)
    for (std::uint32_t v : t) connectivity->SetValue(k++, static_cast<vtkTypeInt32>(v));
  vtkNew<vtkCellArray> tris;
  tris->SetData(3, connectivity);
  poly->SetPolys(tris);
  poly->Modified();
}

void SceneView::Impl::Figure::show(bool on) { actor->SetVisibility(on); }

void SceneView::Impl::Figure::pose(Impl& m, const RigPose& p) {
  skin(m.mesh, m.rig, p, skinned);  // same size: the storage the arrays wrap stays put
  points->Modified();
  normals->Modified();
  poly->GetPoints()->Modified();
  poly->Modified();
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
