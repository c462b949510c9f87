pileplan_add_gtest(perception_tests
  SOURCES depth_camera_test.cpp pcd_io_test.cpp render_cli_test.cpp
  LIBS pileplan::grounding)
add_dependencies(perception_tests pileplan)
