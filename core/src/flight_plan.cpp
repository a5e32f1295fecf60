// The planner's side of flights (issue 14): gait names, the leap a NoPath would need, and how an
// animation spends its time in the air.
#include <brachiate/animation.hpp>
#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace brachiate {

const char* gait_name(Gait g) {
  switch (g) {
    case Gait::Continuous: return "continuous";
    case Gait::Ricochetal: return "ricochetal";
    case Gait::Auto: return "auto";
  }
  return "continuous";
}

Gait parse_gait(const std::string& name) {
  if (name == "continuous") return Gait::Continuous;
  if (name == "ricochetal") return Gait::Ricochetal;
  if (name == "auto") return Gait::Auto;
  throw InvalidArgument("gait is '" + name + "'; use continuous, ricochetal or auto");
}

std::size_t Path::flight_count() const {
  return static_cast<std::size_t>(std::count(gaits.begin(), gaits.end(), Gait::Ricochetal));
}

void explain_leap(const ReachGraph& graph, std::uint32_t goal_slot, const std::vector<char>& reached, NoPath& out) {
  out.leap_limit = graph.has_flights() ? graph.leap_limit() : 0.0;
  const std::vector<Handhold>& holds = graph.handholds();
  const std::size_t n = holds.size();
  const std::ptrdiff_t s = graph.index_of(out.start), t = graph.index_of(out.goal);
  if (s < 0 || t < 0) return;
  if (n <= 3000) {
    // The path whose longest hop is least (a minimax Dijkstra over every pair, n^2 / 2 distances:
    // 20 ms at 3,000 holds): its longest hop is the leap the goal needs, whatever lies between.
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<double> key(n, inf);
    std::vector<std::uint32_t> parent(n, UINT32_MAX);
    std::vector<char> done(n, 0);
    key[static_cast<std::size_t>(s)] = 0.0;
    for (;;) {
      std::size_t u = n;
      double best = inf;
      for (std::size_t v = 0; v < n; ++v)
        if (!done[v] && key[v] < best) best = key[v], u = v;
      if (u == n) return;
      done[u] = 1;
      if (u == static_cast<std::size_t>(t)) break;
      const Vec3 pu = holds[u].position;
      for (std::size_t v = 0; v < n; ++v) {
        if (done[v]) continue;
        const double k = std::max(best, glm::length(holds[v].position - pu));
        if (k < key[v]) key[v] = k, parent[v] = static_cast<std::uint32_t>(u);
      }
    }
    double longest = -1.0;
    for (std::size_t v = static_cast<std::size_t>(t); parent[v] != UINT32_MAX; v = parent[v]) {
      const double d = glm::length(holds[v].position - holds[parent[v]].position);
      if (d > longest) longest = d, out.leap_from = holds[parent[v]].id, out.leap_to = holds[v].id;
    }
    out.leap = std::max(longest, 0.0);
    return;
  }
  // Larger scenes: the shortest gap between the reachable set and the handholds the goal is
  // reachable from (one leap, if nothing lies between), pairs up to 4e7.
  const std::size_t slots = graph.slot_count();
  std::vector<char> side(slots, 0);
  std::vector<std::uint32_t> stack{goal_slot};
  side[goal_slot] = 1;
  while (!stack.empty()) {
    const std::uint32_t u = stack.back();
    stack.pop_back();
    for (std::uint32_t v : graph.neighbours(u))
      if (!side[v] && !reached[v]) side[v] = 1, stack.push_back(v);
  }
  std::vector<std::uint32_t> a, b;
  for (const Handhold& h : holds) {
    const auto v = static_cast<std::uint32_t>(graph.slot_of(h.id));
    if (reached[v]) a.push_back(v);
    else if (side[v]) b.push_back(v);
  }
  if (a.empty() || b.empty() || static_cast<double>(a.size()) * static_cast<double>(b.size()) > 4e7) return;
  const auto pos = graph.positions();
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t ba = 0, bb = goal_slot;
  for (std::uint32_t i : a)
    for (std::uint32_t j : b) {
      const Vec3 d = pos[i] - pos[j];
      const double d2 = glm::dot(d, d);
      if (d2 < best) best = d2, ba = i, bb = j;
    }
  out.leap = std::sqrt(best);
  out.leap_from = graph.handhold_at(ba).id;
  out.leap_to = graph.handhold_at(bb).id;
}

FlightStats flight_stats(const Animation& animation) {
  FlightStats s;
  for (const SwingRecord& r : animation.swings) {
    ++s.swings;
    s.duration += r.duration;
    s.distance += glm::length(r.to_position - r.from_position);
    if (r.diagnostics.flight_time > 0.0) ++s.flights, s.flight_time += r.diagnostics.flight_time;
  }
  return s;
}

std::optional<FlightArc> flown_flight(const Scene& scene, const Animation& a, std::size_t swing) {
  if (swing >= a.swings.size()) return std::nullopt;
  const SwingRecord& r = a.swings[swing];
  if (r.diagnostics.release_time < 0.0 || !(r.diagnostics.flight_time > 0.0)) return std::nullopt;
  const double t_release = r.start_time + r.diagnostics.release_time, T = r.diagnostics.flight_time;
  // The first and last frames strictly inside the flight: p(tau) = p0 + v0 tau + g tau^2 / 2
  // through both gives p0 and v0.
  std::ptrdiff_t first = -1, last = -1;
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    const double tau = a.time(f) - t_release;
    if (tau <= 1e-9 || tau >= T - 1e-9) continue;
    if (first < 0) first = static_cast<std::ptrdiff_t>(f);
    last = static_cast<std::ptrdiff_t>(f);
  }
  if (first < 0 || last <= first) return std::nullopt;
  const Vec3 g = scene.world.gravity;
  const double t1 = a.time(static_cast<std::size_t>(first)) - t_release, t2 = a.time(static_cast<std::size_t>(last)) - t_release;
  const Vec3 p1 = a.frames[static_cast<std::size_t>(first)].body(), p2 = a.frames[static_cast<std::size_t>(last)].body();
  FlightArc arc;
  arc.from = r.from_position, arc.to = r.to_position, arc.gravity = g, arc.reach = scene.gibbon.arm_length;
  arc.release_velocity = (p2 - p1 - 0.5 * (t2 * t2 - t1 * t1) * g) / (t2 - t1);
  arc.release = p1 - t1 * arc.release_velocity - 0.5 * t1 * t1 * g;
  arc.duration = T;
  arc.catch_point = arc.position(T);
  arc.catch_velocity = arc.velocity(T);
  arc.release_phase = r.diagnostics.release_phase;
  const double gl = glm::length(g);
  const Vec3 down = gl > 0 ? g / gl : Vec3{0, 0, -1};
  Vec3 e = arc.to - arc.from;
  e -= glm::dot(e, down) * down;
  if (glm::length(e) > 1e-9) {
    e = glm::normalize(e);
    const Vec3 d = arc.catch_point - arc.to;
    arc.catch_phase = std::atan2(glm::dot(d, e), glm::dot(d, down));
  }
  return arc;
}

}  // namespace brachiate
