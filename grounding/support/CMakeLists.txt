# Support from static equilibrium: contact patches, the equilibrium LP (COIN-OR CLP, which has
# only pkg-config; its headers stay in these .cpp files) and the removal test.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET GLOBAL clp)

target_sources(pileplan_grounding PRIVATE
  convex_solid.cpp
  contact_patches.cpp
  static_equilibrium.cpp
  equilibrium_support.cpp
  support_deadlocks.cpp
)
target_link_libraries(pileplan_grounding PRIVATE PkgConfig::CLP)
