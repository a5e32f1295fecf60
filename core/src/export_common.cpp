#include <brachiate/export.hpp>

namespace brachiate {

Vec3 to_y_up(const Vec3& v) { return {v.x, v.z, -v.y}; }

std::array<Quat, kJointCount> local_rotations_y_up(const RigPose& pose) {
  // Z up -> Y up is a rotation C of -90 degrees about X; a rotation q becomes C q C^-1.
  const Quat c = glm::angleAxis(-0.5 * 3.14159265358979323846, Vec3{1, 0, 0});
  const Quat ci = glm::inverse(c);
  std::array<Quat, kJointCount> world, local;
  for (std::size_t j = 0; j < kJointCount; ++j) world[j] = glm::normalize(c * pose.rotation[j] * ci);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const int p = joint_parent(static_cast<Joint>(j));
    local[j] = p < 0 ? world[j] : glm::normalize(glm::inverse(world[static_cast<std::size_t>(p)]) * world[j]);
  }
  return local;
}

}  // namespace brachiate
