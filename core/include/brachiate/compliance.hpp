#pragma once
// Compliant handholds (issue 16): a hold on a springy branch is a damped spring-mass about its rest
// position, moving along gravity. This header has the branch's stiffness from wood and geometry,
// the oscillator's closed forms, the key-based load model, and the holds' tracks over an animation
// (what the exporters and the view animate). Defaults and their sources: docs/compliance.md.
#include <brachiate/animation.hpp>
#include <brachiate/forest.hpp>
#include <brachiate/geometry.hpp>
#include <brachiate/quality.hpp>
#include <brachiate/scene.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace brachiate {

// Green wood, as a living branch is. Each default's source is in docs/compliance.md.
struct WoodParams {
  double youngs_modulus = 8e9;  // Pa; green hardwoods' modulus of elasticity is about 6-14 GPa
                                // (USDA Wood Handbook, FPL-GTR-190, 2010, ch. 5); branches lie low
  double density = 900.0;       // kg/m^3, green: basic specific gravity about 0.5 at 80% moisture
  double damping_ratio = 0.1;   // of critical; trees: a few percent to about 0.2 (Moore & Maguire 2004)

  bool operator==(const WoodParams&) const = default;
};

// A uniform solid round cantilever of `radius` clamped `length` from the hold (towards the trunk),
// loaded at the hold: k = 3 E I / L^3 with I = pi r^4 / 4, effective mass 33/140 of the beam's
// (Rayleigh, the static deflection shape). Throws InvalidArgument naming the argument and its
// range (radius in (0, 1] m, length in (0, 100] m, wood fields positive and finite), or when the
// stiffness falls outside [kMinStiffness, kMaxStiffness].
Compliance cantilever_compliance(double radius, double length, const WoodParams& wood = {});

// The same beam theory along a branch's centre line (tapered: the radius at each point), clamped at
// the branch's base and loaded at `hold` (its closest point on the centre line): the deflection per
// newton is the integral of (s_h - s)^2 / (E I(s)) from base to hold, the effective mass the
// integral of rho A(s) y(s)^2 / y(s_h)^2 (y the static deflection shape; the branch beyond the hold
// carried straight on its slope). Equals cantilever_compliance for a straight uniform branch held
// at its tip. Stiffness and mass are kept within the scene's limits.
Compliance branch_compliance(const Branch& branch, const Vec3& hold, const WoodParams& wood = {});

// Makes the scene's holds compliant: each hold with a branch id found in `branches` from that
// branch; each other hold from its own radius and `point_length` (the distance to the trunk to
// assume), or left rigid when point_length is empty. Returns how many holds it made compliant.
std::size_t derive_compliance(Scene& scene, const std::vector<Branch>& branches, const WoodParams& wood = {},
                              std::optional<double> point_length = std::nullopt);

// --- the oscillator: x is the hold's displacement along gravity (m, positive down) -------------

struct HoldState {
  double x = 0.0;  // m from rest, along gravity
  double v = 0.0;  // m/s
  bool operator==(const HoldState&) const = default;
};

double static_sag(const Compliance& c, double load_mass, double gravity);  // m g / k
double natural_frequency(const Compliance& c);                              // sqrt(k / m), rad/s
// 2 pi / (omega sqrt(1 - zeta^2)), the time between upward zero crossings; infinite from zeta = 1.
double damped_period(const Compliance& c);
// The unloaded hold released at `start`, t seconds later: the closed form of the damped
// oscillator (under-, critically or over-damped).
HoldState free_sway(const Compliance& c, const HoldState& start, double t);

// The key-based load model. A hold grasped in state `at_grasp` takes the gibbon's weight over
// load_time() seconds: x = (1 - s) free_sway + s sag with s a smoothstep, so position and velocity
// are continuous and, once loaded, it rests at the static sag m g / k. load_time is half the loaded
// hold's natural period, pi sqrt((m_hold + m_gibbon) / k): when a step load first brings it to rest.
double load_time(const Compliance& c, double load_mass);
HoldState loaded(const Compliance& c, double load_mass, double gravity, const HoldState& at_grasp, double t);

// The compliance the solvers use for a hold: none for a rigid hold or with world.branches off.
const Compliance* active_compliance(const Scene& scene, const Handhold& hold);

// --- the passive coupled system (compliance_physics.cpp) --------------------------------------
// The gibbon's body as a point mass on a rod of `length` hanging from a compliant hold, no controls:
// the rod couples body and hold, so the body's pull sags the hold and the hold's give stores energy
// and returns it. The physics solver's coupling is to be built on this step.
struct CoupledSystem {
  Compliance compliance;
  Vec3 rest{0.0};                        // the hold's rest position
  Vec3 gravity{0.0, 0.0, -9.81};
  double body_mass = GibbonParams{}.mass;
  double length = GibbonParams{}.arm_length;  // hold to body centre
};
struct CoupledState {
  Vec3 body{0.0}, body_velocity{0.0};
  HoldState hold;  // displacement along gravity from rest
};
struct CoupledRun {
  std::vector<double> time;
  std::vector<CoupledState> states;
  std::vector<double> energy;  // J: kinetic of both, the spring's, the body's potential
};
// Kinetic energy of body and hold, the spring's, the body's potential (the hold's own weight is in
// its rest position).
double coupled_energy(const CoupledSystem& system, const CoupledState& state);
// Hanging still: the hold at its static sag m g / k, the body one length below it.
CoupledState coupled_hang(const CoupledSystem& system);
// RATTLE on a fixed step (deterministic), one exact scalar constraint solve a step. The start is
// put on the constraint first (the body one length from the hold, no relative velocity along the
// rod). With no damping the energy is kept to O(dt^2), without drift. Throws InvalidArgument for a
// bad system or step.
CoupledRun simulate_coupled(const CoupledSystem& system, const CoupledState& start, double seconds, double dt = 1e-3);

