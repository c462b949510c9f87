// The closed loop: plan, execute in the simulation, monitor, replan, until the pile is clear.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/closed_loop.h"
#include "pileplan/grounding/pile_plugin.h"
#include "pileplan/grounding/reach_check.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/planner/pddl.h"

namespace pileplan::grounding {
namespace {

struct Fixture {
  planner::Domain domain = planner::load_domain(test::source_path("domains/pile.pddl"));
  RobotModel robot =
      RobotModel::from_urdf_file(test::source_path("examples/robots/armar3_upper_body.urdf"));
  BimanualConfig config =
      BimanualConfig::from_json_file(test::source_path("examples/robots/armar3_upper_body.json"));
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

Scene example(const std::string& name) {
  return load_scene(test::source_path("examples/scenes/" + name + ".json"));
}

ClosedLoopOptions clear_options() {
  ClosedLoopOptions o;
  o.planning.clear = true;
  o.planning.ik.hip = HipMode::kFull;
  return o;
}

ClosedLoopResult run(const Scene& scene, const ClosedLoopOptions& o) {
  const Fixture& f = fixture();
  return run_closed_loop(f.domain, scene, f.robot, f.config, o);
}

TEST(ClosedLoop, ClearsAStackTopDownWithoutFalls) {
  const ClosedLoopResult r = run(example("fig3a_stack"), clear_options());
  EXPECT_EQ(r.outcome, LoopOutcome::kGoalReached) << r.message;
  EXPECT_TRUE(r.cleared);
  EXPECT_EQ(r.lifts, 3);
  EXPECT_EQ(r.unintended_falls, 0);
  EXPECT_EQ(r.replans, 0);
  // Top down: box_c first, box_a last.
  std::vector<std::string> lifted;
  for (const auto& s : r.steps)
    if (s.record.step.action == "lift") lifted.push_back(s.record.object);
  EXPECT_EQ(lifted, (std::vector<std::string>{"box_c", "box_b", "box_a"}));
}

TEST(ClosedLoop, Fig1SecuresTheContainerAndPutsItAwayFromTheHand) {
  const ClosedLoopResult r = run(example("fig1_coffee_filters"), clear_options());
  EXPECT_EQ(r.outcome, LoopOutcome::kGoalReached) << r.message;
  EXPECT_TRUE(r.cleared);
  EXPECT_EQ(r.unintended_falls, 0);
  EXPECT_GE(r.safe_steps, 1);
  std::string hand;  // the hand that caught the container
  bool put_from_that_hand = false;
  for (const auto& s : r.steps) {
    const auto& m = s.record.monitor;
    if (m && m->secured == "container" && m->verdict.fell) hand = m->securing_hand;
    if (!hand.empty() && s.record.step.action == "put-away" && s.record.object == "container")
      put_from_that_hand = s.record.step.arguments[0] == hand;
  }
  EXPECT_FALSE(hand.empty());
  EXPECT_TRUE(put_from_that_hand);
}

TEST(ClosedLoop, WithoutUncertaintyDetectionTheContainerFalls) {
  ClosedLoopOptions o = clear_options();
  o.execution.support.uncertainty_detection = false;
  const ClosedLoopResult r = run(example("fig1_coffee_filters"), o);
  EXPECT_EQ(r.safe_steps, 0);
  EXPECT_GE(r.unintended_falls, 1);
  EXPECT_NE(std::find(r.fallen.begin(), r.fallen.end(), "container"), r.fallen.end());
  // The fall made the loop plan again from the world as it was.
  EXPECT_GE(r.replans, 1);
  EXPECT_TRUE(r.cleared) << r.message;
}

// The paper's top-down case: without UD the graph has the container holding the filters up,
// the filters are lifted first and the container falls; the removal truth of the scene before
// that step agrees that it falls without them.
TEST(ClosedLoop, AFallIsExplainedByTheRemovalTruthAndThePlanningGraph) {
  ClosedLoopOptions o = clear_options();
  o.execution.support.uncertainty_detection = false;
  o.explain_falls = true;
  const ClosedLoopResult r = run(example("fig1_coffee_filters"), o);
  int explained = 0;
  for (const auto& s : r.steps) {
    ASSERT_EQ(s.falls_explained.size(), s.record.unintended_falls.size());
    for (std::size_t i = 0; i < s.falls_explained.size(); ++i) {
      const FallExplanation& e = s.falls_explained[i];
      EXPECT_EQ(e.id, s.record.unintended_falls[i]);
      if (e.id != "container") continue;
      EXPECT_EQ(s.record.object, "filters");
      EXPECT_EQ(e.truth, FallTruth::kFalls);
      EXPECT_EQ(e.graph, FallGraph::kReversed);
      ++explained;
    }
  }
  EXPECT_EQ(explained, 1);
  // Off by default: nothing explained, the same run otherwise.
  o.explain_falls = false;
  const ClosedLoopResult plain = run(example("fig1_coffee_filters"), o);
  ASSERT_EQ(plain.steps.size(), r.steps.size());
  for (const auto& s : plain.steps) EXPECT_TRUE(s.falls_explained.empty());
  EXPECT_EQ(closed_loop_to_text(plain).find("removal truth"), std::string::npos);
  EXPECT_NE(closed_loop_to_text(r).find("container fell: removal truth falls without filters, "
                                        "planning graph reversed"),
            std::string::npos);
}

TEST(ClosedLoop, NoFallReplansFromTheCorrectedGraph) {
  const Scene s = parse_scene(R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "pedestal", "shape": "box", "extents": [0.1, 0.16, 0.1], "position": [0.6, 0.1, 0.85]},
    {"id": "board", "shape": "box", "extents": [0.1, 0.24, 0.03], "position": [0.6, 0.1, 0.915]},
    {"id": "weight", "shape": "box", "extents": [0.08, 0.08, 0.06], "position": [0.6, 0.05, 0.96]}
  ]})",
                              "stable_overhang");
  const ClosedLoopResult r = run(s, clear_options());
  EXPECT_EQ(r.outcome, LoopOutcome::kGoalReached) << r.message;
  ASSERT_FALSE(r.steps.empty());
  const LoopStep& first = r.steps[0];
  ASSERT_TRUE(first.record.monitor);
  EXPECT_FALSE(first.record.monitor->verdict.fell);
  EXPECT_NE(first.replan.find("no fall"), std::string::npos);
  EXPECT_EQ(r.replans, 1);
  // The next plan lifts the board with one hand: the edge was refuted.
  for (std::size_t i = 1; i < r.steps.size(); ++i) EXPECT_FALSE(r.steps[i].record.step.safe);
  EXPECT_EQ(r.unintended_falls, 0);
}

