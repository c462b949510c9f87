# Robot model (URDF via urdfdom), forward kinematics and bimanual IK (Ipopt). The urdfdom,
# console_bridge and Ipopt headers stay in these .cpp files; the public headers need Eigen only.
find_package(urdfdom REQUIRED GLOBAL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)

target_sources(pileplan_grounding PRIVATE
  robot_model.cpp
  stl_mesh.cpp
  oriented_box.cpp
  robot_clearance.cpp
  bimanual_config.cpp
  bimanual_ik.cpp
  ipopt_timers.cpp
)
# Ipopt's timers read the monotonic clock instead of getrusage (ipopt_timers.cpp says why).
option(PILEPLAN_IPOPT_WALL_TIMERS "Ipopt's CPU timers read the wall clock (no system calls)" ON)
if(PILEPLAN_IPOPT_WALL_TIMERS)
  set_source_files_properties(ipopt_timers.cpp TARGET_DIRECTORY pileplan_grounding
    PROPERTIES COMPILE_DEFINITIONS PILEPLAN_IPOPT_WALL_TIMERS)
endif()
target_link_libraries(pileplan_grounding PRIVATE
  urdfdom::urdfdom_model PkgConfig::IPOPT)
