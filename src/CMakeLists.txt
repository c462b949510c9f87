add_executable(pileplan
  main.cpp
  cli_util.cpp
  cmd_support.cpp
  cmd_eval.cpp
  cmd_ik.cpp
  cmd_monitor.cpp
  cmd_correct.cpp
  cmd_plan.cpp
  cmd_validate.cpp
  cmd_render.cpp
  cmd_perceive.cpp


)
target_link_libraries(pileplan PRIVATE pileplan::perception pileplan::grounding pileplan::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
pileplan_target_options(pileplan)
install(TARGETS pileplan EXPORT pileplanTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
