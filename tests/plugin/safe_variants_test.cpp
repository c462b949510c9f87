// The generic safe bimanual expansion with a plugin that knows no geometry: any domain, any
// operator name, one secured atom per step, caching, and the (:uncertain ...) declaration.
#include <gtest/gtest.h>

#include <set>

#include "pileplan/error.h"
#include "pileplan/planner/ground_validate.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/plugin_task.h"

#include "kitchen_domain.h"

using namespace pileplan;
using namespace pileplan::planner;

namespace {

const char* kDomain = test::kKitchenDomain;

class FakePlugin : public GroundingPlugin {
 public:
  std::vector<PluginObject> objs{
      {"pan", "thing"}, {"lid", "thing"}, {"g1", "gripper"}, {"g2", "gripper"}};
  std::vector<PluginFact> facts{{"idle", {"g1"}, Certainty::kTrue},
                                {"idle", {"g2"}, Certainty::kTrue},
                                {"rests", {"lid", "pan"}, Certainty::kUncertain}};
  std::set<std::string> infeasible_securing;  // securing hands the fake IK rejects
  int calls = 0;

  std::vector<PluginObject> objects() const override { return objs; }
  std::vector<PluginFact> initial_facts() const override { return facts; }
  StepAnnotation check_safe_step(const SafeStepQuery& q) override {
    ++calls;
    StepAnnotation a;
    a.applicable = !infeasible_securing.count(q.securing_hand);
    a.reason = a.applicable ? "" : "out of reach";
    a.details = "{\"securing\": \"" + q.securing_hand + "\"}";
    return a;
  }
};

struct Solved {
  PluginTask t;
  PlanResult r;
};
Solved solve(FakePlugin& plugin, const std::string& goal) {
  const Domain d = parse_domain(kDomain, "kitchen.pddl");
  CachingPlugin cache(plugin);
  Solved s{build_plugin_task(d, cache, goal), {}};
  s.r = plan(s.t.task);
  return s;
}

}  // namespace

TEST(SafeVariants, AnOperatorOfAnyNameGetsASafeVariant) {
  FakePlugin p;
  Solved s = solve(p, "(gone lid)");
  ASSERT_EQ(s.r.status, PlanStatus::kSolved);
  ASSERT_EQ(s.r.plan.size(), 1u);
  const SafeVariant* v = s.t.expansion.find(s.r.plan[0]);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(s.t.task.operators[v->op].name, "scoop");
  EXPECT_EQ(v->supporter, "lid");
  EXPECT_EQ(v->secured, "pan");
  EXPECT_NE(v->acting_hand, v->securing_hand);
  EXPECT_NE(v->details.find(v->securing_hand), std::string::npos);
  // The pessimistic outcome: the pan now rests in the securing hand, which is busy.
  EXPECT_TRUE(validate_ground_plan(s.t.task, s.r.plan).valid);
  const auto& names = s.t.task.fact_names;
  const std::string held = "(rests " + v->securing_hand + " pan)";
  bool adds_held = false, uses_free = false;
  for (const auto& e : s.t.task.operators[v->op].effects)
    adds_held = adds_held || (e.literal.value && names[e.literal.fact] == held);
  for (const auto& l : s.t.task.operators[v->op].precondition)
    uses_free = uses_free || (l.value && names[l.fact] == "(idle " + v->securing_hand + ")");
  EXPECT_TRUE(adds_held);
  EXPECT_TRUE(uses_free);
  // Scooping the pan needs nothing secured: it supports nothing.
  EXPECT_EQ(solve(p, "(gone pan)").t.expansion.find(solve(p, "(gone pan)").r.plan[0]), nullptr);
}

