# Python must be found before pybind11 so that the project's virtual environment is used.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(BRACHIATE_PY_OUT ${PROJECT_BINARY_DIR}/python/brachiate)
pybind11_add_module(brachiate_python NO_EXTRAS
  src/module.cpp
  src/bind_errors.cpp
  src/bind_scene.cpp
  src/bind_graph.cpp
  src/bind_planner.cpp
  src/bind_animation.cpp
  src/bind_body_mesh.cpp
  src/bind_geometry.cpp
  src/bind_flight.cpp
  src/bind_compliance.cpp
)
set_target_properties(brachiate_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${BRACHIATE_PY_OUT})
target_link_libraries(brachiate_python PRIVATE brachiate::core brachiate_warnings)
target_compile_definitions(brachiate_python PRIVATE BRACHIATE_VERSION="${PROJECT_VERSION}")

# The pure-Python part of the package (with its stubs) is copied next to the extension on every build, so
# PYTHONPATH=build/<preset>/python imports the package as it will be installed.
file(GLOB BRACHIATE_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/brachiate/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/brachiate/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/brachiate/py.typed)
add_custom_target(brachiate_python_package ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${BRACHIATE_PY_OUT}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${BRACHIATE_PY_SOURCES} ${BRACHIATE_PY_OUT}
  DEPENDS ${BRACHIATE_PY_SOURCES}
  COMMENT "Copying the brachiate Python package")
add_dependencies(brachiate_python brachiate_python_package)

if(BRACHIATE_BUILD_VIEW)
  pybind11_add_module(brachiate_python_view NO_EXTRAS src/view_module.cpp)
  set_target_properties(brachiate_python_view PROPERTIES OUTPUT_NAME _view LIBRARY_OUTPUT_DIRECTORY ${BRACHIATE_PY_OUT})
  target_link_libraries(brachiate_python_view PRIVATE brachiate::view brachiate::core brachiate_warnings)
  add_dependencies(brachiate_python_view brachiate_python_package)
endif()

# Install (component python): the package with its extensions, stubs and py.typed. Under
# scikit-build-core (pip install .) the prefix is the wheel's platlib, so the package goes to
# brachiate/; cmake --install puts it under BRACHIATE_INSTALL_PYTHONDIR and adds bin/brachiate.
if(SKBUILD)
  set(BRACHIATE_PY_DEST brachiate)
else()
  set(BRACHIATE_INSTALL_PYTHONDIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
      CACHE PATH "Where cmake --install puts the brachiate Python package (relative to the prefix)")
  set(BRACHIATE_PY_DEST ${BRACHIATE_INSTALL_PYTHONDIR}/brachiate)
endif()
install(TARGETS brachiate_python LIBRARY DESTINATION ${BRACHIATE_PY_DEST} COMPONENT python)
install(FILES ${BRACHIATE_PY_SOURCES} DESTINATION ${BRACHIATE_PY_DEST} COMPONENT python)
if(BRACHIATE_BUILD_VIEW)
  install(TARGETS brachiate_python_view LIBRARY DESTINATION ${BRACHIATE_PY_DEST} COMPONENT python)
endif()
if(NOT SKBUILD)
  # The command line, for an installed prefix: the interpreter the package was built for, the
  # package found relative to the script (the prefix may move).
  file(RELATIVE_PATH BRACHIATE_BIN_TO_PY /${CMAKE_INSTALL_BINDIR} /${BRACHIATE_INSTALL_PYTHONDIR})
  configure_file(brachiate.in ${PROJECT_BINARY_DIR}/install/brachiate @ONLY)
  install(PROGRAMS ${PROJECT_BINARY_DIR}/install/brachiate DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT python)
endif()

# What pip install . builds (pyproject.toml's build.targets): the extensions the package needs.
add_custom_target(brachiate_wheel DEPENDS brachiate_python)
if(BRACHIATE_BUILD_VIEW)
  add_dependencies(brachiate_wheel brachiate_python_view)
endif()
