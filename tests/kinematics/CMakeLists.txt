pileplan_add_gtest(kinematics_tests
  SOURCES robot_model_test.cpp robot_clearance_test.cpp bimanual_ik_test.cpp ik_cli_test.cpp
  LIBS pileplan::grounding ${CMAKE_DL_LIBS})
# The CLI tests run the pileplan program.
add_dependencies(kinematics_tests pileplan)
