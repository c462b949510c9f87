// Plan steps executed in the physics simulation: the securing hand's force trace through the
// fall detector, Algorithm 1's graph update, and unintended falls.
#include <gtest/gtest.h>

#include <string>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/plan_execution.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {
namespace {

Scene example(const std::string& name) {
  return load_scene(test::source_path("examples/scenes/" + name + ".json"));
}

// A board whose centre lies over its pedestal, though only two thirds of its footprint do
// (r_s = 0.67 < 0.7: UD suspects the box on top of holding it down), and the box on its end.
Scene stable_overhang() {
  return parse_scene(R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "pedestal", "shape": "box", "extents": [0.1, 0.16, 0.1], "position": [0.6, 0.1, 0.85]},
    {"id": "board", "shape": "box", "extents": [0.1, 0.24, 0.03], "position": [0.6, 0.1, 0.915]},
    {"id": "weight", "shape": "box", "extents": [0.08, 0.08, 0.06], "position": [0.6, 0.05, 0.96]}
  ]})",
                     "stable_overhang");
}

ScenePlanStep lift(const std::string& a, const std::string& b, const std::string& hand) {
  ScenePlanStep s;
  s.action = "lift";
  s.arguments = {a, b, hand};
  return s;
}

ScenePlanStep safe_lift(const std::string& a, const std::string& b, const std::string& hand,
                        const std::string& securing, const std::string& secured) {
  ScenePlanStep s = lift(a, b, hand);
  s.safe = true;
  s.acting_hand = hand;
  s.securing_hand = securing;
  s.supporter = a;
  s.secured = secured;
  return s;
}

bool has_edge(const SupportGraph& g, const std::string& a, const std::string& b,
              SupportLabel label) {
  const int u = g.find(a), v = g.find(b);
  const auto e = u >= 0 && v >= 0 ? g.edge(u, v) : std::nullopt;
  return e && e->label == label;
}

TEST(PlanExecution, Fig1ContainerFallsIntoTheSecuringHand) {
  PlanExecutor x(example("fig1_coffee_filters"), Eigen::Isometry3d::Identity());
  const int container = x.world().scene().find("container");
  // The analysis suspects the filters of holding the container down (UD).
  ASSERT_TRUE(has_edge(x.support_graph(), "filters", "container", SupportLabel::kUncertain));
  const StepRecord r =
      x.execute(safe_lift("filters", "container", "right", "left", "container"), "step 1");
  ASSERT_TRUE(r.monitor);
  EXPECT_TRUE(r.monitor->verdict.fell);
  EXPECT_GT(r.monitor->verdict.max_filtered, x.params().fall_detector.threshold);
  ASSERT_TRUE(r.monitor->corrected);
  // Algorithm 1: the fall confirms the edge; the hand now holds the container up.
  EXPECT_TRUE(has_edge(r.monitor->graphs.corrected_initial, "filters", "container",
                       SupportLabel::kCertain));
  EXPECT_TRUE(has_edge(r.monitor->graphs.resulting, "left", "container", SupportLabel::kCertain));
  EXPECT_TRUE(x.world().held(container));
  EXPECT_FALSE(x.world().present(x.world().scene().find("filters")));
  EXPECT_TRUE(r.unintended_falls.empty());
  // What the planner starts from: the hand supports the container, the filters are in the
  // right hand.
  const SupportGraph g = x.support_graph();
  EXPECT_TRUE(has_edge(g, "left", "container", SupportLabel::kCertain));
  EXPECT_EQ(g.supporters(g.find("container")).size(), 1u);
  EXPECT_TRUE(has_edge(g, "right", "filters", SupportLabel::kCertain));
  EXPECT_NE(x.planning_problem().find("(holding right filters)"), std::string::npos);
  EXPECT_FALSE(x.cleared());

  // The next plan puts it away with that hand.
  ScenePlanStep put;
  put.action = "put-away";
  put.arguments = {"left", "container"};
  const StepRecord p = x.execute(put, "step 2");
  EXPECT_FALSE(x.world().present(container));
  EXPECT_TRUE(p.unintended_falls.empty());
}

