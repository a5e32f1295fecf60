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

include(GNUInstallDirs)
set(BRACHIATE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/brachiate CACHE PATH
    "Where cmake --install puts brachiateConfig.cmake (relative to the prefix)")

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

# cmake --install: headers, libraries and the CMake package (component development), the Python
# package (component python; pip install . takes only this one) and the editor (component editor).
include(CMakePackageConfigHelpers)
get_property(BRACHIATE_VIEW_VTK_COMPONENTS GLOBAL PROPERTY BRACHIATE_VIEW_VTK_COMPONENTS)
configure_package_config_file(cmake/brachiateConfig.cmake.in ${PROJECT_BINARY_DIR}/brachiateConfig.cmake
                              INSTALL_DESTINATION ${BRACHIATE_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/brachiateConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/brachiateConfig.cmake ${PROJECT_BINARY_DIR}/brachiateConfigVersion.cmake
        DESTINATION ${BRACHIATE_INSTALL_CMAKEDIR} COMPONENT development)
if(TARGET brachiate-editor)
  install(TARGETS brachiate-editor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT editor)
endif()
