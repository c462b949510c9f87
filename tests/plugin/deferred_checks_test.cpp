// Deferred checks with a plugin that knows no geometry: only the steps a plan uses are asked
// about, an infeasible one sends the search elsewhere, no plan means every step is checked,
// and a candidate plan that holds is kept without a search.
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <thread>

#include "pileplan/planner/deferred_checks.h"
#include "pileplan/planner/ground_validate.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/plugin_task.h"

#include "kitchen_domain.h"

using namespace pileplan;
using namespace pileplan::planner;

namespace {

const char* kDomain = test::kKitchenDomain;

// Rejects the plain steps named in `unreachable`; counts what it is asked, and what it is told
// to prepare ("prepare" and the steps, before the asks that follow).
class CountingPlugin : public GroundingPlugin {
 public:
  std::set<std::string> unreachable;  // "scoop pan g1"
  std::vector<std::string> asked;
  std::vector<std::vector<std::string>> prepared;

  void prepare(const std::vector<StepQuery>& plain,
               const std::vector<SafeStepQuery>& safe) override {
    std::vector<std::string> batch;
    for (const auto& q : safe)
      batch.push_back("safe " + q.action + " " + q.args[0] + " " + q.securing_hand);
    for (const auto& q : plain) batch.push_back(q.action + " " + q.args[0] + " " + q.args[1]);
    prepared.push_back(batch);
    asked.push_back("prepare");
  }

