# The bad-input catalogue (cases.txt): the pileplan program on malformed files.
pileplan_add_gtest(bad_inputs_test SOURCES bad_inputs_test.cpp LIBS)
add_dependencies(bad_inputs_test pileplan)
