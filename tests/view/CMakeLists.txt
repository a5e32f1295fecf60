# The view's tests read the camera (project a joint onto the image) through view_vtk.hpp.
find_package(MPI QUIET)
find_package(VTK 9.1 REQUIRED COMPONENTS RenderingCore)
add_executable(brachiate_view_tests ../core/main.cpp test_view.cpp test_view_geometry.cpp test_view_sway.cpp)
target_link_libraries(brachiate_view_tests PRIVATE brachiate::view brachiate::core VTK::RenderingCore Catch2::Catch2
                      brachiate_warnings)
target_compile_definitions(brachiate_view_tests PRIVATE _GLIBCXX_ASSERTIONS BRACHIATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           BRACHIATE_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
find_program(XVFB_RUN xvfb-run REQUIRED)
# One X server for the whole executable: the view tests run in one process, in order.
add_test(NAME view.golden_images
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:brachiate_view_tests>)
set_tests_properties(view.golden_images PROPERTIES LABELS "view" TIMEOUT 600)
