pileplan_add_gtest(plugin_tests
  SOURCES safe_variants_test.cpp deferred_checks_test.cpp step_ways_test.cpp
  LIBS pileplan::planner)
