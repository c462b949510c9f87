// Safe bimanual plans for pile scenes (paper Sec. IV): the Fig. 1 lift, a well-supported
// container, an unreachable securing pose, clearing a pile, α10S unknown edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <vector>

#include "../common/random_pile.h"
#include "../common/run_cli.h"
#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/pile_plugin.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/planner/ground_validate.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/plugin_task.h"

using namespace pileplan;
using namespace pileplan::grounding;
using pileplan::test::source_path;

namespace {

// "plan --domain domains/pile.pddl --scene SCENE --robot ARMAR-III": what the CLI tests run.
std::string plan_args(const std::string& scene) {
  return "plan --domain " + source_path("domains/pile.pddl") + " --scene " + scene + " --robot " +
         source_path("examples/robots/armar3_upper_body.urdf");
}

struct ScenePlan {
  planner::PluginTask t;
  planner::PlanResult r;
  std::vector<std::string> steps;
};

ScenePlan plan_scene(const std::string& scene_name, const std::string& goal,
                     PilePluginOptions options = {}, SupportParams support = {}) {
  const Scene scene = load_scene(source_path("examples/scenes/" + scene_name + ".json"));
  const std::string urdf = source_path("examples/robots/armar3_upper_body.urdf");
  const RobotModel robot = RobotModel::from_urdf_file(urdf);
  IkOptions ik;
  ik.hip = HipMode::kFull;
  PilePlugin plugin(scene, analyse_support(scene, support).graph, robot,
                    BimanualConfig::from_json_file(BimanualConfig::default_path_for(urdf)), ik,
                    Eigen::Isometry3d::Identity(), options);
  planner::CachingPlugin cache(plugin);
  const planner::Domain d = planner::load_domain(source_path("domains/pile.pddl"));
  ScenePlan s{planner::build_plugin_task(d, cache, goal), {}, {}};
  s.r = planner::plan(s.t.task);
  s.steps = planner::plan_steps(s.t.task, s.r.plan);
  if (s.r.status == planner::PlanStatus::kSolved) {
    const auto v = planner::validate_ground_plan(s.t.task, s.r.plan);
    EXPECT_TRUE(v.valid) << v.message;
  }
  return s;
}

}  // namespace

TEST(SafePlan, Fig1LiftIsOneSafeBimanualStep) {
  const ScenePlan s = plan_scene("fig1_coffee_filters", "(holding right filters)");
  ASSERT_EQ(s.r.status, planner::PlanStatus::kSolved);
  ASSERT_EQ(s.r.plan.size(), 1u);
  EXPECT_EQ(s.steps[0].rfind("(lift filters ", 0), 0u) << s.steps[0];
  const planner::SafeVariant* v = s.t.expansion.find(s.r.plan[0]);
  ASSERT_NE(v, nullptr);
  // The filters lie right of the robot's centre (y < 0): the right hand lifts, the left secures.
  EXPECT_EQ(v->acting_hand, "right");
  EXPECT_EQ(v->securing_hand, "left");
  EXPECT_EQ(v->secured, "container");
  const auto d = nlohmann::json::parse(v->details);
  EXPECT_TRUE(d["ik"]["feasible"]);
  EXPECT_EQ(d["ik"]["joint_values"].size(), 17u);
  EXPECT_LE(d["ik"]["residuals"]["left"]["position"].get<double>(), 1e-3);
  EXPECT_LE(d["ik"]["residuals"]["right"]["position"].get<double>(), 1e-3);
  // Secure pose: at the container's robot-facing side, below its top (z 0.92..1.0).
  const double z = d["secure_pose"]["position"][2];
  EXPECT_GT(z, 0.92);
  EXPECT_LT(z, 1.0);
}

TEST(SafePlan, AWellSupportedContainerNeedsOneHand) {
  const ScenePlan s = plan_scene("fig1_container_supported", "(holding right filters)");
  ASSERT_EQ(s.r.status, planner::PlanStatus::kSolved);
  ASSERT_EQ(s.r.plan.size(), 1u);
  EXPECT_EQ(s.t.expansion.find(s.r.plan[0]), nullptr);
  EXPECT_EQ(s.t.uncertain.size(), 0u);
}

TEST(SafePlan, AnUnreachableSecurePoseMakesTheSafeStepInapplicable) {
  PilePluginOptions far;
  far.manipulation.hand_standoff = 1.5;  // the securing hand would be 1.5 m from the container
  const ScenePlan s = plan_scene("fig1_coffee_filters", "(holding right filters)", far);
  EXPECT_EQ(s.r.status, planner::PlanStatus::kUnsolvable);
  EXPECT_TRUE(s.t.expansion.variants.empty());
  ASSERT_FALSE(s.t.expansion.rejected.empty());
  EXPECT_NE(s.t.expansion.rejected[0].second.find("no bimanual IK solution"), std::string::npos);
}

TEST(SafePlan, ClearsAPileOfTenWithSafeStepsWhereNeeded) {
  const ScenePlan s = plan_scene("pile_of_ten", "(and (away book) (away board) (away tea))");
  ASSERT_EQ(s.r.status, planner::PlanStatus::kSolved);
  int safe = 0;
  for (std::size_t k : s.r.plan)
    if (const auto* v = s.t.expansion.find(k)) {
      ++safe;
      EXPECT_EQ(v->secured, "board");  // the book may hold the board up from above
    }
  EXPECT_EQ(safe, 1);
}

TEST(SafePlan, UnknownEdgesOfA10SAreUncertainFacts) {
  SupportParams a10s;
  a10s.strategy = SupportStrategy::kAlphaSupport;
  const ScenePlan s = plan_scene("row_of_boxes", "(and)", {}, a10s);
  EXPECT_GT(s.t.uncertain.size(), 0u);
  for (auto f : s.t.uncertain) EXPECT_EQ(s.t.task.fact_names[f].rfind("(supp ", 0), 0u);
}

