#include <brachiate/animation.hpp>
#include <brachiate/quality.hpp>
#include <brachiate/blend_solver.hpp>
#include <brachiate/physics_solver.hpp>
#include <brachiate/error.hpp>
#include <brachiate/export.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/rig.hpp>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdio>

#include "bindings.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace brachiate::python {

namespace {

Hand hand_from(const std::string& s) {
  if (s == "left") return Hand::Left;
  if (s == "right") return Hand::Right;
  throw InvalidArgument("hand is \"" + s + "\"; use \"left\" or \"right\"");
}

py::array_t<double> pose_positions(const RigPose& p) {
  return py::array_t<double>({static_cast<py::ssize_t>(kJointCount), py::ssize_t{3}}, &p.position[0].x);
}

py::array_t<double> pose_rotations(const RigPose& p) {
  py::array_t<double> out({static_cast<py::ssize_t>(kJointCount), py::ssize_t{4}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Quat& q = p.rotation[j];
    const auto r = static_cast<py::ssize_t>(j);
    a(r, 0) = q.x, a(r, 1) = q.y, a(r, 2) = q.z, a(r, 3) = q.w;
  }
  return out;
}

// A read-only view of every frame's joint positions, no copy: frames x joints x 3.
py::array frames_view(const Animation& a, py::handle owner) {
  if (a.frames.empty()) return py::array_t<double>({py::ssize_t{0}, static_cast<py::ssize_t>(kJointCount), py::ssize_t{3}});
  py::array_t<double> v({static_cast<py::ssize_t>(a.frames.size()), static_cast<py::ssize_t>(kJointCount), py::ssize_t{3}},
                        {static_cast<py::ssize_t>(sizeof(RigPose)), static_cast<py::ssize_t>(sizeof(Vec3)),
                         static_cast<py::ssize_t>(sizeof(double))},
                        &a.frames[0].position[0].x, owner);
  py::detail::array_proxy(v.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return v;
}

}  // namespace

void bind_animation(py::module_& m) {
  std::vector<std::string> names;
  std::vector<int> parents;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    names.emplace_back(joint_name(static_cast<Joint>(j)));
    parents.push_back(joint_parent(static_cast<Joint>(j)));
  }
  m.attr("JOINT_NAMES") = py::tuple(py::cast(names));
  m.attr("JOINT_PARENTS") = py::tuple(py::cast(parents));

  py::class_<Rig>(m, "Rig", "The gibbon rig built from GibbonParams (T-pose rest, Z up).")
      .def(py::init(&make_rig), "gibbon"_a = GibbonParams{})
      .def_readonly("params", &Rig::params)
      .def_readonly("clavicle_length", &Rig::clavicle_length)
      .def_property_readonly("rest_positions", [](const Rig& r) {
        return py::array_t<double>({static_cast<py::ssize_t>(kJointCount), py::ssize_t{3}}, &r.rest_position[0].x);
      })
      .def_property_readonly("rest_offsets", [](const Rig& r) {
        return py::array_t<double>({static_cast<py::ssize_t>(kJointCount), py::ssize_t{3}}, &r.rest_offset[0].x);
      })
      .def("__repr__", [](const Rig& r) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "Rig(%zu joints, reach %.3f m)", kJointCount, r.params.arm_length);
        return std::string(buf);
      });

  py::class_<RigPose>(m, "RigPose", "Joint positions (joints x 3) and rotations (joints x 4, x y z w).")
      .def_property_readonly("positions", &pose_positions)
      .def_property_readonly("rotations", &pose_rotations)
      .def_property_readonly("body", &RigPose::body)
      .def_property_readonly("contact", [](const RigPose& p) { return py::make_tuple(p.contact[0], p.contact[1]); },
                             "(left, right): hand on a hold")
      .def_property_readonly("holds", [](const RigPose& p) { return py::make_tuple(p.hold[0], p.hold[1]); })
      .def("joint", [](const RigPose& p, const std::string& name) {
        for (std::size_t j = 0; j < kJointCount; ++j)
          if (name == joint_name(static_cast<Joint>(j))) return p.position[j];
        throw InvalidArgument("no joint is called \"" + name + "\"");
      }, "name"_a);

  py::class_<ContactPose>(m, "ContactPose", "Where the body hangs when both hands hold: the apex of the isosceles triangle of the two arms.")
      .def_readonly("body", &ContactPose::body)
      .def_readonly("axis", &ContactPose::axis)
      .def_readonly("angle", &ContactPose::angle)
      .def_readonly("vertical", &ContactPose::vertical);
  m.def("contact_pose", &contact_pose, "a"_a, "b"_a, "reach"_a, "down"_a = Vec3{0, 0, -1}, "hint"_a = Vec3{1, 0, 0},
        "Body position with both arms one reach long and the span a-b as base (the paper's figure 2).");
  m.def("pendulum_half_period", &pendulum_half_period, "length"_a, "gravity"_a, "amplitude"_a,
        "2 sqrt(L/g) K(sin(amplitude/2)), seconds.");

  py::class_<Swing>(m, "Swing", "One swing of the plan: from one hold to the next, the leading (free) hand and its blend weight.")
      .def_readonly("index", &Swing::index)
      .def_readonly("from_hold", &Swing::from)
      .def_readonly("to_hold", &Swing::to)
      .def_property_readonly("leading", [](const Swing& s) { return std::string(hand_name(s.leading)); })
      .def_readwrite("weight", &Swing::weight, "0 key-based, 1 physics");

  py::class_<SwingDiagnostics>(m, "SwingDiagnostics", "How a swing went: reached or not, retries, constraint error, energy, and a message when it failed.")
      .def_readonly("reached", &SwingDiagnostics::reached)
      .def_readonly("retries", &SwingDiagnostics::retries)
      .def_readonly("loop_arounds", &SwingDiagnostics::loop_arounds)
      .def_readonly("max_constraint_error", &SwingDiagnostics::max_constraint_error, "metres")
      .def_readonly("energy_start", &SwingDiagnostics::energy_start)
      .def_readonly("energy_end", &SwingDiagnostics::energy_end)
      .def_readonly("message", &SwingDiagnostics::message);

  py::class_<SwingRecord>(m, "SwingRecord", "A swing as animated: the swing, the solver that made it, its start time, duration and diagnostics.")
      .def_readonly("swing", &SwingRecord::swing)
      .def_readonly("solver", &SwingRecord::solver)
      .def_readonly("start_time", &SwingRecord::start_time, "seconds")
      .def_readonly("duration", &SwingRecord::duration, "seconds")
      .def_readonly("diagnostics", &SwingRecord::diagnostics)
      .def("__repr__", [](const SwingRecord& r) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "SwingRecord(%zu: %lld -> %lld, %s hand, %.3f s, %s)", r.swing.index,
                      static_cast<long long>(r.swing.from), static_cast<long long>(r.swing.to),
                      hand_name(r.swing.leading), r.duration, r.solver.c_str());
        return std::string(buf);
      });

  py::class_<ContactEvent>(m, "ContactEvent", "A grasp or a release of one hand on one hold, with its time and first frame.")
      .def_property_readonly("kind", [](const ContactEvent& e) {
        return std::string(e.kind == ContactEvent::Kind::Grasp ? "grasp" : "release");
      })
      .def_property_readonly("hand", [](const ContactEvent& e) { return std::string(hand_name(e.hand)); })
      .def_readonly("hold", &ContactEvent::hold)
      .def_readonly("frame", &ContactEvent::frame)
      .def_readonly("time", &ContactEvent::time)
      .def_readonly("swing", &ContactEvent::swing)
      .def("__repr__", [](const ContactEvent& e) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "ContactEvent(%s %s hand on %lld at frame %zu)",
                      e.kind == ContactEvent::Kind::Grasp ? "grasp" : "release", hand_name(e.hand),
                      static_cast<long long>(e.hold), e.frame);
        return std::string(buf);
      });

  py::class_<SwingSolver>(m, "SwingSolver", "The interface both solvers implement.")
      .def_property_readonly("name", &SwingSolver::name);

  py::class_<KeyframeSettings>(m, "KeyframeSettings", "Settings of the key-based solver: the lateral corrective (1 the full sideways shift) and each arm's mass fraction.")
      .def(py::init([](double lateral_corrective, double arm_mass_fraction) {
             return KeyframeSettings{lateral_corrective, arm_mass_fraction};
           }),
           "lateral_corrective"_a = 1.0, "arm_mass_fraction"_a = 0.08)
      .def_readwrite("lateral_corrective", &KeyframeSettings::lateral_corrective, "0 none, 1 the full sideways shift against the free arm")
      .def_readwrite("arm_mass_fraction", &KeyframeSettings::arm_mass_fraction, "of the total mass, per arm");

  py::class_<KeyframeSolver, SwingSolver>(m, "KeyframeSolver",
                                          "Key-based brachiation: contact poses, pendulum timing, IK.")
      .def(py::init<KeyframeSettings>(), py::arg_v("settings", KeyframeSettings{}, "KeyframeSettings()"))
      .def_property_readonly("settings", &KeyframeSolver::settings)
      .def("__repr__", [](const KeyframeSolver&) { return std::string("KeyframeSolver()"); });

  py::class_<PhysicsSettings>(m, "PhysicsSettings", "Character settings of the physics solver.")
      .def(py::init<>())
      .def_readwrite("time_step", &PhysicsSettings::time_step, "s; fixed, so results do not depend on the frame rate")
      .def_readwrite("hand_mass_fraction", &PhysicsSettings::hand_mass_fraction, "of the total mass in each hand sphere (the arm's inertia)")
      .def_readwrite("body_spring", &PhysicsSettings::body_spring, "1/s^2 per kg, critically damped: holds the body at its contact pose once within near_radius")
      .def_readwrite("near_radius", &PhysicsSettings::near_radius, "m")
      .def_readwrite("grasp_time", &PhysicsSettings::grasp_time, "s the body may wait at the contact pose for the hand")
      .def_readwrite("hand_spring", &PhysicsSettings::hand_spring, "1/s^2: its square root is the free hand's servo gain towards the hold (speed capped at 4 m/s)")
      .def_readwrite("hand_damping", &PhysicsSettings::hand_damping, "1/s: free hand relative to the body")
      .def_readwrite("bias", &PhysicsSettings::bias, "velocity bias towards the target, in g")
      .def_readwrite("lateral_damping", &PhysicsSettings::lateral_damping, "1/s: the velocity's part across the target direction")
      .def_readwrite("arrival_speed", &PhysicsSettings::arrival_speed, "m/s the controller aims to have left at the contact pose")
      .def_readwrite("capture_radius", &PhysicsSettings::capture_radius, "m: a grasp when the free hand is this close to the hold (and slower than 0.5 m/s)")
      .def_readwrite("max_retries", &PhysicsSettings::max_retries, "backswings and new tries after a missed grasp")
      .def_readwrite("retry_energy", &PhysicsSettings::retry_energy, "extra energy per retry, as metres of height")
      .def_readwrite("arm_extension_time", &PhysicsSettings::arm_extension_time, "s: the new locked arm straightens to one reach after a grasp")
      .def_readwrite("guidance", &PhysicsSettings::guidance,
                     "1/s^2, critically damped pull towards the key-based path (0: the paper's controller alone); doubled per retry")
      .def_readwrite("tempo", &PhysicsSettings::tempo, "how much faster than the key-based swing the guidance's path runs")
      .def_readwrite("controls", &PhysicsSettings::controls, "False: a passive double pendulum")
      .def("validate", [](const PhysicsSettings& s) { validate(s); },
           "Raises InvalidArgument naming a setting that is NaN or outside its range (PhysicsSolver does it too).");
  m.def("physics_preset", &physics_preset, "name"_a, "\"lethargic\", \"normal\" or \"vigorous\".");

  py::class_<PhysicsSolver, SwingSolver>(m, "PhysicsSolver",
                                         "Physics-based brachiation: a RATTLE-integrated double pendulum with springs.")
      .def(py::init([](py::object settings) {
             if (settings.is_none()) return PhysicsSolver{};
             if (py::isinstance<py::str>(settings)) return PhysicsSolver{physics_preset(settings.cast<std::string>())};
             return PhysicsSolver{settings.cast<PhysicsSettings>()};
           }),
           "settings"_a = py::none(), "PhysicsSettings or a preset name")
      .def_property_readonly("settings", &PhysicsSolver::settings)
      .def("__repr__", [](const PhysicsSolver&) { return std::string("PhysicsSolver()"); });

  py::class_<BlendSolver, SwingSolver>(m, "BlendSolver",
                                       "Per-swing blend of KeyframeSolver (weight 0) and PhysicsSolver (weight 1).")
      .def(py::init<KeyframeSolver, PhysicsSolver>(), "keyframe"_a = KeyframeSolver{}, "physics"_a = PhysicsSolver{})
      .def("__repr__", [](const BlendSolver&) { return std::string("BlendSolver()"); });

  py::class_<PendulumRun>(m, "PendulumRun", "A passive pendulum run: time, angle and energy per step, and the measured period.")
      .def_property_readonly("time", [](const PendulumRun& r) { return column_array(r.time); })
      .def_property_readonly("angle", [](const PendulumRun& r) { return column_array(r.angle); })
      .def_property_readonly("energy", [](const PendulumRun& r) { return column_array(r.energy); })
      .def_readonly("period", &PendulumRun::period);
  m.def("run_pendulum", &run_pendulum, "length"_a, "gravity"_a, "amplitude"_a, "seconds"_a, "time_step"_a = 1e-3,
        "A passive rigid pendulum integrated with the physics solver's RATTLE step.");

  py::class_<SwingQuality>(m, "SwingQuality",
                           "Motion-quality measures of one swing (or of the whole animation): speeds in m/s, per-frame "
                           "measures scaled to 1/120 s, errors in metres; `broken` names each limit broken.")
      .def_readonly("swing", &SwingQuality::swing)
      .def_readonly("start_time", &SwingQuality::start_time)
      .def_readonly("duration", &SwingQuality::duration)
      .def_readonly("gap", &SwingQuality::gap)
      .def_readonly("max_hand_foot_speed", &SwingQuality::max_hand_foot_speed)
      .def_readonly("max_head_hips_speed", &SwingQuality::max_head_hips_speed)
      .def_readonly("max_other_speed", &SwingQuality::max_other_speed)
      .def_readonly("max_torso_turn", &SwingQuality::max_torso_turn, "degrees per 1/120 s")
      .def_readonly("max_joint_step", &SwingQuality::max_joint_step, "metres per 1/120 s")
      .def_readonly("max_step_joint", &SwingQuality::max_step_joint, "the joint of the largest step")
      .def_readonly("max_step_frame", &SwingQuality::max_step_frame,
                    "the frame of the largest joint step (Animation frame index: at time frame / fps)")
      .def_readonly("max_turn_frame", &SwingQuality::max_turn_frame,
                    "the frame of the largest torso turn (Animation frame index)")
      .def_readonly("bone_length_error", &SwingQuality::bone_length_error)
      .def_readonly("locked_hand_error", &SwingQuality::locked_hand_error)
      .def_readonly("limb_detachment", &SwingQuality::limb_detachment)
      .def_readonly("boundary_velocity_jump", &SwingQuality::boundary_velocity_jump)
      .def_readonly("grasp_speed", &SwingQuality::grasp_speed)
      .def_readonly("early_release", &SwingQuality::early_release,
                    "seconds before the catch the locked hand let go (a handover beyond the span both arms hold)")
      .def_readonly("loop_arounds", &SwingQuality::loop_arounds)
      .def_readonly("hover_time", &SwingQuality::hover_time)
      .def_readonly("min_duration", &SwingQuality::min_duration)
      .def_readonly("non_finite_frames", &SwingQuality::non_finite_frames)
      .def_readonly("broken", &SwingQuality::broken)
      .def_property_readonly("ok", &SwingQuality::ok);
  py::class_<MotionQuality>(m, "MotionQuality", "The motion-quality report: per swing and for the whole animation.")
      .def_readonly("fps", &MotionQuality::fps)
      .def_readonly("swings", &MotionQuality::swings)
      .def_readonly("total", &MotionQuality::total)
      .def_property_readonly("ok", &MotionQuality::ok)
      .def("summary", &MotionQuality::summary)
      .def("__repr__", [](const MotionQuality& q) { return q.summary(); });

  py::class_<Animation>(m, "Animation", "Frames at a fixed rate, contact events and per-swing records.")
      .def("quality", [](const Animation& a) { return quality(a); },
           "The motion-quality report: speeds, torso turn and joint steps per frame, bone lengths, hands on holds, "
           "velocity jumps and hand speed at grasps, loop-arounds, swing durations, each against its limit.")
      .def_readonly("fps", &Animation::fps)
      .def_readonly("rig", &Animation::rig)
      .def_readonly("end_time", &Animation::end_time)
      .def_readonly("events", &Animation::events)
      .def_readonly("swings", &Animation::swings)
      .def_property_readonly("frame_count", &Animation::frame_count)
      .def_property_readonly("complete", &complete, "every swing reached its hold")
      .def_property_readonly("times", [](const Animation& a) {
        py::array_t<double> t(std::vector<py::ssize_t>{static_cast<py::ssize_t>(a.frames.size())});
        double* d = t.mutable_data();
        for (std::size_t f = 0; f < a.frames.size(); ++f) d[f] = a.time(f);
        return t;
      })
      .def_property_readonly("positions", [](py::object self) { return frames_view(self.cast<const Animation&>(), self); },
                             "frames x joints x 3, metres, Z up; a read-only view (no copy)")
      .def("frame", [](const Animation& a, std::size_t f) {
        if (f >= a.frames.size()) throw InvalidArgument("frame " + std::to_string(f) + " is past the last frame " + std::to_string(a.frames.size() - 1));
        return a.frames[f];
      }, "index"_a)
      .def("sample", &Animation::sample, "time"_a, "The pose at any time (interpolated between frames).")
      .def("__len__", &Animation::frame_count)
      .def("__repr__", [](const Animation& a) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "Animation(%zu frames at %g fps, %zu swings, %.2f s)", a.frames.size(), a.fps,
                      a.swings.size(), a.end_time);
        return std::string(buf);
      });

  m.def(
      "animate",
      [](const Scene& scene, std::vector<HandholdId> path, const SwingSolver* solver, double fps,
         const std::string& first_leading, std::vector<double> weights, double default_weight, double settle) {
        const KeyframeSolver fallback;
        const SwingSolver& s = solver ? *solver : fallback;
        AnimateOptions o{fps, hand_from(first_leading), std::move(weights), default_weight, settle};
        py::gil_scoped_release release;
        return animate(scene, path, s, o);
      },
      "scene"_a, "path"_a, "solver"_a = nullptr, "fps"_a = 60.0, "first_leading"_a = "left",
      "weights"_a = std::vector<double>{}, "default_weight"_a = 0.0, "settle"_a = 1.5,
      "Animates a path (handhold ids) with a solver (default KeyframeSolver).");

  // export_gltf is bound in bind_compliance.cpp, after Geometry and Branch (its geometry and branches
  // arguments, issue 16), so the stubs name their types.
  m.def("export_bvh", &export_bvh, "animation"_a, "path"_a, "BVH: Y up, centimetres, ZXY rotations.");
  m.def("export_csv", &export_csv, "animation"_a, "path"_a, "Joint world positions per frame (Z up, metres).");
  m.def("export_json", &export_json, "animation"_a, "path"_a,
        "Joint positions per frame (Z up, metres) with joint names and parents, contact events and per-swing "
        "diagnostics; brachiate info summarises the file.");
}

}  // namespace brachiate::python
