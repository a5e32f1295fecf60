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

// The course's first swing, started hanging still from its first hold (the shoulder line along
// +x), sampled at `sample_rate`: the input a test hands one solver's solve().
inline SwingInput first_swing_input(const Scene& s, const Rig& rig, double sample_rate) {
  SwingInput in;
  in.scene = &s;
  in.rig = &rig;
  in.swing = plan_swings(all_ids(s)).front();
  in.incoming = hanging_state(s, rig, s.handholds.front().id, other(in.swing.leading), Vec3{1, 0, 0});
  in.sample_rate = sample_rate;
  return in;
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

namespace brachiate::testing {

// The motion sweep's courses (the same generator serves `make test` and `make bench`): 3-30
// holds; gaps 0.2 m to exactly two reaches; climbs and descents to 40 degrees; the heading
// wandering or zig-zagging. Odd seeds are edge courses: each gap is exactly two reaches (one in
// three), under 0.5 m (one in three) or anywhere in range.
struct SweepCourse {
  Scene scene;
  double max_climb_deg = 0;  // steepest hop, degrees
  double min_gap = 1e9, max_gap = 0;
  bool zigzag = false;
};

// The wider sweeps, for the flight gaits and compliant holds: `max_gap` > two reaches draws gaps
// up to it (edge courses: one gap in three exactly two reaches, just past them or exactly
// max_gap), `compliant` makes each hold compliant one time in two, its stiffness, damping and
// mass anywhere the scene accepts (one draw in ten at each edge). The holds' places are those of
// the same seed without compliance.
struct SweepOptions {
  double max_gap = 0.0;  // 0: two reaches
  bool compliant = false;
};

inline SweepCourse sweep_course(std::uint64_t seed, const SweepOptions& o = {}) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 12345);
  std::uniform_real_distribution<double> u(0, 1);
  const double reach2 = 2 * GibbonParams{}.arm_length;
  const bool wide = o.max_gap > reach2;
  const double top = wide ? o.max_gap : reach2;
  const int holds = 3 + static_cast<int>(u(rng) * 28);
  const bool edge = seed % 2 == 1;
  SweepCourse c;
  c.zigzag = u(rng) < 0.3;
  std::vector<Vec3> h{{0, 0, 10}};
  double heading = (u(rng) - 0.5) * 6.0;
  for (int i = 1; i < holds; ++i) {
    if (c.zigzag) heading += (i % 2 ? 1 : -1) * (0.3 + 1.0 * u(rng));
    else heading += (u(rng) - 0.5) * 1.2;
    double gap;
    const double r = u(rng);
    if (edge && r < 1.0 / 3) {
      gap = reach2;
      if (wide) {
        const double e = u(rng);
        gap = e < 1.0 / 3 ? reach2 : e < 2.0 / 3 ? reach2 * (1 + 1e-9) : top;
      }
    } else if (edge && r < 2.0 / 3) {
      gap = 0.2 + 0.3 * u(rng);
    } else {
      gap = 0.2 + (top - 0.2) * u(rng);
    }
    const double climb = (u(rng) * 2 - 1) * 40.0 * M_PI / 180;
    const Vec3 step{gap * std::cos(climb) * std::cos(heading), gap * std::cos(climb) * std::sin(heading),
                    gap * std::sin(climb)};
    h.push_back(h.back() + step);
    c.max_climb_deg = std::max(c.max_climb_deg, std::abs(climb) * 180 / M_PI);
    c.min_gap = std::min(c.min_gap, gap);
    c.max_gap = std::max(c.max_gap, gap);
  }
  c.scene = course(h);
  if (o.compliant) {
    std::mt19937_64 crng(seed * 0xD1B54A32D192ED03ull + 777);  // its own stream: the holds stay put
    auto pick = [&](double lo, double hi, double log_lo, double log_hi) {
      const double e = u(crng);
      if (e < 0.1) return lo;
      if (e < 0.2) return hi;
      return std::exp(std::log(log_lo) + (std::log(log_hi) - std::log(log_lo)) * u(crng));
    };
    for (Handhold& hold : c.scene.handholds) {
      if (u(crng) < 0.5) continue;
      Compliance k;
      k.stiffness = pick(kMinStiffness, kMaxStiffness, 50.0, 1e5);
      const double d = u(crng);
      k.damping_ratio = d < 0.1 ? 0.0 : d < 0.2 ? kMaxDampingRatio : u(crng);
      k.mass = pick(kMinHoldMass, kMaxHoldMass, 0.05, 20.0);
      hold.compliance = k;
    }
  }
  return c;
}

}  // namespace brachiate::testing