// Pushing box_b (on box_a) from the front: IK around what never moves brings the arm within
// the clearance of box_a, and another way around it is sought and found. With no way around
// sought, the push would need box_a put away first, the box it stands on.
TEST(SafePlan, AWayAroundAnObjectInTheArmsWayIsSought) {
  const Scene scene = load_scene(source_path("examples/scenes/fig3a_stack.json"));
  const std::string urdf = source_path("examples/robots/armar3_upper_body.urdf");
  const RobotModel robot = RobotModel::from_urdf_file(urdf);
  const BimanualConfig config =
      BimanualConfig::from_json_file(BimanualConfig::default_path_for(urdf));
  const auto graph = analyse_support(scene, {}).graph;
  auto push_b = [&](int max_detour_blockers) {
    PilePluginOptions o;
    o.max_detour_blockers = max_detour_blockers;
    IkOptions ik;
    ik.hip = HipMode::kFull;  // as plan --scene
    PilePlugin plugin(scene, graph, robot, config, ik, Eigen::Isometry3d::Identity(), o);
    return plugin.check_step({"push", {"box_b", "box_a", "right"}, "right"});
  };
  const planner::StepAnnotation around = push_b(2);
  EXPECT_TRUE(around.applicable) << around.reason;
  EXPECT_TRUE(around.needs.empty()) << around.reason;
  const auto details = nlohmann::json::parse(around.details);
  EXPECT_GE(details["clearance"]["pre_pose"]["distance"].get<double>(), 0.01);
  EXPECT_GE(details["clearance"]["target_pose"]["distance"].get<double>(), 0.01);
  const planner::StepAnnotation through = push_b(0);
  EXPECT_TRUE(through.applicable) << through.reason;
  ASSERT_EQ(through.needs.size(), 1u) << through.reason;
  EXPECT_EQ(through.needs[0].args, std::vector<std::string>{"box_a"});
  EXPECT_EQ(through.reason, "the hand passes where box_a now is");
  EXPECT_THROW(push_b(-1), Error);
}

// Steps prepared together on two threads (one IK solver pair each) get the answers that asking
// one by one on one thread gives, to the last joint value in the details, from the same number
// of IK problems; a step that was not prepared is still answered.
TEST(SafePlan, StepsPreparedOnTwoThreadsAreAnsweredAsOneByOne) {
  const Scene scene = load_scene(source_path("examples/scenes/pile_of_ten.json"));
  const std::string urdf = source_path("examples/robots/armar3_upper_body.urdf");
  const RobotModel robot = RobotModel::from_urdf_file(urdf);
  const BimanualConfig config =
      BimanualConfig::from_json_file(BimanualConfig::default_path_for(urdf));
  const SupportGraph graph = analyse_support(scene, {}).graph;
  IkOptions ik;
  ik.hip = HipMode::kFull;
  // Some of every kind (a sanitizer build takes a minute for all of them).
  std::vector<planner::StepQuery> plain;
  std::vector<planner::SafeStepQuery> safe;
  int objects = 0;
  for (const auto& o : scene.objects) {
    if (o.is_static || objects == 6) continue;
    ++objects;
    for (const std::string h : {"left", "right"}) {
      // Lifts from two supporters share one reach, solved once, on one thread.
      plain.push_back({"lift", {o.id, "table", h}, h});
      plain.push_back({"lift", {o.id, "pedestal", h}, h});
      if (objects % 2)
        plain.push_back({"push", {o.id, "table", h}, h});
      else
        plain.push_back({"put-away", {h, o.id}, h});
    }
  }
  for (const auto& e : graph.edges()) {
    const std::string from = graph.name(e.from), to = graph.name(e.to);
    if (from == "table" || safe.size() == 8) continue;
    const bool left = safe.size() % 2;
    const std::string h = left ? "left" : "right", other = left ? "right" : "left";
    safe.push_back({"lift", {from, "table", h}, h, other, from, to});
  }
  ASSERT_GT(safe.size(), 4u);
  const planner::StepQuery unprepared = plain.back();
  plain.pop_back();
  PilePluginOptions one, two;
  one.ik_threads = 1;
  two.ik_threads = 2;
  PilePlugin sequential(scene, graph, robot, config, ik, Eigen::Isometry3d::Identity(), one);
  PilePlugin parallel(scene, graph, robot, config, ik, Eigen::Isometry3d::Identity(), two);
  parallel.prepare(plain, safe);
  if (mumps_lock_built())
    EXPECT_GT(parallel.parallel_checks(), plain.size() / 2);
  else
    EXPECT_EQ(parallel.parallel_checks(), 0u);  // no lock, no threads
  auto same = [](const planner::StepAnnotation& a, const planner::StepAnnotation& b) {
    EXPECT_EQ(a.applicable, b.applicable);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.details, b.details);
    ASSERT_EQ(a.needs.size(), b.needs.size());
    for (std::size_t i = 0; i < a.needs.size(); ++i) EXPECT_EQ(a.needs[i].args, b.needs[i].args);
  };
  int applicable = 0;
  for (const auto& q : safe) {
    SCOPED_TRACE(q.ipc() + " securing " + q.secured);
    const planner::StepAnnotation a = sequential.check_safe_step(q);
    applicable += a.applicable;
    same(a, parallel.check_safe_step(q));
  }
  for (const auto& q : plain) {
    SCOPED_TRACE(q.ipc());
    const planner::StepAnnotation a = sequential.check_step(q);
    applicable += a.applicable;
    same(a, parallel.check_step(q));
  }
  EXPECT_GT(applicable, 0);
  same(sequential.check_step(unprepared), parallel.check_step(unprepared));
  EXPECT_EQ(parallel.ik_solves(), sequential.ik_solves());
  EXPECT_EQ(sequential.parallel_checks(), 0u);
  EXPECT_EQ(mumps_locked_calls() > 0, mumps_lock_built());  // Ipopt's calls took the lock
}

