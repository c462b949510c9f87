# The bad-input catalogue (cases.txt): the pileplan program on malformed files.
pileplan_add_gtest(bad_inputs_test SOURCES bad_inputs_test.cpp LIBS)
add_dependencies(bad_inputs_test pileplan)
# One CTest test per case: rebuild (and so rediscover the cases) when the manifest changes.
set_source_files_properties(bad_inputs_test.cpp PROPERTIES
  OBJECT_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt)
