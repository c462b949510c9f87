// Search engines through the library facade: plans are valid, A* is optimal (checked against
// blind search), unsolvable tasks are proved so, limits end the search with their status,
// and equal inputs give equal plans.
#include <gtest/gtest.h>

#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/planner/planner.h"
#include "task_builder.h"

namespace pileplan::planner {
namespace {

using test::TaskBuilder;

PlanResult run(const GroundTask& t, const std::string& search, double time_limit = 60) {
  SearchOptions o;
  o.search = search;
  o.time_limit_seconds = time_limit;
  return plan(t, o);
}

const std::vector<std::string> kAllConfigs = {"gbfs-ff",
                                              "gbfs-ff:pref=false",
                                              "eager-gbfs-ff",
                                              "gbfs-add",
                                              "wastar-ff",
                                              "wastar-add:w=3",
                                              "astar-lmcut",
                                              "astar-hmax",
                                              "astar-blind",
                                              "blind",
                                              "gbfs-goalcount",
                                              "gbfs-ff+goalcount",
                                              "gbfs-add+goalcount:pref=false",
                                              "lama",
                                              "gbfs-lmcount"};
const std::vector<std::string> kOptimalConfigs = {"astar-lmcut", "astar-hmax", "blind"};

// Direct route s->g costs 10; the detour through m1, m2 costs 3.
GroundTask detour() {
  TaskBuilder b;
  b.init({"s"}).goal({"g"});
  b.op("direct", {"s"}, {"g"}, {"s"}, 10);
  b.op("to-m1", {"s"}, {"m1"}, {"s"}, 1);
  b.op("to-m2", {"m1"}, {"m2"}, {"m1"}, 1);
  b.op("to-g", {"m2"}, {"g"}, {"m2"}, 1);
  return b.task();
}

// Blocks world with n blocks on the table, goal: a tower b0 on b1 on ... on b(n-1).
GroundTask blocks(int n) {
  TaskBuilder b;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("b" + std::to_string(i));
  GroundTask& t = b.task();
  auto f = [&](const std::string& s) { return b.fact(s); };
  f("handempty");
  for (const auto& x : names) {
    t.initial.push_back(f("ontable " + x));
    t.initial.push_back(f("clear " + x));
  }
  t.initial.push_back(f("handempty"));
  for (int i = 0; i + 1 < n; ++i)
    t.goal.push_back({f("on " + names[i] + " " + names[i + 1]), true});
  auto op = [&](const std::string& name, std::vector<std::string> args,
                std::vector<std::string> pre, std::vector<std::string> add,
                std::vector<std::string> del) {
    Operator o;
    o.name = name;
    o.args = args;
    for (auto& p : pre) o.precondition.push_back({f(p), true});
    for (auto& a : add) o.effects.push_back({{}, {f(a), true}});
    for (auto& d : del) o.effects.push_back({{}, {f(d), false}});
    t.operators.push_back(o);
  };
  for (const auto& x : names) {
    op("pick-up", {x}, {"clear " + x, "ontable " + x, "handempty"}, {"holding " + x},
       {"clear " + x, "ontable " + x, "handempty"});
    op("put-down", {x}, {"holding " + x}, {"clear " + x, "ontable " + x, "handempty"},
       {"holding " + x});
    for (const auto& y : names) {
      if (x == y) continue;
      op("stack", {x, y}, {"holding " + x, "clear " + y},
         {"on " + x + " " + y, "clear " + x, "handempty"}, {"holding " + x, "clear " + y});
      op("unstack", {x, y}, {"on " + x + " " + y, "clear " + x, "handempty"},
         {"holding " + x, "clear " + y}, {"on " + x + " " + y, "clear " + x, "handempty"});
    }
  }
  return t;
}

TEST(Search, EveryConfigurationSolvesBlocks) {
  const GroundTask t = blocks(4);
  for (const auto& c : kAllConfigs) {
    const PlanResult r = run(t, c);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << c;
    std::int64_t cost = 0;
    EXPECT_TRUE(test::plan_solves(t, r.plan, &cost)) << c;
    EXPECT_EQ(cost, r.cost) << c;
    EXPECT_GT(r.stats.expanded, 0u) << c;
  }
  // Building a 4-tower from the table takes 3 pick-ups and 3 stacks.
  for (const auto& c : kOptimalConfigs) {
    const PlanResult r = run(t, c);
    EXPECT_EQ(r.cost, 6) << c;
    EXPECT_TRUE(r.optimal) << c;
  }
}

TEST(Search, AStarHonoursActionCosts) {
  const GroundTask t = detour();
  for (const auto& c : kOptimalConfigs) {
    const PlanResult r = run(t, c);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << c;
    EXPECT_EQ(r.cost, 3) << c;
    EXPECT_EQ(r.plan, (std::vector<std::size_t>{1, 2, 3})) << c;
  }
  // Cost-unaware greedy search finds the one-step plan.
  EXPECT_EQ(run(t, "gbfs-ff:costs=one").cost, 10);
}

TEST(Search, AStarMatchesBlindOptimalCostOnRandomTasks) {
  int solved = 0, unsolvable = 0;
  for (unsigned seed = 100; seed < 160; ++seed) {
    const GroundTask t = test::random_task(seed, 9, 16, seed % 2 == 0, seed % 3 != 1);
    const PlanResult blind = run(t, "blind");
    for (const auto& c : {"astar-lmcut", "astar-hmax", "wastar-ff:w=1", "gbfs-ff", "gbfs-add",
                          "gbfs-ff+goalcount", "lama", "gbfs-lmcount:pref=false"}) {
      const PlanResult r = run(t, c);
      ASSERT_EQ(r.status == PlanStatus::kSolved, blind.status == PlanStatus::kSolved)
          << c << " seed " << seed;
      if (r.status != PlanStatus::kSolved) {
        EXPECT_EQ(r.status, PlanStatus::kUnsolvable) << c;
        continue;
      }
      std::int64_t cost = 0;
      EXPECT_TRUE(test::plan_solves(t, r.plan, &cost)) << c << " seed " << seed;
      EXPECT_EQ(cost, r.cost);
      if (std::string(c).rfind("astar", 0) == 0) {
        EXPECT_EQ(r.cost, blind.cost) << c << " seed " << seed;
      }
      EXPECT_GE(r.cost, blind.cost) << c << " seed " << seed;
    }
    (blind.status == PlanStatus::kSolved ? solved : unsolvable)++;
  }
  EXPECT_GT(solved, 15);
  EXPECT_GT(unsolvable, 3);
}

TEST(Search, UnsolvableByHeuristicAtTheRoot) {
  TaskBuilder b;
  b.init({"s"}).goal({"g"});
  b.op("a", {"s"}, {"t"}, {});
  for (const auto& c : kAllConfigs) {
    const PlanResult r = run(b.task(), c);
    EXPECT_EQ(r.status, PlanStatus::kUnsolvable) << c;
    if (c.find("blind") == std::string::npos && c.find("goalcount") == std::string::npos) {
      EXPECT_EQ(r.stats.expanded, 0u) << c;
    }
  }
  EXPECT_EQ(exit_code(PlanStatus::kUnsolvable), kExitUnsolvable);
}

TEST(Search, UnsolvableByExhaustingTheStateSpace) {
  // Both goals need the single token t, which each operator consumes: relaxed-solvable only.
  TaskBuilder b;
  b.init({"t"}).goal({"x", "y"});
  b.op("make-x", {"t"}, {"x"}, {"t"});
  b.op("make-y", {"t"}, {"y"}, {"t"});
  for (const auto& c : kAllConfigs) {
    const PlanResult r = run(b.task(), c);
    EXPECT_EQ(r.status, PlanStatus::kUnsolvable) << c;
    EXPECT_EQ(r.stats.registered, 3u) << c;  // {t}, {x}, {y}
  }
}

TEST(Search, NegativePreconditionsAndConditionalEffects) {
  // "finish" needs the door closed (not open); "toggle" opens a closed door and closes an open
  // one via conditional effects; "prize" is only added by finish when the light is on.
  TaskBuilder b;
  b.init({"open"}).goal({"prize"});
  b.op("toggle", {}, {}, {});
  b.when({"open"}, "!open").when({"!open"}, "open");
  b.op("light", {}, {"light"}, {});
  b.op("finish", {"!open"}, {}, {});
  b.when({"light"}, "prize");
  for (const auto& c : kAllConfigs) {
    const PlanResult r = run(b.task(), c);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << c;
    EXPECT_TRUE(test::plan_solves(b.task(), r.plan)) << c;
    EXPECT_EQ(r.plan.size(), 3u) << c;
  }
}

TEST(Search, ZeroCostOperators) {
  TaskBuilder b;
  b.init({"s"}).goal({"g"});
  b.op("free1", {"s"}, {"a"}, {}, 0);
  b.op("free2", {"a"}, {"b"}, {}, 0);
  b.op("paid", {"b"}, {"g"}, {}, 5);
  b.op("shortcut", {"s"}, {"g"}, {}, 6);
  for (const auto& c : kOptimalConfigs) {
    const PlanResult r = run(b.task(), c);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << c;
    EXPECT_EQ(r.cost, 5) << c;
  }
}

// 2^n reachable states, goal unreachable but relaxed-reachable: any search must exhaust it.
GroundTask counter(int n) {
  TaskBuilder b;
  b.goal({"done"});
  for (int i = 0; i < n; ++i) {
    const std::string bit = "bit" + std::to_string(i);
    b.op("set", {("!" + bit).c_str()}, {bit.c_str()}, {});
    b.op("unset", {bit.c_str()}, {}, {bit.c_str()});
  }
  b.op("finish", {"bit0", "!bit0"}, {"done"}, {});
  return b.task();
}

TEST(Limits, TimeLimitEndsAHardSearch) {
  const GroundTask t = counter(26);
  for (const auto& c : {"gbfs-ff", "astar-blind", "astar-lmcut"}) {
    const PlanResult r = run(t, c, 0.05);
    EXPECT_EQ(r.status, PlanStatus::kTimeLimit) << c;
    EXPECT_TRUE(r.plan.empty());
  }
  EXPECT_EQ(exit_code(PlanStatus::kTimeLimit), kExitTimeLimit);
}

TEST(Limits, MemoryLimitEndsAHardSearch) {
  const GroundTask t = counter(26);
  SearchOptions o;
  o.search = "blind";
  o.memory_limit_mb = 8;
  const PlanResult r = plan(t, o);
  EXPECT_EQ(r.status, PlanStatus::kMemoryLimit);
  EXPECT_GE(r.stats.peak_memory_bytes, 8u * 1024 * 1024);
  EXPECT_EQ(exit_code(PlanStatus::kMemoryLimit), kExitMemoryLimit);
}

TEST(Search, SmallCounterIsExhaustedCompletely) {
  const PlanResult r = run(counter(6), "blind");
  EXPECT_EQ(r.status, PlanStatus::kUnsolvable);
  EXPECT_EQ(r.stats.registered, 64u);
  EXPECT_EQ(r.stats.expanded, 64u);
}

TEST(Search, DeterministicPlans) {
  const GroundTask t = blocks(6);
  for (const auto& c :
       {"gbfs-ff", "gbfs-ff+goalcount", "eager-gbfs-ff", "wastar-ff", "astar-lmcut", "lama"}) {
    const PlanResult a = run(t, c);
    const GroundTask copy = t;
    const PlanResult b = run(copy, c);
    ASSERT_EQ(a.status, PlanStatus::kSolved) << c;
    EXPECT_EQ(a.plan, b.plan) << c;
    EXPECT_EQ(a.stats.expanded, b.stats.expanded) << c;
    EXPECT_EQ(a.stats.generated, b.stats.generated) << c;
  }
}

TEST(PlanWriter, SkipsAuxiliaryOperatorsAndWritesTheCostLine) {
  TaskBuilder b;
  b.init({"s"}).goal({"g"});
  b.op("move", {"s"}, {"m"}, {}).args = {"a", "b"};
  b.op("aux-goal", {"m"}, {"g"}, {}).auxiliary = true;
  GroundTask t = b.task();
  const PlanResult r = run(t, "gbfs-ff");
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.plan, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(format_ipc_plan(t, r.plan), "(move a b)\n; cost = 1 (unit cost)\n");
  EXPECT_EQ(plan_steps(t, r.plan), (std::vector<std::string>{"(move a b)"}));
  t.uses_action_costs = true;
  t.operators[0].cost = 7;
  EXPECT_EQ(format_ipc_plan(t, r.plan), "(move a b)\n; cost = 7 (general cost)\n");
  EXPECT_EQ(format_ipc_plan(t, {}), "; cost = 0 (general cost)\n");
}

TEST(Search, GoalTrueInitially) {
  TaskBuilder b;
  b.init({"g"}).goal({"g"});
  b.op("a", {"g"}, {"h"}, {});
  for (const auto& c : kAllConfigs) {
    const PlanResult r = run(b.task(), c);
    EXPECT_EQ(r.status, PlanStatus::kSolved) << c;
    EXPECT_TRUE(r.plan.empty()) << c;
  }
}

TEST(Search, MalformedTaskThrows) {
  TaskBuilder b;
  b.init({"s"}).goal({"g"});
  b.op("a", {"s"}, {"g"}, {});
  GroundTask t = b.task();
  t.operators[0].precondition.push_back({99, true});
  EXPECT_THROW(run(t, "gbfs-ff"), Error);
}

}  // namespace
}  // namespace pileplan::planner
