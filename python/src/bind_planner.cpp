#include <brachiate/clear_plan.hpp>
#include <brachiate/error.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/planner.hpp>
#include <brachiate/replanner.hpp>
#include <pybind11/stl.h>

#include <cstdio>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

namespace {

Algorithm algorithm_from(const std::string& name) {
  if (name == "astar" || name == "a*") return Algorithm::AStar;
  if (name == "dijkstra") return Algorithm::Dijkstra;
  throw InvalidArgument("algorithm is \"" + name + "\"; use \"astar\" or \"dijkstra\"");
}

PlanResult plan_graph(const ReachGraph& g, HandholdId start, HandholdId goal, const std::string& alg) {
  const PlanOptions o{algorithm_from(alg)};
  if (g.cost_model().is_distance()) {
    py::gil_scoped_release release;  // pure C++ work; a Python cost model needs the GIL
    return plan(g, start, goal, o);
  }
  return plan(g, start, goal, o);
}

}  // namespace

void bind_planner(py::module_& m) {
  py::class_<Path>(m, "Path", "Handholds from start to goal.")
      .def_property_readonly("handholds",
                             [](const Path& p) {
                               return py::array_t<std::int64_t>(
                                   std::vector<py::ssize_t>{static_cast<py::ssize_t>(p.handholds.size())},
                                   p.handholds.data());
                             },
                             "ids, start first")
      .def_property_readonly("positions",
                             [](const Path& p) {
                               py::array_t<double> a({static_cast<py::ssize_t>(p.positions.size()), py::ssize_t{3}});
                               double* d = a.mutable_data();
                               for (std::size_t i = 0; i < p.positions.size(); ++i)
                                 for (int k = 0; k < 3; ++k) d[3 * i + static_cast<std::size_t>(k)] = p.positions[i][k];
                               return a;
                             },
                             "(k, 3) array")
      .def_readonly("length", &Path::length, "total cost; metres with the distance cost")
      .def_property_readonly("swing_count", &Path::swing_count)
      .def("__len__", [](const Path& p) { return p.handholds.size(); })
      .def("__repr__", [](const Path& p) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "Path(%zu handholds, %zu swings, length=%.3f m)",
                      p.handholds.size(), p.swing_count(), p.length);
        return std::string(buf);
      });

  py::class_<NoPath>(m, "NoPath", "Why no path exists.")
      .def_readonly("start", &NoPath::start)
      .def_readonly("goal", &NoPath::goal)
      .def_readonly("reachable_count", &NoPath::reachable_count)
      .def_readonly("closest_reachable", &NoPath::closest_reachable)
      .def_readonly("gap", &NoPath::gap)
      .def_readonly("max_gap", &NoPath::max_gap)
      .def_readonly("blocked_swings", &NoPath::blocked_swings,
                    "swings out of the reachable set that the geometry blocks (0: not what stops the path)")
      .def_readonly("nearest_blocked", &NoPath::nearest_blocked,
                    "of those, the BlockedSwing whose far end lies nearest the goal, or None")
      .def_property_readonly("message", &NoPath::message)
      .def("__repr__", &NoPath::message);

  py::class_<PlanResult>(m, "PlanResult", "A plan that did not raise: the Path, or None and the NoPath diagnostics.")
      .def_readonly("path", &PlanResult::path, "the Path, or None")
      .def_readonly("no_path", &PlanResult::no_path, "diagnostics when path is None")
      .def_readonly("expanded", &PlanResult::expanded, "handholds the search settled")
      .def_property_readonly("ok", &PlanResult::ok);

  py::class_<RegenerateResult>(m, "RegenerateResult", "What sample_until_path found: the scene, its plan, the seed that gave it and the attempts.")
      .def_readonly("scene", &RegenerateResult::scene)
      .def_readonly("result", &RegenerateResult::result)
      .def_readonly("seed", &RegenerateResult::seed, "the seed that gave the scene")
      .def_readonly("attempts", &RegenerateResult::attempts)
      .def_property_readonly("ok", &RegenerateResult::ok);

  py::class_<Replanner>(m, "Replanner",
                        "Exact re-planning while one handhold is dragged: call plan(graph) once, then "
                        "replan(graph, id) after each graph.move(id, ...).")
      .def(py::init<HandholdId, HandholdId>(), "start"_a, "goal"_a)
      .def("plan", [](Replanner& r, const ReachGraph& g) {
             py::gil_scoped_release release;
             return r.plan(g);
           }, "graph"_a, "Full search; caches the distances from start and goal.")
      .def("replan", [](Replanner& r, const ReachGraph& g, HandholdId changed) {
             py::gil_scoped_release release;
             return r.replan(g, changed);
           }, "graph"_a, "changed"_a, "After an edit of `changed`; a full search when anything else changed.")
      .def_property_readonly("last_was_fast", &Replanner::last_was_fast)
      .def_property_readonly("last_expanded", &Replanner::last_expanded);

  m.def("plan_graph", &plan_graph, "graph"_a, "start"_a, "goal"_a, "algorithm"_a = "astar",
        "Shortest path through a reach graph; returns a PlanResult.");
  m.def(
      "plan_scene",
      [](const Scene& s, const std::string& alg, const NumberArg& max_gap) {
        validate(s);
        const ReachGraph g(s, number_arg(max_gap, "plan", "max_gap"));
        return plan_graph(g, s.start, s.goal, alg);
      },
      "scene"_a, "algorithm"_a = "astar", "max_gap"_a = py::none());
  m.def(
      "sample_until_path",
      [](Vec3 box_min, Vec3 box_max, double cell_size, double empty_probability, double jitter,
         std::uint64_t seed, std::optional<GibbonParams> gibbon, int max_attempts, const std::string& alg) {
        const SamplingParams p = sampling_params(box_min, box_max, cell_size, empty_probability, jitter, seed);
        py::gil_scoped_release release;
        return sample_until_path(p, gibbon.value_or(GibbonParams{}), max_attempts, {algorithm_from(alg)});
      },
      "box_min"_a = Vec3{0, 0, 3}, "box_max"_a = Vec3{16, 5, 6}, "cell_size"_a = 0.9,
      "empty_probability"_a = 0.0, "jitter"_a = 1.0, "seed"_a = 1, "gibbon"_a = py::none(),
      "max_attempts"_a = 10, "algorithm"_a = "astar",
      "Samples with seed, seed + 1, ... until a path exists (at most max_attempts scenes).");
}

