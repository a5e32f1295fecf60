# Benchmarks: programs that time brachiate beside the tool a user would pick instead, in one run.
# bench/run_benchmarks.py drives them (`make bench`); nothing here is a test.

# Debian's libcgal-dev 5.5 is header-only; its config brings Boost's headers along.
find_package(CGAL REQUIRED)

# The reach graph's uniform hash grid beside CGAL's Kd_tree + Fuzzy_sphere range queries.
add_executable(reach_graph_peers reach_graph_peers.cpp)
target_link_libraries(reach_graph_peers PRIVATE
  brachiate::core CGAL::CGAL nlohmann_json::nlohmann_json brachiate_warnings)
set_target_properties(reach_graph_peers PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Editor responsiveness (needs the editor library; run under xvfb-run).
if(TARGET brachiate_editor_lib)
  add_executable(editor_drag_bench editor_drag_bench.cpp)
  target_link_libraries(editor_drag_bench PRIVATE brachiate_editor_lib)
  target_compile_definitions(editor_drag_bench PRIVATE BRACHIATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(editor_drag_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()

# The motion sweep: random courses through both solvers and blends, held to the quality report.
add_executable(motion_sweep motion_sweep.cpp)
target_link_libraries(motion_sweep PRIVATE brachiate::core brachiate_warnings)
set_target_properties(motion_sweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Drawing the gibbon per frame: the skinned body mesh beside the old parts drawing (run under xvfb-run).
if(TARGET brachiate_view)
  find_package(MPI QUIET)
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersSources RenderingCore)
  add_executable(body_draw_bench body_draw_bench.cpp)
  target_link_libraries(body_draw_bench PRIVATE brachiate::view brachiate::core VTK::CommonCore VTK::CommonDataModel
                        VTK::FiltersSources VTK::RenderingCore brachiate_warnings)
  target_compile_definitions(body_draw_bench PRIVATE BRACHIATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(body_draw_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()

# Ricochetal brachiation (issue 14): a 100-swing mixed course with 30% flights beside the same
# course all continuous.
add_executable(flight_bench flight_bench.cpp)
target_link_libraries(flight_bench PRIVATE brachiate::core brachiate_warnings)
set_target_properties(flight_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
