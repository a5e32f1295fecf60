#include <brachiate/clear_plan.hpp>
#include <brachiate/error.hpp>
#include <brachiate/swing_clearance.hpp>

#include <cmath>
#include <cstdio>

namespace brachiate {

namespace {

// What part of a swing's (or the clip's) measure meets the mesh: the worst of the body sphere,
// the rig and (when asked) the arms, as a gap (negative inside) with its part and frame.
struct Worst {
  bool meets = false;
  double gap = MeshClearance::kNone;
  std::string part;
  std::size_t frame = 0;
};

Worst worst_of(const MeshClearance& m, double radius, bool arms) {
  Worst w;
  const auto take = [&](int inside, double gap, const std::string& part, std::size_t frame) {
    if (inside <= 0) return;
    w.meets = true;
    if (gap < w.gap) w.gap = gap, w.part = part, w.frame = frame;
  };
  take(m.body_penetrations, m.body_distance - radius, "body sphere", m.body_frame);
  take(m.rig_penetrations, m.rig_gap, m.rig_part, m.rig_frame);
  if (arms) take(m.arm_penetrations, m.arm_gap, m.arm_part, m.arm_frame);
  return w;
}

bool clear_of(const MeshClearance& m, bool arms) { return m.ok() && (!arms || m.arm_penetrations == 0); }

std::string solver_label(const Animation& anim, std::size_t swing, const std::string& name) {
  if (name != "blend" || swing >= anim.swings.size()) return name;
  const double w = anim.swings[swing].swing.weight;
  if (w == 0.0) return "keyframe";  // the blend at 0 and 1 is each solver, bit for bit
  if (w == 1.0) return "physics";
  char buf[64];
  std::snprintf(buf, sizeof buf, "blend %g", w);
  return buf;
}

}  // namespace

bool ClearPlanResult::clear() const { return clear_of(clearance.total, arms); }

std::string ClearPlanResult::summary() const {
  std::string out;
  char buf[200];
  if (!result.ok()) {
    std::snprintf(buf, sizeof buf, "no clear path after %d plan%s (%zu swing%s blocked by the solver)\n", rounds,
                  rounds == 1 ? "" : "s", blocked.size(), blocked.size() == 1 ? "" : "s");
    out += buf;
    out += result.no_path.message() + "\n";
    return out;
  }
  std::snprintf(buf, sizeof buf, "%s path of %zu swings after %d plan%s (%zu swing%s blocked by the solver)\n",
                clear() ? "clear" : "NOT clear", result.path->swing_count(), rounds, rounds == 1 ? "" : "s",
                blocked.size(), blocked.size() == 1 ? "" : "s");
  out += buf;
  std::string report = clearance.summary();
  if (arms)  // counted here
    if (auto at = report.find(" (not counted)"); at != std::string::npos) report.erase(at, 14);
  out += report;
  return out;
}

std::vector<BlockedSwing> swings_meeting_mesh(const Path& path, const Animation& animation,
                                              const MeshClearanceReport& report, const Geometry& geometry,
                                              const std::string& name, bool arms) {
  const auto& hs = path.handholds;
  std::vector<BlockedSwing> found;
  if (clear_of(report.total, arms)) return found;
  const auto blame = [&](std::size_t i_from, std::size_t i_to, const Worst& w, std::size_t swing) {
    BlockedSwing b;
    b.a = std::min(hs[i_from], hs[i_to]);
    b.b = std::max(hs[i_from], hs[i_to]);
    for (const BlockedSwing& f : found)
      if (f.a == b.a && f.b == b.b) return;
    b.clearance = w.gap;
    b.body_radius = report.body_radius;
    b.solver = solver_label(animation, swing, name);
    b.part = w.part;
    b.frame = static_cast<std::ptrdiff_t>(w.frame);
    if (w.frame < animation.frames.size()) {
      const Vec3 at = animation.frames[w.frame].body();
      b.on_path = at;
      if (!geometry.empty()) b.on_mesh = geometry.closest_point(at);
    }
    found.push_back(b);
  };
  for (const MeshClearance& s : report.swings) {
    const Worst w = worst_of(s, report.body_radius, arms);
    if (!w.meets || s.swing + 1 >= hs.size()) continue;
    const double span = static_cast<double>(s.end_frame - s.first_frame);
    const double phase = span > 0 ? (static_cast<double>(w.frame) - static_cast<double>(s.first_frame)) / span : 1.0;
    if (s.swing > 0 && phase < 0.5) blame(s.swing - 1, s.swing, w, s.swing);
    else blame(s.swing, s.swing + 1, w, s.swing);
  }
  if (found.empty() && hs.size() >= 2) {
    // Only the hang at the goal (or frames past the swings) meets it: the last swing's edge.
    const Worst w = worst_of(report.total, report.body_radius, arms);
    blame(hs.size() - 2, hs.size() - 1, w, hs.size() - 2);
  }
  return found;
}

ClearPlanResult clear_plan(ReachGraph& graph, const Scene& scene, HandholdId start, HandholdId goal,
                           const Geometry& geometry, const SwingSolver& solver, const ClearPlanOptions& options) {
  if (options.max_rounds < 1 || options.max_rounds > 10000)
    throw InvalidArgument("clear plan: max_rounds is " + std::to_string(options.max_rounds) + "; it must be 1 to 10000");
  ClearPlanResult out;
  out.arms = options.arms;
  const std::string name = solver.name();
  while (true) {
    ++out.rounds;
    out.result = plan(graph, start, goal, options.plan);
    out.animation = Animation{};
    out.clearance = MeshClearanceReport{};
    if (!out.result.ok()) {
      out.result.no_path.mesh = geometry.source();
      return out;
    }
    const Path& path = *out.result.path;
    out.animation = animate(scene, path, solver, options.animate);
    out.clearance = mesh_clearance(out.animation, geometry, options.clearance);
    if (out.clear() || out.rounds >= options.max_rounds) return out;

    std::vector<BlockedSwing> found =
        swings_meeting_mesh(path, out.animation, out.clearance, geometry, name, options.arms);
    if (found.empty()) return out;  // a one-handhold path hanging inside the mesh: nothing to block
    for (BlockedSwing& b : found) {
      graph.block(b);
      out.blocked.push_back(std::move(b));
    }
  }
}

ClearPlanResult clear_plan(const Scene& scene, const Geometry& geometry, const SwingSolver& solver,
                           const ClearPlanOptions& options) {
  ReachGraph graph(scene, std::nullopt, {}, SwingObstacles::for_scene(scene, geometry));
  return clear_plan(graph, scene, scene.start, scene.goal, geometry, solver, options);
}

}  // namespace brachiate
