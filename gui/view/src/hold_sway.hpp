#pragma once
// The compliant holds' sway in the view (issue 16): each moving hold drawn where its track
// (hold_tracks) has it at the view's time, a sphere in a living branch's green a little larger
// than the handhold's, and a thin line from it up to its rest place while it is displaced. The
// handhold itself stays drawn at rest, so the sag reads as the distance between the two.
#include <brachiate/animation.hpp>
#include <brachiate/compliance.hpp>
#include <brachiate/scene.hpp>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <vector>

class vtkActor;
class vtkPolyData;
class vtkRenderer;

namespace brachiate::view::detail {

class HoldSway {
 public:
  explicit HoldSway(vtkRenderer* renderer);
  ~HoldSway();
  HoldSway(const HoldSway&) = delete;
  HoldSway& operator=(const HoldSway&) = delete;

  // The scene's compliant holds over the animation (none without one, or with branches off).
  void set(const Scene& scene, const Animation* animation);
  // Places them at time t (between frames linearly; before the first and after the last, held).
  void set_time(double t);
  std::size_t holds() const { return tracks_.size(); }
  // Each compliant hold's displacement from rest at time t (as set_time places it).
  std::vector<std::pair<HandholdId, Vec3>> offsets(double t) const;

 private:
  std::vector<HoldTrack> tracks_;
  double fps_ = 60.0;
  Vec3 place(const HoldTrack& track, double t) const;  // a non-empty track's
  vtkNew<vtkPolyData> spheres_, lines_;
  vtkSmartPointer<vtkActor> sphere_actor_, line_actor_;
};

}  // namespace brachiate::view::detail
