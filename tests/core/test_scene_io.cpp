#include <brachiate/brachiate.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

using namespace brachiate;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  auto d = fs::temp_directory_path() / ("brachiate-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

Scene small_scene() {
  SamplingParams p;
  p.box = {{0, 0, 0}, {4, 2, 1}};
  p.cell_size = 1.0;
  p.seed = 7;
  Scene s = sample_scene(p);
  s.handholds[2].branch = 4;
  s.handholds[3].radius = 0.05;
  s.path = std::vector<HandholdId>{s.start, 3, s.goal};
  return s;
}

std::string refusal(const std::string& text) {
  try {
    parse_scene(text, "scene.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string refusal(const char* text) { return refusal(std::string(text)); }
std::string refusal(const json& doc) { return refusal(doc.dump()); }

json base_doc() { return json::parse(scene_to_json(small_scene())); }

}  // namespace

TEST_CASE("a saved scene loads back exactly equal", "[scene_io]") {
  const Scene s = small_scene();
  const fs::path f = temp_dir() / "roundtrip.json";
  save_scene(s, f);
  const Scene back = load_scene(f);
  CHECK(back == s);
  // Positions survive to the last bit.
  for (std::size_t i = 0; i < s.handholds.size(); ++i)
    CHECK(back.handholds[i].position.x == s.handholds[i].position.x);
  CHECK(parse_scene(scene_to_json(back)) == s);
}

TEST_CASE("a malformed scene is refused with a message that names the place", "[scene_io]") {
  SECTION("NaN is not JSON") {
    std::string t = base_doc().dump();
    t.replace(t.find("\"mass\":5.5"), 10, "\"mass\":NaN");
    CHECK_THAT(refusal(t), Catch::Contains("not valid JSON at line 1") && Catch::Contains("NaN"));
  }
  SECTION("infinite number") {
    std::string t2 = base_doc().dump();
    const auto p = t2.find("\"position\":[") + 12;
    t2.replace(p, t2.find(',', p) - p, "1e999");
    CHECK_THAT(refusal(t2), Catch::Contains("scene.json: handholds[0].position[0] at line 1, column ") &&
                               Catch::Contains("number overflow parsing '1e999'") &&
                               Catch::Contains("too large for a double"));
  }
  SECTION("missing field") {
    json d = base_doc();
    d.erase("start");
    CHECK_THAT(refusal(d), Catch::Contains("missing the required field \"start\""));
    json e = base_doc();
    e["handholds"][1].erase("position");
    CHECK_THAT(refusal(e), Catch::Contains("handholds[1] is missing the required field \"position\""));
  }
  SECTION("extra field") {
    json d = base_doc();
    d["handholds"][0]["colour"] = "red";
    CHECK_THAT(refusal(d), Catch::Contains("handholds[0] has an unknown field \"colour\""));
    json e = base_doc();
    e["gibbon"]["tail_length"] = 0.1;
    CHECK_THAT(refusal(e), Catch::Contains("gibbon has an unknown field \"tail_length\""));
  }
  SECTION("wrong types") {
    json d = base_doc();
    d["handholds"][2]["position"] = "up there";
    CHECK_THAT(refusal(d), Catch::Contains("handholds[2].position must be an array of 3 numbers, not a string"));
    json e = base_doc();
    e["handholds"][1]["id"] = 1.5;
    CHECK_THAT(refusal(e), Catch::Contains("handholds[1].id must be a whole number"));
    json f = base_doc();
    f["handholds"][1]["position"] = {1, 2};
    CHECK_THAT(refusal(f), Catch::Contains("handholds[1].position has 2 entries; it must have 3"));
    json g = base_doc();
    g["gibbon"]["mass"] = true;
    CHECK_THAT(refusal(g), Catch::Contains("gibbon.mass must be a number, not a boolean"));
    CHECK_THAT(refusal("[1, 2, 3]"), Catch::Contains("the top level must be an object, not an array"));
  }
  SECTION("unknown version and format") {
    json d = base_doc();
    d["version"] = 6;
    CHECK_THAT(refusal(d), Catch::Contains("version is 6; this brachiate reads versions 1 to 5"));
    json e = base_doc();
    e["format"] = "gltf";
    CHECK_THAT(refusal(e), Catch::Contains("format is \"gltf\""));
  }
  SECTION("duplicate ids") {
    json d = base_doc();
    d["handholds"][5]["id"] = d["handholds"][2]["id"];
    CHECK_THAT(refusal(d), Catch::Contains("handholds[5].id 2 is already used by handholds[2]"));
  }
  SECTION("start equal to goal, unknown start") {
    json d = base_doc();
    d["goal"] = d["start"];
    d.erase("path");
    CHECK_THAT(refusal(d), Catch::Contains("start and goal are both handhold 0"));
    json e = base_doc();
    e["start"] = 999;
    CHECK_THAT(refusal(e), Catch::Contains("start 999 is not the id of any handhold"));
  }
  SECTION("non-positive lengths and out-of-range values") {
    json d = base_doc();
    d["gibbon"]["arm_length"] = 0;
    CHECK_THAT(refusal(d), Catch::Contains("gibbon.arm_length is 0 m; it must be at least 0.01 and at most 5"));
    json e = base_doc();
    e["gibbon"]["mass"] = 1000;
    CHECK_THAT(refusal(e), Catch::Contains("gibbon.mass is 1000 kg") && Catch::Contains("at most 200"));
    json f = base_doc();
    f["handholds"][3]["radius"] = -0.1;
    CHECK_THAT(refusal(f), Catch::Contains("handholds[3].radius is -0.1 m"));
    json g = base_doc();
    g["world"]["bounds"]["max"][2] = -5;
    CHECK_THAT(refusal(g), Catch::Contains("world.bounds.min[2] is not below world.bounds.max[2]"));
  }
  SECTION("not JSON, empty, deeply nested") {
    CHECK_THAT(refusal("hello"), Catch::Contains("scene.json: is not valid JSON at line 1, column 1"));
    CHECK_THAT(refusal("{\n  \"format\": \"brachiate-scene\",\n  oops\n}"),
               Catch::Contains("line 3, column 3"));
    CHECK_THAT(refusal(""), Catch::Contains("scene.json: is empty"));
    CHECK_THAT(refusal("  \n "), Catch::Contains("is empty"));
    const std::string deep = std::string(200000, '[') + std::string(200000, ']');
    CHECK_THAT(refusal(deep), Catch::Contains("scene.json: [0][0]") &&
                                  Catch::Contains("is nested deeper than 64 levels"));
    CHECK_THAT(refusal(std::string("\x89PNG\r\n\x1a\n\0\0", 10)), Catch::Contains("not valid JSON"));
  }
  SECTION("path through unknown handholds") {
    json d = base_doc();
    d["path"] = {0, 77, d["goal"]};
    CHECK_THAT(refusal(d), Catch::Contains("path[1] 77 is not the id of any handhold"));
  }
}

TEST_CASE("an in-memory scene with NaN is refused by name", "[scene_io]") {
  Scene s = small_scene();
  s.handholds[5].position.z = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(validate(s, "scene.json"), "scene.json: handholds[5].position[2] is NaN");
  const fs::path f = temp_dir() / "nan.json";
  fs::remove(f);
  CHECK_THROWS_AS(save_scene(s, f), SceneError);
  CHECK_FALSE(fs::exists(f));
}

TEST_CASE("files that are missing, huge or folders are refused", "[scene_io]") {
  const fs::path d = temp_dir();
  CHECK_THROWS_WITH(load_scene(d / "nope.json"), Catch::Contains("no such file"));
  CHECK_THROWS_WITH(load_scene(d), Catch::Contains("is a folder"));
  const fs::path big = d / "huge.json";
  { std::ofstream(big) << "{"; }
  fs::resize_file(big, kMaxSceneFileBytes + 1);  // sparse: no disk used
  CHECK_THROWS_WITH(load_scene(big), Catch::Contains("larger than the 512 MiB limit"));
  fs::remove(big);
}

TEST_CASE("a failed save leaves the existing file unchanged", "[scene_io]") {
  const fs::path d = temp_dir();
  const fs::path f = d / "keep.json";
  const Scene good = small_scene();
  save_scene(good, f);
  Scene bad = good;
  bad.goal = bad.start;
  CHECK_THROWS_AS(save_scene(bad, f), SceneError);
  CHECK(load_scene(f) == good);
  CHECK_THROWS_WITH(save_scene(good, d / "no-such-folder" / "x.json"),
                    Catch::Contains("cannot write a temporary file"));
}

TEST_CASE("a save killed midway never replaces a good file", "[scene_io]") {
  const fs::path d = temp_dir();
  const fs::path f = d / "interrupted.json";
  const Scene good = small_scene();
  SamplingParams p;
  p.box = {{0, 0, 0}, {60, 60, 20}};
  p.cell_size = 0.6;  // about 330k handholds, tens of MB to write
  const Scene large = sample_scene(p);
  for (int trial = 0; trial < 4; ++trial) {
    save_scene(good, f);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      try {
        for (;;) save_scene(large, f);
      } catch (...) {
      }
      ::_exit(0);
    }
    ::usleep(static_cast<useconds_t>(20000 + 60000 * trial));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const Scene now = load_scene(f);  // must parse: never a half-written file
    CHECK((now == good || now == large));
  }
  for (auto& e : fs::directory_iterator(d))
    if (e.path().filename().string().rfind(".interrupted.json.tmp-", 0) == 0) fs::remove(e.path());
}
