add_library(pileplan_cli STATIC cli_main.cpp cli_util.cpp)
target_link_libraries(pileplan_cli PUBLIC pileplan::grounding CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)
pileplan_target_options(pileplan_cli)

add_executable(pileplan
  main.cpp
  cmd_support.cpp
  cmd_eval.cpp
  cmd_ik.cpp
  cmd_monitor.cpp
  cmd_correct.cpp
  cmd_plan.cpp
  cmd_validate.cpp
  cmd_render.cpp
  cmd_sim.cpp
  cmd_sim_run.cpp
  cmd_sim_bench.cpp
  worker_pool.cpp
  cmd_draw.cpp
  cmd_view.cpp
)
target_link_libraries(pileplan PRIVATE pileplan_cli pileplan::grounding pileplan::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(pileplan PRIVATE pileplan::drawing)
target_link_libraries(pileplan PRIVATE pileplan::simulation)
pileplan_target_options(pileplan)

# `pileplan perceive` runs this program (beside pileplan): only it links PCL.
add_executable(pileplan-perceive perceive_main.cpp cmd_perceive.cpp cmd_draw.cpp)
target_link_libraries(pileplan-perceive PRIVATE pileplan_cli pileplan::perception pileplan::drawing pileplan::grounding CLI11::CLI11)
target_sources(pileplan-perceive PRIVATE cmd_view.cpp)  # `view --cloud` runs here
pileplan_target_options(pileplan-perceive)

install(TARGETS pileplan pileplan-perceive EXPORT pileplanTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
