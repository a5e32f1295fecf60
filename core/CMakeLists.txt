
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
  src/flight.cpp
  src/flight_plan.cpp
  src/flight_swing.cpp
  src/physics_solver.cpp
  src/blend_solver.cpp
  src/animation.cpp
  src/quality.cpp
  src/export_common.cpp
  src/export_bvh.cpp
  src/export_table.cpp
  src/export_gltf.cpp
  src/atomic_file.cpp
  src/geometry.cpp
  src/forest.cpp
  src/branch_handholds.cpp
  src/swing_clearance.cpp
  src/quality_geometry.cpp
  src/clear_plan.cpp
  src/compliance.cpp
  src/compliance_physics.cpp
  src/compliance_bend.cpp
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
# --- geometry (issue 15): Debian's CGAL 5.5 is header-only; it and Eigen (the skeleton's solver)
# are build-time only. GMP and MPFR (CGAL's exact number types) are linked by name, so that the
# installed static library asks its users for them and not for CGAL's CMake package.
# The files that include CGAL are an object library of their own, so that CGAL's compile options
# (-frounding-math) reach them and not the solvers.
find_package(CGAL REQUIRED)
add_library(brachiate_geometry_cgal OBJECT
  src/geometry_io.cpp
  src/geometry_repair.cpp
  src/geometry_query.cpp
  src/branch_skeleton.cpp
)
find_package(Eigen3 3.1.0 REQUIRED)
include(CGAL_Eigen3_support)
target_include_directories(brachiate_geometry_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(brachiate_geometry_cgal PRIVATE GLM_FORCE_XYZW_ONLY)
target_link_libraries(brachiate_geometry_cgal PRIVATE CGAL::CGAL CGAL::Eigen3_support glm::glm brachiate_warnings)
target_sources(brachiate_core PRIVATE $<TARGET_OBJECTS:brachiate_geometry_cgal>)
target_link_libraries(brachiate_core PRIVATE gmp mpfr)
# --- end of geometry

# Installed as brachiate::core (brachiateConfig.cmake finds glm, nlohmann_json and Threads for it).
set_target_properties(brachiate_core PROPERTIES EXPORT_NAME core)
install(TARGETS brachiate_core EXPORT brachiate_core_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT development)
install(DIRECTORY include/brachiate DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(EXPORT brachiate_core_targets NAMESPACE brachiate:: FILE brachiateCoreTargets.cmake
        DESTINATION ${BRACHIATE_INSTALL_CMAKEDIR} COMPONENT development)
