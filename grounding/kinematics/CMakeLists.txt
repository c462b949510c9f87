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
  ipopt_overheads.cpp
  mumps_lock.cpp
)
target_link_libraries(pileplan_grounding PRIVATE
  urdfdom::urdfdom_model PkgConfig::IPOPT ${CMAKE_DL_LIBS})
# Two fixed costs of every Ipopt iteration that change no result (ipopt_overheads.cpp says
# which and why): Ipopt's getrusage timers, and MUMPS 5.5's save-size walk after every call.
option(PILEPLAN_IPOPT_WALL_TIMERS "Ipopt's CPU timers read the wall clock (no system calls)" ON)
set(pileplan_overheads "")
if(PILEPLAN_IPOPT_WALL_TIMERS)
  list(APPEND pileplan_overheads PILEPLAN_IPOPT_WALL_TIMERS)
endif()
# Only for the MUMPS version whose internal routine ipopt_overheads.cpp replaces.
find_file(PILEPLAN_DMUMPS_C_H dmumps_c.h PATHS /usr/include NO_CACHE)
set(pileplan_mumps_version "")
if(PILEPLAN_DMUMPS_C_H)
  file(STRINGS "${PILEPLAN_DMUMPS_C_H}" pileplan_mumps_version
    REGEX "#define MUMPS_VERSION \"[0-9.]+\"")
  string(REGEX REPLACE ".*\"([0-9.]+)\".*" "\\1" pileplan_mumps_version
    "${pileplan_mumps_version}")
endif()
if(pileplan_mumps_version MATCHES "^5\\.5\\.")
  set(pileplan_mumps_5_5 ON)
else()
  set(pileplan_mumps_5_5 OFF)
endif()
option(PILEPLAN_MUMPS_NO_SAVE_SIZES
  "MUMPS 5.5 skips sizing a save file after every call" ${pileplan_mumps_5_5})
if(PILEPLAN_MUMPS_NO_SAVE_SIZES)
  if(NOT pileplan_mumps_5_5)
    message(FATAL_ERROR "PILEPLAN_MUMPS_NO_SAVE_SIZES needs MUMPS 5.5 (found "
      "'${pileplan_mumps_version}'); configure with -DPILEPLAN_MUMPS_NO_SAVE_SIZES=OFF")
  endif()
  list(APPEND pileplan_overheads PILEPLAN_MUMPS_NO_SAVE_SIZES)
endif()
message(STATUS "pileplan: MUMPS ${pileplan_mumps_version}; Ipopt overheads removed: "
  "${pileplan_overheads}")
set_source_files_properties(ipopt_overheads.cpp TARGET_DIRECTORY pileplan_grounding
  PROPERTIES COMPILE_DEFINITIONS "${pileplan_overheads}")
# Ipopt's calls into MUMPS behind one lock (mumps_lock.cpp), so that IK solvers can run on
# several threads. Off: no dmumps_c of pileplan's (e.g. where MUMPS is linked statically), and
# the IK checks stay on one thread.
option(PILEPLAN_MUMPS_LOCK "Ipopt's calls into MUMPS take a process-wide lock (IK in parallel)" ON)
if(PILEPLAN_MUMPS_LOCK)
  set_source_files_properties(mumps_lock.cpp TARGET_DIRECTORY pileplan_grounding
    PROPERTIES COMPILE_DEFINITIONS PILEPLAN_MUMPS_LOCK)
endif()
