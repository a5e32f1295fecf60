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

TEST_CASE("the view bends the bark with its compliant holds", "[view][compliance]") {
  // A 2 cm branch under four holds on top of it, 400 N/m (13 cm of sag), each hold with the
  // branch's direction (the view bends along it); the mesh drawn solid, from the side.
  Scene s;
  for (int i = 0; i < 4; ++i)
    s.handholds.push_back({i, {1.1 * i, 0, 5}, 0.02, 0, Vec3{1, 0, 0}, Compliance{400.0}});  // one branch, id 0
  s.start = 0;
  s.goal = 3;
  std::vector<Vec3> v;
  std::vector<Triangle> t;
  const int rings = 81, sides = 8;
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < sides; ++k) {
      const double phi = 2 * 3.14159265358979 * k / sides;
      v.push_back({-0.6 + 4.6 * r / (rings - 1), 0.02 * std::cos(phi), 4.98 + 0.02 * std::sin(phi)});
    }
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < sides; ++k) {
      const auto a = static_cast<std::uint32_t>(r * sides + k), b = static_cast<std::uint32_t>(r * sides + (k + 1) % sides);
      t.push_back({a, b, b + sides});
      t.push_back({a, b + sides, a + sides});
    }
  GeometryOptions go;
  go.allow_open = true;
  go.repair = false;
  const Geometry mesh = Geometry::from_triangles(v, t, go, "branch");
  const Animation anim = animate(s, std::vector<HandholdId>{0, 1, 2, 3}, KeyframeSolver{}, {60});
  REQUIRE(complete(anim));
  const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
  std::size_t low = 0;  // hold 1 at its deepest
  for (std::size_t f = 0; f < anim.frames.size(); ++f)
    if (tracks[1].displacement[f] > tracks[1].displacement[low]) low = f;
  REQUIRE(tracks[1].displacement[low] > 0.1);
  view::ViewOptions o;
  o.width = 640;
  o.height = 360;
  o.camera = view::Camera::Side;
  o.ground = false;
  view::SceneView view(s, std::nullopt, &anim, o);
  view.set_geometry(mesh);
  auto bark_rows = [&](const view::Image& im, double x) {  // bark-coloured pixels in the column at x
    std::vector<int> rows;
    for (int py = 0; py < o.height; ++py) {
      const auto c = pixel(im, x, py);
      if (c[0] > c[2] + 15 && c[0] < 140 && c[1] < 110 && c[0] > 50) rows.push_back(py);
    }
    return rows;
  };
  view.set_time(anim.time(low));
  const view::Image bent = view.render();
  const auto [x, y] = to_pixel(view, tracks[1].position[low], o.height);
  const auto [xr, yr] = to_pixel(view, tracks[1].rest, o.height);
  const auto [xf, yf] = to_pixel(view, Vec3{-0.55, 0, 5}, o.height);  // the clamped base
  const std::filesystem::path out = std::filesystem::path(BRACHIATE_BINARY_DIR) / "test-output";
  std::filesystem::create_directories(out);
  bent.save_png(out / "bark_bent.png");  // to look at
  REQUIRE(y - yr > 8.0);  // 13 cm is several pixels
  // Beside the hand (8 cm along, clear of the holds' spheres) the bark is down by nearly the hold's
  // sag (its top a pixel or two above the hold's centre, which sits on it), no longer at rest; the
  // clamped base has not moved.
  const Vec3 beside = tracks[1].position[low] + Vec3{0.08, 0, 0};
  const auto [xb, yb] = to_pixel(view, beside, o.height);
  const auto [xbr, ybr] = to_pixel(view, tracks[1].rest + Vec3{0.08, 0, 0}, o.height);
  const std::vector<int> under = bark_rows(bent, xb);
  REQUIRE_FALSE(under.empty());
  CHECK(std::abs(under.front() - yb) < 4.0);
  CHECK(under.front() > ybr + 5.0);
  const std::vector<int> base = bark_rows(bent, xf);
  REQUIRE_FALSE(base.empty());
  CHECK(std::abs(base.front() - yf) < 4.0);
  // Branches off: the bark stays straight.
  Scene rigid = s;
  rigid.world.branches = false;
  REQUIRE(view.update(rigid, std::nullopt, &anim));
  view.set_time(anim.time(low));
  const std::vector<int> straight = bark_rows(view.render(), xbr);
  REQUIRE_FALSE(straight.empty());
  CHECK(std::abs(straight.front() - ybr) < 4.0);
}
