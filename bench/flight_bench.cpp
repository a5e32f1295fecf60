// Ricochetal brachiation (issue 14): plan + animate a 100-swing mixed course with 30% flights,
// beside the same course with its 30 leaps shortened to swings (all continuous), and that course
// flown ricochetal throughout, in one run; and the mixed course blended at 0.5 (issue 14's per-swing
// blend of flights). Medians of --repeat runs (default 5). Then realism against the published
// figures: level courses of 20 holds at 1.2-3.0 m spacing flown ricochetal throughout by both
// solvers, their speed and share of time in the air over the whole course and in steady
// brachiation (the swings after the first, which starts hanging still).
#include <brachiate/brachiate.hpp>
#include <brachiate/scene_io.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

using namespace brachiate;

namespace {

// 100 gaps: 70 of 0.9-1.4 m and 30 of 1.7-2.8 m in a shuffled order, the heading wandering by up
// to 0.3 rad a hold and the height by +-0.2 m. `leaps_as_swings` shortens the 30 to 1.4 m.
Scene mixed_course(bool leaps_as_swings) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<int> kind(100, 0);
  for (int i = 0; i < 30; ++i) kind[i] = 1;
  std::shuffle(kind.begin(), kind.end(), rng);
  Scene s;
  Vec3 p{0, 0, 10};
  double heading = 0;
  s.handholds.push_back({0, p});
  for (int i = 0; i < 100; ++i) {
    const double gap = kind[i] ? 1.7 + 1.1 * u(rng) : 0.9 + 0.5 * u(rng);
    const double g = kind[i] && leaps_as_swings ? 1.4 : gap;
    heading += (u(rng) - 0.5) * 0.6;
    const double dz = (u(rng) - 0.5) * 0.4;
    const double flat = std::sqrt(g * g - dz * dz);
    p += Vec3{flat * std::cos(heading), flat * std::sin(heading), dz};
    s.handholds.push_back({i + 1, p});
  }
  s.start = 0;
  s.goal = 100;
  return s;
}