TEST(SafePlanCli, JsonStepsCarryHandsAndIk) {
  const auto r = pileplan::test::run_cli(
      plan_args(source_path("examples/scenes/fig1_coffee_filters.json")) + " --clear --format json",
      "safe_cli");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  int safe = 0;
  for (const auto& s : j["steps"]) {
    EXPECT_TRUE(s.contains("branch_point"));
    if (s["safe"]) {
      ++safe;
      EXPECT_EQ(s["action"], "lift");
      // eq has the container and the filters hold each other up: either is lifted while the
      // other hand holds the other (the filters from above, the container from the front).
      const std::string secured = s["secured"], target = s["arguments"][0];
      EXPECT_TRUE((secured == "container" && target == "filters") ||
                  (secured == "filters" && target == "container"))
          << s.dump();
      EXPECT_NE(s["securing_hand"], s["acting_hand"]);
      EXPECT_EQ(s["details"]["secure_pose"]["position"].size(), 3u);
      EXPECT_TRUE(s["details"]["ik"]["feasible"]);
      // The clearance the IK kept, and between which links or objects.
      EXPECT_GE(s["details"]["ik"]["clearance"]["distance"].get<double>(), 0.01);
      EXPECT_EQ(s["details"]["ik"]["clearance"]["between"].size(), 2u);
    }
  }
  EXPECT_EQ(safe, 1);
  const auto bad =
      pileplan::test::run_cli(plan_args(source_path("examples/scenes/fig1_coffee_filters.json")) +
                                  " --goal '(away nothing)'",
                              "safe_cli_bad");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("--goal:1:"), std::string::npos) << bad.err;
}

// Fig. 4 with posts fixed to the table in front of A and at its two ends: every pose of the
// securing hand on A (secure_poses) is inside a post or, from above, in B, and no post can ever
// be put away, so every safe variant securing A is rejected naming the post (the first pose's
// reason), and B (which may hold A) cannot be lifted: no plan. The paper's reach-only check
// (--no-collision) plans through the posts. With the front post only, the hand holds A at its
// end instead.
TEST(SafePlanCli, ASecurePoseThroughANeighbourIsRejectedWithTheReason) {
  // α10N+UD: its uncertain edge B -> A is what a safe step secures against.
  const std::string base = plan_args(source_path("tests/data/scenes/fig4_posts_around.json")) +
                           " --clear --strategy a10n";
  const auto strict = pileplan::test::run_cli(base, "safe_cli_post");
  EXPECT_EQ(strict.exit_code, 10) << strict.err;
  EXPECT_NE(strict.err.find("with the left hand securing a rejected: no collision-free bimanual "
                            "IK solution: right hand at the pre-pose of lift B, left hand "
                            "securing A (closest: hand_l_base and post"),
            std::string::npos)
      << strict.err;
  EXPECT_NE(strict.err.find("never reached, even ignoring what steps delete:"), std::string::npos)
      << strict.err;
  const auto paper = pileplan::test::run_cli(base + " --no-collision", "safe_cli_post_paper");
  EXPECT_EQ(paper.exit_code, 0) << paper.err;
  const auto front =
      pileplan::test::run_cli(plan_args(source_path("tests/data/scenes/fig4_post_in_front.json")) +
                                  " --goal '(away b)' --strategy a10n --format json",
                              "safe_cli_post_front");
  ASSERT_EQ(front.exit_code, 0) << front.err;
  const auto steps = nlohmann::json::parse(front.out)["steps"];
  ASSERT_FALSE(steps.empty());
  EXPECT_TRUE(steps[0]["safe"]);
  EXPECT_EQ(steps[0]["secured"], "a");
  EXPECT_GE(steps[0]["details"]["secure"].get<int>(), 2) << steps[0].dump();  // an end of A
  // Without the post, the hand secures A in front of C (flush with A's face, 2 cm off).
  const auto fig4 = pileplan::test::run_cli(
      plan_args(source_path("examples/scenes/fig4_partial_supporters.json")) + " --clear",
      "safe_cli_fig4");
  EXPECT_EQ(fig4.exit_code, 0) << fig4.err;
}

// Plain lifts are checked too (the default; --check-reach says so): a stack's lower boxes are
// reachable once what they hold up is gone, so the stack is still cleared, with the steps a
// plan uses checked and the others not (deferred checks), or with every step checked.
TEST(SafePlanCli, CheckReachKeepsTheStackClearable) {
  const auto r =
      pileplan::test::run_cli(plan_args(source_path("examples/scenes/fig3a_stack.json")) +
                                  " --clear --check-reach --pile-clearance --format json" +
                                  " --stats " + ::testing::TempDir() + "reach_stats.json",
                              "safe_cli_reach");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["steps"].size(), 6u);
  // Every step reports its clearance: lifts at the pre-pose and target pose, put-away steps at
  // the carry pose, 30 cm above where the hand took the object.
  for (const auto& s : j["steps"]) {
    const auto& c = s["details"]["clearance"];
    if (s["action"] == "lift") {
      EXPECT_GE(c["pre_pose"]["distance"].get<double>(), 0.01) << s;
      EXPECT_GE(c["target_pose"]["distance"].get<double>(), 0.01) << s;
    } else {
      ASSERT_EQ(s["action"], "put-away");
      EXPECT_GE(c["carry_pose"]["distance"].get<double>(), 0.01) << s;
      const std::string object = s["arguments"][1];
      for (const auto& l : j["steps"]) {
        if (l["action"] != "lift" || l["arguments"][0] != object) continue;
        EXPECT_NEAR(s["details"]["carry_pose"]["position"][2].get<double>(),
                    l["details"]["target_pose"]["position"][2].get<double>() + 0.30, 1e-9);
      }
    }
  }
  const auto stats =
      nlohmann::json::parse(std::ifstream(::testing::TempDir() + "reach_stats.json"));
  const auto checked = stats["time"]["checked_steps"].get<int>();
  EXPECT_GE(checked, 3);  // at least the plan's three lifts
  EXPECT_GT(stats["time"]["unchecked_steps"].get<int>(), 0);
  const auto every =
      pileplan::test::run_cli(plan_args(source_path("examples/scenes/fig3a_stack.json")) +
                                  " --clear --check-every-step --format json --stats " +
                                  ::testing::TempDir() + "reach_stats_all.json",
                              "safe_cli_reach_all");
  ASSERT_EQ(every.exit_code, 0) << every.err;
  EXPECT_EQ(nlohmann::json::parse(every.out)["steps"].size(), 6u);
  const auto all =
      nlohmann::json::parse(std::ifstream(::testing::TempDir() + "reach_stats_all.json"));
  EXPECT_EQ(all["time"]["unchecked_steps"].get<int>(), 0);
  EXPECT_GT(all["time"]["checked_steps"].get<int>(), checked);
}

