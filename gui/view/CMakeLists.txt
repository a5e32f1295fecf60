# Debian's VTK config needs MPI found first (it was built with it).
find_package(MPI QUIET)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonTransforms FiltersCore FiltersSources FiltersGeneral
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation IOImage InteractionStyle)

add_library(brachiate_view
  src/image.cpp
  src/scene_view.cpp
  src/video.cpp
)
add_library(brachiate::view ALIAS brachiate_view)
target_include_directories(brachiate_view PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(brachiate_view PUBLIC brachiate::core PRIVATE ${VTK_LIBRARIES} brachiate_warnings)
vtk_module_autoinit(TARGETS brachiate_view MODULES ${VTK_LIBRARIES})
