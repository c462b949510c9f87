// domains/pile.pddl through the planner: stacks, several supporters, two hands.
#include <gtest/gtest.h>

#include <algorithm>

#include "../common/test_paths.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/validate.h"

using namespace pileplan::planner;
using pileplan::test::source_path;

namespace {
struct Planned {
  std::vector<std::string> steps;
  ValidationResult validation;
};
Planned plan_text(const std::string& problem_text) {
  const Domain d = load_domain(source_path("domains/pile.pddl"));
  const Problem p = parse_problem(problem_text, "p.pddl", d);
  const GroundTask task = instantiate(d, p);
  const PlanResult r = plan(task);
  EXPECT_EQ(r.status, PlanStatus::kSolved);
  Planned out;
  out.steps = plan_steps(task, r.plan);
  std::string text;
  for (const auto& s : out.steps) text += s + "\n";
  out.validation = validate_plan(d, p, parse_plan(text, "plan"));
  return out;
}
std::size_t index_of(const std::vector<std::string>& steps, const std::string& prefix) {
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (steps[i].rfind(prefix, 0) == 0) return i;
  return steps.size();
}
}  // namespace

TEST(PileDomain, ClearsTheFig1PileTopDown) {
  const Domain d = load_domain(source_path("domains/pile.pddl"));
  const Problem p = load_problem(source_path("examples/problems/fig1_certain_edges.pddl"), d);
  const GroundTask task = instantiate(d, p);
  const PlanResult r = plan(task);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  const auto steps = plan_steps(task, r.plan);
  std::string text;
  for (const auto& s : steps) text += s + "\n";
  EXPECT_TRUE(validate_plan(d, p, parse_plan(text, "plan")).valid);
  // The filters rest on the container and on box_2: both are lifted only after the filters.
  EXPECT_LT(index_of(steps, "(lift filters"), index_of(steps, "(lift container"));
  EXPECT_LT(index_of(steps, "(lift filters"), index_of(steps, "(lift box_2"));
  EXPECT_LT(index_of(steps, "(lift container"), index_of(steps, "(lift box_1"));
}

TEST(PileDomain, NothingIsLiftedFromUnderneathAnother) {
  // A stack a on b on c: the only way is top-down, one object per hand at a time.
  const auto r = plan_text(R"((define (problem stack) (:domain pile)
    (:objects table - surface a b c - item left right - hand)
    (:init (supp table c) (supp c b) (supp b a) (free left) (free right))
    (:goal (and (away a) (away b) (away c)))))");
  EXPECT_TRUE(r.validation.valid) << r.validation.message;
  EXPECT_LT(index_of(r.steps, "(lift a"), index_of(r.steps, "(lift b"));
  EXPECT_LT(index_of(r.steps, "(lift b"), index_of(r.steps, "(lift c"));
}

TEST(PileDomain, TopDownSupportBlocksTheLift) {
  // a lies on b and holds b up from above (supp a b): lifting a is not allowed, and nothing
  // else can get a away either, so the task is unsolvable in plain PDDL.
  const Domain d = load_domain(source_path("domains/pile.pddl"));
  const Problem p = parse_problem(R"((define (problem td) (:domain pile)
    (:objects table - surface a b - item left right - hand)
    (:init (supp table b) (supp b a) (supp a b) (free left) (free right))
    (:goal (away a))))",
                                  "td.pddl", d);
  EXPECT_EQ(plan(instantiate(d, p)).status, PlanStatus::kUnsolvable);
}