// A wall between the robot and a small box: the arm can reach the box only once the wall is
// gone. With the pile's clearance and plain steps checked, the plan puts the wall away first
// and says why; with the paper's reach-only check it lifts the box at once.
TEST(SafePlanCli, WhatIsInTheArmsWayIsPutAwayFirst) {
  const std::string scene = ::testing::TempDir() + "pileplan_wall.json";
  std::ofstream(scene) << R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "low", "shape": "box", "extents": [0.06, 0.06, 0.06], "position": [0.62, -0.2, 0.83]},
    {"id": "wall", "shape": "box", "extents": [0.04, 0.6, 0.4], "position": [0.52, -0.2, 1.0]}]})";
  const std::string base = plan_args(scene) + " --goal '(away low)' --format json";
  const auto checked = pileplan::test::run_cli(base, "wall1");
  ASSERT_EQ(checked.exit_code, 0) << checked.err;
  const auto j = nlohmann::json::parse(checked.out);
  ASSERT_EQ(j["steps"].size(), 4u) << checked.out;
  EXPECT_EQ(j["steps"][0]["arguments"][0], "wall");
  EXPECT_EQ(j["steps"][2]["action"], "lift");
  EXPECT_EQ(j["steps"][2]["arguments"][0], "low");
  const auto& d = j["steps"][2]["details"];
  EXPECT_EQ(d["needs_away"], nlohmann::json::array({"wall"}));
  EXPECT_GE(d["clearance"]["pre_pose"]["distance"].get<double>(), 0.01);
  EXPECT_GE(d["clearance"]["target_pose"]["distance"].get<double>(), 0.01);
  const auto paper = pileplan::test::run_cli(base + " --no-collision", "wall2");
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_EQ(nlohmann::json::parse(paper.out)["steps"].size(), 2u) << paper.out;
}

// The hand reaches the box under a lamp, but cannot carry it up out of the pile: put-away is
// left out with the reason, and the box cannot be cleared; without the reach check it can.
TEST(SafePlanCli, AnObjectThatCannotBeCarriedOutIsNotPutAway) {
  const std::string base =
      plan_args(source_path("tests/data/scenes/lamp_above_box.json")) + " --goal '(away low)'";
  const auto checked = pileplan::test::run_cli(base, "lamp1");
  EXPECT_EQ(checked.exit_code, 10) << checked.err;
  EXPECT_NE(checked.err.find("(put-away right low) left out: no collision-free IK solution: right "
                             "hand at the carry pose of put-away low (closest: hand_r_base and "
                             "lamp"),
            std::string::npos)
      << checked.err;
  EXPECT_EQ(checked.err.find("(lift low table"), std::string::npos) << checked.err;  // reachable
  const auto unchecked = pileplan::test::run_cli(base + " --no-reach-check --format json", "lamp2");
  ASSERT_EQ(unchecked.exit_code, 0) << unchecked.err;
  const auto steps = nlohmann::json::parse(unchecked.out)["steps"];
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[1]["action"], "put-away");
}

// A box on a stand 1.5 m high: 30 cm above it is out of the arm's reach, so the hand carries it
// only until its bottom clears the post beside it (1 cm above the post's top).
TEST(SafePlanCli, AnObjectTooHighToCarryFarIsCarriedUntilItClearsItsNeighbours) {
  const std::string scene = ::testing::TempDir() + "pileplan_stand.json";
  std::ofstream(scene) << R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "stand", "shape": "box", "extents": [0.1, 0.3, 0.7], "position": [0.66, -0.15, 1.15], "static": true},
    {"id": "top", "shape": "box", "extents": [0.06, 0.06, 0.06], "position": [0.66, -0.2, 1.53]},
    {"id": "post", "shape": "box", "extents": [0.06, 0.06, 0.15], "position": [0.66, -0.08, 1.575], "static": true}]})";
  const auto r = pileplan::test::run_cli(plan_args(scene) + " --goal '(away top)' --format json",
                                         "carry_stand");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto steps = nlohmann::json::parse(r.out)["steps"];
  ASSERT_EQ(steps.size(), 2u) << r.out;
  const auto& put = steps[1];
  ASSERT_EQ(put["action"], "put-away") << put;
  // The lift's target on the box's top (1.56 m), raised to 1 cm above the post's top (1.65 m).
  EXPECT_NEAR(steps[0]["details"]["target_pose"]["position"][2].get<double>(), 1.56, 1e-9);
  EXPECT_NEAR(put["details"]["carry_pose"]["position"][2].get<double>(), 1.56 + 0.16, 1e-9);
  EXPECT_GE(put["details"]["clearance"]["carry_pose"]["distance"].get<double>(), 0.01);
}

