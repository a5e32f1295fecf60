// Scene file version 2: the "plan" and "editor" sections beside the scene. The scene itself is
// read and written by scene_io.cpp; this file adds what an artist set to animate it.
#include <brachiate/error.hpp>
#include <brachiate/scene_document.hpp>
#include <brachiate/scene_io.hpp>

#include "atomic_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

namespace brachiate {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

// Every field of the physics settings, by its name in the file. A field added to PhysicsSettings
// is added here to be saved.
struct PhysicsField {
  const char* name;
  double PhysicsSettings::*value;
};
constexpr PhysicsField kPhysicsFields[] = {
    {"time_step", &PhysicsSettings::time_step},
    {"hand_mass_fraction", &PhysicsSettings::hand_mass_fraction},
    {"body_spring", &PhysicsSettings::body_spring},
    {"near_radius", &PhysicsSettings::near_radius},
    {"grasp_time", &PhysicsSettings::grasp_time},
    {"hand_spring", &PhysicsSettings::hand_spring},
    {"hand_damping", &PhysicsSettings::hand_damping},
    {"bias", &PhysicsSettings::bias},
    {"lateral_damping", &PhysicsSettings::lateral_damping},
    {"arrival_speed", &PhysicsSettings::arrival_speed},
    {"capture_radius", &PhysicsSettings::capture_radius},
    {"retry_energy", &PhysicsSettings::retry_energy},
    {"arm_extension_time", &PhysicsSettings::arm_extension_time},
};

struct KeyframeField {
  const char* name;
  double KeyframeSettings::*value;
};
constexpr KeyframeField kKeyframeFields[] = {
    {"lateral_corrective", &KeyframeSettings::lateral_corrective},
    {"arm_mass_fraction", &KeyframeSettings::arm_mass_fraction},
};

class Sections {
 public:
  explicit Sections(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw SceneError(source_ + ": " + where + " " + what);
  }

  void fields(const json& v, const std::string& where, const std::vector<std::string>& allowed) const {
    if (!v.is_object()) fail(where, "must be an object");
    for (auto it = v.begin(); it != v.end(); ++it) {
      bool ok = false;
      for (const std::string& a : allowed) ok = ok || it.key() == a;
      if (ok) continue;
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(where, "has an unknown field \"" + it.key() + "\"; the allowed fields are " + list);
    }
  }

  double number(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(where, "is not finite");
    return d;
  }

  std::string text(const json& v, const std::string& where) const {
    if (!v.is_string()) fail(where, "must be a string");
    return v.get<std::string>();
  }

  Vec3 vec3(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 3) fail(where, "must be an array of 3 numbers (x, y, z)");
    return {number(v[0], where + "[0]"), number(v[1], where + "[1]"), number(v[2], where + "[2]")};
  }

 private:
  std::string source_;
};

// ---- flight (issue 14): plan.gait and plan.gaits, from format version 5.
Gait read_gait(const json& v, const std::string& where, const Sections& r) {
  const std::string name = r.text(v, where);
  if (name != "continuous" && name != "ricochetal" && name != "auto")
    r.fail(where, "is \"" + name + "\"; a gait is \"continuous\", \"ricochetal\" or \"auto\"");
  return parse_gait(name);
}

void read_gaits(const json& p, PlanSettings& s, const Sections& r, int version) {
  for (const char* k : {"gait", "gaits"})
    if (p.find(k) != p.end() && version < 5)
      r.fail(std::string("plan.") + k, "is a version 5 field; this file says \"version\": " + std::to_string(version) +
                                           " (write 5, or remove it)");
  if (auto it = p.find("gait"); it != p.end()) s.gait = read_gait(*it, "plan.gait", r);
  if (auto it = p.find("gaits"); it != p.end()) {
    if (!it->is_array()) r.fail("plan.gaits", "must be an array of gaits (\"continuous\", \"ricochetal\" or \"auto\"), one per swing");
    for (std::size_t i = 0; i < it->size(); ++i) s.gaits.push_back(read_gait((*it)[i], "plan.gaits[" + std::to_string(i) + "]", r));
  }
}
// ---- end flight

