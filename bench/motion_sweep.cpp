// The motion sweep: random courses (tests/core/courses.hpp) animated at 120 fps by the key-based
// solver, the physics solver and blends, each held to the motion-quality report. Prints courses
// per second and every failure count, and writes them as JSON.
//   motion_sweep [--courses N] [--seed S] [--out FILE] [--solvers keyframe,physics,0.25,0.5,0.75]
//                [--fps F] [--gait continuous|auto|ricochetal] [--max-gap M] [--compliant]
//     --gait auto flies the gaps beyond two reaches (with --max-gap up to the leap limit, 3 m);
//     --compliant makes half the holds compliant, stiffness, damping and mass anywhere valid;
//     a swing a solver cannot make must end the course with a diagnostic (counted as failed).
//   motion_sweep --save-course SEED FILE   (one course's scene, to open in the editor or Python)
//   motion_sweep --list TEXT ...            (also prints every swing whose broken limit contains
//                                            TEXT, with its seed, gap and climb: what to look at)
#include <brachiate/scene_io.hpp>
#include <brachiate/brachiate.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/core/courses.hpp"

using namespace brachiate;

namespace {

struct Counts {
  std::string solver;
  int courses = 0, swings = 0, swings_failed = 0, courses_incomplete = 0, courses_broken = 0;
  int swings_failed_core = 0, swings_core = 0;  // climbs <= 30 deg, gaps 0.5-1.5 m
  int no_grasp = 0, loop_arounds = 0, solver_loop_arounds = 0, non_finite = 0, exceptions = 0;
  std::map<std::string, int> broken;  // limit name -> swings breaking it
  double seconds = 0, anim_seconds = 0;
  double worst_torso = 0, worst_step = 0, worst_jump = 0, worst_grasp = 0, worst_hand = 0, worst_bone = 0;
  std::uint64_t worst_step_seed = 0, worst_jump_seed = 0, worst_torso_seed = 0;  // the courses to look at first
  std::string first_failure;
};

std::string limit_name(const std::string& b) {
  if (b.rfind("joint step (", 0) == 0) return "joint step " + b.substr(12, b.find(',') - 12);
  const auto p = b.find_first_of("0123456789");
  std::string s = b.substr(0, p == std::string::npos ? b.size() : p);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (s.empty()) s = b.substr(b.find(' ') + 1);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int courses = 200;
  std::uint64_t seed = 1;
  std::string out = "bench/results/motion_sweep.json";
  std::string list;  // --list: the swings breaking a limit whose text contains this
  std::vector<std::string> solvers{"keyframe", "physics", "0.25", "0.5", "0.75"};
  double fps = 120;
  Gait gait = Gait::Continuous;
  testing::SweepOptions wide;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (a == "--courses") courses = std::stoi(next());
    else if (a == "--seed") seed = std::stoull(next());
    else if (a == "--out") out = next();
    else if (a == "--list") list = next();
    else if (a == "--fps") fps = std::stod(next());
    else if (a == "--max-gap") wide.max_gap = std::stod(next());
    else if (a == "--compliant") wide.compliant = true;
    else if (a == "--gait") {
      const std::string g = next();
      if (g == "continuous") gait = Gait::Continuous;
      else if (g == "auto") gait = Gait::Auto;
      else if (g == "ricochetal") gait = Gait::Ricochetal;
      else {
        std::fprintf(stderr, "motion_sweep: --gait is %s; use continuous, auto or ricochetal\n", g.c_str());
        return 2;
      }
    } else if (a == "--save-course") {  // --save-course SEED FILE: write one course's scene to look at
      auto course = testing::sweep_course(std::stoull(next()), wide);
      // The course's own hold order as the scene's path: a gap drawn at exactly two reaches may
      // round past them and be no edge for the planner (animate(scene, path=scene.path) in Python).
      course.scene.path = testing::all_ids(course.scene);
      save_scene(course.scene, next());
      return 0;
    }
    else if (a == "--solvers") {
      solvers.clear();
      std::stringstream ss(next());
      for (std::string t; std::getline(ss, t, ',');) solvers.push_back(t);
    } else {
      std::fprintf(stderr, "motion_sweep: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<Counts> all;
  for (const std::string& name : solvers) {
    Counts c;
    c.solver = name;
    const KeyframeSolver key;
    const PhysicsSolver phys;
    const BlendSolver blend;
    const SwingSolver* solver = name == "keyframe" ? static_cast<const SwingSolver*>(&key)
                                : name == "physics" ? static_cast<const SwingSolver*>(&phys)
                                                    : static_cast<const SwingSolver*>(&blend);
    const double weight = name == "keyframe" ? 0.0 : name == "physics" ? 1.0 : std::stod(name);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < courses; ++k) {
      const auto course = testing::sweep_course(seed + static_cast<std::uint64_t>(k), wide);
      AnimateOptions opt;
      opt.fps = fps;
      opt.default_weight = weight;
      opt.default_gait = gait;
      ++c.courses;
      Animation a;
      try {
        a = animate(course.scene, testing::all_ids(course.scene), *solver, opt);
      } catch (const std::exception& e) {
        ++c.exceptions;
        if (c.first_failure.empty()) c.first_failure = "seed " + std::to_string(seed + k) + ": " + e.what();
        continue;
      }
      c.anim_seconds += a.end_time;
      const MotionQuality q = wide.compliant ? quality(course.scene, a) : quality(a);  // hands on the holds' tracks
      const std::size_t planned = course.scene.handholds.size() - 1;
      c.swings += static_cast<int>(planned);
      int reached = 0;
      for (const SwingRecord& r : a.swings) reached += r.diagnostics.reached ? 1 : 0;
      c.swings_failed += static_cast<int>(planned) - reached;
      for (std::size_t i = 0; i < planned; ++i) {
        const Vec3 d = course.scene.handholds[i + 1].position - course.scene.handholds[i].position;
        const double gap = glm::length(d), climb = std::asin(std::abs(d.z) / gap) * 180 / M_PI;
        if (climb <= 30 && gap >= 0.5 && gap <= 1.5) {
          ++c.swings_core;
          if (i >= a.swings.size() || !a.swings[i].diagnostics.reached) ++c.swings_failed_core;
        }
      }
      if (!complete(a) || a.swings.size() < planned) {
        ++c.courses_incomplete;
        for (const SwingRecord& r : a.swings)
          if (!r.diagnostics.reached) {
            if (r.diagnostics.message.find("no grasp") != std::string::npos) ++c.no_grasp;
            if (c.first_failure.empty()) c.first_failure = "seed " + std::to_string(seed + k) + ": " + r.diagnostics.message;
          }
      }
      for (const SwingRecord& r : a.swings) c.solver_loop_arounds += r.diagnostics.loop_arounds;
      c.loop_arounds += q.total.loop_arounds;
      c.non_finite += q.total.non_finite_frames;
      if (!q.ok()) ++c.courses_broken;
      for (const SwingQuality& s : q.swings)
        for (const std::string& b : s.broken) {
          ++c.broken[limit_name(b)];
          if (!list.empty() && b.find(list) != std::string::npos && s.swing < planned) {
            const Vec3 d = course.scene.handholds[s.swing + 1].position - course.scene.handholds[s.swing].position;
            std::printf("%s seed %llu swing %zu gap %.3f climb %+.1f: %s\n", name.c_str(),
                        static_cast<unsigned long long>(seed + k), s.swing, glm::length(d),
                        std::asin(d.z / glm::length(d)) * 180 / M_PI, b.c_str());
          }
        }
      for (const std::string& b : q.total.broken)  // the hang at the goal is no swing of q.swings
        if (!list.empty() && b.rfind("hang", 0) == 0 && b.find(list) != std::string::npos)
          std::printf("%s seed %llu: %s\n", name.c_str(), static_cast<unsigned long long>(seed + k), b.c_str());
      if (q.total.max_torso_turn > c.worst_torso) {
        c.worst_torso = q.total.max_torso_turn;
        c.worst_torso_seed = seed + static_cast<std::uint64_t>(k);
      }
      if (q.total.max_joint_step > c.worst_step) {
        c.worst_step = q.total.max_joint_step;
        c.worst_step_seed = seed + static_cast<std::uint64_t>(k);
      }
      if (q.total.boundary_velocity_jump > c.worst_jump) {
        c.worst_jump = q.total.boundary_velocity_jump;
        c.worst_jump_seed = seed + static_cast<std::uint64_t>(k);
      }
      c.worst_grasp = std::max(c.worst_grasp, q.total.grasp_speed);
      c.worst_hand = std::max(c.worst_hand, q.total.max_hand_foot_speed);
      c.worst_bone = std::max(c.worst_bone, q.total.bone_length_error);
    }
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    all.push_back(c);
  }

  std::printf("motion sweep: %d courses from seed %llu, %g fps, gait %s%s%s\n", courses,
              static_cast<unsigned long long>(seed), fps, gait_name(gait),
              wide.max_gap > 0 ? (", gaps to " + std::to_string(wide.max_gap) + " m").c_str() : "",
              wide.compliant ? ", compliant holds" : "");
  std::printf("%-9s %9s %7s %7s %6s %6s %7s %6s %6s %8s %7s %7s %7s %7s\n", "solver", "courses/s", "ratio",
              "swings", "failed", "core", "incompl", "loops", "broken", "torso", "step", "jump", "grasp", "hand");
  const double peer = all.empty() ? 1 : all.front().courses / all.front().seconds;
  for (const Counts& c : all) {
    const double cps = c.courses / c.seconds;
    std::printf("%-9s %9.1f %7.2f %7d %6d %6d %7d %6d %6d %8.2f %7.4f %7.3f %7.3f %7.2f\n", c.solver.c_str(), cps,
                cps / peer, c.swings, c.swings_failed, c.swings_failed_core, c.courses_incomplete, c.loop_arounds,
                c.courses_broken, c.worst_torso, c.worst_step, c.worst_jump, c.worst_grasp, c.worst_hand);
    for (const auto& [k, v] : c.broken) std::printf("    %-28s %d swings\n", k.c_str(), v);
    if (!c.first_failure.empty()) std::printf("    first failure: %s\n", c.first_failure.c_str());
    std::printf("    worst joint step: course seed %llu; velocity jump: seed %llu; torso turn: seed %llu\n",
                static_cast<unsigned long long>(c.worst_step_seed), static_cast<unsigned long long>(c.worst_jump_seed),
                static_cast<unsigned long long>(c.worst_torso_seed));
  }
  std::printf("ratio: courses per second against the first solver listed (%s), in the same run\n",
              all.empty() ? "-" : all.front().solver.c_str());
  std::ofstream js(out);
  if (js) {
    js << "{\"benchmark\": \"motion_sweep\", \"courses\": " << courses << ", \"seed\": " << seed << ", \"fps\": " << fps
       << ", \"gait\": \"" << gait_name(gait) << "\", \"max_gap\": " << wide.max_gap
       << ", \"compliant\": " << (wide.compliant ? "true" : "false") << ", \"solvers\": [";
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Counts& c = all[i];
      js << (i ? ", " : "") << "{\"solver\": \"" << c.solver << "\", \"courses_per_second\": " << c.courses / c.seconds
         << ", \"swings\": " << c.swings << ", \"swings_failed\": " << c.swings_failed
         << ", \"swings_core\": " << c.swings_core << ", \"swings_failed_core\": " << c.swings_failed_core
         << ", \"courses_incomplete\": " << c.courses_incomplete << ", \"no_grasp\": " << c.no_grasp
         << ", \"loop_arounds\": " << c.loop_arounds << ", \"solver_loop_arounds\": " << c.solver_loop_arounds
         << ", \"non_finite_frames\": " << c.non_finite << ", \"exceptions\": " << c.exceptions
         << ", \"courses_breaking_quality\": " << c.courses_broken << ", \"max_torso_turn_deg\": " << c.worst_torso
         << ", \"max_joint_step_m\": " << c.worst_step << ", \"max_velocity_jump\": " << c.worst_jump
         << ", \"max_grasp_speed\": " << c.worst_grasp << ", \"max_hand_speed\": " << c.worst_hand
         << ", \"max_bone_error\": " << c.worst_bone << ", \"broken\": {";
      bool first = true;
      for (const auto& [k, v] : c.broken) {
        js << (first ? "" : ", ") << "\"" << k << "\": " << v;
        first = false;
      }
      js << "}}";
    }
    js << "]}\n";
  }
  return 0;
}
