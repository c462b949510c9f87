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
    // Keep runs short: instantiation is exponential in the action arity. Known finding 7 of
    // docs/fuzzing.md: it also ignores every limit, so tasks with more than 10^8 bindings of one
    // action are not instantiated (tests/fuzz/findings/pddl/ holds such inputs).
    if (problem.objects.size() > 40) return 0;
    for (const Action& a : domain.actions) {
      double bindings = 1;
      for (int i = 0; i < a.num_parameters; ++i)
        bindings *= static_cast<double>(problem.objects.size());
      if (bindings > 1e8) return 0;
    }
    (void)instantiate(domain, problem);
  } catch (const pileplan::Error&) {
    // Rejected input: the expected outcome for most fuzz inputs.
  }
  return 0;
}
