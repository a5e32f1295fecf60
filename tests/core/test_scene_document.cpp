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

// ---- flight (issue 14): the gaits an artist set, in format version 5.
TEST_CASE("a document's gaits round-trip as version 5 and a document without them stays as it was", "[flight]") {
  SceneDocument d = tuned_document();
  const std::string before = scene_document_to_json(d);
  d.plan.gait = Gait::Auto;
  d.plan.gaits = {Gait::Auto, Gait::Ricochetal, Gait::Continuous};
  const fs::path file = fs::temp_directory_path() / ("brachiate-gaits-" + std::to_string(::getpid()) + ".json");
  save_scene_document(d, file);
  const SceneDocument back = load_scene_document(file);
  fs::remove(file);
  CHECK(back.plan == d.plan);
  CHECK(back.plan.gaits == std::vector<Gait>{Gait::Auto, Gait::Ricochetal, Gait::Continuous});
  const json j = json::parse(scene_document_to_json(d));
  CHECK(j["version"] == 5);
  CHECK(j["plan"]["gait"] == "auto");
  CHECK(j["plan"]["gaits"] == json({"auto", "ricochetal", "continuous"}));
  // No gaits: the file of before, version 3 and no gait fields.
  d.plan.gait = Gait::Continuous;
  d.plan.gaits.clear();
  CHECK(scene_document_to_json(d) == before);
  CHECK_FALSE(json::parse(before)["plan"].contains("gaits"));
}

TEST_CASE("a bad gait in a document is refused with its field", "[flight]") {
  SceneDocument d = tuned_document();
  d.plan.gaits = {Gait::Ricochetal};
  const json good = json::parse(scene_document_to_json(d));
  json a = good;
  a["plan"]["gaits"] = {"continuous", "hop"};
  CHECK_THAT(refusal(a.dump()), Catch::Contains("scene.json: plan.gaits[1] is \"hop\"; a gait is \"continuous\", "
                                                "\"ricochetal\" or \"auto\""));
  json b = good;
  b["plan"]["gait"] = 2;
  CHECK_THAT(refusal(b.dump()), Catch::Contains("plan.gait must be a string"));
  json c = good;
  c["plan"]["gaits"] = "ricochetal";
  CHECK_THAT(refusal(c.dump()), Catch::Contains("plan.gaits must be an array of gaits"));
  json e = good;
  e["version"] = 4;
  CHECK_THAT(refusal(e.dump()), Catch::Contains("plan.gaits is a version 5 field; this file says \"version\": 4"));
  CHECK(refusal(good.dump()) == "accepted");
}

TEST_CASE("each swing takes the artist's gait where set and the planner's elsewhere", "[flight]") {
  Path path;
  path.handholds = {0, 1, 2, 3};
  path.gaits = {Gait::Continuous, Gait::Ricochetal, Gait::Continuous};
  PlanSettings p;
  CHECK(swing_gaits(p, path) == path.gaits);
  p.gaits = {Gait::Auto, Gait::Continuous};  // swing 1 swung by hand; the rest the planner's
  CHECK(swing_gaits(p, path) == std::vector<Gait>{Gait::Continuous, Gait::Continuous, Gait::Continuous});
  p.gaits = {Gait::Ricochetal, Gait::Auto, Gait::Auto, Gait::Continuous};  // an entry past the path: unused
  CHECK(swing_gaits(p, path) == std::vector<Gait>{Gait::Ricochetal, Gait::Ricochetal, Gait::Continuous});
  Path bare;  // a path planned without gaits (the re-planner): Auto, resolved by animate()
  bare.handholds = {0, 1, 2};
  CHECK(swing_gaits(PlanSettings{}, bare) == std::vector<Gait>{Gait::Auto, Gait::Auto});
  PlanSettings all;
  all.gait = Gait::Ricochetal;
  CHECK(swing_gaits(all, bare) == std::vector<Gait>{Gait::Ricochetal, Gait::Ricochetal});
}