// After bind_animation and bind_geometry: its signatures name their types.
void bind_clear_plan(py::module_& m) {
  py::class_<ClearPlanResult>(m, "ClearPlanResult",
                              "A plan whose swings, as the solver animates them, keep the body outside the mesh "
                              "(clear_plan): the path, its animation and clearance, and the swings blocked.")
      .def_readonly("result", &ClearPlanResult::result, "the last PlanResult: the path, or why there is none")
      .def_property_readonly("path", [](const ClearPlanResult& r) { return r.result.path; }, "the Path, or None")
      .def_property_readonly("no_path", [](const ClearPlanResult& r) { return r.result.no_path; },
                             "NoPath diagnostics when path is None")
      .def_readonly("animation", &ClearPlanResult::animation, "the path animated by the solver (empty without a path)")
      .def_readonly("clearance", &ClearPlanResult::clearance, "the MeshClearanceReport of that animation")
      .def_readonly("blocked", &ClearPlanResult::blocked,
                    "the BlockedSwings the solver's animation met the mesh in, in the order found")
      .def_readonly("rounds", &ClearPlanResult::rounds, "plans made")
      .def_readonly("arms", &ClearPlanResult::arms, "whether the arms (but the hands and the forearm beside them) counted")
      .def_property_readonly("clear", &ClearPlanResult::clear)
      .def_property_readonly("ok", &ClearPlanResult::ok, "a path whose animation keeps clear")
      .def("summary", &ClearPlanResult::summary)
      .def("__repr__", [](const ClearPlanResult& r) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "ClearPlanResult(%s, %d rounds, %zu blocked by the solver)",
                      r.ok() ? "clear" : r.result.ok() ? "NOT clear" : "no path", r.rounds, r.blocked.size());
        return std::string(buf);
      });
  m.def(
      "clear_plan",
      [](const Scene& scene, const Geometry& geometry, const SwingSolver* solver, ReachGraph* graph, double fps,
         const std::string& first_leading, std::vector<double> weights, double default_weight, double settle,
         const std::string& alg, bool arms, int max_rounds, const NumberArg& body_radius, double hold_zone) {
        validate(scene);
        const KeyframeSolver fallback;
        const SwingSolver& s = solver ? *solver : fallback;
        if (first_leading != "left" && first_leading != "right")
          throw InvalidArgument("clear_plan: first_leading is \"" + first_leading + "\"; use \"left\" or \"right\"");
        ClearPlanOptions o;
        o.plan.algorithm = algorithm_from(alg);
        o.animate = AnimateOptions{fps, first_leading == "left" ? Hand::Left : Hand::Right, std::move(weights),
                                   default_weight, settle};
        o.arms = arms;
        o.max_rounds = max_rounds;
        if (auto r = number_arg(body_radius, "clear_plan", "body_radius")) o.clearance.body_radius = *r;
        o.clearance.hold_zone = hold_zone;
        py::gil_scoped_release release;
        if (graph) return clear_plan(*graph, scene, scene.start, scene.goal, geometry, s, o);
        return clear_plan(scene, geometry, s, o);
      },
      "scene"_a, "geometry"_a, "solver"_a = nullptr, "graph"_a = nullptr, "fps"_a = 60.0, "first_leading"_a = "left",
      "weights"_a = std::vector<double>{}, "default_weight"_a = 0.0, "settle"_a = 1.5, "algorithm"_a = "astar",
      "arms"_a = true, "max_rounds"_a = 64, "body_radius"_a = py::none(), "hold_zone"_a = MeshClearanceOptions{}.hold_zone,
      "Plans from scene.start to scene.goal, animates the path with the solver (default KeyframeSolver), measures "
      "its clearance of the mesh, blocks each swing whose body meets the mesh and plans again, until the path is "
      "clear or none remains. graph (a ReachGraph of the scene) keeps the blocks; without it the obstacle-aware "
      "graph of the scene and geometry is built. arms=False leaves the arms out of the body.");
}

}  // namespace brachiate::python
