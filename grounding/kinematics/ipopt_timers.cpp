// Ipopt 3.11 times every phase of every iteration (TimedTask, always on; the timing_statistics
// option that turns it off came with 3.14), and each timer reads the process's CPU and system
// time with two getrusage system calls. On a virtual machine those calls were a quarter of
// all planning time (perf on a 15-object clearing plan: 22 % in getrusage). pileplan defines
// the two functions Ipopt's timers call, and Ipopt's calls bind to them (they go through its
// PLT): CPU time reads the monotonic clock (no system call) and system time is 0. Ipopt's
// reported CPU times are then wall-clock times and its max_cpu_time option limits wall-clock
// time, for every Ipopt use in the process. Configure with -DPILEPLAN_IPOPT_WALL_TIMERS=OFF to
// keep Ipopt's own. docs/kinematics.md, "Ipopt's timers".
#include <chrono>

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

namespace pileplan::grounding {

// Referenced by the IK solver, so that linking the solver from the static library links this
// file too (nothing else refers to it: Ipopt's references are resolved at load time).
bool ipopt_wall_timers() {
#ifdef PILEPLAN_IPOPT_WALL_TIMERS
  return true;
#else
  return false;
#endif
}

}  // namespace pileplan::grounding
