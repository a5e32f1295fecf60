#pragma once
// The scene model: handholds, start and goal, the gibbon, the world. Plain values.
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace brachiate {

using Vec3 = glm::dvec3;
using HandholdId = std::int64_t;

// A compliant handhold (issue 16): the hold is a damped spring-mass about its rest position that
// moves along gravity, sagging under the gibbon and swaying after release. Set by hand, or derived
// from the branch (compliance.hpp: a cantilever of wood). Defaults and their sources: docs/compliance.md.
struct Compliance {
  double stiffness = 2000.0;   // N/m, k: the hold sags m g / k under a hanging mass m
  double damping_ratio = 0.1;  // of critical; trees sway at a few percent to about 0.2 (Moore &
                               // Maguire 2004, Trees 18:195-203, a review of measured sway)
  double mass = 0.5;           // kg, effective mass moving with the hold: 33/140 of a 1 m branch of
                               // 2.5 cm radius in green wood (900 kg/m^3), Rayleigh's cantilever

  bool operator==(const Compliance&) const = default;
};

struct Handhold {
  HandholdId id = 0;
  Vec3 position{0.0};
  double radius = 0.03;                 // branch radius at the hold, metres
  std::optional<std::int64_t> branch;   // which branch the hold is on, if known
  std::optional<Vec3> direction;        // the branch's direction at the hold (unit), if known
  std::optional<Compliance> compliance; // absent: a rigid hold (the default)

  bool operator==(const Handhold&) const = default;
};

// Gibbon body measurements. Defaults are Hylobates lar (white-handed gibbon); see
// docs/parameters.md for the source of each value.
struct GibbonParams {
  double mass = 5.5;               // kg; lar 5.3 (female) to 5.7 (male), Fleagle
  double arm_length = 0.75;        // m, body centre to hand: the planner's reach (Reda et al. 2022)
  double upper_arm_length = 0.26;  // m (Reda et al. 2022)
  double forearm_length = 0.28;    // m (Reda et al. 2022)
  double shoulder_width = 0.16;    // m, shoulder separation (Reda et al. 2022)
  double torso_length = 0.30;      // m, shoulders to hips; head-body 43-63 cm
  double leg_length = 0.415;       // m, hip to ankle; intermembral index (arm / leg) about 130
  // m, the longest hold-to-hold gap a ricochetal flight is planned over (issue 14): the level gap
  // whose tangent flight (Bertram et al. 1999) a 0.75 m swing begun 35 degrees above the horizontal
  // reaches, releasing at 4.3 m/s; Reda et al. 2022's simulated gibbon flies 1.2-2.0 m. Gibbons'
  // own leaps of 10 m and more (Channon et al. 2011, take-off 8.3 m/s) push off with the legs.
  double leap_limit = 3.0;

  bool operator==(const GibbonParams&) const = default;
};

struct Bounds {
  Vec3 min{0.0};
  Vec3 max{0.0};
  bool operator==(const Bounds&) const = default;
};

struct WorldSettings {
  Vec3 gravity{0.0, 0.0, -9.81};   // m/s^2, Z up
  std::optional<Bounds> bounds;    // the volume the handholds were sampled in, if any
  bool branches = true;            // compliant holds move; false animates every hold as rigid

  bool operator==(const WorldSettings&) const = default;
};

// A mesh the scene stands in (scene file version 3): trees, a set. geometry.hpp loads it.
struct GeometryReference {
  std::string path;                // as the scene file has it: relative to the file's folder, or absolute
  glm::dmat4 transform{1.0};       // applied to the mesh's vertices (column-major, as glm)
  bool allow_open = false;         // accept an open mesh (see GeometryOptions)

  bool operator==(const GeometryReference&) const = default;
};

struct Scene {
  std::vector<Handhold> handholds;
  HandholdId start = 0;
  HandholdId goal = 0;
  GibbonParams gibbon;
  WorldSettings world;
  // The planned handhold sequence, when the scene was saved after planning.
  std::optional<std::vector<HandholdId>> path;
  std::vector<GeometryReference> geometry;  // meshes, drawn and cleared; none in an empty box

  bool operator==(const Scene&) const = default;

  // Index of the handhold with this id, or -1.
  std::ptrdiff_t index_of(HandholdId id) const;
  const Handhold& handhold(HandholdId id) const;  // throws InvalidArgument for an unknown id
};

// Limits validate() enforces, each because something downstream needs it (docs/guide.md, "Limits"):
// Handhold and bounds coordinates, metres. At 1e6 m a double still resolves 1.2e-10 m (geometry
// is held to 1e-9 m); from about 1e16 m a time or position step is lost in rounding and the
// animation loop never ends, and the reach graph's integer grid cells overflow sooner.
inline constexpr double kMaxCoordinate = 1e6;
// Gravity magnitude, m/s^2. A swing's half-period grows as 1/sqrt(g): 8.6 s for the 0.75 m reach
// at 0.1 m/s^2, but 2.7e6 s (160 million frames) at 1e-12; 100 is about 10 g.
inline constexpr double kMinGravity = 0.1;
inline constexpr double kMaxGravity = 100.0;
// Gibbon lengths (m) and mass (kg): a reach of 1e-300 m makes grid cells of 1e-300 m.
inline constexpr double kMinBodyLength = 0.01;
inline constexpr double kMaxBodyLength = 5.0;
inline constexpr double kMinMass = 0.1;
inline constexpr double kMaxMass = 200.0;
// The leap limit, m: 0 (no flights) to 50 (five times the longest gibbon leaps reported).
inline constexpr double kMaxLeapLimit = 50.0;

// Compliant hold limits (issue 16). Stiffness, N/m: under 10 N/m a 5.5 kg gibbon sags more than 5 m
// (the linear spring is meaningless there); 1e9 N/m sags it by 5e-8 m (rigid in all but name).
inline constexpr double kMinStiffness = 10.0;
inline constexpr double kMaxStiffness = 1e9;
// Damping ratio of critical: 0 (undamped, swaying for ever) to 10 (creeping back).
inline constexpr double kMaxDampingRatio = 10.0;
// Effective mass, kg: a twig's few grams to a bough's tonne.
inline constexpr double kMinHoldMass = 1e-3;
inline constexpr double kMaxHoldMass = 1e3;

// Checks every rule of the scene format on an in-memory scene and throws SceneError naming
// the first broken one ("handholds[3].position[0] is NaN"). `where` prefixes the message.
void validate(const Scene& scene, const std::string& where = "scene");

}  // namespace brachiate
