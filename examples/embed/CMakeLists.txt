# Embedding the pileplan planner in another program: build against the installed package.
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/path/to/install
#   cmake --build build-embed && build-embed/plan_pddl domain.pddl problem.pddl
cmake_minimum_required(VERSION 3.25)
project(pileplan_embed_example LANGUAGES C CXX)

find_package(pileplan REQUIRED)

add_executable(plan_pddl main.cpp)
target_link_libraries(plan_pddl PRIVATE pileplan::planner)
target_compile_features(plan_pddl PRIVATE cxx_std_20)