PlanSettings read_plan(const json& p, const Sections& r, int version) {
  PlanSettings s;
  r.fields(p, "plan", {"solver", "fps", "default_weight", "weights", "physics_preset", "physics", "keyframe", "gait", "gaits"});
  read_gaits(p, s, r, version);  // flight (issue 14)
  if (auto it = p.find("physics_preset"); it != p.end()) {
    s.physics_preset = r.text(*it, "plan.physics_preset");
    try {
      s.physics = brachiate::physics_preset(s.physics_preset);  // the fields below override it
    } catch (const InvalidArgument& e) {
      r.fail("plan.physics_preset", std::string("is not a preset: ") + e.what());
    }
  }
  if (auto it = p.find("solver"); it != p.end()) s.solver = r.text(*it, "plan.solver");
  if (auto it = p.find("fps"); it != p.end()) s.fps = r.number(*it, "plan.fps");
  if (auto it = p.find("default_weight"); it != p.end()) s.default_weight = r.number(*it, "plan.default_weight");
  if (auto it = p.find("weights"); it != p.end()) {
    if (!it->is_array()) r.fail("plan.weights", "must be an array of numbers, one per swing");
    for (std::size_t i = 0; i < it->size(); ++i)
      s.weights.push_back(r.number((*it)[i], "plan.weights[" + std::to_string(i) + "]"));
  }
  if (auto it = p.find("physics"); it != p.end()) {
    std::vector<std::string> names{"max_retries", "controls"};
    for (const PhysicsField& f : kPhysicsFields) names.emplace_back(f.name);
    r.fields(*it, "plan.physics", names);
    for (const PhysicsField& f : kPhysicsFields)
      if (auto v = it->find(f.name); v != it->end()) s.physics.*f.value = r.number(*v, std::string("plan.physics.") + f.name);
    if (auto v = it->find("max_retries"); v != it->end()) {
      if (!v->is_number_integer()) r.fail("plan.physics.max_retries", "must be a whole number");
      s.physics.max_retries = v->get<int>();
    }
    if (auto v = it->find("controls"); v != it->end()) {
      if (!v->is_boolean()) r.fail("plan.physics.controls", "must be true or false");
      s.physics.controls = v->get<bool>();
    }
  }
  if (auto it = p.find("keyframe"); it != p.end()) {
    std::vector<std::string> names;
    for (const KeyframeField& f : kKeyframeFields) names.emplace_back(f.name);
    r.fields(*it, "plan.keyframe", names);
    for (const KeyframeField& f : kKeyframeFields)
      if (auto v = it->find(f.name); v != it->end()) s.keyframe.*f.value = r.number(*v, std::string("plan.keyframe.") + f.name);
  }
  return s;
}

EditorSettings read_editor(const json& e, const Sections& r) {
  EditorSettings s;
  r.fields(e, "editor", {"cameras", "unsaved_edits_of"});
  if (auto it = e.find("unsaved_edits_of"); it != e.end()) s.unsaved_edits_of = r.text(*it, "editor.unsaved_edits_of");
  if (auto it = e.find("cameras"); it != e.end()) {
    if (!it->is_array()) r.fail("editor.cameras", "must be an array of camera bookmarks");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string w = "editor.cameras[" + std::to_string(i) + "]";
      const json& c = (*it)[i];
      r.fields(c, w, {"name", "position", "focal_point", "view_up", "view_angle"});
      CameraBookmark b;
      for (const char* k : {"name", "position", "focal_point"})
        if (c.find(k) == c.end()) r.fail(w, std::string("is missing the required field \"") + k + "\"");
      b.name = r.text(c["name"], w + ".name");
      b.position = r.vec3(c["position"], w + ".position");
      b.focal_point = r.vec3(c["focal_point"], w + ".focal_point");
      if (auto u = c.find("view_up"); u != c.end()) b.view_up = r.vec3(*u, w + ".view_up");
      if (auto a = c.find("view_angle"); a != c.end()) b.view_angle = r.number(*a, w + ".view_angle");
      if (!(b.view_angle > 0.0 && b.view_angle < 180.0)) r.fail(w + ".view_angle", "must be between 0 and 180 degrees");
      if (glm::length(b.position - b.focal_point) < 1e-9) r.fail(w, "has its focal point at its position");
      s.cameras.push_back(std::move(b));
    }
  }
  return s;
}

ojson vec_json(const Vec3& v) { return ojson::array({v.x, v.y, v.z}); }

}  // namespace

void validate(const PlanSettings& p, const std::string& source) {
  auto fail = [&source](const std::string& what) { throw InvalidArgument(source + ": " + what); };
  if (p.solver != "blend" && p.solver != "keyframe" && p.solver != "physics")
    fail("solver is \"" + p.solver + "\"; use keyframe, physics or blend");
  if (!(p.fps >= 1.0 && p.fps <= 1000.0)) fail("fps is " + std::to_string(p.fps) + "; a frame rate is in [1, 1000]");
  auto weight = [&fail](double w, const std::string& what) {
    if (!(w >= 0.0 && w <= 1.0))
      fail(what + " is " + std::to_string(w) + "; a blend weight is in [0, 1] (0 key-based, 1 physics)");
  };
  weight(p.default_weight, "default_weight");
  for (std::size_t i = 0; i < p.weights.size(); ++i) weight(p.weights[i], "weights[" + std::to_string(i) + "]");
  for (const PhysicsField& f : kPhysicsFields)
    if (!(p.physics.*f.value >= 0.0) || !std::isfinite(p.physics.*f.value))
      fail(std::string("physics.") + f.name + " is " + std::to_string(p.physics.*f.value) + "; it must be finite and not negative");
  if (!(p.physics.time_step > 0.0 && p.physics.time_step <= 0.01))
    fail("physics.time_step is " + std::to_string(p.physics.time_step) + " s; it must be in (0, 0.01]");
  if (p.physics.max_retries < 0 || p.physics.max_retries > 100)
    fail("physics.max_retries is " + std::to_string(p.physics.max_retries) + "; it must be in [0, 100]");
  for (const KeyframeField& f : kKeyframeFields)
    if (!(p.keyframe.*f.value >= 0.0 && p.keyframe.*f.value <= 1.0))
      fail(std::string("keyframe.") + f.name + " is " + std::to_string(p.keyframe.*f.value) + "; it must be in [0, 1]");
}

