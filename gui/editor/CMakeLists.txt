find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Concurrent Test)
find_package(VTK 9.1 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore InteractionStyle CommonCore
  ChartsCore ViewsContext2D RenderingContextOpenGL2 CommonDataModel)
set(CMAKE_AUTOMOC ON)
# The Python console embeds the interpreter of the project's environment.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Embed)
find_package(pybind11 CONFIG REQUIRED)
execute_process(COMMAND ${Python_EXECUTABLE} -c "import site; print(site.getsitepackages()[0])"
                OUTPUT_VARIABLE BRACHIATE_SITE_PACKAGES OUTPUT_STRIP_TRAILING_WHITESPACE)

# The editor as a library, so the GUI tests drive the same widgets the application shows.
add_library(brachiate_editor_lib STATIC
  src/document.cpp
  src/viewport.cpp
  src/main_window.cpp
  src/menus.cpp
  src/export.cpp
  src/swings_dock.cpp
  src/handhold_dock.cpp
  src/parameters_dock.cpp
  src/timeline_dock.cpp
  src/python_console.cpp
  src/plots.cpp
  src/recovery.cpp
  src/messages_dock.cpp
  src/startup.cpp
  src/interrupt.cpp
  src/branch_holds.cpp
)
target_include_directories(brachiate_editor_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src PRIVATE ${PROJECT_SOURCE_DIR}/python/src)
target_link_libraries(brachiate_editor_lib PUBLIC brachiate::view brachiate::core Qt5::Widgets Qt5::Concurrent ${VTK_LIBRARIES}
                      PRIVATE brachiate_warnings)
target_compile_options(brachiate_editor_lib PRIVATE -Wno-conversion -Wno-shadow)
target_link_libraries(brachiate_editor_lib PUBLIC pybind11::embed)
target_compile_definitions(brachiate_editor_lib PRIVATE BRACHIATE_VERSION="${PROJECT_VERSION}" BRACHIATE_PYTHON_DIR="${PROJECT_BINARY_DIR}/python"
                           BRACHIATE_INSTALLED_PYTHON_DIR="lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
                           BRACHIATE_SITE_PACKAGES="${BRACHIATE_SITE_PACKAGES}")
vtk_module_autoinit(TARGETS brachiate_editor_lib MODULES ${VTK_LIBRARIES})

add_executable(brachiate-editor src/main.cpp)
target_link_libraries(brachiate-editor PRIVATE brachiate_editor_lib)
target_compile_definitions(brachiate-editor PRIVATE BRACHIATE_VERSION="${PROJECT_VERSION}")
