# Scene pictures (pileplan::drawing). The tests decode the PNGs with Cairo to read pixels.
pileplan_add_gtest(drawing_tests
  SOURCES scene_drawing_test.cpp drawing_camera_test.cpp draw_cli_test.cpp storyboard_test.cpp
    support_picture_test.cpp
  LIBS pileplan::drawing pileplan::grounding PkgConfig::CAIRO)
add_dependencies(drawing_tests pileplan)
# The viewer (pileplan view): the page's data, the CLI, and the page in headless Chromium (skipped
# without it). `view --cloud` runs in pileplan-perceive.
target_sources(drawing_tests PRIVATE scene_viewer_test.cpp view_cli_test.cpp)
target_link_libraries(drawing_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(drawing_tests pileplan-perceive)
