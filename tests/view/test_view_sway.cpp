// The view draws compliant holds where their tracks have them (issue 16). Run under xvfb-run.
#include <brachiate/brachiate.hpp>
#include <brachiate/view.hpp>
#include <brachiate/view_vtk.hpp>
#include <vtkRenderer.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

using namespace brachiate;

namespace {

std::pair<double, double> to_pixel(view::SceneView& v, const Vec3& p, int height) {
  vtkRenderer* r = view::renderer_of(v);
  r->SetWorldPoint(p.x, p.y, p.z, 1.0);
  r->WorldToDisplay();
  double d[3];
  r->GetDisplayPoint(d);
  return {d[0], height - 1 - d[1]};  // image rows run top down
}

std::array<int, 3> pixel(const view::Image& im, double x, double y) {
  const auto i = static_cast<std::size_t>((std::lround(y) * im.width + std::lround(x)) * 3);
  return {im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
}

bool branch_green(const std::array<int, 3>& c) { return c[1] > 110 && c[1] > c[0] + 15 && c[1] > c[2] + 40; }

}  // namespace

TEST_CASE("the view draws a swaying hold where its track has it, apart from its rest place", "[view][compliance]") {
  // Four holds on springy branches (400 N/m: 13 cm of sag; lightly damped, so a hold still sways
  // well after the hand has left it). Hold 1 (neither the start nor the goal, drawn as a plain
  // handhold) is let go as swing 2 begins.
  Scene s;
  for (int i = 0; i < 4; ++i)
    s.handholds.push_back({i, {1.1 * i, 0, 5}, 0.03, std::nullopt, std::nullopt, Compliance{400.0, 0.02, 0.5}});
  s.start = 0;
  s.goal = 3;
  const Animation anim = animate(s, std::vector<HandholdId>{0, 1, 2, 3}, KeyframeSolver{}, {60});
  REQUIRE(complete(anim));
  const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
  REQUIRE(tracks.size() == 4);
  const HoldTrack& track = tracks[1];
  // The frames of its lowest and highest sway once the hand has gone (0.25 s on).
  const double release = anim.swings[2].start_time;
  std::size_t low = 0, high = 0;
  for (std::size_t f = 0; f < anim.frames.size(); ++f) {
    if (anim.time(f) < release + 0.25 || anim.time(f) > anim.swings[2].start_time + anim.swings[2].duration) continue;
    if (low == 0 || track.displacement[f] > track.displacement[low]) low = f;
    if (high == 0 || track.displacement[f] < track.displacement[high]) high = f;
  }
  REQUIRE(track.displacement[low] > 0.08);
  REQUIRE(track.displacement[high] < -0.08);

  view::ViewOptions o;
  o.width = 640;
  o.height = 360;
  o.camera = view::Camera::Side;
  Scene rigid_view = s;  // the same animation drawn with the branches switched off: no sway
  rigid_view.world.branches = false;
  view::SceneView on(s, std::nullopt, &anim, o), off(rigid_view, std::nullopt, &anim, o);
  const Vec3 rest = s.handholds[1].position;
  double y_low = 0.0, y_high = 0.0;
  for (std::size_t f : {low, high}) {
    CAPTURE(f, track.displacement[f]);
    on.set_time(anim.time(f));
    off.set_time(anim.time(f));
    const view::Image a = on.render(), b = off.render();
    const std::filesystem::path out = std::filesystem::path(BRACHIATE_BINARY_DIR) / "test-output";
    std::filesystem::create_directories(out);
    a.save_png(out / ("sway_" + std::to_string(f) + ".png"));  // to look at
    const auto [x, y] = to_pixel(on, track.position[f], o.height);
    const auto [xr, yr] = to_pixel(on, rest, o.height);
    REQUIRE(x > 5);
    REQUIRE(x < o.width - 5);
    // Where the track has the hold the view draws it, in a branch's green; without the branches
    // nothing is there.
    CHECK(branch_green(pixel(a, x, y)));
    CHECK_FALSE(branch_green(pixel(b, x, y)));
    // The pixels that differ between the two are round the compliant holds where their tracks
    // have them (this one, and the one the hand holds, sagging) and nowhere else.
    std::vector<double> columns;
    for (const HoldTrack& t : tracks) columns.push_back(to_pixel(on, t.position[f], o.height).first);
    std::size_t changed = 0, elsewhere = 0;
    double sum_y = 0.0;
    for (int py = 0; py < o.height; ++py)
      for (int px = 0; px < o.width; ++px) {
        const auto ca = pixel(a, px, py), cb = pixel(b, px, py);
        if (std::abs(ca[0] - cb[0]) + std::abs(ca[1] - cb[1]) + std::abs(ca[2] - cb[2]) < 60) continue;
        if (std::none_of(columns.begin(), columns.end(), [&](double c) { return std::abs(px - c) < 20; })) ++elsewhere;
        if (std::abs(px - x) >= 20) continue;
        ++changed;
        sum_y += py;
      }
    CHECK(elsewhere == 0);
    CHECK(changed > 60);
    // Round this hold their middle lies nearer the hold's place than its rest (the sphere outweighs
    // the line up to the rest place).
    const double mid = sum_y / static_cast<double>(std::max<std::size_t>(changed, 1));
    CHECK(std::abs(mid - y) < 0.5 * std::abs(yr - y));
    (f == low ? y_low : y_high) = y;
  }
  // Below its rest place at the bottom of the sway, above it at the top: 0.16 m apart or more.
  CHECK(y_low - y_high > 10.0);
}
