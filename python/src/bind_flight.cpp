// Ricochetal brachiation (issue 14): gaits, the leap limit, tangent flights, flight edges.
#include <brachiate/animation.hpp>
#include <brachiate/error.hpp>
#include <brachiate/flight.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/scene_document.hpp>
#include <pybind11/stl/filesystem.h>
#include <pybind11/stl.h>

#include <cstdio>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

namespace {

std::vector<std::string> gait_names(const std::vector<Gait>& gaits) {
  std::vector<std::string> out;
  for (Gait g : gaits) out.emplace_back(gait_name(g));
  return out;
}

std::vector<Gait> gaits_from(const std::vector<std::string>& names) {
  std::vector<Gait> out;
  for (const std::string& n : names) out.push_back(parse_gait(n));
  return out;
}

Hand hand_named(const std::string& s) {
  if (s == "left") return Hand::Left;
  if (s == "right") return Hand::Right;
  throw InvalidArgument("hand is \"" + s + "\"; use \"left\" or \"right\"");  // as animate()
}

}  // namespace

void bind_flight(py::module_& m) {
  auto gibbon_cls = py::reinterpret_borrow<py::class_<GibbonParams>>(m.attr("GibbonParams"));
  gibbon_cls.def_property(
      "leap_limit", [](const GibbonParams& g) { return g.leap_limit; },
      [](GibbonParams& g, double v) {
        if (!(v >= 0.0 && v <= kMaxLeapLimit)) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "GibbonParams.leap_limit is %g m; it must be in [0, %g] m (at most 2 x arm_length: no flights)",
                        v, kMaxLeapLimit);
          throw InvalidArgument(buf);
        }
        g.leap_limit = v;
      },
      "m: the longest gap a ricochetal flight is planned over (default 3.0; docs/parameters.md)");

  auto path_cls = py::reinterpret_borrow<py::class_<Path>>(m.attr("Path"));
  path_cls.def_property_readonly("gaits", [](const Path& p) { return gait_names(p.gaits); },
                             "each swing's gait: 'continuous' or 'ricochetal'")
      .def_property_readonly("flight_count", &Path::flight_count, "swings that fly");

  auto no_path = py::reinterpret_borrow<py::class_<NoPath>>(m.attr("NoPath"));
  no_path.def_readonly("leap", &NoPath::leap, "m: the shortest gap between the reachable set and the goal's side")
      .def_readonly("leap_from", &NoPath::leap_from)
      .def_readonly("leap_to", &NoPath::leap_to)
      .def_readonly("leap_limit", &NoPath::leap_limit, "m; 0: planned without flights");

  auto swing_cls = py::reinterpret_borrow<py::class_<Swing>>(m.attr("Swing"));
  swing_cls.def_property_readonly("gait", [](const Swing& s) { return std::string(gait_name(s.gait)); });
  auto diag = py::reinterpret_borrow<py::class_<SwingDiagnostics>>(m.attr("SwingDiagnostics"));
  diag.def_readonly("release_time", &SwingDiagnostics::release_time,
                    "s into the swing the locked hand let go (ricochetal); -1: none")
      .def_readonly("flight_time", &SwingDiagnostics::flight_time, "s in the air")
      .def_readonly("release_phase", &SwingDiagnostics::release_phase,
                    "radians ahead of straight below the locked hold at the release (ricochetal)");
  // --- wind-up (issue 14)
  diag.def_readonly("half_swings", &SwingDiagnostics::half_swings,
                    "half swings round the hold before the release (a wind-up from low energy) or, after a catch "
                    "at flight speed, before the grasp (a swing-through); 0: straight there");
  // --- end
  // --- continuous fallback (issue 14)
  diag.def_property_readonly(
          "gait", [](const SwingDiagnostics& d) { return std::string(gait_name(d.gait)); },
          "the gait the swing was animated with: 'continuous' or 'ricochetal' (a ricochetal swing no tangent "
          "flight joins, within two reaches, swings continuously; see note)")
      .def_readonly("note", &SwingDiagnostics::note,
                    "why the swing took another gait than its own (the swing, the reason, the gait used); empty "
                    "otherwise");
  // --- end

  py::class_<FlightArc>(m, "FlightArc",
                        "A tangent flight (Bertram et al. 1999): release on one swing circle, an exact parabola, "
                        "the catch on the next hold's circle moving along it.")
      .def_readonly("release", &FlightArc::release)
      .def_readonly("release_velocity", &FlightArc::release_velocity)
      .def_readonly("catch_point", &FlightArc::catch_point)
      .def_readonly("catch_velocity", &FlightArc::catch_velocity)
      .def_readonly("release_phase", &FlightArc::release_phase, "radians ahead of straight below the first hold")
      .def_readonly("catch_phase", &FlightArc::catch_phase, "radians from straight below the second (negative: behind)")
      .def_readonly("duration", &FlightArc::duration, "s in the air")
      .def_property_readonly("speed", &FlightArc::speed, "release speed, m/s")
      .def("position", &FlightArc::position, "t"_a)
      .def("velocity", &FlightArc::velocity, "t"_a)
      .def("__repr__", [](const FlightArc& a) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "FlightArc(release %.1f deg, catch %.1f deg, %.2f m/s, %.3f s)",
                      a.release_phase * 57.29577951308232, a.catch_phase * 57.29577951308232, a.speed(), a.duration);
        return std::string(buf);
      });
  m.def("plan_flight", &plan_flight, "from_hold"_a, "to_hold"_a, "reach"_a = 0.75, "gravity"_a = Vec3{0, 0, -9.81},
        "The flight a ricochetal swing flies between two hold positions, or None.");
  m.def("tangent_flight", &tangent_flight, "from_hold"_a, "to_hold"_a, "reach"_a, "gravity"_a, "release_phase"_a,
        "The tangent flight released at release_phase (radians), or None.");
  m.def("flight_cost",
        [](const Handhold& a, const Handhold& b, double reach, double gravity) { return flight_cost(a, b, reach, gravity); },
        "a"_a, "b"_a, "reach"_a = 0.75, "gravity"_a = 9.81, "The flight edges' default cost, metres.");

  m.def(
      "flight_graph",
      [](const Scene& scene, const NumberArg& max_gap, const NumberArg& leap_limit) {
        validate(scene);
        Flights f = scene_flights(scene);
        if (auto l = number_arg(leap_limit, "flight_graph", "leap_limit")) f.leap_limit = *l;
        return ReachGraph(scene, number_arg(max_gap, "flight_graph", "max_gap"), {}, std::nullopt, f);
      },
      "scene"_a, "max_gap"_a = py::none(), "leap_limit"_a = py::none(),
      "A ReachGraph with flight edges up to leap_limit (default scene.gibbon.leap_limit).");
  auto graph_cls = py::reinterpret_borrow<py::class_<ReachGraph>>(m.attr("ReachGraph"));
  graph_cls.def_property_readonly("has_flights", &ReachGraph::has_flights)
      .def_property_readonly("leap_limit", &ReachGraph::leap_limit)
      .def_property_readonly("flight_edge_count", &ReachGraph::flight_edge_count)
      .def("is_flight", &ReachGraph::is_flight, "a"_a, "b"_a);

  m.def(
      "plan_scene_gait",
      [](const Scene& s, const std::string& gait, const std::string& alg) {
        PlanOptions o;
        o.algorithm = alg == "dijkstra" ? Algorithm::Dijkstra : Algorithm::AStar;
        if (alg != "dijkstra" && alg != "astar" && alg != "a*")
          throw InvalidArgument("algorithm is \"" + alg + "\"; use \"astar\" or \"dijkstra\"");
        o.gait = parse_gait(gait);
        py::gil_scoped_release release;
        return plan(s, o);
      },
      "scene"_a, "gait"_a = "auto", "algorithm"_a = "astar", "Plans with a gait (continuous, ricochetal, auto).");

  m.def(
      "animate_gaits",
      [](const Scene& scene, std::vector<HandholdId> path, const SwingSolver* solver, double fps,
         const std::string& first_leading, std::vector<double> weights, double default_weight, double settle,
         const std::vector<std::string>& gaits, const std::string& default_gait) {
        const KeyframeSolver fallback;
        const SwingSolver& s = solver ? *solver : fallback;
        AnimateOptions o{fps, hand_named(first_leading), std::move(weights), default_weight, settle};
        o.gaits = gaits_from(gaits);
        o.default_gait = parse_gait(default_gait);
        py::gil_scoped_release release;
        return animate(scene, path, s, o);
      },
      "scene"_a, "path"_a, "solver"_a = nullptr, "fps"_a = 60.0, "first_leading"_a = "left",
      "weights"_a = std::vector<double>{}, "default_weight"_a = 0.0, "settle"_a = 1.5,
      "gaits"_a = std::vector<std::string>{}, "default_gait"_a = "continuous",
      "Animates with a gait per swing (missing entries take default_gait; auto flies beyond two reaches).");

  py::class_<FlightStats>(m, "FlightStats", "How an animation spends its time: in the air, and its speed.")
      .def_readonly("swings", &FlightStats::swings)
      .def_readonly("flights", &FlightStats::flights)
      .def_readonly("duration", &FlightStats::duration, "s, the swings without the settle")
      .def_readonly("flight_time", &FlightStats::flight_time, "s")
      .def_readonly("distance", &FlightStats::distance, "m along the holds")
      .def_property_readonly("flight_fraction", &FlightStats::flight_fraction)
      .def_property_readonly("speed", &FlightStats::speed, "m/s");
  m.def("flight_stats", &flight_stats, "animation"_a);

  // The plan an artist saved with a scene (scene file version 2+), read-only: what animates it,
  // the gaits among it (version 5).
  py::class_<PlanSettings>(m, "PlanSettings", "The plan settings saved with a scene file (read-only).")
      .def_readonly("solver", &PlanSettings::solver, "keyframe, physics or blend")
      .def_readonly("fps", &PlanSettings::fps)
      .def_readonly("default_weight", &PlanSettings::default_weight)
      .def_readonly("weights", &PlanSettings::weights, "per swing: 0 key-based, 1 physics")
      .def_property_readonly("gait", [](const PlanSettings& p) { return std::string(gait_name(p.gait)); },
                             "the planner's gait: continuous, ricochetal or auto")
      .def_property_readonly("gaits", [](const PlanSettings& p) { return gait_names(p.gaits); },
                             "per swing as the artist set it; auto: the planner's choice")
      .def(
          "swing_gaits", [](const PlanSettings& p, const Path& path) { return gait_names(swing_gaits(p, path)); },
          "path"_a, "Each swing's gait: the artist's where set, else the planner's (path.gaits).");
  py::class_<SceneDocument>(m, "SceneDocument", "A scene file whole: the scene and the plan saved with it.")
      .def_readonly("scene", &SceneDocument::scene)
      .def_readonly("plan", &SceneDocument::plan);
  m.def("load_document", &load_scene_document, "path"_a,
        "Loads a scene file with its plan settings (raises SceneError naming a bad field).");
}

}  // namespace brachiate::python
