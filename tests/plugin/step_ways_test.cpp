// A plain step the plugin can take in more than one way (StepAnnotation::alternatives): one
// operator per way, so that a plan takes the way whose conditions its state can meet, and the
// plan step carries that way's details.
#include <gtest/gtest.h>

#include <algorithm>

#include "pileplan/planner/deferred_checks.h"
#include "pileplan/planner/ground_validate.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/plugin_task.h"

#include "kitchen_domain.h"

using namespace pileplan;
using namespace pileplan::planner;

namespace {

// Scooping the pan needs the lid gone first, or (another way) the bowl; scooping the lid needs
// the pan gone. The first ways alone close a cycle: pan waits for lid, lid for pan.
class TwoWaysPlugin : public GroundingPlugin {
 public:
  bool offer_other_way = true;

  std::vector<PluginObject> objects() const override {
    return {{"pan", "thing"},  {"lid", "thing"},  {"bowl", "thing"},
            {"g1", "gripper"}, {"g2", "gripper"}, {"g3", "gripper"}};
  }
  std::vector<PluginFact> initial_facts() const override {
    return {{"idle", {"g1"}}, {"idle", {"g2"}}, {"idle", {"g3"}}};
  }
  StepAnnotation check_safe_step(const SafeStepQuery&) override { return {}; }
  StepAnnotation check_step(const StepQuery& q) override {
    StepAnnotation a;
    a.applicable = true;
    a.details = "{\"way\": \"first\"}";
    const std::string& what = q.args[0];
    if (what == "pan") {
      a.needs = {{"gone", {"lid"}}};
      a.reason = "the lid is in the way";
      if (offer_other_way)
        a.alternatives.push_back({{{"gone", {"bowl"}}}, "{\"way\": \"other\"}", "the bowl is"});
    } else if (what == "lid") {
      a.needs = {{"gone", {"pan"}}};
      a.reason = "the pan is in the way";
    }
    return a;
  }
};

const Domain& kitchen() {
  static const Domain d = parse_domain(test::kKitchenDomain, "kitchen.pddl");
  return d;
}

// The details of the plan's step that scoops `what`.
std::string details_of(const PluginTask& t, const PlanResult& r, const std::string& what) {
  for (std::size_t op : r.plan)
    if (t.task.operators[op].args[0] == what) {
      auto d = t.expansion.step_details.find(op);
      return d == t.expansion.step_details.end() ? "" : d->second;
    }
  return "(not in the plan)";
}

}  // namespace

TEST(StepWays, AnotherWayOfAStepBreaksTheCycleOfTheFirstWays) {
  TwoWaysPlugin p;
  const PluginTask t = build_plugin_task(kitchen(), p, "(and (gone pan) (gone lid))");
  // Three scoops, one with two ways: each way an operator of its own, the second one noted.
  const auto scoops_pan = std::count_if(t.task.operators.begin(), t.task.operators.end(),
                                        [](const Operator& o) { return o.args[0] == "pan"; });
  EXPECT_EQ(scoops_pan, 2 * 3);  // two ways for each of three grippers
  EXPECT_EQ(t.expansion.other_ways.size(), 3u);
  const PlanResult r = plan(t.task);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_TRUE(validate_ground_plan(t.task, r.plan).valid);
  const auto steps = plan_steps(t.task, r.plan);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0].rfind("(scoop bowl", 0), 0u) << steps[0];
  EXPECT_EQ(details_of(t, r, "pan"), "{\"way\": \"other\"}");
  EXPECT_EQ(details_of(t, r, "lid"), "{\"way\": \"first\"}");
}

TEST(StepWays, WithTheFirstWaysAloneThereIsNoPlan) {
  TwoWaysPlugin p;
  p.offer_other_way = false;
  const PluginTask t = build_plugin_task(kitchen(), p, "(and (gone pan) (gone lid))");
  EXPECT_TRUE(t.expansion.other_ways.empty());
  EXPECT_EQ(plan(t.task).status, PlanStatus::kUnsolvable);
}

// Checked only when a plan needs them (build_with_deferred_checks), the ways come with the
// step's answer: the plan found first takes the other way.
TEST(StepWays, DeferredChecksKeepTheOtherWays) {
  TwoWaysPlugin p;
  auto build = [&](GroundingPlugin& g) {
    return build_plugin_task(kitchen(), g, "(and (gone pan) (gone lid))");
  };
  const DeferredTask d = build_with_deferred_checks(build, p, SearchOptions{});
  const PlanResult r = plan(d.task.task);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(details_of(d.task, r, "pan"), "{\"way\": \"other\"}");
}
