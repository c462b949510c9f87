// The time and memory budget of one instantiate() call (InstantiateLimits), shared by the
// instantiator and the normaliser: every enumeration loop ticks it, every stored structure is
// charged to it. Reaching a limit throws LimitReached.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "pileplan/planner/instantiate.h"

namespace pileplan::planner::detail {

class Budget {
 public:
  explicit Budget(const InstantiateLimits& limits)
      : limits_(limits), start_(std::chrono::steady_clock::now()) {
    check_time();
  }

  // One step of an enumeration loop. The clock is read every kTicksPerCheck steps: a step
  // costs at least a few nanoseconds, a clock read some 20, so the check adds under 1 %, and
  // the deadline is overshot by well under a millisecond.
  void tick() {
    if ((++ticks_ & (kTicksPerCheck - 1)) == 0) check_time();
  }

  // Memory that stays allocated until instantiate() returns.
  void charge(std::size_t bytes) {
    bytes_ += bytes;
    check(bytes_);
  }
  // Memory held only for a while on top of what is charged (a normal form being built, the
  // effects of one operator): checked, not added.
  void check_transient(std::size_t bytes) { check(bytes_ + bytes); }

  void check_time() const {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed >= limits_.time_limit_seconds) {
      // Three significant digits: a closed loop's last seconds read "0.000412 s", not "0.000000".
      std::ostringstream limit;
      limit.precision(3);
      limit << limits_.time_limit_seconds;
      throw LimitReached(PlanStatus::kTimeLimit,
                         "instantiation reached the time limit of " + limit.str() + " s");
    }
  }

  // The largest estimate checked so far: a memory limit of at least this lets the same
  // instantiation through, a smaller one stops it.
  std::size_t peak_bytes() const { return peak_; }

  // Approximate heap bytes of a std::vector of n elements of `elem` bytes held in a container:
  // the vector object, the allocation and its malloc header.
  static constexpr std::size_t vector_bytes(std::size_t n, std::size_t elem) {
    return 24 + 16 + n * elem;
  }

 private:
  static constexpr std::uint64_t kTicksPerCheck = 4096;

  void check(std::size_t estimate) {
    if (estimate > peak_) peak_ = estimate;
    if (limits_.memory_limit_bytes > 0 && estimate > limits_.memory_limit_bytes) memory_reached();
  }

  [[noreturn]] void memory_reached() const {
    throw LimitReached(PlanStatus::kMemoryLimit,
                       "instantiation reached the memory limit of " +
                           std::to_string(limits_.memory_limit_bytes / (1024 * 1024)) + " MB");
  }

  InstantiateLimits limits_;
  std::chrono::steady_clock::time_point start_;
  std::uint64_t ticks_ = 0;
  std::size_t bytes_ = 0;
  std::size_t peak_ = 0;
};

}  // namespace pileplan::planner::detail
