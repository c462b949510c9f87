// pileplan validate: checks an IPC plan file against a PDDL domain and problem with the lifted
// semantics (independently of the instantiator).
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "pileplan/exit_codes.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/validate.h"

namespace pileplan::cli {

namespace {

struct ValidateOptions {
  std::string domain;
  std::string problem;
  std::string plan;
};

int run_validate(const ValidateOptions& o) {
  using namespace planner;
  const Domain d = load_domain(o.domain);
  const Problem p = load_problem(o.problem, d);
  const std::vector<PlanStep> plan = parse_plan(read_text_file(o.plan), o.plan);
  const ValidationResult r = validate_plan(d, p, plan);
  if (!r.valid) {
    std::cout << "plan invalid: " << r.message << "\n";
    return kExitPlanInvalid;
  }
  std::cout << "plan valid, cost " << r.cost << "\n";
  return kExitOk;
}

}  // namespace

void register_validate(CLI::App& app, CommandTable& table) {
  auto opts = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate", "check that a plan (IPC format) solves a PDDL problem; exit 4 if it does not");
  sub->add_option("domain", opts->domain, "PDDL domain file")->required();
  sub->add_option("problem", opts->problem, "PDDL problem file")->required();
  sub->add_option("plan", opts->plan, "plan file: one (action arg ...) per line")->required();
  table.add(sub, [opts] { return run_validate(*opts); });
}

}  // namespace pileplan::cli