// ---- flight (issue 14)
std::vector<Gait> swing_gaits(const PlanSettings& plan, const Path& path) {
  std::vector<Gait> out(path.swing_count(), plan.gait == Gait::Ricochetal ? Gait::Ricochetal : Gait::Auto);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i < path.gaits.size()) out[i] = path.gaits[i];
    if (i < plan.gaits.size() && plan.gaits[i] != Gait::Auto) out[i] = plan.gaits[i];
  }
  return out;
}
// ---- end flight

SceneDocument parse_scene_document(std::string_view text, const std::string& source) {
  SceneDocument d;
  d.scene = parse_scene(text, source);  // the scene's own checks, and that the text is JSON
  // Read again without the handholds (the bulk of a large file) for the two sections.
  const json doc = json::parse(text.begin(), text.end(), [](int depth, json::parse_event_t event, json& parsed) {
    return !(depth == 1 && event == json::parse_event_t::key && parsed == "handholds");
  });
  const Sections r(source);
  const int version = doc.at("version").get<int>();  // checked by parse_scene
  if (auto it = doc.find("plan"); it != doc.end()) d.plan = read_plan(*it, r, version);
  if (auto it = doc.find("editor"); it != doc.end()) d.editor = read_editor(*it, r);
  try {
    validate(d.plan, "plan");
  } catch (const InvalidArgument& e) {
    throw SceneError(source + ": " + e.what());
  }
  return d;
}

SceneDocument load_scene_document(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  if (!in || !std::filesystem::is_regular_file(file, ec) || std::filesystem::file_size(file, ec) > kMaxSceneFileBytes)
    load_scene(file);  // throws the scene loader's message (no such file, a folder, too large)
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_scene_document(text, file.string());
}

std::string scene_document_to_json(const SceneDocument& d) {
  const PlanSettings& p = d.plan;
  ojson plan;
  plan["solver"] = p.solver;
  plan["fps"] = p.fps;
  plan["default_weight"] = p.default_weight;
  plan["weights"] = p.weights;
  plan["physics_preset"] = p.physics_preset;
  ojson physics;
  for (const PhysicsField& f : kPhysicsFields) physics[f.name] = p.physics.*f.value;
  physics["max_retries"] = p.physics.max_retries;
  physics["controls"] = p.physics.controls;
  plan["physics"] = physics;
  ojson keyframe;
  for (const KeyframeField& f : kKeyframeFields) keyframe[f.name] = p.keyframe.*f.value;
  plan["keyframe"] = keyframe;
  // ---- flight (issue 14): each written when set, and the file is then version 5.
  if (p.gait != Gait::Continuous) plan["gait"] = gait_name(p.gait);
  if (!p.gaits.empty()) {
    ojson gaits = ojson::array();
    for (Gait g : p.gaits) gaits.push_back(gait_name(g));
    plan["gaits"] = gaits;
  }
  // ---- end flight
  ojson editor;
  editor["cameras"] = ojson::array();
  for (const CameraBookmark& c : d.editor.cameras)
    editor["cameras"].push_back({{"name", c.name},
                                 {"position", vec_json(c.position)},
                                 {"focal_point", vec_json(c.focal_point)},
                                 {"view_up", vec_json(c.view_up)},
                                 {"view_angle", c.view_angle}});
  if (!d.editor.unsaved_edits_of.empty()) editor["unsaved_edits_of"] = d.editor.unsaved_edits_of;
  // The scene's text (one handhold a line), with the two sections as its first fields.
  std::string scene = scene_to_json(d.scene);
  // ---- flight (issue 14): gaits need version 5 (the scene's own version is 3 or 4).
  if (p.has_gaits()) {
    const std::size_t at = scene.find("\"version\": ");
    const std::size_t end = scene.find(',', at);
    if (at != std::string::npos && end != std::string::npos)
      scene.replace(at, end - at, "\"version\": " + std::to_string(kSceneFormatVersion));
  }
  // ---- end flight
  const std::string head = "{\n \"plan\": " + plan.dump() + ",\n \"editor\": " + editor.dump() + ",\n";
  return head + scene.substr(scene.find('\n') + 1);
}

void save_scene_document(const SceneDocument& d, const std::filesystem::path& file) {
  validate(d.scene, file.string());
  validate(d.plan, file.string() + ": plan");
  detail::write_file_atomically(file, scene_document_to_json(d));
}

}  // namespace brachiate