// A scene made elsewhere has its table at the origin, where the robot's base is by default:
// planning says so instead of planning with the robot inside the table; the scene's
// robot_pose, or --robot-pose, places the robot in front of it.
TEST(SafePlanCli, ARobotInsideTheTableIsRefusedAndTheScenesRobotPoseIsUsed) {
  const std::string objects = R"("objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0, 0, 0.78], "static": true},
    {"id": "can", "shape": "cylinder", "radius": 0.03, "height": 0.1, "position": [-0.2, 0, 0.85]}])";
  const std::string inside = ::testing::TempDir() + "pileplan_robot_inside.json";
  const std::string placed = ::testing::TempDir() + "pileplan_robot_placed.json";
  std::ofstream(inside) << "{" << objects << "}";
  std::ofstream(placed) << "{" << objects << R"(, "robot_pose": {"position": [-0.8, 0, 0],
    "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}}})";
  auto plan = [](const std::string& scene, const std::string& extra, const std::string& tag) {
    return pileplan::test::run_cli(plan_args(scene) + " --clear" + extra, tag);
  };
  const auto refused = plan(inside, "", "robot_in");
  EXPECT_EQ(refused.exit_code, 3) << refused.err;
  EXPECT_NE(refused.err.find("overlaps the static object \"table\""), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("--robot-pose"), std::string::npos) << refused.err;
  EXPECT_EQ(refused.out, "");
  const auto from_scene = plan(placed, "", "robot_scene");
  EXPECT_EQ(from_scene.exit_code, 0) << from_scene.err;
  const auto from_option = plan(inside, " --robot-pose '-0.8 0 0 0'", "robot_opt");
  EXPECT_EQ(from_option.exit_code, 0) << from_option.err;
  // The paper's reach-only check has no link shapes to place: it plans as before.
  EXPECT_EQ(plan(inside, " --no-collision", "robot_nc").exit_code, 0);
}

TEST(SafePlanCli, NoFallReplansFromTheCorrectedGraphWithOneHand) {
  // Algorithm 1 after the safe lift: the container did not fall, so G_corr drops the uncertain
  // edge, and planning again from it lifts the filters with one hand.
  const std::string dir = ::testing::TempDir();
  const std::string scene = source_path("examples/scenes/fig1_coffee_filters.json");
  ASSERT_EQ(
      pileplan::test::run_cli("support " + scene + " --format json -o " + dir + "g.json", "rp1")
          .exit_code,
      0);
  ASSERT_EQ(pileplan::test::run_cli("correct " + dir +
                                        "g.json --target filters --secured container --hand left "
                                        "--no-fall --emit corrected -o " +
                                        dir + "gcorr.json",
                                    "rp2")
                .exit_code,
            0);
  const auto r =
      pileplan::test::run_cli(plan_args(scene) + " --graph " + dir +
                                  "gcorr.json --goal '(holding right filters)' --format json",
                              "rp3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["steps"].size(), 1u);
  EXPECT_FALSE(j["steps"][0]["safe"]);
}

TEST(SafePlanCli, AProblemFileAddsObjectsFactsAndGoals) {
  const std::string extra = ::testing::TempDir() + "extra.pddl";
  std::ofstream(extra) << "(define (problem extra) (:domain pile)\n  (:objects tray - surface)\n"
                          "  (:init (pushed cup))\n  (:goal (and (away sugar) (pushed cup))))\n";
  const std::string base = plan_args(source_path("examples/scenes/fig1_coffee_filters.json")) +
                           " --no-collision --problem " + extra;
  const auto r = pileplan::test::run_cli(base + " --goal '(away cup)' --format json", "extra1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> away;
  const auto plan_json = nlohmann::json::parse(r.out);
  for (const auto& s : plan_json["steps"])
    if (s["action"] == "put-away") away.insert(s["arguments"][1].get<std::string>());
  EXPECT_EQ(away, (std::set<std::string>{"cup", "sugar"}));  // both goals, and no push needed
  // Only the file's goal.
  EXPECT_EQ(pileplan::test::run_cli(base, "extra2").exit_code, 0);
  // A syntax error in the file names it with line and column.
  std::ofstream(extra) << "(define (problem x) (:domain pile)\n (:goal (away cup))";
  const auto bad = pileplan::test::run_cli(base, "extra3");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find(extra + ":1:1: error:"), std::string::npos) << bad.err;
}

// Scene planning analyses support with static equilibrium unless told otherwise: the plan is
// eq's (box_8, which a safe lift of box_6 would still drop, is put away before box_6 is lifted),
// not the paper's rules'.
// A clearing plan does without pushes (a push moves nothing away; a safe push only let the
// secured object fall into the other hand, and what the pushed object shoves falls): on this
// pile the only plan pushed box_8 while securing box_9, so there is none without.
// --clear-with-pushes lets it push; a goal other than clearing may push anyway.
TEST(SafePlanCli, AClearingPlanDoesWithoutPushes) {
  const std::string base = plan_args(source_path("tests/data/scenes/mutual_pair_in_a_pile.json"));
  const auto without = pileplan::test::run_cli(base + " --clear", "clear_no_push");
  const auto with = pileplan::test::run_cli(base + " --clear --clear-with-pushes", "clear_push");
  EXPECT_EQ(without.exit_code, 10) << without.err;
  EXPECT_EQ(without.out.find("(push "), std::string::npos) << without.out;
  EXPECT_EQ(without.err.find("(push "), std::string::npos) << without.err;  // none checked
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.out.find("(push box_8 box_9 "), std::string::npos) << with.out;
  const auto goal = pileplan::test::run_cli(base + " --goal \"(pushed cyl_7)\"", "pushed_goal");
  ASSERT_EQ(goal.exit_code, 0) << goal.err;
  EXPECT_NE(goal.out.find("(push cyl_7 "), std::string::npos) << goal.out;
}

