# Pictures of scenes (Cairo), as their own library so that only what draws links Cairo. Cairo's
# headers stay in these .cpp files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)

add_library(pileplan_drawing
  drawing_camera.cpp
  shape_mesh.cpp
  polygon2d.cpp
  projected_scene.cpp
  depth_order.cpp
  label_placement.cpp
  colours.cpp
  scene_painter.cpp
  png_output.cpp
  step_title.cpp
  storyboard.cpp
)
add_library(pileplan::drawing ALIAS pileplan_drawing)
set_target_properties(pileplan_drawing PROPERTIES EXPORT_NAME drawing)
target_include_directories(pileplan_drawing PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pileplan_drawing
  PUBLIC pileplan::grounding Eigen3::Eigen
  PRIVATE PkgConfig::CAIRO)
pileplan_target_options(pileplan_drawing)
install(TARGETS pileplan_drawing EXPORT pileplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
