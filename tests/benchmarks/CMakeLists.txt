# Google Benchmark programs (not tests): run them by hand, see README "Measured figures".
add_executable(support_bench support_bench.cpp)
target_link_libraries(support_bench PRIVATE pileplan::grounding benchmark::benchmark)
target_compile_definitions(support_bench PRIVATE PILEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pileplan_target_options(support_bench)

# Clearing plans of a 15-object pile end to end (support analysis, IK checks, search).
add_executable(scene_planning_bench scene_planning_bench.cpp)
target_link_libraries(scene_planning_bench PRIVATE pileplan::grounding benchmark::benchmark)
target_compile_definitions(scene_planning_bench PRIVATE PILEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pileplan_target_options(scene_planning_bench)

# Bimanual IK against KDL's ChainIkSolverPos_NR_JL per arm (orocos_kdl is linked here only).
find_package(orocos_kdl REQUIRED)
add_executable(ik_benchmark ik_benchmark.cpp)
target_include_directories(ik_benchmark SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(ik_benchmark PRIVATE pileplan::grounding benchmark::benchmark
  ${orocos_kdl_LIBRARIES})
target_compile_definitions(ik_benchmark PRIVATE PILEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pileplan_target_options(ik_benchmark)

# Perception: a 640×480 cloud to a scene, with per-stage times as counters.
add_executable(perception_bench perception_bench.cpp)
target_link_libraries(perception_bench PRIVATE pileplan::perception pileplan::grounding
  benchmark::benchmark)
target_compile_definitions(perception_bench PRIVATE PILEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pileplan_target_options(perception_bench)

# The physics simulation (Bullet): solver settings against stability, removal truth, piles.
add_executable(simulation_bench simulation_bench.cpp)
target_link_libraries(simulation_bench PRIVATE pileplan::simulation benchmark::benchmark)
target_compile_definitions(simulation_bench PRIVATE PILEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pileplan_target_options(simulation_bench)

# The planner's per-state costs on large IPC tasks (h_FF, the successor generator); it reads
# the planner's private search headers.
add_executable(heuristic_bench heuristic_bench.cpp)
target_include_directories(heuristic_bench PRIVATE ${PROJECT_SOURCE_DIR}/planner)
target_link_libraries(heuristic_bench PRIVATE pileplan::planner benchmark::benchmark)
target_compile_definitions(heuristic_bench PRIVATE
  PILEPLAN_IPC_ALL_DIR="${PROJECT_BINARY_DIR}/tests/data/ipc-all/ipc"
  PILEPLAN_IPC_DIR="${PROJECT_SOURCE_DIR}/tests/data/pddl/ipc")
pileplan_target_options(heuristic_bench)
