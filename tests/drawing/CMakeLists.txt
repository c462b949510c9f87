# Scene pictures (pileplan::drawing). The tests decode the PNGs with Cairo to read pixels.
pileplan_add_gtest(drawing_tests
  SOURCES scene_drawing_test.cpp drawing_camera_test.cpp draw_cli_test.cpp storyboard_test.cpp
  LIBS pileplan::drawing pileplan::grounding PkgConfig::CAIRO)
add_dependencies(drawing_tests pileplan)
