
add_library(brachiate_core
  src/scene.cpp
  src/scene_io.cpp
  src/scene_document.cpp
  src/sampling.cpp
  src/reach_graph.cpp
  src/planner.cpp
  src/replanner.cpp
  src/rig.cpp
  src/body_mesh.cpp
  src/solver.cpp
  src/keyframe_solver.cpp
  src/physics_solver.cpp
  src/blend_solver.cpp
  src/animation.cpp
  src/quality.cpp
  src/export_common.cpp
  src/export_bvh.cpp
  src/export_table.cpp
  src/export_gltf.cpp
  src/atomic_file.cpp
)
add_library(brachiate::core ALIAS brachiate_core)
target_include_directories(brachiate_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
# brachiate_warnings is wrapped in BUILD_INTERFACE so the installed package does not ask for it.
target_link_libraries(brachiate_core PUBLIC glm::glm Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:brachiate_warnings>)
target_compile_definitions(brachiate_core PUBLIC GLM_FORCE_XYZW_ONLY)

# Installed as brachiate::core (brachiateConfig.cmake finds glm, nlohmann_json and Threads for it).
set_target_properties(brachiate_core PROPERTIES EXPORT_NAME core)
install(TARGETS brachiate_core EXPORT brachiate_core_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT development)
install(DIRECTORY include/brachiate DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(EXPORT brachiate_core_targets NAMESPACE brachiate:: FILE brachiateCoreTargets.cmake
        DESTINATION ${BRACHIATE_INSTALL_CMAKEDIR} COMPONENT development)
