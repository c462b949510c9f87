include(GoogleTest)

# The whole IPC collection (526 problems) ships as one small archive (tests/data/README.md);
# the tests that read every problem find it unpacked here.
set(PILEPLAN_IPC_ARCHIVE ${PROJECT_SOURCE_DIR}/tests/data/pddl/ipc-all.tar.xz)
set(PILEPLAN_IPC_ALL_DIR ${CMAKE_CURRENT_BINARY_DIR}/data/ipc-all)
file(REMOVE_RECURSE ${PILEPLAN_IPC_ALL_DIR})
file(ARCHIVE_EXTRACT INPUT ${PILEPLAN_IPC_ARCHIVE} DESTINATION ${PILEPLAN_IPC_ALL_DIR})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PILEPLAN_IPC_ARCHIVE})

# pileplan_add_gtest(NAME SOURCES... LIBS libs...): one GoogleTest binary, its tests registered
# with CTest one by one. Tests run in the source tree so that examples/ and tests/data resolve.
function(pileplan_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PILEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PILEPLAN_IPC_ALL_DIR="${PILEPLAN_IPC_ALL_DIR}/ipc"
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
add_subdirectory(drawing)
add_subdirectory(simulation)

# A clone stands alone: no project file outside docs/ names the development folder beside it.
add_test(NAME ProjectStandsAlone COMMAND bash ${PROJECT_SOURCE_DIR}/tests/standalone_check.sh)
