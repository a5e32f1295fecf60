#pragma once
// Test courses shared by the solver tests: a scene from a list of holds, and random 3D courses.
#include <brachiate/brachiate.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace brachiate::testing {

inline Scene course(const std::vector<Vec3>& holds) {
  Scene s;
  for (std::size_t i = 0; i < holds.size(); ++i) s.handholds.push_back({static_cast<HandholdId>(i), holds[i]});
  s.start = 0;
  s.goal = static_cast<HandholdId>(holds.size() - 1);
  return s;
}

inline std::vector<HandholdId> all_ids(const Scene& s) {
  std::vector<HandholdId> p;
  for (const Handhold& h : s.handholds) p.push_back(h.id);
  return p;
}

// Each hold (min_fraction .. 1) x two reaches from the last, the heading wandering, the rise
// (u - 0.5) x climb x gap.
inline Scene random_course(std::mt19937_64& rng, int holds, double min_fraction, double climb) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> h{{0, 0, 5}};
  double heading = 0;
  for (int i = 1; i < holds; ++i) {
    heading += (u(rng) - 0.5) * 1.2;
    const double gap = (min_fraction + (1 - min_fraction) * u(rng)) * 1.5;
    const double dz = (u(rng) - 0.5) * climb * gap;
    const double flat = std::sqrt(gap * gap - dz * dz);
    h.push_back(h.back() + Vec3{flat * std::cos(heading), flat * std::sin(heading), dz});
  }
  return course(h);
}

}  // namespace brachiate::testing
