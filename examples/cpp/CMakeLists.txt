# A program built against the installed brachiate, as a user's own project would be:
#
#   cmake --install build/release --prefix ~/opt/brachiate
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=~/opt/brachiate
#   cmake --build build/example && build/example/plan_and_animate examples/scenes/default.json out/
#
# -DWITH_VIEW=ON also links brachiate::view and renders a still (needs X: xvfb-run -a).
cmake_minimum_required(VERSION 3.25)
project(brachiate_example LANGUAGES CXX)

option(WITH_VIEW "Render a PNG still with brachiate::view" OFF)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(WITH_VIEW)
  enable_language(C)  # Debian's VTK config, which the view component finds, needs it
  find_package(brachiate 0.1 REQUIRED COMPONENTS view)
else()
  find_package(brachiate 0.1 REQUIRED)
endif()

add_executable(plan_and_animate plan_and_animate.cpp)
target_link_libraries(plan_and_animate PRIVATE brachiate::core)
if(WITH_VIEW)
  target_link_libraries(plan_and_animate PRIVATE brachiate::view)
  target_compile_definitions(plan_and_animate PRIVATE WITH_VIEW)
endif()
