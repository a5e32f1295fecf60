// Golden-image tests of the view. Run under xvfb-run (Debian's VTK renders through X only).
// BRACHIATE_RESET_BASELINES=1 rewrites the baselines; a missing baseline is written and fails.
#include <brachiate/brachiate.hpp>
#include <brachiate/view.hpp>
#include <brachiate/view_vtk.hpp>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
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

namespace {

// The gibbon's silhouette in a render: the pixels that change when the figure is moved out of the
// picture (everything else in the scene stays where it is).
struct Silhouette {
  int width = 0, height = 0;
  std::vector<int> label;           // component of each figure pixel (8-connected), -1 background
  std::vector<std::size_t> sizes;   // pixels per component
  std::size_t pixels = 0, dark = 0;  // figure pixels; those darker than 20/255 in every channel
  int largest() const {
    return static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  }
  // Distance in pixels from (x, y) to the nearest pixel of component c.
  double distance_to(int c, double x, double y) const {
    double best = 1e300;
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i)
        if (label[static_cast<std::size_t>(j * width + i)] == c) best = std::min(best, std::hypot(i - x, j - y));
    return best;
  }
};

Silhouette silhouette(const view::Image& with, const view::Image& without) {
  Silhouette s;
  s.width = with.width, s.height = with.height;
  const std::size_t n = static_cast<std::size_t>(with.width) * static_cast<std::size_t>(with.height);
  std::vector<char> mask(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int d = 0;
    for (std::size_t c = 0; c < 3; ++c) d += std::abs(int(with.rgb[3 * i + c]) - int(without.rgb[3 * i + c]));
    mask[i] = d > 24;
    if (mask[i]) {
      ++s.pixels;
      if (with.rgb[3 * i] < 20 && with.rgb[3 * i + 1] < 20 && with.rgb[3 * i + 2] < 20) ++s.dark;
    }
  }
  s.label.assign(n, -1);
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!mask[seed] || s.label[seed] >= 0) continue;
    const int c = static_cast<int>(s.sizes.size());
    s.sizes.push_back(0);
    stack.assign(1, seed);
    s.label[seed] = c;
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      ++s.sizes.back();
      const int x = static_cast<int>(p % static_cast<std::size_t>(s.width)), y = static_cast<int>(p / static_cast<std::size_t>(s.width));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= s.width || v >= s.height) continue;
          const auto q = static_cast<std::size_t>(v * s.width + u);
          if (mask[q] && s.label[q] < 0) {
            s.label[q] = c;
            stack.push_back(q);
          }
        }
    }
  }
  return s;
}

// Where a world point lands in the image (column, row from the top).
std::pair<double, double> project(view::SceneView& v, const Vec3& p, int height) {
  vtkRenderer* r = view::renderer_of(v);
  r->SetWorldPoint(p.x, p.y, p.z, 1.0);
  r->WorldToDisplay();
  const double* d = r->GetDisplayPoint();
  return {d[0], height - 1 - d[1]};
}

}  // namespace

TEST_CASE("the gibbon is one body: its silhouette is one blob from hand to hand", "[view]") {
  // The parts drawing the view had before failed this at 3 of these 15 poses (its main blob held
  // 60%, 81% and 86% of the figure: arms floating off the torso); the skinned mesh's holds 98.5%
  // or more, the rest fingertips past a hold (bench/body_draw_bench.cpp keeps the parts drawing).
  Fixture f;
  view::ViewOptions o = f.small(view::Camera::Follow);
  o.width = 480;
  o.height = 360;
  o.ground = false;
  // No path drawn: its tube and balls would cross the figure in front and cut its silhouette.
  view::SceneView v(f.scene, std::nullopt, &f.animation, o);
  std::vector<double> times;
  for (std::size_t s = 2; s < 7; ++s) {  // past the start marker, which hides the first swing
    const SwingRecord& r = f.animation.swings[s];
    times.push_back(r.start_time);  // a grasp: both hands on holds
    times.push_back(r.start_time + 0.3 * r.duration);
    times.push_back(r.start_time + 0.6 * r.duration);  // the free arm swinging past the body
  }
  for (double t : times) {
    const RigPose pose = f.animation.sample(t);
    v.set_camera(view::Camera::Follow);
    v.set_pose(pose);
    const view::Image with = v.render();
    // The same frame from the same camera with the figure far below, out of the picture.
    vtkCamera* cam = view::renderer_of(v)->GetActiveCamera();
    double pos[3], focal[3], range[2];
    const double angle = cam->GetViewAngle();
    cam->GetPosition(pos);
    cam->GetFocalPoint(focal);
    cam->GetClippingRange(range);
    v.set_camera(view::Camera::Side);  // a camera that does not follow the body
    RigPose away = pose;
    for (Vec3& p : away.position) p += Vec3{0, 0, -100};
    v.set_pose(away);
    cam->SetPosition(pos);
    cam->SetFocalPoint(focal);
    cam->SetViewUp(0, 0, 1);
    cam->SetClippingRange(range);
    cam->SetViewAngle(angle);
    const view::Image without = v.render();
    v.set_camera(view::Camera::Follow);
    v.set_pose(pose);
    const Silhouette s = silhouette(with, without);
    if (s.sizes.size() != 1) {
      fs::create_directories(kOutput);
      with.save_png(kOutput / ("silhouette_" + std::to_string(t) + ".png"));
      without.save_png(kOutput / ("silhouette_" + std::to_string(t) + ".empty.png"));
    }
    INFO("t = " << t << " s: " << s.pixels << " figure pixels in " << s.sizes.size() << " blobs");
    REQUIRE(s.pixels > 2000);  // the gibbon is in the picture, a good size
    const int main = s.largest();
    // The only other blobs are fingertips seen past the hold in front of a hand (a hook hand wraps
    // its hold): small and beside a hand. A detached arm would be a large blob anywhere.
    std::array<std::pair<double, double>, 2> hand_px;
    double hold_px = 3.0;  // a hold's radius (and a little), on screen
    for (Hand h : {Hand::Left, Hand::Right}) {
      const Vec3 at = pose.at(hand_joint(h));
      hand_px[static_cast<std::size_t>(h)] = project(v, at, o.height);
      const auto [x2, y2] = project(v, at + Vec3{0.05, 0, 0}, o.height);
      hold_px = std::max(hold_px, std::hypot(x2 - hand_px[static_cast<std::size_t>(h)].first,
                                             y2 - hand_px[static_cast<std::size_t>(h)].second));
    }
    CHECK(static_cast<double>(s.sizes[static_cast<std::size_t>(main)]) >= 0.97 * static_cast<double>(s.pixels));
    for (int c = 0; c < static_cast<int>(s.sizes.size()); ++c) {
      // A pixel or two where the figure passes behind the rim of a hold is not a limb.
      if (c == main || s.sizes[static_cast<std::size_t>(c)] <= 3) continue;
      const double near = std::min(s.distance_to(c, hand_px[0].first, hand_px[0].second),
                                   s.distance_to(c, hand_px[1].first, hand_px[1].second));
      INFO("blob " << c << " of " << s.sizes[static_cast<std::size_t>(c)] << " pixels, " << near << " px from a hand");
      CHECK(static_cast<double>(s.sizes[static_cast<std::size_t>(c)]) <= 0.02 * static_cast<double>(s.pixels));
      CHECK(near <= 1.5 * hold_px);
    }
    for (Hand h : {Hand::Left, Hand::Right}) {
      // The hand is in the main blob, or hidden by its hold: within the hold's radius of it.
      const auto [x, y] = hand_px[static_cast<std::size_t>(h)];
      INFO(hand_name(h) << " hand at (" << x << ", " << y << ")");
      CHECK(s.distance_to(main, x, y) <= hold_px);
    }
    // Lit, not inside out: no black faces.
    CHECK(static_cast<double>(s.dark) <= 0.01 * static_cast<double>(s.pixels));
  }
}

