cmake_minimum_required(VERSION 3.25)
project(brachiate VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Motion planning and animation of gibbon brachiation")

option(BRACHIATE_BUILD_TESTS "Build the tests" ON)
option(BRACHIATE_BUILD_PYTHON "Build the Python bindings" ON)
option(BRACHIATE_BUILD_BENCH "Build the benchmarks" OFF)
option(BRACHIATE_BUILD_VIEW "Build the VTK view library" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_library(brachiate_warnings INTERFACE)
target_compile_options(brachiate_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                    -Wno-sign-conversion -Wno-missing-field-initializers
                                                    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(core)
if(BRACHIATE_BUILD_VIEW)
  add_subdirectory(gui)
endif()
if(BRACHIATE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(BRACHIATE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BRACHIATE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
