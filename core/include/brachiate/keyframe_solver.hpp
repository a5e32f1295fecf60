#pragma once
// The key-based solver (the paper's section 3): contact poses from the isosceles triangle, the
// body on the arc round the locked hold with pendulum timing, the free arm swinging down and
// round the torso, a lateral corrective, two-bone IK for the elbows.
#include <brachiate/solver.hpp>

namespace brachiate {

struct ContactPose {
  Vec3 body{0.0};
  Vec3 axis{0.0};      // span x down, normalised; the rotation axis of the paper's figure 2
  double angle = 0.0;  // between the span and the arm at the first hold, radians
  bool vertical = false;  // the span was vertical and `hint` chose the side
};

// Whether two holds `d` apart can both be held by arms `reach` long: d <= 2 reach, with a relative
// 1e-12 for rounding (a gap of exactly two reaches often comes out 1.5000000000000002 m). The one
// test contact_pose() and the solvers share: the physics solver once tested d <= 2 reach alone,
// so such gaps swung without the key-based guidance.
inline bool within_two_reaches(double d, double reach) { return d <= 2.0 * reach * (1.0 + 1e-12); }

// Both arms one reach long, the span a -> b as base, the body below it. A vertical span puts
// the body on the side of `hint` (any vector; its part across the span is used). Throws
// InvalidArgument when the holds are more than two reaches apart.
ContactPose contact_pose(const Vec3& a, const Vec3& b, double reach, const Vec3& down = {0, 0, -1},
                         const Vec3& hint = {1, 0, 0});

// Half period of a pendulum of length `length` swinging with amplitude `amplitude` (radians):
// 2 sqrt(L/g) K(sin(amplitude / 2)), pi sqrt(L/g) for small swings.
double pendulum_half_period(double length, double gravity, double amplitude);

// Angle of a pendulum released from rest at -amplitude, at time t in [0, half period]; exact
// (Jacobi amplitude from the incomplete elliptic integral).
double pendulum_angle(double length, double gravity, double amplitude, double t);

struct KeyframeSettings {
  double lateral_corrective = 1.0;  // [0, 2]; 1: the body shifts to keep the centre of gravity in the swing plane
  double arm_mass_fraction = 0.08;  // [0, 0.25] of total mass, one arm (lar forelimbs are heavy)

  bool operator==(const KeyframeSettings&) const = default;
};

class KeyframeSolver final : public SwingSolver {
 public:
  // Throws InvalidArgument naming a setting that is NaN or out of its range.
  explicit KeyframeSolver(KeyframeSettings settings = {});
  std::string name() const override { return "keyframe"; }
  SwingResult solve(const SwingInput& input) const override;
  // The pose at local time t of the swing (0 <= t <= duration), without sampling a whole swing.
  RigPose pose_at(const SwingInput& input, double t) const;
  double duration(const SwingInput& input) const;
  // The body's and the free hand's paths over the swing at times 0, step, 2 step, ... up to its
  // duration (the last sample is the contact pose): the reference the physics solver's guidance
  // follows.
  struct Path {
    std::vector<Vec3> body, hand;
  };
  Path reference_path(const SwingInput& input, double step) const;
  const KeyframeSettings& settings() const { return settings_; }

 private:
  KeyframeSettings settings_;
};

}  // namespace brachiate
