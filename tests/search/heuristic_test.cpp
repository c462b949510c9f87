// Heuristic values on hand-made tasks against values computed by hand, and admissibility of
// h_max and LM-cut against optimal costs found by blind search.
#include <gtest/gtest.h>

#include "pileplan/planner/planner.h"
#include "search/ff_heuristic.h"
#include "search/heuristic.h"
#include "search/state_registry.h"
#include "search/successor_generator.h"
#include "task_builder.h"

namespace pileplan::planner {
namespace {

using search::CostType;
using search::kInfinity;
using test::TaskBuilder;

std::int64_t h_init(const GroundTask& t, const std::string& name,
                    CostType costs = CostType::kNormal) {
  const search::SearchTask st(t);
  auto h = search::make_heuristic(name, st, costs);
  return h->evaluate(st.initial_state().data(), nullptr);
}

// s -> g1 (cost 2), s -> g2 (cost 3): independent goals.
GroundTask two_goals() {
  TaskBuilder b;
  b.init({"s"}).goal({"g1", "g2"});
  b.op("a", {"s"}, {"g1"}, {}, 2);
  b.op("b", {"s"}, {"g2"}, {}, 3);
  return b.task();
}

// s -(o1)-> p, p -(o2)-> g1, p -(o3)-> g2, unit costs: o1 is shared by both goals.
GroundTask shared_subgoal() {
  TaskBuilder b;
  b.init({"s"}).goal({"g1", "g2"});
  b.op("o1", {"s"}, {"p"}, {});
  b.op("o2", {"p"}, {"g1"}, {});
  b.op("o3", {"p"}, {"g2"}, {});
  return b.task();
}

TEST(Heuristics, IndependentGoalsSumVersusMax) {
  const GroundTask t = two_goals();
  EXPECT_EQ(h_init(t, "max"), 3);
  EXPECT_EQ(h_init(t, "add"), 5);
  EXPECT_EQ(h_init(t, "ff"), 5);
  EXPECT_EQ(h_init(t, "lmcut"), 5);  // two disjoint landmarks {a}, {b}
  EXPECT_EQ(h_init(t, "ff", CostType::kOne), 2);
  EXPECT_EQ(h_init(t, "add", CostType::kPlusOne), 7);
  EXPECT_EQ(h_init(t, "goalcount"), 2);
}

TEST(Heuristics, SharedSubgoalCountedOnceByFF) {
  const GroundTask t = shared_subgoal();
  EXPECT_EQ(h_init(t, "max"), 2);
  EXPECT_EQ(h_init(t, "add"), 4);  // the shared o1 counted for each goal
  EXPECT_EQ(h_init(t, "ff"), 3);   // relaxed plan {o1, o2, o3}
  EXPECT_EQ(h_init(t, "lmcut"), 3);
}

TEST(Heuristics, FFPreferredOperatorsAreApplicableRelaxedPlanSteps) {
  TaskBuilder b;
  b.init({"s"}).goal({"g"});
  b.op("useless", {"s"}, {"u"}, {});
  b.op("step1", {"s"}, {"m"}, {});
  b.op("step2", {"m"}, {"g"}, {});
  const search::SearchTask st(b.task());
  search::FFHeuristic ff(st, CostType::kNormal);
  std::vector<search::OpId> pref;
  EXPECT_EQ(ff.evaluate(st.initial_state().data(), &pref), 2);
  ASSERT_EQ(pref.size(), 1u);
  EXPECT_EQ(pref[0], 1u);  // step1; step2 is not applicable yet, useless is not in the plan
}

TEST(Heuristics, NegativePreconditionsAreComplementAtomsInTheRelaxation) {
  TaskBuilder b;
  b.init({"s", "x"}).goal({"g"});
  b.op("blocked", {"s", "!x"}, {"g"}, {});
  b.op("unblock", {"x"}, {}, {"x"});
  const search::SearchTask st(b.task());
  search::FFHeuristic ff(st, CostType::kNormal);
  std::vector<search::OpId> pref;
  // "not x" is reached by deleting x: the relaxed plan is {unblock, blocked}, and only unblock
  // applies now. (Dropping "not x" would say 1 and prefer nothing.)
  EXPECT_EQ(ff.evaluate(st.initial_state().data(), &pref), 2);
  ASSERT_EQ(pref.size(), 1u);
  EXPECT_EQ(b.task().operators[pref[0]].name, "unblock");
  EXPECT_EQ(h_init(b.task(), "add"), 2);
  EXPECT_EQ(h_init(b.task(), "max"), 2);
}

// Three objects in a ring, each resting on the next (s-X-Y: Y rests on X): lifting X needs
// nothing on it, and lifting takes X off what it rests on. Nothing can ever be lifted, and the
// delete relaxation sees it at once through the complements of the s-facts (with negative
// preconditions dropped every h said 3). Break the ring and there is a plan.
TEST(Heuristics, ARingOfNegativePreconditionsIsADeadEndAtTheStart) {
  auto ring = [](std::initializer_list<const char*> init) {
    TaskBuilder r;
    r.init(init).goal({"away-a", "away-b", "away-c"});
    r.op("lift-a", {"!s-a-b"}, {"away-a"}, {"s-c-a"});
    r.op("lift-b", {"!s-b-c"}, {"away-b"}, {"s-a-b"});
    r.op("lift-c", {"!s-c-a"}, {"away-c"}, {"s-b-c"});
    return r.task();
  };
  const auto closed = ring({"s-a-b", "s-b-c", "s-c-a"});
  for (const char* name : {"max", "add", "ff"}) EXPECT_EQ(h_init(closed, name), kInfinity) << name;
  const PlanResult p = plan(closed, SearchOptions{});
  EXPECT_EQ(p.status, PlanStatus::kUnsolvable);
  EXPECT_EQ(p.stats.expanded, 0u);
  EXPECT_EQ(p.stats.initial_h, -1);
  const PlanResult open = plan(ring({"s-a-b", "s-b-c"}), SearchOptions{});
  EXPECT_EQ(open.status, PlanStatus::kSolved);
  EXPECT_EQ(open.plan.size(), 3u);
}

TEST(Heuristics, GoalStateIsZeroAndUnreachableGoalIsInfinite) {
  TaskBuilder b;
  b.init({"g"}).goal({"g"});
  b.op("a", {"g"}, {"h"}, {});
  for (const char* name : {"max", "add", "ff", "lmcut", "blind", "goalcount"})
    EXPECT_EQ(h_init(b.task(), name), 0) << name;

  TaskBuilder c;
  c.init({"s"}).goal({"never"});
  c.op("a", {"s"}, {"t"}, {});
  for (const char* name : {"max", "add", "ff", "lmcut"})
    EXPECT_EQ(h_init(c.task(), name), kInfinity) << name;
}

TEST(Heuristics, ConditionalEffectsInTheRelaxation) {
  // "use" adds g only when a holds; "make-a" adds a. h* = 2.
  TaskBuilder b;
  b.init({"s"}).goal({"g"});
  b.op("make-a", {"s"}, {"a"}, {});
  b.op("use", {"s"}, {}, {});
  b.when({"a"}, "g");
  EXPECT_EQ(h_init(b.task(), "add"), 2);
  EXPECT_EQ(h_init(b.task(), "max"), 2);
  EXPECT_EQ(h_init(b.task(), "ff"), 2);
  // LM-cut drops effect conditions (to stay admissible): 1 <= h* = 2.
  EXPECT_EQ(h_init(b.task(), "lmcut"), 1);
}

TEST(Heuristics, LMCutBeatsHmaxOnChainsOfDistinctLandmarks) {
  // A chain of 4 unit steps plus a side goal of cost 2: h_max = 4, LM-cut = h* = 6.
  TaskBuilder b;
  b.init({"a0"}).goal({"a4", "side"});
  b.op("m1", {"a0"}, {"a1"}, {});
  b.op("m2", {"a1"}, {"a2"}, {});
  b.op("m3", {"a2"}, {"a3"}, {});
  b.op("m4", {"a3"}, {"a4"}, {});
  b.op("s", {"a0"}, {"side"}, {}, 2);
  EXPECT_EQ(h_init(b.task(), "max"), 4);
  EXPECT_EQ(h_init(b.task(), "lmcut"), 6);
  EXPECT_EQ(h_init(b.task(), "add"), 6);
}

TEST(Heuristics, AdmissibleHeuristicsNeverExceedOptimalCostOnRandomTasks) {
  int solved = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    const GroundTask t = test::random_task(seed, 8, 14, seed % 2 == 0, seed % 3 != 0);
    SearchOptions o;
    o.search = "blind";
    const PlanResult opt = plan(t, o);
    ASSERT_NE(opt.status, PlanStatus::kTimeLimit);
    const std::int64_t hmax = h_init(t, "max"), lmcut = h_init(t, "lmcut");
    if (opt.status == PlanStatus::kUnsolvable) continue;
    ++solved;
    EXPECT_LE(hmax, opt.cost) << "seed " << seed;
    EXPECT_LE(lmcut, opt.cost) << "seed " << seed;
    // LM-cut dominates h_max, except that it drops effect conditions that h_max keeps.
    if (seed % 2 != 0) {
      EXPECT_GE(lmcut, hmax) << "seed " << seed;
    }
  }
  EXPECT_GT(solved, 15);  // the test must actually exercise solvable tasks
}

TEST(StateRegistry, DuplicatesGetTheSameIdAndRowsSurviveGrowth) {
  search::StateRegistry reg(130);  // three words per state
  std::vector<search::StateId> ids;
  for (std::uint64_t i = 0; i < 50000; ++i) {
    search::Word row[3] = {i, i * 7919, i % 3};
    const auto [id, fresh] = reg.insert(row);
    EXPECT_TRUE(fresh);
    ids.push_back(id);
  }
  EXPECT_EQ(reg.size(), 50000u);
  for (std::uint64_t i = 0; i < 50000; i += 997) {
    search::Word row[3] = {i, i * 7919, i % 3};
    const auto [id, fresh] = reg.insert(row);
    EXPECT_FALSE(fresh);
    EXPECT_EQ(id, ids[i]);
    EXPECT_EQ(reg.lookup(id)[1], i * 7919);
  }
}

TEST(SuccessorGenerator, MatchesBruteForceOnRandomTasksAndStates) {
  std::mt19937 rng(7);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const GroundTask t = test::random_task(seed, 70, 300, true, false);
    const search::SearchTask st(t);
    const search::SuccessorGenerator gen(st);
    for (int k = 0; k < 50; ++k) {
      std::vector<search::Word> s(st.num_words(), 0);
      for (FactId f = 0; f < t.num_facts(); ++f)
        if (rng() % 2) search::set_fact(s.data(), f);
      std::vector<search::OpId> got, want;
      gen.applicable(s.data(), got);
      for (search::OpId o = 0; o < t.operators.size(); ++o)
        if (st.applicable(s.data(), o)) want.push_back(o);
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, want);
    }
  }
}

TEST(SearchTask, AddWinsOverDeleteAndConditionsSeeTheOldState) {
  TaskBuilder b;
  b.init({"x", "c"}).goal({"x"});
  b.op("both", {}, {"x"}, {"x", "c"});
  b.when({"c"}, "y");   // c is deleted by the same operator but held before it
  b.when({"!c"}, "z");  // c held before: does not fire
  const search::SearchTask st(b.task());
  std::vector<search::Word> out(st.num_words());
  st.apply(st.initial_state().data(), 0, out.data());
  const auto facts = search::unpack(out.data(), st.num_facts());
  std::vector<std::string> names;
  for (FactId f : facts) names.push_back(b.task().fact_names[f]);
  EXPECT_EQ(names, (std::vector<std::string>{"(x)", "(y)"}));
}

}  // namespace
}  // namespace pileplan::planner
