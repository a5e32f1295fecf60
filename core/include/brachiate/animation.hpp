#pragma once
// A whole path as frames at a fixed rate, with contact events and per-swing diagnostics.
#include <brachiate/planner.hpp>
#include <brachiate/solver.hpp>

#include <string>
#include <vector>

namespace brachiate {

struct ContactEvent {
  enum class Kind { Grasp, Release };
  Kind kind = Kind::Grasp;
  Hand hand = Hand::Left;
  HandholdId hold = -1;
  std::size_t frame = 0;  // first frame at or after the event
  double time = 0.0;      // seconds
  std::size_t swing = 0;
};

struct SwingRecord {
  Swing swing;
  std::string solver;
  double start_time = 0.0;
  double duration = 0.0;
  SwingDiagnostics diagnostics;
  Vec3 from_position{0.0};  // the holds, so that an animation can be measured on its own
  Vec3 to_position{0.0};
};

struct Animation {
  double fps = 60.0;
  Rig rig;
  std::vector<RigPose> frames;  // frame f at time f / fps; the last holds the final pose
  std::vector<ContactEvent> events;
  std::vector<SwingRecord> swings;
  double end_time = 0.0;  // when the clip ends: the last swing and the settle at the goal (<= the last frame's time)

  std::size_t frame_count() const { return frames.size(); }
  double time(std::size_t frame) const { return static_cast<double>(frame) / fps; }
  // The pose at any time: positions interpolated linearly and rotations spherically between the
  // two nearest frames (held at either end).
  RigPose sample(double t) const;
};

struct AnimateOptions {
  double fps = 60.0;             // 24, 30, 60, 120 or any rate in [1, 1000]
  Hand first_leading = Hand::Left;
  // Solver blend weight per swing (0 key-based, 1 physics), read by BlendSolver; missing
  // entries take `default_weight`.
  std::vector<double> weights;
  double default_weight = 0.0;
  // Seconds the gibbon hangs from the goal hold after the last grasp: the other hand lets go and
  // drops, the body's swing settles (a damped pendulum). 0 ends the clip on the contact pose.
  double settle = 1.5;
  // ---- flight (issue 14): gait per swing (missing entries take `default_gait`); Auto flies
  // the swings longer than two reaches. Animating a Path with no gaits here takes the path's.
  std::vector<Gait> gaits;
  Gait default_gait = Gait::Continuous;
  // ---- end flight
};

// Animates the path with one solver. A swing that fails (a missed grasp, a gap beyond two
// reaches) ends the animation there: its record says why and the last frame holds the pose it
// ended in. Throws InvalidArgument for a bad rate, a weight outside [0, 1] or an unknown handhold.
bool complete(const Animation& animation);  // every swing reached its hold
Animation animate(const Scene& scene, const std::vector<HandholdId>& path, const SwingSolver& solver,
                  const AnimateOptions& options = {});
Animation animate(const Scene& scene, const Path& path, const SwingSolver& solver,
                  const AnimateOptions& options = {});

}  // namespace brachiate
