// MUMPS is not thread-safe, even with one instance per thread (its Fortran modules keep an
// instance table and work arrays in module variables), and Ipopt 3.11 calls it without a lock
// (3.14 added one). pileplan defines MUMPS's C entry point, dmumps_c, which Ipopt calls
// through its PLT, as a wrapper that takes one process-wide lock around MUMPS's own: Ipopt's
// iterations, the IK residuals and the clearance queries of several solvers then run in
// parallel, their linear solves one at a time. docs/kinematics.md, "IK in parallel".
#include <cstddef>

#ifdef PILEPLAN_MUMPS_LOCK
#include <dlfcn.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace {

using DmumpsC = void (*)(void*);

std::mutex& mumps_mutex() {
  static std::mutex m;
  return m;
}

std::atomic<std::size_t>& locked_calls() {
  static std::atomic<std::size_t> n{0};
  return n;
}

DmumpsC mumps_own() {
  // The next dmumps_c after this object's: MUMPS's, in libdmumps_seq.
  static const DmumpsC own = reinterpret_cast<DmumpsC>(dlsym(RTLD_NEXT, "dmumps_c"));
  return own;
}

}  // namespace

// void dmumps_c(DMUMPS_STRUC_C*) of dmumps_c.h (not included: its declaration would clash).
extern "C" __attribute__((visibility("default"))) void dmumps_c(void* id) {
  const DmumpsC own = mumps_own();
  if (!own) {
    // Cannot happen where Ipopt links MUMPS dynamically; a static MUMPS clashes at link time.
    std::fputs("pileplan: MUMPS's dmumps_c not found behind pileplan's lock\n", stderr);
    std::abort();
  }
  const std::lock_guard<std::mutex> lock(mumps_mutex());
  locked_calls().fetch_add(1, std::memory_order_relaxed);
  own(id);
}

namespace pileplan::grounding {

std::size_t mumps_locked_calls() {
  return locked_calls().load(std::memory_order_relaxed);
}

bool mumps_lock_built() {
  return true;
}

}  // namespace pileplan::grounding

#else

namespace pileplan::grounding {

// Built with -DPILEPLAN_MUMPS_LOCK=OFF: no call takes a lock, and nothing runs Ipopt in
// parallel.
std::size_t mumps_locked_calls() {
  return 0;
}

bool mumps_lock_built() {
  return false;
}

}  // namespace pileplan::grounding

#endif
