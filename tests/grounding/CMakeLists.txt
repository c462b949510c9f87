pileplan_add_gtest(grounding_tests
  SOURCES scene_test.cpp support_analysis_test.cpp support_graph_test.cpp
  LIBS pileplan::grounding)