// The securing hand holds where the step's details say (secure_poses' way "secure"), as the
// plan checked it, and the object still falls into it.
TEST(PlanExecution, TheSecuringHandHoldsWhereThePlanSays) {
  for (int way : {0, 1}) {
    SCOPED_TRACE(way);
    PlanExecutor x(example("fig1_coffee_filters"), Eigen::Isometry3d::Identity());
    const Object container =
        x.world().scene().objects[static_cast<std::size_t>(x.world().scene().find("container"))];
    ScenePlanStep step = safe_lift("filters", "container", "right", "left", "container");
    step.details = "{\"secure\": " + std::to_string(way) + "}";
    const StepRecord r = x.execute(step, "step 1");
    ASSERT_TRUE(r.securing_target);
    const HandTarget expected =
        secure_poses(container, Eigen::Isometry3d::Identity())[static_cast<std::size_t>(way)];
    EXPECT_TRUE(r.securing_target->position.isApprox(expected.position, 1e-6));
    EXPECT_TRUE(r.securing_target->approach.isApprox(expected.approach, 1e-6));
    ASSERT_TRUE(r.monitor);
    EXPECT_TRUE(r.monitor->verdict.fell);
    EXPECT_TRUE(x.world().held(x.world().scene().find("container")));
    EXPECT_TRUE(r.unintended_falls.empty());
  }
}

TEST(PlanExecution, AStableOverhangDoesNotFallAndTheEdgeIsRemoved) {
  PlanExecutor x(stable_overhang(), Eigen::Isometry3d::Identity());
  ASSERT_TRUE(has_edge(x.support_graph(), "weight", "board", SupportLabel::kUncertain));
  const StepRecord r = x.execute(safe_lift("weight", "board", "left", "right", "board"), "step 1");
  ASSERT_TRUE(r.monitor);
  EXPECT_FALSE(r.monitor->verdict.fell);
  EXPECT_LT(r.monitor->verdict.max_filtered, x.params().fall_detector.threshold);
  ASSERT_TRUE(r.monitor->corrected);
  const auto& g = r.monitor->graphs.corrected_initial;
  EXPECT_FALSE(g.has_edge(g.find("weight"), g.find("board")));
  EXPECT_FALSE(x.world().held(x.world().scene().find("board")));  // released
  EXPECT_TRUE(r.unintended_falls.empty());
  EXPECT_TRUE(r.moved.empty());
}

TEST(PlanExecution, APlainLiftKnocksNothingOver) {
  PlanExecutor x(example("fig3a_stack"), Eigen::Isometry3d::Identity());
  const StepRecord r = x.execute(lift("box_c", "box_b", "right"), "step 1");
  EXPECT_FALSE(r.monitor);
  EXPECT_TRUE(r.moved.empty());
  EXPECT_TRUE(r.unintended_falls.empty());
  EXPECT_EQ(r.object, "box_c");
  EXPECT_EQ(r.scene_after.find("box_c"), -1);
  EXPECT_NE(r.scene_after.find("box_b"), -1);
  EXPECT_TRUE(x.fallen().empty());
}

TEST(PlanExecution, AnUnsecuredDropIsAnUnintendedFall) {
  // Lifting the filters with one hand: nothing holds the container's end down any more.
  PlanExecutor x(example("fig1_coffee_filters"), Eigen::Isometry3d::Identity());
  const StepRecord r = x.execute(lift("filters", "container", "right"), "step 1");
  ASSERT_EQ(r.unintended_falls.size(), 1u);
  EXPECT_EQ(r.unintended_falls[0], "container");
  ASSERT_FALSE(r.moved.empty());
  EXPECT_TRUE(r.moved[0].unintended);
  EXPECT_GT(r.moved[0].displacement.angle_deg, x.params().motion.angle_deg);
  EXPECT_EQ(x.fallen(), std::vector<std::string>{"container"});
}

TEST(PlanExecution, PushMovesTheObjectAwayFromTheRobot) {
  PlanExecutor x(example("fig3a_stack"), Eigen::Isometry3d::Identity());
  const int c = x.world().scene().find("box_c");
  const Eigen::Vector3d before = x.world().pose(c).position;
  ScenePlanStep push;
  push.action = "push";
  push.arguments = {"box_c", "box_b", "right"};
  const StepRecord r = x.execute(push, "step 1");
  const Eigen::Vector3d moved = x.world().pose(c).position - before;
  EXPECT_GT(moved.x(), 0.8 * x.params().push_distance);  // the robot stands at the origin
  EXPECT_LT(std::abs(moved.z()), 0.005);
  EXPECT_NE(x.planning_problem().find("(pushed box_c)"), std::string::npos);
  EXPECT_TRUE(r.unintended_falls.empty());
}

