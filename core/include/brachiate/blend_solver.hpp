#pragma once
// Per-swing blending of the two solvers: weight 0 is the key-based motion, 1 the physics motion.
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/physics_solver.hpp>

namespace brachiate {

// Aligns the two motions in phase (each swing's time is normalised by its own duration; the
// blend lasts the weighted mean of the two), blends body position and orientation and the free
// hand, then re-enforces the constraints: the body back at its distance from the locked hold,
// the locked hand on it, arm segments at their lengths (the rig's IK), the target in the hand at
// the end. Weights 0 and 1 return each solver's result unchanged. When the physics misses its
// grasp, every weight above 0 reports that failure.
class BlendSolver final : public SwingSolver {
 public:
  explicit BlendSolver(KeyframeSolver keyframe = KeyframeSolver{}, PhysicsSolver physics = PhysicsSolver{})
      : keyframe_(keyframe), physics_(physics) {}
  std::string name() const override { return "blend"; }
  SwingResult solve(const SwingInput& input) const override;
  const KeyframeSolver& keyframe() const { return keyframe_; }
  const PhysicsSolver& physics() const { return physics_; }

 private:
  KeyframeSolver keyframe_;
  PhysicsSolver physics_;
};

}  // namespace brachiate
