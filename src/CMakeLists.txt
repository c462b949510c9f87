add_executable(pileplan
  main.cpp


)
target_link_libraries(pileplan PRIVATE pileplan::grounding pileplan::planner CLI11::CLI11)
pileplan_target_options(pileplan)
install(TARGETS pileplan EXPORT pileplanTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