// The executor's reach check, the plan's own checks off (with them, there is no plan). A step
// out of reach is planned around once (the world may have crept since the plan was checked);
// the same step out of reach again, nothing done between, ends the loop.
TEST(ClosedLoop, ARobotThatCannotReachStopsAtTheFirstStep) {
  ClosedLoopOptions o = clear_options();
  o.planning.base_in_world = robot_pose(-3, 0, 0, 0);
  const ClosedLoopResult planned = run(example("fig3a_stack"), o);
  EXPECT_EQ(planned.outcome, LoopOutcome::kNoPlan);
  EXPECT_NE(planned.message.find("never reached: (away box_a)"), std::string::npos)
      << planned.message;
  o.planning.plugin.check_plain_steps = false;
  const ClosedLoopResult r = run(example("fig3a_stack"), o);
  EXPECT_EQ(r.outcome, LoopOutcome::kUnreachable);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0].replan.rfind("out of reach now: step 1 (lift box_c", 0), 0u)
      << r.steps[0].replan;
  EXPECT_EQ(r.replans, 1);
  EXPECT_EQ(r.lifts, 0);
  EXPECT_NE(r.message.find("step 1 (lift box_c"), std::string::npos) << r.message;
  EXPECT_FALSE(r.cleared);
}

TEST(ClosedLoop, SameSceneSameReport) {
  const Scene s = example("fig1_coffee_filters");
  EXPECT_EQ(closed_loop_to_json(run(s, clear_options())),
            closed_loop_to_json(run(s, clear_options())));
}

