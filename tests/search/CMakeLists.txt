pileplan_add_gtest(search_tests
  SOURCES heuristic_test.cpp landmark_test.cpp search_test.cpp config_test.cpp ipc_test.cpp
  LIBS pileplan::planner)
# The heuristic and engine tests read the planner's internal headers.
target_include_directories(search_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner)

# The `pileplan plan` command, run as a program.
pileplan_add_gtest(plan_cli_tests
  SOURCES plan_cli_test.cpp
  LIBS pileplan::planner)
add_dependencies(plan_cli_tests pileplan)