TEST(PlanExecution, UnknownObjectsAndActionsAreBadInput) {
  PlanExecutor x(example("fig3a_stack"), Eigen::Isometry3d::Identity());
  const double settled = x.world().time();  // the initial settling
  try {
    x.execute(lift("ghost", "box_b", "right"), "step 4 (lift ghost box_b right)");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("step 4 (lift ghost box_b right)"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ghost"), std::string::npos);
  }
  ScenePlanStep s = lift("box_c", "box_b", "middle");
  EXPECT_THROW(x.execute(s, "step 1"), Error);
  s = lift("box_c", "box_b", "right");
  s.action = "juggle";
  EXPECT_THROW(x.execute(s, "step 1"), Error);
  EXPECT_THROW(x.execute(lift("table", "box_b", "right"), "step 1"), Error);
  // Nothing moved: a bad step is found before the hands move.
  EXPECT_EQ(x.world().time(), settled);
}

TEST(PlanExecution, AStepTheWorldNoLongerAllowsFails) {
  PlanExecutor x(example("fig3a_stack"), Eigen::Isometry3d::Identity());
  x.execute(lift("box_c", "box_b", "right"), "step 1");
  EXPECT_THROW(x.execute(lift("box_c", "box_b", "left"), "step 2"), StepFailure);   // gone
  EXPECT_THROW(x.execute(lift("box_b", "box_a", "right"), "step 2"), StepFailure);  // busy hand
}

// The domain lets a hand take what the other one carries (lift X from the hand): a hand-over,
// in which nothing in the world moves; the other hand is free then.
TEST(PlanExecution, AHandTakesWhatTheOtherOneCarries) {
  PlanExecutor x(example("fig3a_stack"), Eigen::Isometry3d::Identity());
  EXPECT_FALSE(x.execute(lift("box_c", "box_b", "right"), "step 1").hand_over);
  const StepRecord r = x.execute(lift("box_c", "right", "left"), "step 2");
  EXPECT_TRUE(r.hand_over);  // not a lift from the pile: the closed loop does not count it
  EXPECT_TRUE(r.exit_path.empty());
  EXPECT_TRUE(r.unintended_falls.empty());
  ScenePlanStep put;
  put.action = "put-away";
  put.arguments = {"right", "box_c"};
  EXPECT_THROW(x.execute(put, "step 3"), StepFailure);  // the right hand gave it away
  put.arguments = {"left", "box_c"};
  EXPECT_NO_THROW(x.execute(put, "step 3"));
  EXPECT_NO_THROW(x.execute(lift("box_b", "box_a", "right"), "step 4"));  // the right is free
  EXPECT_NO_THROW(x.execute(lift("box_a", "table", "left"), "step 5"));
  // No hand-over into a hand that holds something.
  try {
    x.execute(lift("box_b", "right", "left"), "step 6");
    ADD_FAILURE() << "a busy hand took an object";
  } catch (const StepFailure& e) {
    EXPECT_NE(std::string(e.what()).find("the left hand is not free"), std::string::npos)
        << e.what();
  }
}

TEST(PlanExecution, SameStepsSamePoses) {
  auto run = [] {
    PlanExecutor x(example("fig1_coffee_filters"), Eigen::Isometry3d::Identity());
    x.execute(lift("filters", "container", "right"), "step 1");
    return x.world().current_scene();
  };
  const Scene a = run(), b = run();
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].position, b.objects[i].position) << a.objects[i].id;
    EXPECT_EQ(a.objects[i].orientation.coeffs(), b.objects[i].orientation.coeffs());
  }
}

}  // namespace
}  // namespace pileplan::grounding

namespace pileplan::grounding {
namespace {

// A box under a wide lid on two pillars, 4 cm below it: no way out up or sideways.
Scene box_under_lid() {
  return parse_scene(R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "low", "shape": "box", "extents": [0.06, 0.06, 0.06], "position": [0.6, 0, 0.83]},
    {"id": "pillar_a", "shape": "box", "extents": [0.06, 0.06, 0.1], "position": [0.6, 0.2, 0.85]},
    {"id": "pillar_b", "shape": "box", "extents": [0.06, 0.06, 0.1], "position": [0.6, -0.2, 0.85]},
    {"id": "lid", "shape": "box", "extents": [0.5, 0.5, 0.02], "position": [0.6, 0, 0.91]}
  ]})",
                     "box_under_lid");
}

