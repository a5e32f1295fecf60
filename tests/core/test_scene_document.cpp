// Scene file version 2: the plan and editor sections round-trip; version 1 still loads.
#include <brachiate/brachiate.hpp>
#include <brachiate/scene_document.hpp>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

using namespace brachiate;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

SceneDocument tuned_document() {
  SamplingParams p;
  p.box = {{0, 0, 0}, {4, 2, 1}};
  p.cell_size = 1.0;
  p.seed = 7;
  SceneDocument d;
  d.scene = sample_scene(p);
  d.plan.solver = "physics";
  d.plan.fps = 24.0;
  d.plan.default_weight = 0.25;
  d.plan.weights = {0.0, 0.5, 1.0, 0.125};
  d.plan.physics_preset = "vigorous";
  d.plan.physics = physics_preset("vigorous");
  d.plan.physics.bias = 0.8125;  // tuned after the preset
  d.plan.physics.max_retries = 5;
  d.plan.physics.controls = false;
  d.plan.keyframe.lateral_corrective = 0.5;
  d.editor.cameras.push_back({"over the gap", {1.5, -6.0, 4.25}, {2.0, 1.0, 0.5}, {0.0, 0.0, 1.0}, 35.0});
  d.editor.cameras.push_back({"top", {2.0, 1.0, 12.0}, {2.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, 30.0});
  return d;
}

std::string refusal(const std::string& text) {
  try {
    parse_scene_document(text, "scene.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("a version 2 document keeps every plan setting and camera bookmark through a save") {
  const SceneDocument d = tuned_document();
  const fs::path file = fs::temp_directory_path() / ("brachiate-doc-" + std::to_string(::getpid()) + ".json");
  save_scene_document(d, file);
  const SceneDocument back = load_scene_document(file);
  fs::remove(file);
  CHECK(back.plan == d.plan);
  CHECK(back.editor == d.editor);
  REQUIRE(back.scene.handholds.size() == d.scene.handholds.size());
  for (std::size_t i = 0; i < d.scene.handholds.size(); ++i)
    CHECK(back.scene.handholds[i].position == d.scene.handholds[i].position);  // bit for bit
  // The same text again: a second save changes nothing.
  CHECK(scene_document_to_json(back) == scene_document_to_json(d));
  const json j = json::parse(scene_document_to_json(d));
  CHECK(j["version"] == 3);  // the lowest version that holds it: 4 only with compliant holds
  CHECK(j["plan"]["physics"]["bias"] == 0.8125);
}

TEST_CASE("a version 1 file loads with the default plan settings") {
  SceneDocument d = tuned_document();
  json j = json::parse(scene_to_json(d.scene));
  j["version"] = 1;
  const SceneDocument back = parse_scene_document(j.dump());
  CHECK(back.plan == PlanSettings{});
  CHECK(back.editor.cameras.empty());
  // A version 1 file has no plan section.
  j["plan"] = json::object();
  CHECK_THAT(refusal(j.dump()), Catch::Contains("unknown field \"plan\""));
}

TEST_CASE("a bad plan setting is refused with its name") {
  const json good = json::parse(scene_document_to_json(tuned_document()));
  json a = good;
  a["plan"]["weights"][2] = 7;
  CHECK_THAT(refusal(a.dump()), Catch::Contains("weights[2] is 7.000000; a blend weight is in [0, 1]"));
  json b = good;
  b["plan"]["solver"] = "mujoco";
  CHECK_THAT(refusal(b.dump()), Catch::Contains("solver is \"mujoco\"; use keyframe, physics or blend"));
  json c = good;
  c["plan"]["physics"]["springiness"] = 3;
  CHECK_THAT(refusal(c.dump()), Catch::Contains("plan.physics has an unknown field \"springiness\""));
  json e = good;
  e["plan"]["fps"] = 0;
  CHECK_THAT(refusal(e.dump()), Catch::Contains("fps is 0.000000; a frame rate is in [1, 1000]"));
  json f = good;
  f["editor"]["cameras"][0].erase("focal_point");
  CHECK_THAT(refusal(f.dump()), Catch::Contains("editor.cameras[0] is missing the required field \"focal_point\""));
  json g = good;
  g["plan"]["physics_preset"] = "sleepy";
  CHECK_THAT(refusal(g.dump()), Catch::Contains("plan.physics_preset is not a preset"));
}
