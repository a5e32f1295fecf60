#pragma once
// The motion-quality report: what an animator sees in a clip, measured frame by frame and held
// to limits taken from gibbons (speeds, smoothness, contact). One report per swing and one for
// the whole animation; the editor marks swings that break a limit and the tests hold both
// solvers and every blend to it.
#include <brachiate/animation.hpp>

#include <string>
#include <vector>

namespace brachiate {

// Limits of the report. Per-frame limits are stated for 120 fps and scaled by the frame interval
// at other rates (a 60 fps clip may move a joint 10 cm a frame where 120 fps allows 5 cm).
struct QualityLimits {
  double hand_foot_speed = 10.0;      // m/s, hands and feet
  double head_hips_speed = 8.0;       // m/s, head and body centre
  double other_joint_speed = 10.0;    // m/s, elbows, shoulders, knees, spine
  double torso_turn = 6.0;            // degrees per 1/120 s frame
  double joint_step = 0.05;           // m per 1/120 s frame, any joint (stricter than the speed
                                      // limits at 120 fps: 6 m/s)
  double bone_length = 1e-3;          // m, any bone against its rest length
  double locked_hand = 1e-3;          // m, a hand in contact against its hold
  double limb_detachment = 0.0;       // m a shoulder may stray beyond the torso's shoulder zone
  double boundary_velocity_jump = 0.5;  // m/s, body velocity change between frames at a grasp
  double grasp_speed = 1.0;           // m/s, the free hand arriving at its hold
  double early_release = 0.3;         // s before the catch the locked hand may let go (the
                                      // handover beyond the span both arms hold, kHandoverTime)
  double min_swing_fraction = 0.75;   // of the arm's small-swing pendulum half period
  double reach_over_gap = 0.5;        // m at a 0.75 m reach (scaled by reach): below it a swing
                                      // is a reach-over and may be as short as it likes
};

// The measures of one swing, or of the whole animation (maxima and sums over its swings).
struct SwingQuality {
  std::size_t swing = 0;      // index; for the whole animation the number of swings
  double start_time = 0.0;    // s
  double duration = 0.0;      // s
  double gap = 0.0;           // m between the swing's holds
  double max_hand_foot_speed = 0.0;   // m/s
  double max_head_hips_speed = 0.0;   // m/s
  double max_other_speed = 0.0;       // m/s
  double max_torso_turn = 0.0;        // degrees per frame, scaled to 1/120 s
  double max_joint_step = 0.0;        // m per frame, scaled to 1/120 s
  std::string max_step_joint;         // the joint and the frame of that step
  std::size_t max_step_frame = 0;
  std::size_t max_turn_frame = 0;     // the frame of the largest torso turn
  double bone_length_error = 0.0;     // m
  double locked_hand_error = 0.0;     // m
  double limb_detachment = 0.0;       // m
  double boundary_velocity_jump = 0.0;  // m/s at the grasp that ends the swing
  double grasp_speed = 0.0;           // m/s of the free hand as it takes the hold
  double early_release = 0.0;         // s before the swing's end its locked hand left its hold
  int loop_arounds = 0;               // free hand wound round the locked hold, or body over it
  double hover_time = 0.0;            // s the body was held up above its hold and contact pose
  double min_duration = 0.0;          // s this swing may not be shorter than (0: a reach-over)
  int non_finite_frames = 0;
  std::vector<std::string> broken;    // names of the limits broken, with value and limit
  bool ok() const { return broken.empty(); }
};

struct MotionQuality {
  double fps = 0.0;
  QualityLimits limits;
  std::vector<SwingQuality> swings;
  SwingQuality total;      // the whole animation, the hang at the goal included
  bool ok() const { return total.broken.empty(); }
  std::string summary() const;  // a few lines for a terminal
};

// Measures the animation frame by frame. Hold positions come from the animation's swing records.
MotionQuality quality(const Animation& animation, const QualityLimits& limits = {});

}  // namespace brachiate
