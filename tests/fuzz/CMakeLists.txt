# Fuzz targets. Each target source defines LLVMFuzzerTestOneInput and is built twice:
#  - always: fuzz_<name>_replay, linked with replay_main.cpp (no fuzzing engine), which CTest runs
#    on the seed inputs under corpus/<name>/ and the regression inputs under regressions/<name>/;
#  - with -DPILEPLAN_FUZZ=ON (clang): fuzz_<name>, a libFuzzer binary with ASan+UBSan
#    (scripts/fuzz.sh builds and runs it; see docs/fuzzing.md).
set(PILEPLAN_FUZZ_TARGETS pddl scene plan support_graph force_trace point_cloud)
set(fuzz_libs_pddl pileplan::planner)
set(fuzz_libs_plan pileplan::planner)
set(fuzz_libs_scene pileplan::grounding)
set(fuzz_libs_support_graph pileplan::grounding)
set(fuzz_libs_force_trace pileplan::grounding)
set(fuzz_libs_point_cloud pileplan::perception)

foreach(name IN LISTS PILEPLAN_FUZZ_TARGETS)
  add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(fuzz_${name}_replay PRIVATE ${fuzz_libs_${name}})
  pileplan_target_options(fuzz_${name}_replay)
  add_test(NAME fuzz_replay_${name}
    COMMAND fuzz_${name}_replay tests/fuzz/corpus/${name} tests/fuzz/regressions/${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 60 LABELS fuzz)

  if(PILEPLAN_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs_${name}})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    pileplan_target_options(fuzz_${name})
  endif()
endforeach()

if(PILEPLAN_FUZZ)
  add_custom_target(fuzz_targets)
  foreach(name IN LISTS PILEPLAN_FUZZ_TARGETS)
    add_dependencies(fuzz_targets fuzz_${name})
  endforeach()
endif()
