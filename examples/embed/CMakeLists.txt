# Embedding pileplan in another program: two small programs built against the installed package.
#   cmake --install build --prefix /path/to/install
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/path/to/install
#   cmake --build build-embed
#   build-embed/plan_pddl domain.pddl problem.pddl     (pileplan::planner)
#   build-embed/support_graph scene.json               (pileplan::grounding)
cmake_minimum_required(VERSION 3.25)
project(pileplan_embed_example LANGUAGES C CXX)

find_package(pileplan REQUIRED)

add_executable(plan_pddl main.cpp)
target_link_libraries(plan_pddl PRIVATE pileplan::planner)
target_compile_features(plan_pddl PRIVATE cxx_std_20)

add_executable(support_graph support_graph.cpp)
target_link_libraries(support_graph PRIVATE pileplan::grounding)
target_compile_features(support_graph PRIVATE cxx_std_20)