TEST(SafePlanCli, ScenePlanningAnalysesWithStaticEquilibriumByDefault) {
  const std::string base =
      plan_args(source_path("tests/data/scenes/held_and_lifted.json")) + " --clear --format json";
  const auto def = pileplan::test::run_cli(base, "default_strategy");
  const auto eq = pileplan::test::run_cli(base + " --strategy eq", "eq_strategy");
  const auto rules = pileplan::test::run_cli(base + " --strategy a10n", "a10n_strategy");
  ASSERT_EQ(def.exit_code, 0) << def.err;
  ASSERT_EQ(rules.exit_code, 0) << rules.err;
  EXPECT_EQ(def.out, eq.out);
  EXPECT_NE(def.out, rules.out);
  // box_8 leans on box_6: it leaves the pile first (or box_6's lift secures it).
  int lift_b8 = -1, lift_b6 = -1, i = 0;
  bool b6_secures_b8 = false;
  const auto plan = nlohmann::json::parse(def.out);
  for (const auto& s : plan["steps"]) {
    if (s["action"] == "lift" && s["arguments"][0] == "box_8") lift_b8 = i;
    if (s["action"] == "lift" && s["arguments"][0] == "box_6") {
      lift_b6 = i;
      b6_secures_b8 = s.value("secured", nlohmann::json()) == "box_8";
    }
    ++i;
  }
  ASSERT_GE(lift_b6, 0);
  // A box_8 secured by box_6's lift is in the hand then: it is put away, not lifted.
  EXPECT_TRUE(b6_secures_b8 || (lift_b8 >= 0 && lift_b8 < lift_b6)) << def.out;
}

// A perceived pile with the robot placed so that its platform touches the perceived table: FCL's
// signed distance of that cylinder-box pair aborted the program (libccd's EPA asserts); now
// the placement check answers, and the lifts are left out naming the pair.
TEST(SafePlanCli, ARobotTouchingTheTableIsAnAnswerNotACrash) {
  const auto r =
      pileplan::test::run_cli(plan_args(source_path("tests/data/scenes/perceived_learn17.json")) +
                                  " --clear --robot-pose \"-0.65 0 -0.8 0\"",
                              "platform_on_table");
  EXPECT_EQ(r.exit_code, 10) << r.err;
  EXPECT_NE(r.err.find("platform and table"), std::string::npos) << r.err;
}

// The limits hold for scene tasks too: a pile of 400 objects grounds far more than 1 MB of
// actions, and instantiation stops at the bound with its exit code instead of growing.
TEST(SafePlanCli, SceneTaskInstantiationStopsAtTheMemoryLimit) {
  const std::string scene = ::testing::TempDir() + "pile_400.json";
  std::ofstream(scene) << pileplan::grounding::scene_to_json(pileplan::test::random_pile(400, 3));
  // The paper's rules: under eq an object of this pile has no supporter, and planning stops
  // before anything is instantiated.
  // The pile's table has its top at z = 0, where the robot's base is by default.
  const std::string base = plan_args(scene) + " --clear --strategy a10n --place-robot";
  const auto r = pileplan::test::run_cli(base + " --memory-limit 1", "scene_memory_limit");
  EXPECT_EQ(r.exit_code, pileplan::kExitMemoryLimit) << r.err;
  EXPECT_NE(r.err.find("instantiating"), std::string::npos) << r.err;
  const auto t = pileplan::test::run_cli(base + " --time-limit 0.001", "scene_time_limit");
  EXPECT_EQ(t.exit_code, pileplan::kExitTimeLimit) << t.err;
}

// Without --memory-limit a scene task runs under half of the machine's memory (a search that
// cannot end stops with exit 13, not by the kernel); --memory-limit still decides when given.
TEST(SafePlanCli, SceneTasksHaveADefaultMemoryLimit) {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double total_kb = 0;
  while (meminfo >> key) {
    if (key == "MemTotal:") {
      meminfo >> total_kb;
      break;
    }
  }
  ASSERT_GT(total_kb, 0);
  const double half_mb = total_kb / 1024 / 2;
  EXPECT_NEAR(static_cast<double>(pileplan::planner::default_memory_limit_mb()), half_mb,
              0.02 * half_mb);
  EXPECT_NEAR(static_cast<double>(pileplan::planner::default_memory_limit_mb(0.25)), half_mb / 2,
              0.02 * half_mb);
  const std::string stats = ::testing::TempDir() + "scene_default_memory.json";
  const std::string base = plan_args(source_path("examples/scenes/fig1_coffee_filters.json")) +
                           " --clear --stats " + stats;
  ASSERT_EQ(pileplan::test::run_cli(base, "scene_default_memory").exit_code, 0);
  nlohmann::json j;
  std::ifstream(stats) >> j;
  EXPECT_EQ(j.at("memory_limit_mb").get<std::size_t>(),
            pileplan::planner::default_memory_limit_mb());
  ASSERT_EQ(pileplan::test::run_cli(base + " --memory-limit 777", "scene_given_memory").exit_code,
            0);
  std::ifstream(stats) >> j;
  EXPECT_EQ(j.at("memory_limit_mb").get<std::size_t>(), 777u);
}

