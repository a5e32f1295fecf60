// The scene's mesh in the view: solid, translucent or hidden, and the swings it blocks. Golden
// images as in test_view.cpp (BRACHIATE_RESET_BASELINES=1 rewrites them; a missing one is
// written and fails).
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

void check_baseline(const view::Image& actual, const std::string& name) {
  fs::create_directories(kOutput);
  const fs::path baseline = kBaselines / (name + ".png");
  if (std::getenv("BRACHIATE_RESET_BASELINES") || !fs::exists(baseline)) {
    const bool missing = !fs::exists(baseline);
    actual.save_png(baseline);
    if (missing) FAIL("no baseline " << baseline << ": wrote the output there; check it and commit it");
    return;
  }
  const view::Comparison c = view::compare(actual, view::Image::load_png(baseline));
  if (c.error > 0.02) {
    actual.save_png(kOutput / (name + ".actual.png"));
    c.difference.save_png(kOutput / (name + ".diff.png"));
  }
  INFO(name << ": error " << c.error << "; output in " << kOutput);
  CHECK(c.error <= 0.02);
}

Geometry post(double x, double y, double half, double height) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.push_back({x + (i & 1 ? half : -half), y + (i & 2 ? half : -half), i & 4 ? height : 0.0});
  const std::vector<Triangle> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return Geometry::from_triangles(v, t, {}, "post");
}

// Two rows of handholds 1 m apart at 6 m, two trunks standing in the near row: the path goes
// round them by the far row, and the swings past the trunks are blocked.
struct Grove {
  Scene scene;
  Geometry mesh;
  std::optional<ReachGraph> graph;
  Path path;
  Grove() {
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 2; ++j) scene.handholds.push_back({i * 2 + j, {1.0 * i, 1.1 * j, 6.0 + 0.15 * j}});
    scene.start = 0;
    scene.goal = 14;
    mesh = Geometry::merge({post(2.5, 0.0, 0.2, 8.0), post(4.6, -0.1, 0.25, 8.5)});
    graph.emplace(scene, std::nullopt, CostModel{}, SwingObstacles::for_scene(scene, mesh));
    path = *plan(*graph, scene.start, scene.goal).path;
  }
  view::ViewOptions options() const {
    view::ViewOptions o;
    o.width = 320;
    o.height = 240;
    o.camera = view::Camera::Perspective;
    return o;
  }
};

}  // namespace

TEST_CASE("the mesh is drawn solid or translucent, with the swings it blocks", "[view]") {
  Grove g;
  REQUIRE(g.graph->blocked_count() > 0);
  view::SceneView v(g.scene, g.path, nullptr, g.options());
  const view::Image bare = v.render();
  v.set_geometry(g.mesh, view::SceneView::MeshStyle::Solid);
  v.set_blocked_swings(g.scene, g.graph->blocked_swings());
  v.set_camera(view::Camera::Perspective);  // takes in the trunks
  const view::Image solid = v.render();
  check_baseline(solid, "geometry_blocked");
  v.set_mesh_style(view::SceneView::MeshStyle::Translucent);
  const view::Image translucent = v.render();
  CHECK(view::compare(solid, translucent).error > 0.01);
  // Hidden, without blocked swings, from the first camera: the view without a mesh.
  v.set_mesh_style(view::SceneView::MeshStyle::Hidden);
  v.set_blocked_swings(g.scene, {});
  v.set_geometry(Geometry());
  v.set_camera(view::Camera::Perspective);
  CHECK(view::compare(bare, v.render()).error < 0.005);
  // Bark fills part of the solid picture; the violet of a blocked swing shows.
  int bark = 0, violet = 0;
  for (std::size_t i = 0; i + 2 < solid.rgb.size(); i += 3) {
    const int r = solid.rgb[i], gr = solid.rgb[i + 1], b = solid.rgb[i + 2];
    if (r > b + 15 && r < 140 && gr < 110 && r > 50) ++bark;
    if (b > 200 && r > 140 && r < 220 && gr < 110) ++violet;
  }
  CHECK(bark > 500);
  CHECK(violet > 20);
  // Among bark the handholds are pale (wood-coloured holds on bark vanish); without it, wood.
  auto pale = [](const view::Image& im) {
    int n = 0;
    for (std::size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
      const int r = im.rgb[i], b = im.rgb[i + 2];
      if (r > 150 && b > 0.45 * r && r > b + 15) ++n;  // warm and light: not sky, bark, amber path or red goal
    }
    return n;
  };
  CHECK(pale(solid) > 30);
  CHECK(pale(bare) < 5);
}
