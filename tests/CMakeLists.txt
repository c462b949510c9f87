include(GoogleTest)

# pileplan_add_gtest(NAME SOURCES... LIBS libs...): one GoogleTest binary, its tests registered
# with CTest one by one. Tests run in the source tree so that examples/ and ../shared resolve.
function(pileplan_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PILEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PILEPLAN_BINARY="$<TARGET_FILE:pileplan>")
  pileplan_target_options(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(grounding)
add_subdirectory(kinematics)
add_subdirectory(search)
add_subdirectory(pddl)
add_subdirectory(plugin)
add_subdirectory(fuzz)
add_subdirectory(bad_inputs)
add_subdirectory(perception)
