// Golden-image tests of the view. Run under xvfb-run (Debian's VTK renders through X only).
// BRACHIATE_RESET_BASELINES=1 rewrites the baselines; a missing baseline is written and fails.
#include <brachiate/brachiate.hpp>
#include <brachiate/view.hpp>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

using namespace brachiate;
namespace fs = std::filesystem;

namespace {

const fs::path kBaselines = fs::path(BRACHIATE_SOURCE_DIR) / "tests" / "baselines";
const fs::path kOutput = fs::path(BRACHIATE_BINARY_DIR) / "test-output";
constexpr double kThreshold = 0.02;  // Mesa's software rasteriser is deterministic; allow a little

void check_against_baseline(const view::Image& actual, const std::string& name) {
  fs::create_directories(kOutput);
  const fs::path baseline = kBaselines / (name + ".png");
  if (std::getenv("BRACHIATE_RESET_BASELINES") || !fs::exists(baseline)) {
    const bool missing = !fs::exists(baseline);
    actual.save_png(baseline);
    if (missing) FAIL("no baseline " << baseline << ": wrote the output there; check it and commit it");
    return;
  }
  const view::Image expected = view::Image::load_png(baseline);
  const view::Comparison c = view::compare(actual, expected);
  if (c.error > kThreshold) {
    actual.save_png(kOutput / (name + ".actual.png"));
    c.difference.save_png(kOutput / (name + ".diff.png"));
  }
  INFO(name << ": error " << c.error << " (global " << c.global << ", worst block " << c.worst_block << "); output in "
            << kOutput);
  CHECK(c.error <= kThreshold);
}

struct Fixture {
  Scene scene = load_scene(fs::path(BRACHIATE_SOURCE_DIR) / "examples" / "scenes" / "default.json");
  Path path = *plan(scene).path;
  Animation animation = animate(scene, path, KeyframeSolver{}, {30});
  view::ViewOptions small(view::Camera c) const {
    view::ViewOptions o;
    o.width = 320;
    o.height = 240;
    o.camera = c;
    return o;
  }
};

}  // namespace

TEST_CASE("image comparison catches global and local changes", "[view]") {
  view::Image a;
  a.width = 320;
  a.height = 240;
  a.rgb.assign(320 * 240 * 3, 90);
  for (std::size_t i = 0; i < a.rgb.size(); i += 7) a.rgb[i] = static_cast<std::uint8_t>(i % 200);
  CHECK(view::compare(a, a).error == 0.0);
  view::Image shifted = a;
  for (auto& v : shifted.rgb) v = static_cast<std::uint8_t>(std::min(255, v + 100));
  CHECK(view::compare(a, shifted).error > 0.3);  // VTK's default regression test passes this
  view::Image patch = a;
  for (int y = 100; y < 116; ++y)
    for (int x = 200; x < 216; ++x)
      for (int c = 0; c < 3; ++c) patch.rgb[static_cast<std::size_t>((y * 320 + x) * 3 + c)] = 255;
  CHECK(view::compare(a, patch).error > 0.05);
  view::Image noise = a;
  for (std::size_t i = 0; i < noise.rgb.size(); i += 3) noise.rgb[i] = static_cast<std::uint8_t>(noise.rgb[i] ^ 1);
  CHECK(view::compare(a, noise).error < 0.01);
  view::Image other;
  other.width = 10;
  other.height = 10;
  other.rgb.assign(300, 0);
  CHECK_THROWS_WITH(view::compare(a, other), Catch::Contains("must be the same size"));
}

TEST_CASE("the default scene, framed", "[view]") {
  Fixture f;
  check_against_baseline(view::render_still(f.scene, &f.animation, 0.0, f.small(view::Camera::FrameAll)), "default_framed");
}

TEST_CASE("a mid-swing pose from the side", "[view]") {
  Fixture f;
  view::SceneView v(f.scene, f.path, &f.animation, f.small(view::Camera::Follow));
  v.set_time(f.animation.swings[3].start_time + 0.5 * f.animation.swings[3].duration);
  const view::Image img = v.render();
  check_against_baseline(img, "mid_swing_follow");
  // The gibbon is in the picture: its fur colour fills part of the frame's middle.
  int fur = 0;
  for (int y = 60; y < 180; ++y)
    for (int x = 100; x < 220; ++x) {
      const auto* p = &img.rgb[static_cast<std::size_t>((y * img.width + x) * 3)];
      if (p[0] > p[2] + 20 && p[0] < 140 && p[1] < 110) ++fur;
    }
  CHECK(fur > 300);
}

TEST_CASE("the follow camera keeps the gibbon in view", "[view]") {
  Fixture f;
  view::SceneView v(f.scene, f.path, &f.animation, f.small(view::Camera::Follow));
  v.set_time(f.animation.end_time * 0.75);
  check_against_baseline(v.render(), "follow_late");
  v.set_camera(view::Camera::Top);
  const view::Image top = v.render();
  v.set_camera(view::Camera::Side);
  CHECK(view::compare(top, v.render()).error > 0.05);  // the cameras differ
}

TEST_CASE("PNG round trip and MP4 through ffmpeg", "[view]") {
  Fixture f;
  fs::create_directories(kOutput);
  const view::Image img = view::render_still(f.scene, &f.animation, 1.0, f.small(view::Camera::Perspective));
  img.save_png(kOutput / "roundtrip.png");
  CHECK(view::compare(img, view::Image::load_png(kOutput / "roundtrip.png")).error == 0.0);
  Animation shortanim = f.animation;
  shortanim.frames.resize(12);
  const fs::path mp4 = kOutput / "short.mp4";
  fs::remove(mp4);
  std::size_t calls = 0;
  view::render_mp4(f.scene, shortanim, mp4, 30, f.small(view::Camera::Follow), [&](std::size_t, std::size_t) { ++calls; });
  CHECK(calls == 12);
  CHECK(fs::file_size(mp4) > 1000);
  // A file name the shell would misread: quotes, spaces, a dollar sign.
  const fs::path odd_name = kOutput / "it's a $HOME \"take\".mp4";
  fs::remove(odd_name);
  view::render_mp4(f.scene, shortanim, odd_name, 30, f.small(view::Camera::Follow));
  CHECK(fs::file_size(odd_name) > 1000);
  fs::remove(odd_name);
  view::ViewOptions odd = f.small(view::Camera::Follow);
  odd.width = 321;
  CHECK_THROWS_WITH(view::render_mp4(f.scene, shortanim, mp4, 30, odd), Catch::Contains("even width and height"));
}
