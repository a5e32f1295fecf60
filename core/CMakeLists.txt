
add_library(brachiate_core
  src/scene.cpp
  src/scene_io.cpp
  src/sampling.cpp
  src/reach_graph.cpp
  src/planner.cpp
  src/replanner.cpp
  src/rig.cpp
  src/solver.cpp
  src/keyframe_solver.cpp
  src/physics_solver.cpp
  src/blend_solver.cpp
  src/animation.cpp
  src/export_common.cpp
  src/export_bvh.cpp
  src/export_table.cpp
  src/export_gltf.cpp
)
add_library(brachiate::core ALIAS brachiate_core)
target_include_directories(brachiate_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(brachiate_core PUBLIC glm::glm Threads::Threads PRIVATE nlohmann_json::nlohmann_json brachiate_warnings)
target_compile_definitions(brachiate_core PUBLIC GLM_FORCE_XYZW_ONLY)
