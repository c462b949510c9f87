pileplan_add_gtest(simulation_tests
  SOURCES physics_world_test.cpp stability_test.cpp removal_truth_test.cpp
          pile_generator_test.cpp sim_cli_test.cpp
          plan_execution_test.cpp closed_loop_test.cpp sim_run_cli_test.cpp
          fall_explanation_test.cpp
          way_out_test.cpp
  LIBS pileplan::simulation pileplan::grounding)
target_link_libraries(simulation_tests PRIVATE nlohmann_json::nlohmann_json)
# The CLI tests run the pileplan program.
add_dependencies(simulation_tests pileplan)
