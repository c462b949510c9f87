# Perception (point clouds to scenes) with PCL, as its own library so that users who embed only
# the planner and the geometric grounding do not link PCL. PCL headers stay in these .cpp files.
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters features search kdtree octree
             sample_consensus segmentation registration)
find_package(PNG REQUIRED)  # debug images

add_library(pileplan_perception
  point_cloud_io.cpp
  view_registration.cpp
  table_plane.cpp
  segmentation.cpp
  segmentation_score.cpp
  shape_fitting.cpp
  perception.cpp
  perception_debug.cpp
  png_writer.cpp
)
add_library(pileplan::perception ALIAS pileplan_perception)
set_target_properties(pileplan_perception PROPERTIES EXPORT_NAME perception)
target_include_directories(pileplan_perception PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# SYSTEM: PCL's and VTK's headers are not ours to keep warning-free.
target_include_directories(pileplan_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(pileplan_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(pileplan_perception
  PUBLIC pileplan::grounding Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES} PNG::PNG nlohmann_json::nlohmann_json)
pileplan_target_options(pileplan_perception)
install(TARGETS pileplan_perception EXPORT pileplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