TEST(SafeVariants, InfeasibleStepsAreNotAddedAndSayWhy) {
  FakePlugin p;
  p.infeasible_securing = {"g1", "g2"};
  Solved s = solve(p, "(gone lid)");
  EXPECT_EQ(s.r.status, PlanStatus::kUnsolvable);
  EXPECT_TRUE(s.t.expansion.variants.empty());
  ASSERT_EQ(s.t.expansion.rejected.size(), 2u);  // scoop lid with g1 (g2 secures) and vice versa
  EXPECT_EQ(s.t.expansion.rejected[0].second, "out of reach");
  // One hand out of reach: the other assignment carries the plan.
  p.infeasible_securing = {"g1"};
  Solved t = solve(p, "(gone lid)");
  ASSERT_EQ(t.r.status, PlanStatus::kSolved);
  EXPECT_EQ(t.t.expansion.find(t.r.plan[0])->securing_hand, "g2");
}

TEST(SafeVariants, OnlyOneUncertainAtomIsSecuredPerStep) {
  FakePlugin p;
  p.objs.push_back({"cup", "thing"});
  p.facts.push_back({"rests", {"lid", "cup"}, Certainty::kUncertain});
  Solved s = solve(p, "(gone lid)");
  // Each variant secures one of pan and cup and still needs the other atom absent.
  EXPECT_EQ(s.t.expansion.variants.size(), 4u);
  EXPECT_EQ(s.r.status, PlanStatus::kUnsolvable);
}

TEST(SafeVariants, CertainFactsNeedNoSecuring) {
  FakePlugin p;
  p.facts[2].certainty = Certainty::kTrue;
  Solved s = solve(p, "(gone lid)");
  EXPECT_EQ(s.r.status, PlanStatus::kUnsolvable);  // lid certainly holds the pan: no scoop
  EXPECT_EQ(s.t.expansion.candidates, 0u);
  EXPECT_EQ(p.calls, 0);
}

TEST(SafeVariants, TheCacheAsksEachQueryOnce) {
  FakePlugin p;
  CachingPlugin cache(p);
  SafeStepQuery q{"scoop", {"lid", "g1"}, "g1", "g2", "lid", "pan"};
  cache.check_safe_step(q);
  cache.check_safe_step(q);
  EXPECT_EQ(p.calls, 1);
  EXPECT_EQ(cache.hits(), 1u);
}

TEST(SafeVariants, AGoalThatDoesNotParseNamesTheGoal) {
  FakePlugin p;
  const Domain d = parse_domain(kDomain, "kitchen.pddl");
  try {
    build_plugin_task(d, p, "(gone spoon)", "--goal");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "--goal");
    EXPECT_NE(std::string(e.what()).find("spoon"), std::string::npos) << e.what();
  }
}

struct BadDecl {
  const char* decl;
  const char* fragment;
};
class UncertainDeclTest : public ::testing::TestWithParam<BadDecl> {};
TEST_P(UncertainDeclTest, IsRejectedWithPosition) {
  const std::string text =
      std::string(
          "(define (domain d) (:types hand)\n(:predicates (on ?x ?y) (free ?h - hand) (p ?x))\n") +
      GetParam().decl + ")";
  try {
    parse_domain(text, "d.pddl");
    FAIL() << GetParam().decl;
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 3) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().fragment), std::string::npos) << e.what();
  }
}
INSTANTIATE_TEST_SUITE_P(
    Domain, UncertainDeclTest,
    ::testing::Values(
        BadDecl{"(:uncertain (nope ?x ?y) :at-risk ?y :free-hand free)",
                "unknown predicate 'nope'"},
        BadDecl{"(:uncertain (p ?x) :at-risk ?x :free-hand free)", "must take two arguments"},
        BadDecl{"(:uncertain (on ?x ?y) :at-risk ?z :free-hand free)", "'?z' is not a variable"},
        BadDecl{"(:uncertain (on ?x ?y) :at-risk ?y :free-hand on)", "must take one argument"},
        BadDecl{"(:uncertain (on ?x ?y) :at-risk ?y :hand free)",
                "expected ':at-risk' or ':free-hand'"},
        BadDecl{"(:uncertain (on ?x ?y))", "expected (:uncertain"}));

TEST(SafeVariants, APlainDomainIsPlainPddl) {
  const Domain d = parse_domain("(define (domain d) (:predicates (p)))", "d.pddl");
  EXPECT_FALSE(d.uncertainty.has_value());
}
