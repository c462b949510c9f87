# The planner library: PDDL front end, ground task, search. No geometry library here.
add_library(pileplan_planner
  error.cpp
  task.cpp
  safe_variants.cpp
  deferred_checks.cpp
  plugin_task.cpp
  ground_validate.cpp
  planner.cpp
  plan_writer.cpp
  search_config.cpp
  search/state_registry.cpp
  search/search_task.cpp
  search/successor_generator.cpp
  search/relaxation_heuristic.cpp
  search/unreachable_goals.cpp
  search/ff_heuristic.cpp
  search/lmcut_heuristic.cpp
  search/landmark_graph.cpp
  search/landmark_rhw.cpp
  search/landmark_count_heuristic.cpp
  search/blind_heuristic.cpp
  search/heuristic_factory.cpp
  search/search_engine.cpp
  search/eager_search.cpp
  search/lazy_search.cpp
  sexpr.cpp
  pddl_parser.cpp
  pddl_ast.cpp
  normalise.cpp
  instantiate.cpp
  validate.cpp
)
add_library(pileplan::planner ALIAS pileplan_planner)
set_target_properties(pileplan_planner PROPERTIES EXPORT_NAME planner)
target_include_directories(pileplan_planner PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pileplan_planner PUBLIC cxx_std_20)
pileplan_target_options(pileplan_planner)
install(TARGETS pileplan_planner EXPORT pileplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
