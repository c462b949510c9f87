pileplan_add_gtest(grounding_tests
  SOURCES scene_test.cpp
  LIBS pileplan::grounding)