  std::vector<PluginObject> objects() const override {
    return {{"pan", "thing"}, {"lid", "thing"}, {"g1", "gripper"}, {"g2", "gripper"}};
  }
  std::vector<PluginFact> initial_facts() const override {
    return {{"idle", {"g1"}, Certainty::kTrue},
            {"idle", {"g2"}, Certainty::kTrue},
            {"rests", {"lid", "pan"}, Certainty::kUncertain}};
  }
  StepAnnotation check_safe_step(const SafeStepQuery& q) override {
    asked.push_back("safe " + q.action + " " + q.args[0] + " " + q.securing_hand);
    StepAnnotation a;
    a.applicable = true;
    a.details = "{}";
    return a;
  }
  StepAnnotation check_step(const StepQuery& q) override {
    const std::string step = q.action + " " + q.args[0] + " " + q.args[1];
    asked.push_back(step);
    StepAnnotation a;
    a.applicable = !unreachable.count(step);
    if (!a.applicable) a.reason = "out of reach";
    return a;
  }
};

struct Outcome {
  DeferredTask d;
  PlanResult r;
};

Outcome run(CountingPlugin& plugin, const std::string& goal, const CandidatePlan& candidate = {}) {
  const Domain domain = parse_domain(kDomain, "kitchen.pddl");
  auto build = [&](GroundingPlugin& p) { return build_plugin_task(domain, p, goal); };
  Outcome out{build_with_deferred_checks(build, plugin, SearchOptions{}, candidate), {}};
  out.r = plan(out.d.task.task);
  return out;
}

// The asks alone, without the prepare markers.
std::vector<std::string> asks(const CountingPlugin& p) {
  std::vector<std::string> out;
  for (const auto& a : p.asked)
    if (a != "prepare") out.push_back(a);
  return out;
}

std::vector<std::string> steps(const Outcome& x) {
  return plan_steps(x.d.task.task, x.r.plan);
}

TEST(DeferredChecks, OnlyThePlansStepsAreCheckedAndAnInfeasibleOneIsLeftOut) {
  CountingPlugin plugin;
  plugin.unreachable = {"scoop pan g1"};
  const Outcome x = run(plugin, "(gone pan)");
  ASSERT_EQ(x.r.status, PlanStatus::kSolved);
  EXPECT_EQ(steps(x), std::vector<std::string>{"(scoop pan g2)"});
  // The first plan took g1; that step was checked, left out, and the next plan took g2.
  EXPECT_EQ(asks(plugin), (std::vector<std::string>{"scoop pan g1", "scoop pan g2"}));
  EXPECT_EQ(x.d.searches, 3);  // g1, g2, and the plan of checked steps only
  EXPECT_EQ(x.d.checked, 2u);
  EXPECT_GT(x.d.unchecked, 0u);  // the lid's steps and their safe variants
  ASSERT_EQ(x.d.task.expansion.unreachable.size(), 1u);
  EXPECT_EQ(x.d.task.expansion.unreachable[0].second, "out of reach");
  // What no plan needed is not in the task, and not reported as rejected.
  for (const auto& op : x.d.task.task.operators) EXPECT_NE(op.args[0], "lid") << op.ipc_string();
  EXPECT_TRUE(x.d.task.expansion.rejected.empty());
}

TEST(DeferredChecks, ASafeVariantInThePlanIsCheckedWithItsPlainStep) {
  CountingPlugin plugin;
  const Outcome x = run(plugin, "(gone lid)");
  ASSERT_EQ(x.r.status, PlanStatus::kSolved);
  ASSERT_EQ(x.r.plan.size(), 1u);
  const SafeVariant* v = x.d.task.expansion.find(x.r.plan[0]);
  ASSERT_NE(v, nullptr);  // the lid may rest on the pan: secured by the other gripper
  const std::set<std::string> asked(plugin.asked.begin(), plugin.asked.end());
  EXPECT_TRUE(asked.count("safe scoop lid " + v->securing_hand));
  EXPECT_TRUE(asked.count("scoop lid " + v->acting_hand));
  EXPECT_EQ(asks(plugin).size(), 2u);
}

TEST(DeferredChecks, NoPlanChecksEveryStepForTheReasons) {
  CountingPlugin plugin;
  plugin.unreachable = {"scoop pan g1", "scoop pan g2"};
  const Outcome x = run(plugin, "(gone pan)");
  EXPECT_EQ(x.r.status, PlanStatus::kUnsolvable);
  EXPECT_EQ(x.d.unchecked, 0u);
  EXPECT_EQ(x.d.task.expansion.unreachable.size(), 2u);
  const std::set<std::string> asked(plugin.asked.begin(), plugin.asked.end());
  EXPECT_TRUE(asked.count("scoop lid g1"));  // checked although no plan could use it
  EXPECT_EQ(relaxed_unreachable_goals(x.d.task.task), std::vector<std::string>{"(gone pan)"});
}

TEST(DeferredChecks, ACandidatePlanThatHoldsIsKeptWithoutASearch) {
  CountingPlugin plugin;
  auto candidate = [](const PluginTask& t) -> std::optional<std::vector<std::size_t>> {
    for (std::size_t i = 0; i < t.task.operators.size(); ++i)
      if (t.task.operators[i].ipc_string() == "(scoop pan g2)") return std::vector{i};
    return std::nullopt;
  };
  const Outcome x = run(plugin, "(gone pan)", candidate);
  EXPECT_EQ(x.d.searches, 0);
  EXPECT_EQ(asks(plugin), std::vector<std::string>{"scoop pan g2"});
  EXPECT_EQ(steps(x), std::vector<std::string>{"(scoop pan g2)"});
  // A candidate that fails its check gives way to the searches.
  CountingPlugin blocked;
  blocked.unreachable = {"scoop pan g2"};
  const Outcome y = run(blocked, "(gone pan)", candidate);
  EXPECT_EQ(steps(y), std::vector<std::string>{"(scoop pan g1)"});
  EXPECT_GE(y.d.searches, 1);
}

// The unchecked steps of a plan are prepared together (a plugin may check them in parallel),
// each once, before they are asked one by one: the safe variant with its plain step.
TEST(DeferredChecks, APlansUncheckedStepsArePreparedTogetherBeforeTheAsks) {
  CountingPlugin plugin;
  const Outcome x = run(plugin, "(gone lid)");
  ASSERT_EQ(x.r.status, PlanStatus::kSolved);
  const SafeVariant* v = x.d.task.expansion.find(x.r.plan.at(0));
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(plugin.prepared.size(), 1u);
  EXPECT_EQ(plugin.prepared[0], (std::vector<std::string>{"safe scoop lid " + v->securing_hand,
                                                          "scoop lid " + v->acting_hand}));
  ASSERT_FALSE(plugin.asked.empty());
  EXPECT_EQ(plugin.asked[0], "prepare");
  EXPECT_EQ(std::vector<std::string>(plugin.asked.begin() + 1, plugin.asked.end()), asks(plugin));
  // No plan: every step asked about and not checked is prepared at once, none twice.
  CountingPlugin none;
  none.unreachable = {"scoop pan g1", "scoop pan g2"};
  const Outcome y = run(none, "(gone pan)");
  EXPECT_EQ(y.r.status, PlanStatus::kUnsolvable);
  std::multiset<std::string> prepared;
  for (const auto& b : none.prepared) prepared.insert(b.begin(), b.end());
  const std::vector<std::string> asked = asks(none);
  EXPECT_EQ(prepared, std::multiset<std::string>(asked.begin(), asked.end()));
  EXPECT_EQ(std::set<std::string>(asked.begin(), asked.end()).size(), asked.size());
}

// The search's time limit bounds the searches, not the checks between them: a check slower than
// the whole limit (IK on a busy machine) does not end the rounds before a plan of checked steps.
TEST(DeferredChecks, TheSearchTimeLimitDoesNotCountTheChecks) {
  struct SlowPlugin : CountingPlugin {
    StepAnnotation check_step(const StepQuery& q) override {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      return CountingPlugin::check_step(q);
    }
  } plugin;
  plugin.unreachable = {"scoop pan g1"};
  const Domain domain = parse_domain(kDomain, "kitchen.pddl");
  auto build = [&](GroundingPlugin& p) { return build_plugin_task(domain, p, "(gone pan)"); };
  SearchOptions search;
  search.time_limit_seconds = 0.25;
  const DeferredTask d = build_with_deferred_checks(build, plugin, search);
  EXPECT_EQ(d.searches, 3);  // g1 (left out), g2, and the plan of checked steps only
  const PlanResult r = plan(d.task.task);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(plan_steps(d.task.task, r.plan), std::vector<std::string>{"(scoop pan g2)"});
}

// A cache in front of the plugin passes on only what it cannot answer.
TEST(DeferredChecks, ACachingPluginPreparesOnlyWhatItHasNotAnswered) {
  CountingPlugin plugin;
  CachingPlugin cache(plugin);
  const StepQuery a{"scoop", {"pan", "g1"}, "g1"}, b{"scoop", {"lid", "g1"}, "g1"};
  cache.check_step(a);
  cache.prepare({a, b}, {});
  ASSERT_EQ(plugin.prepared.size(), 1u);
  EXPECT_EQ(plugin.prepared[0], std::vector<std::string>{"scoop lid g1"});
  cache.prepare({a, b}, {});
  cache.check_step(b);
  cache.prepare({a, b}, {});
  EXPECT_EQ(plugin.prepared.size(), 2u);  // b not yet asked, so passed on again; then nothing
}

}  // namespace
