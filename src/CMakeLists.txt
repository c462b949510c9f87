# The planner-only part of the command line: pileplan links it and nothing geometric.
add_library(pileplan_cli_core STATIC cli_main.cpp output_file.cpp program_beside.cpp
  cmd_plan.cpp cmd_validate.cpp)
target_link_libraries(pileplan_cli_core PUBLIC pileplan::planner CLI11::CLI11 Eigen3::Eigen
  nlohmann_json::nlohmann_json)
pileplan_target_options(pileplan_cli_core)

add_library(pileplan_cli STATIC cli_util.cpp)
target_link_libraries(pileplan_cli PUBLIC pileplan_cli_core pileplan::grounding CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)
pileplan_target_options(pileplan_cli)

# pileplan: PDDL tasks by itself (a tiny task's start-up is a few shared libraries, not 50);
# every other command line runs pileplan-scene, beside it.
add_executable(pileplan main.cpp)
target_link_libraries(pileplan PRIVATE pileplan_cli_core)
pileplan_target_options(pileplan)

add_executable(pileplan-scene
  scene_main.cpp
  cmd_support.cpp
  cmd_eval.cpp
  cmd_ik.cpp
  cmd_monitor.cpp
  cmd_correct.cpp
  cmd_plan_scene.cpp
  cmd_render.cpp
  cmd_sim.cpp
  cmd_sim_run.cpp
  cmd_sim_bench.cpp
  worker_pool.cpp
  cmd_draw.cpp
  cmd_view.cpp
)
target_link_libraries(pileplan-scene PRIVATE pileplan_cli pileplan::grounding pileplan::planner CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(pileplan-scene PRIVATE pileplan::drawing)
target_link_libraries(pileplan-scene PRIVATE pileplan::simulation)
pileplan_target_options(pileplan-scene)

# `pileplan perceive` runs this program (beside pileplan): only it links PCL.
add_executable(pileplan-perceive perceive_main.cpp cmd_perceive.cpp cmd_draw.cpp)
target_link_libraries(pileplan-perceive PRIVATE pileplan_cli pileplan::perception pileplan::drawing pileplan::grounding CLI11::CLI11)
target_sources(pileplan-perceive PRIVATE cmd_view.cpp)  # `view --cloud` runs here
pileplan_target_options(pileplan-perceive)

# Building pileplan builds the programs it hands command lines to.
add_dependencies(pileplan pileplan-scene pileplan-perceive)

install(TARGETS pileplan pileplan-scene pileplan-perceive EXPORT pileplanTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
