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
)
target_link_libraries(pileplan_grounding PRIVATE
  urdfdom::urdfdom_model PkgConfig::IPOPT)
