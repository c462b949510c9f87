# The grounding library: scene model, support analysis, kinematics, perception.
add_library(pileplan_grounding
  json_util.cpp
  scene.cpp
  contacts.cpp
  separating_plane.cpp
  support_polygon.cpp
  support_graph.cpp
  support_analysis.cpp
  support_graph_io.cpp
  evaluation.cpp
  fall_detection.cpp
  graph_correction.cpp
  safe_manipulation.cpp
  pile_plugin.cpp
  robot_placement.cpp
  robot_stands.cpp
  scene_planning.cpp
  depth_camera.cpp
  pcd_io.cpp
)
add_library(pileplan::grounding ALIAS pileplan_grounding)
set_target_properties(pileplan_grounding PROPERTIES EXPORT_NAME grounding)
target_include_directories(pileplan_grounding PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pileplan_grounding
  PUBLIC pileplan::planner Eigen3::Eigen
  PRIVATE fcl CGAL::CGAL Boost::graph nlohmann_json::nlohmann_json)
pileplan_target_options(pileplan_grounding)
install(TARGETS pileplan_grounding EXPORT pileplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
add_subdirectory(kinematics)
add_subdirectory(support)
add_subdirectory(perception)
add_subdirectory(simulation)
add_subdirectory(drawing)
