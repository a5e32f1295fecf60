#include "hold_sway.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

namespace brachiate::view::detail {

namespace {

constexpr double kSwayRadius = 0.055;              // m: over the handhold's 0.045 m sphere at rest
constexpr double kBranchGreen[3] = {0.55, 0.78, 0.20};  // apart from the start's green and the path's amber
constexpr double kShown = 1e-3;                    // m: the line is drawn from this displacement

}  // namespace

HoldSway::HoldSway(vtkRenderer* renderer) {
  vtkNew<vtkOpenGLSphereMapper> sm;
  sm->SetInputData(spheres_);
  sm->SetRadius(static_cast<float>(kSwayRadius));
  sphere_actor_ = vtkSmartPointer<vtkActor>::New();
  sphere_actor_->SetMapper(sm);
  sphere_actor_->GetProperty()->SetColor(kBranchGreen[0], kBranchGreen[1], kBranchGreen[2]);
  sphere_actor_->GetProperty()->SetSpecular(0.2);
  sphere_actor_->GetProperty()->SetSpecularPower(20);
  sphere_actor_->PickableOff();
  vtkNew<vtkPolyDataMapper> lm;
  lm->SetInputData(lines_);
  line_actor_ = vtkSmartPointer<vtkActor>::New();
  line_actor_->SetMapper(lm);
  line_actor_->GetProperty()->SetColor(kBranchGreen[0], kBranchGreen[1], kBranchGreen[2]);
  line_actor_->GetProperty()->SetLineWidth(2.0f);
  line_actor_->GetProperty()->LightingOff();
  line_actor_->PickableOff();
  renderer->AddActor(sphere_actor_);
  renderer->AddActor(line_actor_);
  set_time(0.0);
}

HoldSway::~HoldSway() = default;

void HoldSway::set(const Scene& scene, const Animation* animation) {
  tracks_ = animation && !animation->frames.empty() ? hold_tracks(scene, *animation) : std::vector<HoldTrack>{};
  fps_ = animation ? animation->fps : 60.0;
  set_time(0.0);
}

// The track's place at time t: between its two frames about t, held at either end.
Vec3 HoldSway::place(const HoldTrack& tr, double t) const {
  const double f = std::clamp(std::isfinite(t) ? t * fps_ : 0.0, 0.0, static_cast<double>(tr.position.size() - 1));
  const auto i = static_cast<std::size_t>(f);
  return i + 1 < tr.position.size() ? glm::mix(tr.position[i], tr.position[i + 1], f - static_cast<double>(i))
                                    : tr.position.back();
}

std::vector<std::pair<HandholdId, Vec3>> HoldSway::offsets(double t) const {
  std::vector<std::pair<HandholdId, Vec3>> out;
  for (const HoldTrack& tr : tracks_) {
    if (tr.position.empty()) continue;
    const Vec3 p = place(tr, t);
    out.push_back({tr.hold, p - tr.rest});
  }
  return out;
}

void HoldSway::set_time(double t) {
  vtkNew<vtkPoints> centres, ends;
  vtkNew<vtkCellArray> verts, segments;
  for (const HoldTrack& tr : tracks_) {
    if (tr.position.empty()) continue;
    const Vec3 p = place(tr, t);
    const vtkIdType c = centres->InsertNextPoint(p.x, p.y, p.z);
    verts->InsertNextCell(1, &c);
    if (glm::length(p - tr.rest) >= kShown) {
      const vtkIdType ids[2] = {ends->InsertNextPoint(tr.rest.x, tr.rest.y, tr.rest.z), ends->InsertNextPoint(p.x, p.y, p.z)};
      segments->InsertNextCell(2, ids);
    }
  }
  spheres_->SetPoints(centres);
  spheres_->SetVerts(verts);
  lines_->SetPoints(ends);
  lines_->SetLines(segments);
  spheres_->Modified();
  lines_->Modified();
  sphere_actor_->SetVisibility(!tracks_.empty());
  line_actor_->SetVisibility(segments->GetNumberOfCells() > 0);
}

}  // namespace brachiate::view::detail
