#pragma once
// Scene files: JSON, {"format": "brachiate-scene", "version": 1, ...}. Schema: docs/scene.schema.json.
#include <brachiate/scene.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace brachiate {

inline constexpr int kSceneFormatVersion = 1;
// Larger files are refused before parsing: a 10^6-handhold scene is about 90 MB.
inline constexpr std::size_t kMaxSceneFileBytes = std::size_t{512} << 20;

// Parses and validates scene text. `source` names it in messages ("scene.json").
// Throws SceneError; never returns a partly filled scene.
Scene parse_scene(std::string_view text, const std::string& source = "scene");
Scene load_scene(const std::filesystem::path& file);

std::string scene_to_json(const Scene& scene, int indent = 1);
// Validates, then writes atomically: a temporary file beside the target, flushed and synced,
// renamed over it. An interrupted save leaves the old file as it was.
void save_scene(const Scene& scene, const std::filesystem::path& file);

}  // namespace brachiate