// --- the holds over an animation ---------------------------------------------------------------

// One compliant hold's position at every frame of an animation.
struct HoldTrack {
  HandholdId hold = -1;
  Vec3 rest{0.0};
  std::vector<double> displacement;  // m along gravity, one per frame
  std::vector<Vec3> position;        // rest + displacement * down, one per frame
  // The hold's energy at every frame (J): its spring's k x^2 / 2 and its kinetic m v^2 / 2 (m the
  // branch's effective mass), and what its damper has taken since frame 0. `velocity` (m/s along
  // gravity) is the closed form's while it sways free, the track's central difference while held.
  std::vector<double> velocity;
  std::vector<double> spring_energy, kinetic_energy, damping_loss;
};

// Every compliant hold's track (scene order), empty for a scene without one. While a hand holds
// it the hold is where the solver put that hand (its offset from rest along gravity); before its
// first grasp it rests; after a release it sways freely (free_sway from the last held frame, its
// velocity read from the last two held frames). Its energies frame by frame with it: while it
// sways free the damper takes what the sway loses, while held c v^2 over the frames.
std::vector<HoldTrack> hold_tracks(const Scene& scene, const Animation& animation);

// The motion-quality report with compliant holds (quality.cpp): a hand in contact is measured
// against its hold's track at that frame, not the hold's rest place, so locked_hand is the hand on
// its moving hold. Holds without a track are measured at rest, as quality(animation) does. Throws
// InvalidArgument for a track whose length is not the animation's frame count.
MotionQuality quality(const Animation& animation, const std::vector<HoldTrack>& tracks, const QualityLimits& limits = {});
// The same with the tracks of the scene's compliant holds (hold_tracks(scene, animation)).
MotionQuality quality(const Scene& scene, const Animation& animation, const QualityLimits& limits = {});

// --- the branch bending with its holds (compliance_bend.cpp) -----------------------------------
// A mesh the scene stands in (trees, a set) bends near each compliant hold as the hold moves: a
// vertex of the hold's branch moves by the hold's displacement times the branch's deflection shape
// at its place (the tapered Euler-Bernoulli beam of branch_compliance, clamped at the branch's base,
// 0 there and 1 at the hold), the branch beyond the hold and every branch forking from the bending
// part moving rigidly with it (at the weight of their fork); between two holds on one branch it
// eases from the one's displacement to the other's (a smoothstep), so the bark under every hold is
// where the hold is. Linear in the holds' displacements, so
// an exporter writes it as a skin (one joint a hold) and a view adds it up per frame.
struct BranchBend {
  std::vector<HandholdId> holds;                      // the holds that bend the mesh, scene order
  std::vector<std::uint32_t> vertices;                // the mesh vertices that move, ascending
  std::vector<std::array<std::uint16_t, 3>> joints;   // per moving vertex: up to 3 indices into holds
  std::vector<std::array<float, 3>> weights;          // their shares of each hold's displacement (sum <= 1;
                                                      // unused slots 0)
  bool empty() const { return vertices.empty(); }
};

// The bend of `mesh` under the scene's compliant holds (none with world.branches off). A hold whose
// branch id is one of `branches` (generate_forest's, skeleton_branches') bends that branch's
// vertices: those within 1.5 radii of its centre line, and those of the branches forking from it.
// Holds without one, but with a direction (sample_handholds gives it), bend a branch through the
// holds of one branch id (each hold alone without an id), along the first one's direction, clamped
// the length of the first one's own cantilever back from it (cbrt(3 E I / k), E from `wood`), the
// bend fading out over half the last one's length beyond it (the tip is not known). A hold with
// neither bends nothing. Throws InvalidArgument for an invalid wood.
BranchBend branch_bend(const Geometry& mesh, const Scene& scene, const std::vector<Branch>& branches = {},
                       const WoodParams& wood = {});
// The mesh's vertices at frame `frame` of the tracks (hold_tracks of the same scene): each moving
// vertex displaced by the sum of its weights times its holds' displacements. A hold without a
// track does not move. Throws InvalidArgument for a frame beyond a track.
std::vector<Vec3> bent_vertices(const Geometry& mesh, const BranchBend& bend, const std::vector<HoldTrack>& tracks,
                                std::size_t frame);

}  // namespace brachiate