struct Run {
  double graph = 0, plan = 0, animate = 0;  // s
  std::size_t swings = 0, flights = 0, frames = 0;
  double clip = 0, speed = 0, fraction = 0;  // s, m/s, 0-1
  bool complete = false;
  bool quality_ok = false;  // the motion-quality report at its defaults
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Run run(const Scene& s, Gait gait, double weight) {
  Run r;
  const double t0 = now();
  const ReachGraph g = gait == Gait::Continuous ? ReachGraph(s)
                                                : ReachGraph(s, std::nullopt, {}, std::nullopt, scene_flights(s));
  const double t1 = now();
  PlanOptions po;
  po.gait = gait;
  const PlanResult pr = plan(g, s.start, s.goal, po);
  const double t2 = now();
  if (!pr.ok()) {
    std::fprintf(stderr, "no path: %s\n", pr.no_path.message().c_str());
    std::exit(1);
  }
  AnimateOptions o;
  o.fps = 60;
  o.default_weight = weight;
  const BlendSolver blend;  // weight 0: the key-based solver's result, bit for bit
  const Animation a = animate(s, *pr.path, blend, o);
  const double t3 = now();
  const FlightStats st = flight_stats(a);
  r.graph = t1 - t0, r.plan = t2 - t1, r.animate = t3 - t2;
  r.swings = st.swings, r.flights = st.flights, r.frames = a.frame_count();
  r.clip = st.duration, r.speed = st.speed(), r.fraction = st.flight_fraction();
  r.complete = complete(a);
  r.quality_ok = quality(a).ok();
  return r;
}

Run median(const Scene& s, Gait gait, int repeat, double weight = 0.0) {
  std::vector<Run> runs;
  for (int i = 0; i < repeat; ++i) runs.push_back(run(s, gait, weight));
  auto med = [&](double Run::*f) {
    std::vector<double> v;
    for (const Run& r : runs) v.push_back(r.*f);
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  Run m = runs.front();
  m.graph = med(&Run::graph), m.plan = med(&Run::plan), m.animate = med(&Run::animate);
  return m;
}

// A level course of `holds` holds `spacing` apart, every swing ricochetal.
struct Realism {
  double speed = 0, fraction = 0;                // the whole course
  double steady_speed = 0, steady_fraction = 0;  // the swings after the first
  double first = 0;                              // s, the first swing (from hanging still)
  bool complete = false, quality_ok = false;
};
Realism realism(double spacing, const SwingSolver& solver, int holds = 20) {
  Scene s;
  for (int i = 0; i < holds; ++i) s.handholds.push_back({i, Vec3{spacing * i, 0, 10}});
  s.start = 0;
  s.goal = holds - 1;
  std::vector<HandholdId> ids;
  for (int i = 0; i < holds; ++i) ids.push_back(i);
  AnimateOptions o;
  o.fps = 60;
  o.settle = 0.0;
  o.gaits.assign(static_cast<std::size_t>(holds - 1), Gait::Ricochetal);
  const Animation a = animate(s, ids, solver, o);
  Realism r;
  const FlightStats st = flight_stats(a);
  r.speed = st.speed(), r.fraction = st.flight_fraction();
  double time = 0, air = 0, way = 0;
  for (std::size_t i = 1; i < a.swings.size(); ++i) {
    time += a.swings[i].duration;
    air += a.swings[i].diagnostics.flight_time;
    way += glm::length(a.swings[i].to_position - a.swings[i].from_position);
  }
  r.steady_speed = time > 0 ? way / time : 0.0;
  r.steady_fraction = time > 0 ? air / time : 0.0;
  r.first = a.swings.empty() ? 0.0 : a.swings.front().duration;
  r.complete = complete(a);
  r.quality_ok = quality(a).ok();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::max(1, std::atoi(argv[i + 1]));
  const Scene mixed = mixed_course(false), closed = mixed_course(true);
  // --save-courses DIR: the two 100-swing courses as scenes (mixed.json, closed.json), to look at.
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--save-courses")) {
      save_scene(mixed, std::string(argv[i + 1]) + "/mixed.json");
      save_scene(closed, std::string(argv[i + 1]) + "/closed.json");
      return 0;
    }
  const Run a = median(mixed, Gait::Auto, repeat);
  const Run b = median(closed, Gait::Continuous, repeat);
  const Run c = median(closed, Gait::Ricochetal, repeat);
  const Run d = median(mixed, Gait::Auto, repeat, 0.5);
  std::printf("| course (60 fps; medians of %d) | swings | flights | graph, ms | plan, ms | animate, ms "
              "| frames | clip, s | speed, m/s | in the air | quality |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
              repeat);
  auto row = [](const char* name, const Run& r) {
    std::printf("| %s | %zu | %zu | %.2f | %.3f | %.1f | %zu | %.1f | %.2f | %.0f%% | %s |%s\n", name, r.swings,
                r.flights, 1e3 * r.graph, 1e3 * r.plan, 1e3 * r.animate, r.frames, r.clip, r.speed, 100 * r.fraction,
                r.quality_ok ? "ok" : "broken", r.complete ? "" : " (incomplete)");
  };
  row("mixed: 30 leaps of 1.7-2.8 m, gait auto, key-based", a);
  row("the same, leaps shortened to 1.4 m swings, continuous, key-based (peer)", b);
  row("that course flown ricochetal throughout, key-based", c);
  row("mixed, blended at 0.5 (both solvers per swing, flights too)", d);
  std::printf("\nplan + animate, mixed / continuous peer: %.2fx the time for %.2fx the speed along the holds\n",
              (a.graph + a.plan + a.animate) / (b.graph + b.plan + b.animate), a.speed / b.speed);

  // Realism: Reda, Ling & van de Panne 2022's simulated gibbon brachiates gaps of 1.2-2.0 m at
  // 1.1-2.2 m/s (typically about 1.9) with 19-48% of the time in the air; issue 14's target is
  // 1.5-3 m/s and 15-50% in the air at 1.2-2.0 m spacing.
  std::printf("\n| spacing (20 level holds, ricochetal, 60 fps) | solver | speed, m/s | in the air | steady: speed, m/s "
              "| steady: in the air | first swing, s | quality |\n|---|---|---:|---:|---:|---:|---:|---|\n");
  const KeyframeSolver keyframe;
  const PhysicsSolver physics;
  bool all = true;
  for (double spacing : {1.2, 1.6, 2.0, 3.0})
    for (const SwingSolver* solver : {static_cast<const SwingSolver*>(&keyframe), static_cast<const SwingSolver*>(&physics)}) {
      const Realism r = realism(spacing, *solver);
      all = all && r.complete;
      std::printf("| %.1f m | %s | %.2f | %.0f%% | %.2f | %.0f%% | %.2f | %s |%s\n", spacing, solver->name().c_str(), r.speed,
                  100 * r.fraction, r.steady_speed, 100 * r.steady_fraction, r.first, r.quality_ok ? "ok" : "broken",
                  r.complete ? "" : " (incomplete)");
    }
  return a.complete && b.complete && c.complete && d.complete && all ? 0 : 1;
}