TEST_CASE("ghosts are the same body, translucent in their solver's colour", "[view]") {
  Fixture f;
  view::ViewOptions o = f.small(view::Camera::Follow);
  o.ground = false;
  view::SceneView v(f.scene, std::nullopt, &f.animation, o);
  const SwingRecord& r = f.animation.swings[3];
  const double t = r.start_time + 0.5 * r.duration;
  v.set_time(t);
  const view::Image plain = v.render();
  // The physics ghost a little ahead of the animated gibbon, as the editor shows a blend's sides.
  RigPose ahead = f.animation.sample(t + 0.12);
  v.set_ghost(view::SceneView::Ghost::Physics, ahead);
  const view::Image ghosted = v.render();
  fs::create_directories(kOutput);
  ghosted.save_png(kOutput / "ghost_physics.png");
  // The ghost tints what is behind it towards its pink (0.95, 0.45, 0.80): red gains on green.
  int pink = 0, changed = 0;
  for (std::size_t i = 0; i < plain.rgb.size(); i += 3) {
    const auto* p = &ghosted.rgb[i];
    if (std::abs(int(p[0]) - int(plain.rgb[i])) + std::abs(int(p[1]) - int(plain.rgb[i + 1])) +
            std::abs(int(p[2]) - int(plain.rgb[i + 2])) > 24) {
      ++changed;
      if ((int(p[0]) - int(p[1])) - (int(plain.rgb[i]) - int(plain.rgb[i + 1])) > 20) ++pink;
    }
  }
  INFO(changed << " pixels changed, " << pink << " of them pink");
  CHECK(changed > 300);
  CHECK(pink > 0.8 * changed);
  v.set_ghost(view::SceneView::Ghost::Physics, std::nullopt);
  CHECK(view::compare(v.render(), plain).error == 0.0);  // hidden again: the picture it was
}

TEST_CASE("a view updated to a new gibbon draws the new gibbon's body", "[view]") {
  Fixture f;
  view::ViewOptions o = f.small(view::Camera::Follow);
  o.ground = false;
  view::SceneView v(f.scene, std::nullopt, nullptr, o);
  const Vec3 at{0, 0, -30};  // far below the forest: nothing else in the picture
  const RigPose pose = pose_rig(make_rig(f.scene.gibbon), at, Quat(1, 0, 0, 0), {at + Vec3{-0.5, 0, 0.4}, at + Vec3{0.5, 0, 0.4}});
  v.set_pose(pose);
  const view::Image before = v.render();
  Scene bigger = f.scene;
  bigger.gibbon.torso_length *= 1.4;  // a much stockier trunk (the arms as they were)
  REQUIRE(v.update(bigger, std::nullopt, nullptr));
  v.set_pose(pose_rig(make_rig(bigger.gibbon), at, Quat(1, 0, 0, 0), {at + Vec3{-0.5, 0, 0.4}, at + Vec3{0.5, 0, 0.4}}));
  const view::Image after = v.render();
  after.save_png(kOutput / "updated_gibbon.png");
  auto fur_pixels = [](const view::Image& img) {
    int n = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3)
      if (img.rgb[i] > img.rgb[i + 2] + 15 && img.rgb[i] < 150) ++n;
    return n;
  };
  INFO("fur pixels: " << fur_pixels(before) << " before, " << fur_pixels(after) << " after");
  CHECK(fur_pixels(after) > 1.2 * fur_pixels(before));
}
