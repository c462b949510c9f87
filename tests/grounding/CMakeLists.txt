pileplan_add_gtest(grounding_tests
  SOURCES scene_test.cpp support_analysis_test.cpp support_graph_test.cpp support_cli_test.cpp
          fall_detection_test.cpp graph_correction_test.cpp example_scenes_test.cpp
          monitor_cli_test.cpp safe_manipulation_test.cpp pile_domain_test.cpp safe_plan_test.cpp
          determinism_test.cpp equilibrium_test.cpp robot_placement_test.cpp
          robot_stands_test.cpp plan_step_mapping_test.cpp
  LIBS pileplan::grounding)
target_link_libraries(grounding_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(grounding_tests pileplan)
