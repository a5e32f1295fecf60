
add_executable(brachiate_core_tests
  main.cpp
  test_scene_io.cpp
  test_hostile_input.cpp
  test_scene_document.cpp
  test_sampling.cpp
  test_reach_graph.cpp
  test_swing_clearance.cpp
  test_forest_clearance.cpp
  test_planner.cpp
  test_keyframe_solver.cpp
  test_replanner.cpp
  test_search_heap.cpp
  test_scene_validate.cpp
  test_scene_index.cpp
  test_physics_solver.cpp
  test_rig.cpp
  test_body_mesh.cpp
  test_motion_quality.cpp
  test_geometry.cpp
  test_geometry_forest.cpp
  test_geometry_skeleton.cpp
  test_flight.cpp
  test_flight_wind_up.cpp
  test_physics_grasp.cpp
  test_compliance.cpp
  test_compliance_bend.cpp
)
# test_search_heap.cpp tests the planners' internal queues through their headers.
target_include_directories(brachiate_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(brachiate_core_tests PRIVATE brachiate::core nlohmann_json::nlohmann_json Catch2::Catch2 brachiate_warnings)
# libstdc++'s checks make a test that reads an empty optional (a plan with no path) abort instead
# of comparing whatever the memory held.
target_compile_definitions(brachiate_core_tests PRIVATE _GLIBCXX_ASSERTIONS)
include(Catch)
# ctest runs each test case by its name, which the discovery splits at a ';': with --warn NoTests a
# name that selects no test case fails instead of passing having run nothing.
catch_discover_tests(brachiate_core_tests EXTRA_ARGS --warn NoTests PROPERTIES LABELS "core;unit" TIMEOUT 300
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