// Lifting the box is refused before anything moves; from then on the graph has the lid go first.
TEST(PlanExecution, AnObjectThatCannotBeTakenOutIsRefusedAndWhatIsAboveGoesFirst) {
  PlanExecutor x(box_under_lid(), Eigen::Isometry3d::Identity());
  const Scene before = x.world().current_scene();
  try {
    x.execute(lift("low", "table", "left"), "step 1");
    FAIL() << "lifted a box from under the lid";
  } catch (const StepFailure& f) {
    EXPECT_EQ(f.kind(), StepFailure::Kind::kBlocked);
    EXPECT_EQ(f.blockers(), std::vector<std::string>{"lid"});
    EXPECT_EQ(f.object(), "low");
    EXPECT_NE(std::string(f.what()).find("low cannot be taken out"), std::string::npos);
  }
  const Scene after = x.world().current_scene();
  for (std::size_t i = 0; i < before.objects.size(); ++i)
    EXPECT_TRUE(after.objects[i].position.isApprox(before.objects[i].position));
  EXPECT_TRUE(has_edge(x.support_graph(), "low", "lid", SupportLabel::kCertain));
  // The lid lifts straight up; then the box does.
  const StepRecord lid = x.execute(lift("lid", "pillar_a", "left"), "step 2");
  ASSERT_EQ(lid.exit_path.size(), 1u);
  EXPECT_GT(lid.exit_path[0].z(), 0.2);
  EXPECT_TRUE(lid.unintended_falls.empty());
  const StepRecord low = x.execute(lift("low", "table", "right"), "step 3");
  EXPECT_FALSE(low.exit_path.empty());
  EXPECT_TRUE(low.unintended_falls.empty());
}

}  // namespace
}  // namespace pileplan::grounding

namespace pileplan::grounding {
namespace {

// Under a static shelf nothing can make way: the step cannot be executed (not a replan).
TEST(PlanExecution, AnObjectUnderAStaticShelfCannotBeTakenOut) {
  Scene s = box_under_lid();
  s.objects.back().is_static = true;  // the lid is a shelf now
  PlanExecutor x(s, Eigen::Isometry3d::Identity());
  try {
    x.execute(lift("low", "table", "left"), "step 1");
    FAIL() << "lifted a box from under a shelf";
  } catch (const StepFailure& f) {
    EXPECT_EQ(f.kind(), StepFailure::Kind::kNotExecutable);
    EXPECT_TRUE(f.blockers().empty());
    EXPECT_NE(std::string(f.what()).find("above it: lid"), std::string::npos) << f.what();
  }
}

}  // namespace
}  // namespace pileplan::grounding

namespace pileplan::grounding {
namespace {

// Fig. 3b: B lies across A's end and holds it down. A cannot be taken out from under B, so B
// goes first; but B may hold A up (UD's top-down edge), and that stays: B is then lifted with A
// secured, not plainly, which would let A fall.
TEST(PlanExecution, WhatBlocksAnObjectAndMayHoldItUpStaysItsUncertainSupporter) {
  PlanExecutor x(example("fig3b_top_down"), Eigen::Isometry3d::Identity());
  ASSERT_TRUE(has_edge(x.support_graph(), "B", "A", SupportLabel::kUncertain));
  try {
    x.execute(lift("A", "C", "left"), "step 1");
    FAIL() << "took A out from under B";
  } catch (const StepFailure& f) {
    ASSERT_EQ(f.kind(), StepFailure::Kind::kBlocked) << f.what();
    EXPECT_EQ(f.blockers(), std::vector<std::string>{"B"});
  }
  const SupportGraph g = x.support_graph();
  EXPECT_TRUE(has_edge(g, "A", "B", SupportLabel::kCertain));
  EXPECT_TRUE(has_edge(g, "B", "A", SupportLabel::kUncertain));
}

}  // namespace
}  // namespace pileplan::grounding

namespace pileplan::grounding {
namespace {

// The premise of EquilibriumSupport.WhatASafeLiftWouldStillDropIsPlannedWith in
// physics: securing cyl_2 while box_6 is lifted does not keep box_8, which leans on box_6.
TEST(PlanExecution, SecuringOneSupporterDoesNotHoldWhatLeansOnTheLiftedObject) {
  PlanExecutor x(load_scene(test::source_path("tests/data/scenes/held_and_lifted.json")),
                 Eigen::Isometry3d::Identity());
  const StepRecord r = x.execute(safe_lift("box_6", "table", "right", "left", "cyl_2"), "step 1");
  EXPECT_EQ(r.unintended_falls, std::vector<std::string>{"box_8"});
}

}  // namespace
}  // namespace pileplan::grounding
