// Fuzz target: the PDDL domain and problem parsers, normalisation and instantiation.
// Input: a domain, a line "%%%%", a problem. Without a separator the input is a domain only.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "pileplan/error.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pileplan::planner;
  const auto parts = pileplan::fuzz::split_parts(data, size, 2);
  try {
    const Domain domain = parse_domain(parts[0], "domain.pddl");
    if (parts.size() < 2) return 0;
    const Problem problem = parse_problem(parts[1], "problem.pddl", domain);
    // Instantiation is exponential in the action arity; the limits keep every input short
    // (and check that instantiation honours them: a run past them is a libFuzzer timeout or
    // out-of-memory report).
    InstantiateLimits limits;
    limits.time_limit_seconds = 0.05;
    limits.memory_limit_bytes = std::size_t{32} << 20;
    (void)instantiate(domain, problem, nullptr, limits);
  } catch (const pileplan::Error&) {
    // Rejected input: the expected outcome for most fuzz inputs.
  } catch (const LimitReached&) {
    // A valid task too large for the limits.
  }
  return 0;
}
