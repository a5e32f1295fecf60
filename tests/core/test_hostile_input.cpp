// Regression cases of issue 19: hostile scene files and values are refused with a short message
// that names the field or the line and column; nothing crashes, hangs or grows without limit.
#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <vector>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

using namespace brachiate;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const char* kGood = R"({
 "format": "brachiate-scene", "version": 1, "start": 0, "goal": 1,
 "handholds": [{"id": 0, "position": [0, 0, 5]}, {"id": 1, "position": [1, 0, 5]}]
})";

std::string refusal(const std::string& text) {
  try {
    parse_scene(text, "scene.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string with(const std::string& from, const std::string& to) {
  std::string t = kGood;
  const auto p = t.find(from);
  REQUIRE(p != std::string::npos);
  return t.replace(p, from.size(), to);
}

Scene good_scene() { return parse_scene(kGood); }

std::string validation(const Scene& s) {
  try {
    validate(s, "scene");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(valid)";
}

}  // namespace

TEST_CASE("the good base document is accepted", "[scene_io][hostile]") {
  CHECK(refusal(kGood) == "(accepted)");
}

TEST_CASE("100000 levels of nesting under format are refused without overflowing the stack", "[scene_io][hostile]") {
  const std::string deep = with("\"brachiate-scene\"", std::string(100000, '[') + std::string(100000, ']'));
  const std::string m = refusal(deep);
  CHECK_THAT(m, Catch::StartsWith("scene.json: format[0][0]") && Catch::Contains("nested deeper than 64 levels"));
  CHECK(m.size() < 200);
  // Within the limit the document is read and refused by the format's own rule.
  const std::string shallow = with("\"brachiate-scene\"", std::string(60, '[') + std::string(60, ']'));
  CHECK_THAT(refusal(shallow), Catch::Contains("format is an array of 1 entries"));
  const std::string objects = with("\"brachiate-scene\"", [] {
    std::string s;
    for (int i = 0; i < 5000; ++i) s += "{\"a\":";
    return s + "1" + std::string(5000, '}');
  }());
  CHECK_THAT(refusal(objects), Catch::Contains("format.a.a.a") && Catch::Contains("nested deeper than 64"));
}

TEST_CASE("bytes that are not UTF-8 are a SceneError naming line and column and never echoed raw", "[scene_io][hostile]") {
  CHECK(refusal("\xff") == "scene.json: is not valid JSON at line 1, column 1: byte 0xff is not UTF-8 (a scene file is UTF-8 text)");
  const std::string in_string = with("\"brachiate-scene\"", "\"brach\xc3\x28iate\"");
  CHECK_THAT(refusal(in_string), Catch::Contains("at line 2, column 18: byte 0xc3 is not UTF-8"));
  CHECK_THAT(refusal(with("\"goal\": 1", "\"goal\": 1\xed\xa0\x80")), Catch::Contains("byte 0xed is not UTF-8"));
  // Valid UTF-8 outside ASCII is read (and refused here only by the format rule).
  CHECK_THAT(refusal(with("\"brachiate-scene\"", "\"gibbon \xe2\x9c\x93\"")),
             Catch::Contains("format is \"gibbon \xe2\x9c\x93\""));
}

TEST_CASE("messages cut offending values to a short excerpt", "[scene_io][hostile]") {
  const std::string big(523116, 'x');
  const std::string a = refusal(with("\"brachiate-scene\"", "\"" + big + "\""));
  CHECK_THAT(a, Catch::Contains("format is \"xxxxxxxx") && Catch::Contains("... (523116 bytes)"));
  CHECK(a.size() < 200);
  const std::string b = refusal(with("\"start\"", "\"" + big + "\": 1, \"start\""));
  CHECK_THAT(b, Catch::Contains("has an unknown field \"xxx") && Catch::Contains("(523116 bytes)"));
  CHECK(b.size() < 400);
  const std::string c = refusal(with("\"goal\": 1", "\"goal\": " + std::string(300000, 't')));
  CHECK_THAT(c, Catch::Contains("not valid JSON at line 2") && Catch::Contains("(in goal)"));
  CHECK(c.size() < 400);
  const std::string d = refusal(with("\"goal\": 1", "\"goal\": \"" + big));  // unterminated string
  CHECK_THAT(d, Catch::Contains("not valid JSON"));
  CHECK(d.size() < 400);
  const std::string e = refusal(with("[1, 0, 5]", "[1, 0, 1" + std::string(400000, '0') + "]"));
  CHECK_THAT(e, Catch::Contains("handholds[1].position[2] at line 3, column") && Catch::Contains("number overflow"));
  CHECK(e.size() < 300);
}

TEST_CASE("number overflow names the field and the line and column", "[scene_io][hostile]") {
  CHECK(refusal(with("[1, 0, 5]", "[1, 0, 5e999]")) ==
        "scene.json: handholds[1].position[2] at line 3, column 79: number overflow parsing '5e999'; it is too "
        "large for a double, write a finite number");
  CHECK_THAT(refusal(with("\"goal\": 1", "\"goal\": 1, \"gibbon\": {\"mass\": -1e400}")),
             Catch::Contains("scene.json: gibbon.mass at line 2, column ") && Catch::Contains("'-1e400'"));
}

TEST_CASE("a field given twice is refused and not read as the last", "[scene_io][hostile]") {
  CHECK(refusal(with("\"goal\": 1", "\"goal\": 1, \"goal\": 0")) ==
        "scene.json: goal appears twice; each field may be given once");
  CHECK(refusal(with("{\"id\": 1,", "{\"id\": 1, \"id\": 2,")) ==
        "scene.json: handholds[1].id appears twice; each field may be given once");
}

TEST_CASE("coordinates beyond 1e6 m are refused so no step is lost in rounding", "[scene][hostile]") {
  CHECK(refusal(with("[1, 0, 5]", "[1, 0, 1e16]")) ==
        "scene.json: handholds[1].position[2] is 1e+16 m; coordinates must be within 1e+06 m of the origin "
        "(move the scene nearer to it)");
  CHECK_THAT(refusal(with("[0, 0, 5]", "[-1e300, 0, 5]")), Catch::Contains("handholds[0].position[0] is -1e+300 m"));
  CHECK(refusal(with("[0, 0, 5]", "[1e6, -1e6, 5]")) == "(accepted)");
  CHECK_THAT(refusal(with("\"goal\": 1", "\"goal\": 1, \"world\": {\"bounds\": {\"min\": [0,0,0], \"max\": [1e300,1,1]}}")),
             Catch::Contains("world.bounds.max[0] is 1e+300 m"));
  Scene s = good_scene();
  s.handholds[0].position.z = 1e16;
  CHECK_THAT(validation(s), Catch::Contains("handholds[0].position[2] is 1e+16 m"));
}

TEST_CASE("gravity is refused outside 0.1 to 100 m/s^2", "[scene][hostile]") {
  CHECK(refusal(with("\"goal\": 1", "\"goal\": 1, \"world\": {\"gravity\": [0, 0, -1e-12]}")) ==
        "scene.json: world.gravity has magnitude 1e-12 m/s^2; it must be at least 0.1 and at most 100 (Earth's is "
        "9.81)");
  CHECK_THAT(refusal(with("\"goal\": 1", "\"goal\": 1, \"world\": {\"gravity\": [0, 0, 0]}")),
             Catch::Contains("magnitude 0 m/s^2"));
  CHECK_THAT(refusal(with("\"goal\": 1", "\"goal\": 1, \"world\": {\"gravity\": [1e200, 1e200, 0]}")),
             Catch::Contains("magnitude Infinity m/s^2"));
  CHECK(refusal(with("\"goal\": 1", "\"goal\": 1, \"world\": {\"gravity\": [0, 0, -1.62]}")) == "(accepted)");
  Scene s = good_scene();
  s.world.gravity = {0, 0, -1e-12};
  CHECK_THAT(validation(s), Catch::Contains("world.gravity has magnitude 1e-12"));
}

TEST_CASE("gibbon lengths below 1 cm and masses below 0.1 kg are refused", "[scene][hostile]") {
  Scene s = good_scene();
  s.gibbon.arm_length = 1e-300;
  CHECK_THAT(validation(s), Catch::Contains("gibbon.arm_length is 1e-300 m; it must be at least 0.01 and at most 5"));
  s = good_scene();
  s.gibbon.mass = -1;
  CHECK_THAT(validation(s), Catch::Contains("gibbon.mass is -1 kg"));
  s = good_scene();
  s.gibbon.shoulder_width = std::numeric_limits<double>::quiet_NaN();
  CHECK(validation(s) == "scene: gibbon.shoulder_width is NaN");
}

TEST_CASE("every scene in the fuzz corpus is refused or read and never crashes", "[scene_io][hostile][fuzz]") {
  const fs::path dir = fs::path("tests") / "fuzz" / "corpus" / "scene";
  REQUIRE(fs::is_directory(dir));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ++files;
    try {
      const Scene s = parse_scene(text, e.path().filename().string());
      validate(s);
    } catch (const SceneError& err) {
      CHECK(std::string(err.what()).size() < 600);
    }
  }
  CHECK(files > 0);
}

namespace {

// Seeded byte-level mutations of a scene file: flips, hostile tokens, cut and repeated runs.
std::string mutated(std::string text, std::mt19937_64& rng) {
  static const std::vector<std::string> tokens = {
      "1e999", "-1e400", "1e16", "1e300", "5e-324", "NaN", "99999999999999999999999", "\xff", "\xc3\x28",
      "\xed\xa0\x80", std::string(1, '\0'), "\"", "\\", "[", "]", "{", "}", ",", ":", "null", "[[[[[[[[",
      std::string(70, '['), "{\"a\":{\"a\":{\"a\":", "\"id\": 0, \"id\": 1, ", "\\ud800", "-0", "1e6"};
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    if (text.empty()) text = "{";
    const std::size_t i = rng() % text.size();
    switch (rng() % 6) {
      case 0: text[i] = static_cast<char>(text[i] ^ (1 << (rng() % 8))); break;
      case 1: text.insert(i, tokens[rng() % tokens.size()]); break;
      case 2: text.erase(i, 1 + rng() % 64); break;
      case 3: text.insert(rng() % text.size(), text.substr(i, 1 + rng() % 256)); break;
      case 4: text.resize(i); break;
      default: {  // a number in place of a run of digits
        std::size_t j = i;
        while (j < text.size() && std::strchr("0123456789.-+eE", text[j]) && text[j] != '\0') ++j;
        text.replace(i, j - i, tokens[rng() % 7]);
      }
    }
  }
  return text;
}

}  // namespace

TEST_CASE("two thousand mutated scene files are refused or read without a crash or undefined behaviour",
          "[scene_io][hostile][fuzz]") {
  // In the sanitize build (ASan + UBSan, halting) any memory error or undefined behaviour fails it.
  std::ifstream in(fs::path("examples") / "scenes" / "default.json", std::ios::binary);
  const std::vector<std::string> seeds = {
      std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), kGood};
  REQUIRE(seeds[0].size() > 1000);
  std::mt19937_64 rng(19);
  int accepted = 0, refused = 0;
  for (int n = 0; n < 2000; ++n) {
    const std::string text = mutated(seeds[n % 2], rng);
    try {
      const Scene s = parse_scene(text, "fuzz.json");
      ++accepted;
      if (s.handholds.size() <= 400) (void)plan(s);
    } catch (const SceneError& e) {
      ++refused;
      CHECK(std::string(e.what()).size() < 600);
    } catch (const Error&) {
      ++refused;
    }
  }
  CHECK(accepted + refused == 2000);
  CHECK(refused > 0);
}
