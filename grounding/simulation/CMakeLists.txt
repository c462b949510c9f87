# The physics simulation (Bullet): the world of a scene, rest checks, removal truth, piles. Its
# own library so that only what simulates links Bullet; Bullet's headers stay in these .cpp files.
# Debian's libbullet-dev has a float and a double build; pkg-config `bullet` is the float one.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET GLOBAL bullet>=3.24)

add_library(pileplan_simulation
  displacement.cpp
  physics_world.cpp
  rest_check.cpp
  removal_truth.cpp
  pile_motifs.cpp
  pile_generator.cpp
  reach_check.cpp
  way_out.cpp
  plan_execution.cpp
  closed_loop.cpp
  closed_loop_report.cpp
  fall_explanation.cpp
)
add_library(pileplan::simulation ALIAS pileplan_simulation)
set_target_properties(pileplan_simulation PROPERTIES EXPORT_NAME simulation)
target_include_directories(pileplan_simulation PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pileplan_simulation
  PUBLIC pileplan::grounding Eigen3::Eigen
  PRIVATE PkgConfig::BULLET nlohmann_json::nlohmann_json)
pileplan_target_options(pileplan_simulation)
install(TARGETS pileplan_simulation EXPORT pileplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
