pileplan_add_gtest(pddl_tests
  SOURCES parser_test.cpp instantiate_test.cpp validate_test.cpp
  LIBS pileplan::planner)
# The command-line test needs the program; kept apart so that the library tests build alone.
pileplan_add_gtest(pddl_cli_tests
  SOURCES validate_cli_test.cpp
  LIBS pileplan::planner)
add_dependencies(pddl_cli_tests pileplan)
