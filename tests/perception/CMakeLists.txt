pileplan_add_gtest(perception_tests
  SOURCES depth_camera_test.cpp pcd_io_test.cpp render_cli_test.cpp
  LIBS pileplan::grounding)
add_dependencies(perception_tests pileplan)

# The PCL pipeline (pileplan::perception): loading, registration, table, segmentation, fitting.
pileplan_add_gtest(perception_pcl_tests
  SOURCES point_cloud_io_test.cpp view_registration_test.cpp table_plane_test.cpp
          segmentation_test.cpp mosd_segmentation_test.cpp shape_fitting_test.cpp
          perception_test.cpp perceive_cli_test.cpp
  LIBS pileplan::perception pileplan::grounding)
add_dependencies(perception_pcl_tests pileplan)