// What the plugin accepts of a mutual pair's safe lifts (lifting one with the other secured),
// the executor's reach check accepts in the same world, from the plan's own solution; the
// securing hand keeps clear of the one lifted, which is there until the lift. The support cycle
// once counted it as gone before its own lift: in box_4 <-> box_11 the plugin accepted a
// securing pose 11 cm inside box_11, and the executor then stopped the run.
TEST(ClosedLoop, TheSecuringHandKeepsClearOfTheObjectLiftedFromAMutualPair) {
  const Fixture& f = fixture();
  IkOptions ik;
  ik.hip = HipMode::kFull;
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  SupportParams eq;
  eq.strategy = SupportStrategy::kEquilibrium;
  ReachCheck reach(f.robot, f.config, ik, base, {}, true);
  // The safe lifts of the pair a <-> b the plugin accepts, each checked by the executor.
  auto accepted = [&](const Scene& s, const SupportGraph& g, PilePlugin& plugin,
                      const std::string& a, const std::string& b) {
    auto object = [&](const std::string& id) {
      return *std::find_if(s.objects.begin(), s.objects.end(),
                           [&](const Object& o) { return o.id == id; });
    };
    int n = 0;
    for (const auto& [lifted, secured] : {std::pair{a, b}, std::pair{b, a}})
      for (const std::string h : {"left", "right"}) {
        const std::string other = h == "left" ? "right" : "left";
        const planner::SafeStepQuery q{"lift", {lifted, secured, h}, h, other, lifted, secured};
        SCOPED_TRACE(q.ipc() + " securing " + secured);
        const planner::StepAnnotation ann = plugin.check_safe_step(q);
        if (!ann.applicable) continue;
        ++n;
        const auto d = nlohmann::json::parse(ann.details);
        std::map<std::string, double> joints;
        for (std::size_t i = 0; i < d["ik"]["joint_names"].size(); ++i)
          joints[d["ik"]["joint_names"][i]] = d["ik"]["joint_values"][i];
        // The world at the step: what it needs away is gone, and so is what the lifted object
        // holds up other than the secured one (the lift's preconditions).
        std::set<std::string> away;
        for (const auto& fact : ann.needs) away.insert(fact.args.begin(), fact.args.end());
        const int from = g.find(lifted);
        for (const auto& e : g.edges())
          if (e.from == from && g.name(e.to) != secured) away.insert(g.name(e.to));
        Scene world = s;
        std::erase_if(world.objects, [&](const Object& o) { return away.count(o.id) > 0; });
        const Object target = object(lifted), held = object(secured);
        PlannedReach planned;
        planned.joints = joints;
        if (d.contains("grasp")) planned.grasp = d["grasp"];
        if (d.contains("secure")) planned.secure = d["secure"];
        const auto why = reach.unreachable(h == "left" ? Hand::kLeft : Hand::kRight, target,
                                           Approach::kFromAbove, &held, &world, planned);
        EXPECT_FALSE(why) << *why;
      }
    return n;
  };
  for (const auto& [file, a, b] : {std::tuple{"mutual_pair_beside", "box_2", "box_4"},
                                   std::tuple{"mutual_pair_secured_under", "box_4", "box_11"}}) {
    SCOPED_TRACE(file);
    const Scene s =
        load_scene(test::source_path(std::string("tests/data/scenes/") + file + ".json"));
    const SupportGraph g = planning_graph(analyse_support(s, eq));
    ASSERT_TRUE(g.has_edge(g.find(a), g.find(b)));
    ASSERT_TRUE(g.has_edge(g.find(b), g.find(a)));
    PilePlugin plugin(s, g, f.robot, f.config, ik, base, {});
    const int n = accepted(s, g, plugin, a, b);
    if (std::string(file) == "mutual_pair_beside") {
      EXPECT_GT(n, 0);  // the lift that clears this pile
    } else {
      // The lift of box_11 by the right hand, the left securing box_4, was accepted through it:
      // the hand at box_4's side facing the robot passes through box_11. Accepted now only
      // where the hand holds box_4 elsewhere (and the executor's check above agreed).
      const planner::StepAnnotation through = plugin.check_safe_step(
          {"lift", {"box_11", "box_4", "right"}, "right", "left", "box_11", "box_4"});
      if (through.applicable) {
        EXPECT_NE(nlohmann::json::parse(through.details)["secure"].get<int>(), 0)
            << through.details;
      } else {
        EXPECT_NE(through.reason.find("box_11"), std::string::npos) << through.reason;
      }
    }
  }
}

}  // namespace
}  // namespace pileplan::grounding