// A pile that no plan can clear says which object and why, before any search (a box floating
// above the table: perception lost what it rests on).
TEST(SafePlanCli, ClearingAnUnsupportedObjectIsNamedAtOnce) {
  const std::string scene = ::testing::TempDir() + "floating.json";
  std::ofstream(scene) << R"({"objects": [
 {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
 {"id": "box_1", "shape": "box", "extents": [0.1, 0.1, 0.1], "position": [0.6, 0, 0.85]},
 {"id": "ghost", "shape": "box", "extents": [0.1, 0.1, 0.1], "position": [0.6, 0.2, 1.1]}]})";
  const auto r = pileplan::test::run_cli(plan_args(scene) + " --clear", "plan_floating");
  EXPECT_EQ(r.exit_code, pileplan::kExitUnsolvable) << r.err;
  EXPECT_NE(r.err.find("cannot clear the pile: ghost: nothing supports it"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("search space exhausted"), std::string::npos) << r.err;
}

// A robot that may walk around the table (--walk-around) takes what it cannot reach from its
// base from another side: the box at the far edge of a deep table is out of reach from the
// origin (no plan clears it), and the plan's steps on it name the stand, at one of the table's
// other sides, facing it; the box in front is taken from the base.
TEST(SafePlanCli, AWalkingRobotTakesTheFarBoxFromAnotherSideOfTheTable) {
  const std::string base =
      plan_args(source_path("tests/data/scenes/box_at_the_far_edge.json")) + " --clear";
  const auto stays = pileplan::test::run_cli(base, "far_box_base");
  EXPECT_EQ(stays.exit_code, 10) << stays.err;
  EXPECT_NE(stays.err.find("far_box"), std::string::npos) << stays.err;
  const auto walks = pileplan::test::run_cli(base + " --walk-around --format json", "far_box_walk");
  ASSERT_EQ(walks.exit_code, 0) << walks.err;
  const auto plan = nlohmann::json::parse(walks.out);
  int far_steps = 0;
  for (const auto& s : plan["steps"]) {
    const bool far = s["arguments"][0] == "far_box" || s["arguments"][1] == "far_box";
    if (!far) {
      // The base's own steps: stand 0 (or no stand at all).
      if (s.contains("details") && s["details"].contains("stand")) {
        EXPECT_EQ(s["details"]["stand"]["index"], 0) << s.dump();
      }
      continue;
    }
    ++far_steps;
    ASSERT_TRUE(s.contains("details") && s["details"].contains("stand")) << s.dump();
    const auto& stand = s["details"]["stand"];
    EXPECT_GE(stand["index"].get<int>(), 1);
    const double x = stand["base"][0], y = stand["base"][1], yaw = stand["base"][3];
    // Off the table (x 0.4 .. 2.0, y -0.6 .. 0.6), at its +y, -y or +x side, facing it.
    EXPECT_TRUE(std::abs(y) > 0.6 || x > 2.0) << stand.dump();
    const double to_table = std::atan2(0.0 - y, 1.2 - x);
    EXPECT_LT(std::abs(std::remainder(yaw - to_table, 2 * std::numbers::pi)), 0.8) << stand.dump();
  }
  EXPECT_EQ(far_steps, 2) << walks.out;  // its lift and its put-away
  // The text plan says where the robot stands for such a step.
  const auto text = pileplan::test::run_cli(base + " --walk-around", "far_box_walk_text");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("; from stand "), std::string::npos) << text.out;
}

// A stand's answer that needs nothing away beats the base's that does: from the origin the arm
// reaching the cup passes where the board in front of it is (the board goes first), from the
// table's side it does not, and a walking robot takes the cup alone from there.
TEST(SafePlanCli, AWalkingRobotTakesTheCupFromWhereNothingIsInTheWay) {
  const std::string base = plan_args(source_path("tests/data/scenes/cup_behind_a_wall.json")) +
                           " --goal \"(away cup)\" --format json";
  const auto stays = pileplan::test::run_cli(base, "cup_base");
  const auto walks = pileplan::test::run_cli(base + " --walk-around", "cup_walk");
  ASSERT_EQ(stays.exit_code, 0) << stays.err;
  ASSERT_EQ(walks.exit_code, 0) << walks.err;
  auto lifts = [](const std::string& out) {
    std::vector<std::string> ids;
    const auto plan = nlohmann::json::parse(out);  // kept: the loop runs over a part of it
    for (const auto& s : plan["steps"])
      if (s["action"] == "lift") ids.push_back(s["arguments"][0]);
    return ids;
  };
  EXPECT_EQ(lifts(stays.out), (std::vector<std::string>{"wall", "cup"})) << stays.out;
  EXPECT_EQ(lifts(walks.out), (std::vector<std::string>{"cup"})) << walks.out;
  const auto walked = nlohmann::json::parse(walks.out);
  for (const auto& s : walked["steps"])
    EXPECT_GE(s["details"]["stand"]["index"].get<int>(), 1) << s.dump();
}

