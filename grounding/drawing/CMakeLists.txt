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
  picture_output.cpp
  file_output.cpp
  support_edges.cpp
  step_title.cpp
  storyboard.cpp
  plan_storyboard.cpp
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

# The interactive viewer (scene_viewer.cpp): its page inlines three.js (third_party/three) and
# the page script, embedded into the library at build time so that nothing is read at run time.
set(PILEPLAN_VIEWER_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
set(PILEPLAN_VIEWER_JS
  ${PROJECT_SOURCE_DIR}/third_party/three/three.module.min.js
  ${PROJECT_SOURCE_DIR}/third_party/three/OrbitControls.js
  ${CMAKE_CURRENT_SOURCE_DIR}/scene_viewer.js)
add_custom_command(OUTPUT ${PILEPLAN_VIEWER_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${PILEPLAN_VIEWER_ASSETS}
    -DNAMES=kThreeModule|kOrbitControls|kViewerScript
    "-DFILES=${PROJECT_SOURCE_DIR}/third_party/three/three.module.min.js|${PROJECT_SOURCE_DIR}/third_party/three/OrbitControls.js|${CMAKE_CURRENT_SOURCE_DIR}/scene_viewer.js"
    -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${PILEPLAN_VIEWER_JS} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the viewer's JavaScript (three.js)"
  VERBATIM)
target_sources(pileplan_drawing PRIVATE scene_viewer.cpp ${PILEPLAN_VIEWER_ASSETS})
target_link_libraries(pileplan_drawing PRIVATE nlohmann_json::nlohmann_json)