namespace pileplan::grounding {
namespace {

// A box far to the robot's right: unchecked, the plan lifts it with the left hand, which cannot
// reach it; the right hand can, and the loop takes it with that one instead of giving up. With
// the plan's reach checks, the plan says right from the start.
// The executor's hand takes the object where the plan's grasp point is: the bar behind the post
// at a quarter of its length from its centre, with no replan.
TEST(ClosedLoop, TheHandTakesTheBarAtThePlansGraspPoint) {
  ClosedLoopOptions o = clear_options();
  o.planning.clear = false;
  o.planning.goal = "(away bar)";
  const ClosedLoopResult r =
      run(load_scene(test::source_path("tests/data/scenes/bar_behind_a_post.json")), o);
  ASSERT_FALSE(r.steps.empty()) << r.message;
  EXPECT_EQ(r.outcome, LoopOutcome::kGoalReached) << r.message;
  EXPECT_EQ(r.replans, 0);
  const StepRecord& lift = r.steps.front().record;
  EXPECT_EQ(lift.step.ipc().rfind("(lift bar ", 0), 0U) << lift.step.ipc();
  EXPECT_NEAR(std::abs(lift.acting_target.position.y() + 0.1), 0.11, 2e-3);
  EXPECT_EQ(r.unintended_falls, 0);
}

TEST(ClosedLoop, WhatThePlannedHandCannotReachTheOtherHandLifts) {
  const Scene s = parse_scene(R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "box", "shape": "box", "extents": [0.05, 0.05, 0.08], "position": [0.55, -0.55, 0.84]}
  ]})",
                              "far_right");  // too small a top for a grasp off its centre
  const ClosedLoopResult checked = run(s, clear_options());
  ASSERT_FALSE(checked.steps.empty()) << checked.message;
  EXPECT_TRUE(checked.cleared);
  EXPECT_EQ(checked.steps.front().record.step.ipc(), "(lift box table right)");
  EXPECT_EQ(checked.plans, 1);
  ClosedLoopOptions o = clear_options();
  o.planning.plugin.check_plain_steps = false;
  const ClosedLoopResult r = run(s, o);
  ASSERT_FALSE(r.steps.empty()) << r.message;
  EXPECT_EQ(r.outcome, LoopOutcome::kGoalReached) << r.message;
  EXPECT_TRUE(r.cleared);
  EXPECT_EQ(r.steps.front().record.step.ipc(), "(lift box table right)");
  EXPECT_EQ(r.plans, 2);  // the plan said left; the rest of it was made again
}

}  // namespace
}  // namespace pileplan::grounding

namespace pileplan::grounding {
namespace {

// Lifting `low` off the table in front of the robot, with `obstacle` (a box's JSON) beside it.
Scene low_box_and(const std::string& obstacle) {
  return parse_scene(R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "low", "shape": "box", "extents": [0.06, 0.06, 0.06], "position": [0.62, -0.2, 0.83]},
    )" + obstacle + "]}",
                     "low box");
}

ScenePlanStep lift_low() {
  ScenePlanStep lift;
  lift.action = "lift";
  lift.arguments = {"low", "table", "right"};
  return lift;
}

// The executor's reach check keeps clear of the world as it is now: a wall between the robot
// and a small box stops a lift of the box, naming the wall; without the pile's objects as
// obstacles (the paper's reach), the lift runs.
TEST(ClosedLoop, TheExecutorsReachCheckKeepsClearOfTheWorldNow) {
  const Scene s = low_box_and(
      R"({"id": "wall", "shape": "box", "extents": [0.04, 0.6, 0.4], "position": [0.52, -0.2, 1.0]})");
  const ScenePlanStep lift = lift_low();
  const Fixture& f = fixture();
  IkOptions ik;
  ik.hip = HipMode::kFull;
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  ReachCheck strict(f.robot, f.config, ik, base, {}, true);
  const ClosedLoopResult r = execute_plan(s, {lift}, base, {}, &strict);
  EXPECT_EQ(r.outcome, LoopOutcome::kUnreachable);
  EXPECT_NE(r.message.find("clear of the links and objects (closest: "), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("wall"), std::string::npos) << r.message;
  ReachCheck loose(f.robot, f.config, ik, base, {}, false);
  const ClosedLoopResult ok = execute_plan(s, {lift}, base, {}, &loose);
  EXPECT_EQ(ok.outcome, LoopOutcome::kPlanExecuted) << ok.message;
}

// At the step the check keeps half the planning clearance: objects creep by millimetres between
// planning and acting. The arm passes over a wall 27.75 cm high 5-10 mm clear of it: reachable
// with the planning clearance 1 cm (5 mm kept), not with 2 cm (1 cm kept).
TEST(ClosedLoop, TheExecutorsReachCheckKeepsHalfThePlanningClearance) {
  const Scene s = low_box_and(
      R"({"id": "wall", "shape": "box", "extents": [0.04, 0.6, 0.2775], "position": [0.52, -0.2, 0.93875]})");
  const ScenePlanStep lift = lift_low();
  const Fixture& f = fixture();
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  IkOptions ik;
  ik.hip = HipMode::kFull;
  ik.min_clearance = 0.01;
  ReachCheck half(f.robot, f.config, ik, base, {}, true);
  EXPECT_EQ(execute_plan(s, {lift}, base, {}, &half).outcome, LoopOutcome::kPlanExecuted);
  ik.min_clearance = 0.02;
  ReachCheck full(f.robot, f.config, ik, base, {}, true);
  const ClosedLoopResult r = execute_plan(s, {lift}, base, {}, &full);
  EXPECT_EQ(r.outcome, LoopOutcome::kUnreachable);
  EXPECT_NE(r.message.find("wall"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace pileplan::grounding
