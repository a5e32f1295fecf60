# Debian's VTK config needs MPI found first (it was built with it).
find_package(MPI QUIET)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonTransforms FiltersCore FiltersSources FiltersGeneral
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation IOImage InteractionStyle)

add_library(brachiate_view
  src/hold_sway.cpp
  src/image.cpp
  src/scene_view.cpp
  src/video.cpp
)
add_library(brachiate::view ALIAS brachiate_view)
target_include_directories(brachiate_view PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# The core's atomic file writer (a private header): renders replace a file only once complete.
target_include_directories(brachiate_view PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/src>)
target_link_libraries(brachiate_view PUBLIC brachiate::core PRIVATE ${VTK_LIBRARIES} $<BUILD_INTERFACE:brachiate_warnings>)
vtk_module_autoinit(TARGETS brachiate_view MODULES ${VTK_LIBRARIES})

# Installed as brachiate::view. A static brachiate_view carries its VTK libraries into the link of
# whoever uses it, so brachiateConfig.cmake finds the same VTK components (named here).
set_target_properties(brachiate_view PROPERTIES EXPORT_NAME view)
string(REPLACE "VTK::" "" BRACHIATE_VIEW_VTK_COMPONENTS "${VTK_LIBRARIES}")
set_property(GLOBAL PROPERTY BRACHIATE_VIEW_VTK_COMPONENTS "${BRACHIATE_VIEW_VTK_COMPONENTS}")
install(TARGETS brachiate_view EXPORT brachiate_view_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT development)
install(DIRECTORY include/brachiate DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(EXPORT brachiate_view_targets NAMESPACE brachiate:: FILE brachiateViewTargets.cmake
        DESTINATION ${BRACHIATE_INSTALL_CMAKEDIR} COMPONENT development)
