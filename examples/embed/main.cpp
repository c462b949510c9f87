// Plans a PDDL domain/problem pair through the pileplan planner library and prints the plan.
//   plan_pddl DOMAIN.pddl PROBLEM.pddl [SEARCH] [TIME_LIMIT_SECONDS]
#include <iostream>
#include <string>

#include "pileplan/error.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"

int main(int argc, char** argv) {
  namespace pp = pileplan::planner;
  if (argc < 3) {
    std::cerr << "usage: plan_pddl DOMAIN.pddl PROBLEM.pddl [SEARCH] [TIME_LIMIT_SECONDS]\n";
    return 2;
  }
  try {
    const pp::Domain domain = pp::load_domain(argv[1]);
    const pp::Problem problem = pp::load_problem(argv[2], domain);
    const pp::GroundTask task = pp::instantiate(domain, problem);

    pp::SearchOptions options;  // default: satisficing greedy search
    if (argc > 3) options.search = argv[3];
    if (argc > 4) options.time_limit_seconds = std::stod(argv[4]);
    const pp::PlanResult result = pp::plan(task, options);

    std::cerr << "search " << result.config << ": " << pp::to_string(result.status) << ", "
              << result.stats.expanded << " states expanded\n";
    if (result.status != pp::PlanStatus::kSolved) return pp::exit_code(result.status);
    std::cout << pp::format_ipc_plan(task, result.plan);
    return 0;
  } catch (const pileplan::Error& e) {
    std::cerr << e.what() << "\n";
    return 3;
  }
}
