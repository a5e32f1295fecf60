// Plans a scene, animates the path with the key-based and the physics solver, and exports both.
//   plan_and_animate SCENE.json OUT_DIR
#include <brachiate/brachiate.hpp>
#ifdef WITH_VIEW
#include <brachiate/view.hpp>
#endif

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: plan_and_animate SCENE.json OUT_DIR\n";
    return 2;
  }
  const std::filesystem::path out = argv[2];
  try {
    const brachiate::Scene scene = brachiate::load_scene(argv[1]);
    const brachiate::ReachGraph graph(scene);  // max gap: two arm lengths
    const brachiate::PlanResult result = brachiate::plan(graph, scene.start, scene.goal);
    if (!result.ok()) {
      std::cerr << result.no_path.message() << "\n";
      return 2;
    }
    const brachiate::Path& path = *result.path;
    std::printf("scene      %zu handholds, %zu reach edges\n", scene.handholds.size(), graph.edge_count());
    std::printf("path       %zu swings, %.3f m\n", path.swing_count(), path.length);

    std::filesystem::create_directories(out);
    const brachiate::AnimateOptions options{30.0};
    const brachiate::KeyframeSolver keyframe;
    const brachiate::PhysicsSolver physics(brachiate::physics_preset("normal"));
    for (const brachiate::SwingSolver* solver : {static_cast<const brachiate::SwingSolver*>(&keyframe),
                                                 static_cast<const brachiate::SwingSolver*>(&physics)}) {
      const brachiate::Animation anim = brachiate::animate(scene, path, *solver, options);
      const auto file = out / (solver->name() + ".glb");
      brachiate::export_gltf(anim, file, &scene);
      brachiate::export_bvh(anim, out / (solver->name() + ".bvh"));
      std::printf("%-10s %zu frames, %.2f s, %s; wrote %s\n", solver->name().c_str(), anim.frame_count(),
                  anim.end_time, brachiate::complete(anim) ? "every hold reached" : "a swing missed",
                  file.string().c_str());
      if (!brachiate::complete(anim)) return 3;
#ifdef WITH_VIEW
      brachiate::view::ViewOptions view;
      view.width = 320;
      view.height = 240;
      brachiate::view::render_still(scene, &anim, 0.5 * anim.end_time, view)
          .save_png(out / (solver->name() + ".png"));
#endif
    }
  } catch (const brachiate::Error& e) {
    std::cerr << "plan_and_animate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
