#pragma once
// Scene files: JSON, {"format": "brachiate-scene", "version": 3, ...}; versions 1 and 2 still load.
// Version 3 adds "geometry" (meshes by a path relative to the scene file) and handholds' "direction".
// Version 4 adds handholds' "compliance" (a swaying branch) and world.branches; a scene without
// them is still written as version 3. Version 5 adds the plan's "gait" and "gaits" (issue 14;
// scene_document.hpp), written only when set. The plan and editor sections of version 2 are read by scene_document.hpp. Schema: docs/scene.schema.json.
#include <brachiate/scene.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace brachiate {

inline constexpr int kSceneFormatVersion = 5;  // 4: compliant handholds (issue 16); 5: gaits in the plan (issue 14)
// Larger files are refused before parsing: a 10^6-handhold scene is about 90 MB.
inline constexpr std::size_t kMaxSceneFileBytes = std::size_t{512} << 20;
// Deeper JSON nesting is refused while parsing: a scene nests at most 4 levels, and the limit
// bounds the stack of every step that walks the document (100,000 levels overflowed it).
inline constexpr int kMaxSceneNesting = 64;

// Parses and validates scene text. `source` names it in messages ("scene.json").
// Throws SceneError; never returns a partly filled scene. Refused besides the format's rules:
// text that is not UTF-8, a field given twice, a number beyond double range (each named by field
// and line and column), nesting deeper than kMaxSceneNesting. Messages cut values to an excerpt.
Scene parse_scene(std::string_view text, const std::string& source = "scene");
Scene load_scene(const std::filesystem::path& file);

std::string scene_to_json(const Scene& scene, int indent = 1);
// Validates, then writes atomically: a temporary file beside the target, flushed and synced,
// renamed over it. An interrupted save leaves the old file as it was.
void save_scene(const Scene& scene, const std::filesystem::path& file);

}  // namespace brachiate
