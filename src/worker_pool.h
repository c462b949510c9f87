// Jobs run in forked child processes, a few at a time: Debian's Ipopt solves with MUMPS, which
// is not thread-safe, so parallel IK needs processes. Each child writes its result as text to
// a pipe; results come back by job index, so what is printed does not depend on timing.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace pileplan::cli {

struct JobResult {
  std::string output;     // what the job emitted (up to its end, or until it was killed)
  bool finished = false;  // it returned normally
  bool killed = false;    // it ran past its deadline and was killed
  std::string error;      // why it did not finish (exception message, signal, deadline)
};

// Sends text from the child to the parent at once, so that it survives a kill.
using Emit = std::function<void(const std::string&)>;
using Job = std::function<void(int index, const Emit& emit)>;

// Runs job(i) for i in [0, n) in at most `jobs` children at once. A child that runs longer than
// `deadline_seconds` is killed. An exception in a job becomes JobResult::error. `done(finished,
// n)` is called in the parent after each job. The parent must have no threads of its own
// running (fork copies only the calling thread).
std::vector<JobResult> run_in_children(int n, int jobs, double deadline_seconds, const Job& job,
                                       const std::function<void(int, int)>& done = {});

}  // namespace pileplan::cli
