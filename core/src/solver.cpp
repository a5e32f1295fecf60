#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>
#include <brachiate/solver.hpp>

#include <cmath>

namespace brachiate {

std::vector<Swing> plan_swings(const std::vector<HandholdId>& path, Hand first_leading) {
  std::vector<Swing> out;
  Hand lead = first_leading;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    out.push_back(Swing{i, path[i], path[i + 1], lead, 0.0});
    lead = other(lead);
  }
  return out;
}

SwingState hanging_state(const Scene& scene, const Rig& rig, HandholdId hold, Hand locked,
                         const Vec3& travel) {
  Vec3 a = scene.handhold(hold).position;
  const double g = glm::length(scene.world.gravity);
  const Vec3 down = g > 0 ? scene.world.gravity / g : Vec3{0, 0, -1};
  // --- compliant start (issue 16): hanging still from a compliant hold, the gibbon hangs from it
  // where its weight sags it (m g / k), as both solvers have the first locked hold; left at the
  // rigid hang, a hold sagging more than a reach had the body above its own hand.
  if (const Compliance* c = active_compliance(scene, scene.handhold(hold)); c && g > 0)
    a += static_sag(*c, rig.params.mass, g) * down;
  // --- end compliant start
  Vec3 t = travel - glm::dot(travel, down) * down;
  if (glm::length(t) < 1e-9) t = std::abs(down.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  t = glm::normalize(t - glm::dot(t, down) * down);
  SwingState s;
  s.body = a + rig.params.arm_length * down;
  // The leading hand trails: with the right hand locked the right shoulder faces the travel.
  s.orientation = body_orientation(-down, locked == Hand::Right ? t : -t);
  const Hand free = other(locked);
  const double side = free == Hand::Left ? -1.0 : 1.0;
  const double k = rig.params.arm_length / 0.75;
  s.hands[static_cast<std::size_t>(locked)] = HandState{a, hold};
  s.hands[static_cast<std::size_t>(free)] =
      HandState{s.body + s.orientation * (k * Vec3{side * 0.14, 0.06, -0.2}), -1};
  return s;
}

}  // namespace brachiate
