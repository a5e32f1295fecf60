find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Test)
find_package(VTK 9.1 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore InteractionStyle CommonCore)
set(CMAKE_AUTOMOC ON)

# The editor as a library, so the GUI tests drive the same widgets the application shows.
add_library(brachiate_editor_lib STATIC
  src/document.cpp
  src/viewport.cpp
  src/main_window.cpp
)
target_include_directories(brachiate_editor_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(brachiate_editor_lib PUBLIC brachiate::view brachiate::core Qt5::Widgets ${VTK_LIBRARIES}
                      PRIVATE brachiate_warnings)
target_compile_options(brachiate_editor_lib PRIVATE -Wno-conversion -Wno-shadow)
vtk_module_autoinit(TARGETS brachiate_editor_lib MODULES ${VTK_LIBRARIES})

add_executable(brachiate-editor src/main.cpp)
target_link_libraries(brachiate-editor PRIVATE brachiate_editor_lib)
