#pragma once
// The whole document an artist saves (scene file format version 2): the scene, the plan settings
// that animate it (solver, per-swing blend weights, physics preset and settings, key-based
// settings, frame rate) and the editor's camera bookmarks. Version 1 files load with the default
// settings. Schema: docs/scene.schema.json.
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/physics_solver.hpp>
#include <brachiate/planner.hpp>
#include <brachiate/scene.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace brachiate {

struct PlanSettings {
  std::string solver = "blend";  // "keyframe", "physics" or "blend" (the per-swing weights)
  double fps = 30.0;             // frames per second of the animation, in [1, 1000]
  double default_weight = 0.0;   // blend weight of swings without one of their own
  std::vector<double> weights;   // per swing of the path, in order: 0 key-based, 1 physics
  std::string physics_preset = "normal";  // the preset the physics settings started from
  PhysicsSettings physics = brachiate::physics_preset("normal");
  KeyframeSettings keyframe;
  // ---- flight (issue 14; scene format version 5): the planner's gait (Continuous: swings only;
  // Auto: flight edges up to gibbon.leap_limit, flown where a gap is beyond two reaches;
  // Ricochetal: every swing flies) and each swing's own as the artist set it, in path order
  // (Auto, or no entry: the planner's choice for that swing).
  Gait gait = Gait::Continuous;
  std::vector<Gait> gaits;
  bool has_gaits() const { return gait != Gait::Continuous || !gaits.empty(); }  // written as version 5
  // ---- end flight

  bool operator==(const PlanSettings&) const = default;
};

// ---- flight (issue 14): the gait each swing of `path` is animated with: the artist's where set
// (not Auto), else the planner's (path.gaits; Ricochetal everywhere when the plan's gait is).
std::vector<Gait> swing_gaits(const PlanSettings& plan, const Path& path);
// ---- end flight

// A saved view: where the camera is, what it looks at, which way is up, its vertical view angle.
struct CameraBookmark {
  std::string name;
  Vec3 position{0.0}, focal_point{0.0}, view_up{0.0, 0.0, 1.0};
  double view_angle = 30.0;  // degrees

  bool operator==(const CameraBookmark&) const = default;
};

struct EditorSettings {
  std::vector<CameraBookmark> cameras;
  // Only in a recovery file: the scene file whose unsaved edits it keeps (empty: untitled).
  std::string unsaved_edits_of;

  bool operator==(const EditorSettings&) const = default;
};

struct SceneDocument {
  Scene scene;
  PlanSettings plan;
  EditorSettings editor;
};

// Throws InvalidArgument naming the setting (`source` starts the message) and what it may be.
void validate(const PlanSettings& plan, const std::string& source = "plan");

// Parses and validates the scene (as parse_scene does) and its "plan" and "editor" sections.
// Throws SceneError; never returns a partly filled document.
SceneDocument parse_scene_document(std::string_view text, const std::string& source = "scene");
SceneDocument load_scene_document(const std::filesystem::path& file);
std::string scene_document_to_json(const SceneDocument& document);
// Validates, then writes atomically (as save_scene).
void save_scene_document(const SceneDocument& document, const std::filesystem::path& file);

}  // namespace brachiate
