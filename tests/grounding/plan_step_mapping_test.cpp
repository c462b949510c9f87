// Plan steps mapped back onto the operators of a rebuilt task (map_scene_plan_steps), where a
// step may have several operators, one per way of taking it.
#include <gtest/gtest.h>

#include "pileplan/grounding/scene_planning.h"
#include "pileplan/planner/ground_validate.h"

using namespace pileplan;
using namespace pileplan::grounding;

// A plan's steps mapped back onto a rebuilt task (the closed loop's "does the rest of the plan
// still hold"): a step with several ways maps to its own way (the same grasp point and stand)
// where that way can run, else to another that can, not to whichever way comes first.
TEST(PlanStepMapping, AStepMapsToItsOwnWayOfTakingIt) {
  planner::GroundTask t;
  t.fact_names = {"(free right)", "(away post)", "(away post_left)", "(away bar)"};
  t.initial = {0, 2};
  t.goal = {{3, true}};
  auto lift = [](planner::FactId needs) {
    planner::Operator op;
    op.name = "lift";
    op.args = {"bar", "table", "right"};
    op.precondition = {{0, true}, {needs, true}};
    op.effects = {{{}, {3, true}}};
    return op;
  };
  t.operators = {lift(1), lift(2), lift(2)};  // needs post away; post_left; post_left
  planner::SafeExpansion x;
  x.step_details[0] = R"({"grasp": 0})";
  x.step_details[1] = R"({"grasp": 1})";
  x.step_details[2] = R"({"grasp": 2, "stand": {"index": 1}})";
  x.other_ways = {1, 2};
  ScenePlanStep s;
  s.action = "lift";
  s.arguments = {"bar", "table", "right"};
  std::vector<std::size_t> ops;
  s.details = R"({"grasp": 2, "stand": {"index": 1, "base": [0, 0, 0, 0]}})";
  ASSERT_TRUE(map_scene_plan_steps(t, x, {s}, ops));
  EXPECT_EQ(ops, std::vector<std::size_t>{2});
  // Its own way cannot run (post is not away): another that can.
  s.details = R"({"grasp": 0})";
  ASSERT_TRUE(map_scene_plan_steps(t, x, {s}, ops));
  EXPECT_EQ(ops, std::vector<std::size_t>{1});
  EXPECT_TRUE(planner::validate_ground_plan(t, ops).valid);
  // None can: the first, which the plan's check refuses.
  t.initial = {0};
  ASSERT_TRUE(map_scene_plan_steps(t, x, {s}, ops));
  EXPECT_EQ(ops, std::vector<std::size_t>{0});
  s.action = "push";
  EXPECT_FALSE(map_scene_plan_steps(t, x, {s}, ops));
}
