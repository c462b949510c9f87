// Two fixed costs of every Ipopt iteration in Debian's Ipopt 3.11 with MUMPS 5.5, neither of
// which changes a result; together they were over half of scene-planning time (perf on a
// 15-object clearing plan). pileplan defines the functions that cost it, and the libraries'
// calls bind to these definitions (they go through their PLTs), for every use of Ipopt and
// MUMPS in the process. docs/kinematics.md, "Ipopt's fixed costs".
//
// 1. Timers (CMake option PILEPLAN_IPOPT_WALL_TIMERS): Ipopt 3.11 times every phase of every
//    iteration (TimedTask, always on; 3.14 added the timing_statistics option), each timer with
//    two getrusage system calls, 22 % of the time on this virtual machine. Here CPU time reads
//    the monotonic clock (no system call) and system time is 0: Ipopt's reported CPU times are
//    wall-clock times and its max_cpu_time option limits wall-clock time.
// 2. MUMPS' save sizes (CMake option PILEPLAN_MUMPS_NO_SAVE_SIZES, only with MUMPS 5.5, whose
//    signature this is): at the end of every call MUMPS 5.5 works out how large a file saving
//    the instance would be (JOB=7, which Ipopt never asks for), walking the whole structure
//    with string compares, 28 % of the time once the timers were gone. Here the sizes are 0:
//    MUMPS then reports 0 in RINFO(7:8), RINFOG(17:18) and KEEP8(55:58).
#include <chrono>
#include <cstdint>

#ifdef PILEPLAN_IPOPT_WALL_TIMERS
#include <coin/IpUtils.hpp>

namespace Ipopt {

__attribute__((visibility("default"))) Number CpuTime() {
  return std::chrono::duration<Number>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

__attribute__((visibility("default"))) Number SysTime() {
  return 0.0;
}

}  // namespace Ipopt
#endif

#ifdef PILEPLAN_MUMPS_NO_SAVE_SIZES
// SUBROUTINE DMUMPS_COMPUTE_MEMORY_SAVE(id, TOTAL_FILE_SIZE, TOTAL_STRUC_SIZE) of module
// DMUMPS_SAVE_RESTORE: TYPE(DMUMPS_STRUC) id, INTEGER(8) sizes, all by reference.
extern "C" __attribute__((visibility("default"))) void
__dmumps_save_restore_MOD_dmumps_compute_memory_save(void* /*id*/, std::int64_t* file_size,
                                                     std::int64_t* struc_size) {
  *file_size = 0;
  *struc_size = 0;
}
#endif

namespace pileplan::grounding {

// Referenced by the IK solver, so that linking the solver from the static library links this
// file too (nothing else refers to it: the libraries' references are bound at load time).
bool ipopt_wall_timers() {
#ifdef PILEPLAN_IPOPT_WALL_TIMERS
  return true;
#else
  return false;
#endif
}

bool mumps_save_sizes_skipped() {
#ifdef PILEPLAN_MUMPS_NO_SAVE_SIZES
  return true;
#else
  return false;
#endif
}

}  // namespace pileplan::grounding