// A hand takes an object from above away from its centre where a neighbour is in the way there:
// the arm reaching the bar's centre passes where the post in front of it is; a point a quarter
// of the bar's length from its centre is clear, so the bar goes alone (the plan before grasp
// points put the post away first).
TEST(SafePlanCli, AHandTakesTheBarNearItsEndWhereThePostIsNotInTheWay) {
  const std::string stats = ::testing::TempDir() + "bar_grasp_stats.json";
  const auto r =
      pileplan::test::run_cli(plan_args(source_path("tests/data/scenes/bar_behind_a_post.json")) +
                                  " --goal \"(away bar)\" --format json --stats " + stats,
                              "bar_grasp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plan = nlohmann::json::parse(r.out);
  ASSERT_EQ(plan["steps"].size(), 2U) << r.out;
  const auto& lift = plan["steps"][0];
  EXPECT_EQ(lift["action"], "lift");
  EXPECT_EQ(lift["arguments"][0], "bar");
  const int grasp = lift["details"]["grasp"];
  EXPECT_GE(grasp, 1);
  // The bar (0.44 m long along y, centred at y = -0.1): the hand a quarter of it, 0.11 m, off.
  const auto& p = lift["details"]["target_pose"]["position"];
  EXPECT_NEAR(p[0].get<double>(), 0.64, 1e-9);
  EXPECT_NEAR(std::abs(p[1].get<double>() + 0.1), 0.11, 1e-9) << p.dump();
  // Every point tried is counted: two IK problems each (pre-pose and target pose), and the
  // put-away's carry pose.
  std::ifstream in(stats);
  const auto st = nlohmann::json::parse(in);
  EXPECT_GE(st["time"]["ik_solves"].get<int>(), 2 * (grasp + 1) + 1) << st.dump();
}

// Where every point of the bar's top has a post in the hand's way, each point that needs other
// posts away than the others is a way of its own (StepAnnotation::alternatives), with its grasp
// point in its details: the planner may clear one post where it cannot clear another.
TEST(SafePlan, EachGraspPointWithOtherObjectsInTheWayIsAWayOfItsOwn) {
  const Scene scene = load_scene(source_path("tests/data/scenes/bar_behind_three_posts.json"));
  const std::string urdf = source_path("examples/robots/armar3_upper_body.urdf");
  const RobotModel robot = RobotModel::from_urdf_file(urdf);
  const BimanualConfig config =
      BimanualConfig::from_json_file(BimanualConfig::default_path_for(urdf));
  const auto graph = analyse_support(scene, {}).graph;
  IkOptions ik;
  ik.hip = HipMode::kFull;
  PilePlugin plugin(scene, graph, robot, config, ik, Eigen::Isometry3d::Identity(), {});
  const planner::StepAnnotation a = plugin.check_step({"lift", {"bar", "table", "right"}, "right"});
  ASSERT_TRUE(a.applicable) << a.reason;
  ASSERT_FALSE(a.needs.empty()) << a.details;
  ASSERT_FALSE(a.alternatives.empty()) << a.details;
  std::set<int> grasps{nlohmann::json::parse(a.details)["grasp"].get<int>()};
  std::set<std::set<std::string>> needs;
  auto away = [](const std::vector<planner::PluginFact>& n) {
    std::set<std::string> out;
    for (const auto& f : n) out.insert(f.args[0]);
    return out;
  };
  needs.insert(away(a.needs));
  for (const auto& w : a.alternatives) {
    const auto d = nlohmann::json::parse(w.details);
    grasps.insert(d["grasp"].get<int>());
    // No way needs all that another needs.
    const auto mine = away(w.needs);
    for (const auto& n : needs)
      EXPECT_FALSE(std::includes(mine.begin(), mine.end(), n.begin(), n.end())) << w.details;
    needs.insert(mine);
    EXPECT_EQ(d["needs_away"].size(), w.needs.size());
    EXPECT_EQ(w.reason.rfind("the hand passes where ", 0), 0u) << w.reason;
  }
  EXPECT_EQ(grasps.size(), 1 + a.alternatives.size());
  for (const auto& n : needs)
    for (const auto& id : n) EXPECT_EQ(id.rfind("post", 0), 0u) << id;
}

namespace {

// Where a low post stands right in front of the object to secure, the securing hand cannot
// hold it from the robot's side (a static object in the way), and holds it from above: the
// safe step needs nothing away, and its details say where the hand holds. Without the post,
// the side facing the robot is the first way and is taken.
TEST(SafePlan, WhereThePostBlocksTheFrontTheSecuringHandHoldsFromAbove) {
  const Scene scene = load_scene(source_path("tests/data/scenes/held_behind_a_post.json"));
  const std::string urdf = source_path("examples/robots/armar3_upper_body.urdf");
  const RobotModel robot = RobotModel::from_urdf_file(urdf);
  const BimanualConfig config =
      BimanualConfig::from_json_file(BimanualConfig::default_path_for(urdf));
  IkOptions ik;
  ik.hip = HipMode::kFull;
  auto graph_of = [](const Scene& s) {
    std::vector<std::string> names;
    for (const auto& o : s.objects) names.push_back(o.id);
    SupportGraph g(names);
    g.add_edge({g.find("table"), g.find("block"), SupportLabel::kCertain, {}});
    g.add_edge({g.find("table"), g.find("held"), SupportLabel::kCertain, {}});
    g.add_edge({g.find("block"), g.find("held"), SupportLabel::kUncertain, {}});
    return g;
  };
  const planner::SafeStepQuery q{"lift", {"block", "table", "right"}, "right", "left", "block",
                                 "held"};
  PilePlugin plugin(scene, graph_of(scene), robot, config, ik, Eigen::Isometry3d::Identity(), {});
  const planner::StepAnnotation a = plugin.check_safe_step(q);
  ASSERT_TRUE(a.applicable) << a.reason;
  EXPECT_TRUE(a.needs.empty()) << a.details;
  const auto d = nlohmann::json::parse(a.details);
  const int secure = d["secure"].get<int>();
  EXPECT_EQ(secure, 1) << a.details;  // from above
  const HandTarget expected =
      secure_poses(scene.objects[static_cast<std::size_t>(scene.find("held"))],
                   Eigen::Isometry3d::Identity())[static_cast<std::size_t>(secure)];
  EXPECT_NEAR(d["secure_pose"]["position"][2].get<double>(), expected.position.z(), 1e-9);

  Scene open = scene;
  open.objects.erase(open.objects.begin() + open.find("post"));
  PilePlugin without(open, graph_of(open), robot, config, ik, Eigen::Isometry3d::Identity(), {});
  const planner::StepAnnotation b = without.check_safe_step(q);
  ASSERT_TRUE(b.applicable) << b.reason;
  EXPECT_EQ(nlohmann::json::parse(b.details)["secure"].get<int>(), 0) << b.details;
}

}  // namespace
