// pileplan sim execute, sim run and sim bench from the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/run_cli.h"
#include "../common/test_paths.h"

namespace pileplan::test {
namespace {

const std::string kRobot = " --robot " + source_path("examples/robots/armar3_upper_body.urdf");
const std::string kDomain = " --domain " + source_path("domains/pile.pddl");

std::string scene(const std::string& name) {
  return source_path("examples/scenes/" + name + ".json");
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SimCli, ExecuteRunsAPlanOfPlanScene) {
  const auto plan = run_cli("plan" + kDomain + " --scene " + scene("fig1_coffee_filters") + kRobot +
                                " --clear --format json",
                            "sim_plan");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const std::string file = write_temp("fig1_plan.json", plan.out);
  const auto r = run_cli("sim execute --scene " + scene("fig1_coffee_filters") + " --plan " + file +
                             kRobot + " --format json",
                         "sim_execute");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome"], "plan-executed");
  EXPECT_TRUE(j["cleared"].get<bool>());
  EXPECT_EQ(j["unintended_falls"], 0);
  const auto p = nlohmann::json::parse(plan.out);
  ASSERT_EQ(j["steps"].size(), p["steps"].size());
  // The safe step: the monitor saw the container fall into the hand, the graph keeps the edge.
  bool safe = false;
  for (const auto& s : j["steps"]) {
    if (!s["safe"].get<bool>()) continue;
    safe = true;
    EXPECT_EQ(s["secured"], "container");
    EXPECT_TRUE(s["monitor"]["fell"].get<bool>());
    bool hand_supports = false;
    for (const auto& e : s["corrected_graph"]["edges"])
      if (e["from"] == s["securing_hand"] && e["to"] == "container") hand_supports = true;
    EXPECT_TRUE(hand_supports);
  }
  EXPECT_TRUE(safe);
}

TEST(SimCli, RunClearsAPileAndIsDeterministic) {
  const std::string args =
      "sim run --scene " + scene("fig3b_top_down") + kRobot + kDomain + " --clear --format json";
  const auto a = run_cli(args, "sim_run_a");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_TRUE(j["cleared"].get<bool>());
  EXPECT_EQ(j["outcome"], "goal-reached");
  // B is lifted while a hand secures A, which falls into it (Fig. 3b): A is put away from the
  // hand without a lift of its own.
  EXPECT_EQ(j["lifts"], 3);
  EXPECT_EQ(j["safe_steps"], 1);
  int put_away = 0;
  for (const auto& s : j["steps"]) put_away += s["action"] == "put-away" ? 1 : 0;
  EXPECT_EQ(put_away, 4);
  EXPECT_EQ(j["unintended_falls"], 0);
  EXPECT_TRUE(j["fallen"].empty());
  const auto b = run_cli(args, "sim_run_b");
  EXPECT_EQ(a.out, b.out);
}

// --storyboard DIR: one picture per step, named in step order.
TEST(SimCli, RunWritesAStoryboardPagePerStep) {
  const std::string dir = ::testing::TempDir() + "sim_run_storyboard";
  std::filesystem::remove_all(dir);
  const auto r = run_cli("sim run --scene " + scene("fig3b_top_down") + kRobot + kDomain +
                             " --clear --format json --storyboard " + dir,
                         "sim_run_storyboard");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto steps = nlohmann::json::parse(r.out)["steps"].size();
  std::vector<std::string> pages;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    pages.push_back(e.path().filename().string());
  std::sort(pages.begin(), pages.end());
  ASSERT_EQ(pages.size(), steps);
  EXPECT_EQ(pages.front(), "step_001.png");
  char last[32];
  std::snprintf(last, sizeof last, "step_%03zu.png", steps);
  EXPECT_EQ(pages.back(), last);
  std::ifstream png(dir + "/step_001.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

// --scenes DIR: the scene after every step, a scene file that the support analysis reads; each
// has the objects still there (the one lifted in it gone, a carried one out of the world).
TEST(SimCli, RunWritesTheSceneAfterEveryStep) {
  const std::string dir = ::testing::TempDir() + "sim_run_scenes";
  std::filesystem::remove_all(dir);
  // Fig. 3b with the robot's stand in the file (at the origin, where it stands without one).
  auto input = nlohmann::json::parse(std::ifstream(scene("fig3b_top_down")));
  input["robot_pose"] = {{"position", {0, 0, 0}},
                         {"orientation", {{"w", 1}, {"x", 0}, {"y", 0}, {"z", 0}}}};
  const std::string file = write_temp("fig3b_with_robot_pose.json", input.dump());
  const auto r = run_cli(
      "sim run --scene " + file + kRobot + kDomain + " --clear --format json --scenes " + dir,
      "sim_run_scenes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto steps = nlohmann::json::parse(r.out)["steps"];
  std::size_t movable = 0;
  for (const auto& o : input["objects"]) movable += o.value("static", false) ? 0 : 1;
  std::size_t previous = movable;
  for (std::size_t k = 1; k <= steps.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/step_%03zu.json", k);
    std::ifstream f(dir + name);
    ASSERT_TRUE(f) << name;
    const auto j = nlohmann::json::parse(f);
    std::size_t present = 0;
    bool has_lifted = false;
    for (const auto& o : j["objects"]) {
      present += o.value("static", false) ? 0 : 1;
      if (steps[k - 1]["action"] == "lift" && o["id"] == steps[k - 1]["object"]) has_lifted = true;
    }
    EXPECT_FALSE(has_lifted) << name;
    EXPECT_LE(present, previous) << name;
    previous = present;
    EXPECT_EQ(j["robot_pose"], input["robot_pose"]) << name;
  }
  EXPECT_EQ(previous, 0u);  // cleared: only the table is left
  EXPECT_FALSE(std::filesystem::exists(dir + "/step_000.json"));
  const auto first = run_cli("support " + dir + "/step_001.json --strategy eq", "sim_run_scene_1");
  EXPECT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("->"), std::string::npos) << first.out;
  // A directory that cannot be made is bad input, before anything runs.
  const std::string not_dir = write_temp("sim_run_scenes_file", "x");
  const auto bad = run_cli("sim run --scene " + scene("fig3b_top_down") + kRobot + kDomain +
                               " --clear --scenes " + not_dir + "/sub",
                           "sim_run_scenes_bad");
  EXPECT_EQ(bad.exit_code, 3) << bad.err;
  EXPECT_NE(bad.err.find("cannot make the scenes directory"), std::string::npos) << bad.err;
}

TEST(SimCli, AGoalOverSceneIds) {
  const auto r = run_cli(
      "sim run --scene " + scene("fig3a_stack") + kRobot + kDomain + " --goal \"(away box_b)\"",
      "sim_run_goal");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("goal-reached"), std::string::npos);
  EXPECT_NE(r.out.find("not cleared"), std::string::npos);  // box_a is still there
}

TEST(SimCli, UnknownObjectInAPlanStepIsBadInput) {
  const std::string plan = write_temp("ghost_plan.json", R"({"steps": [
    {"action": "lift", "arguments": ["box_c", "box_b", "right"], "safe": false},
    {"action": "lift", "arguments": ["ghost", "box_a", "left"], "safe": false}], "cost": 2})");
  const std::string out = ::testing::TempDir() + "ghost_report.json";
  const auto r =
      run_cli("sim execute --scene " + scene("fig3a_stack") + " --plan " + plan + " -o " + out,
              "sim_ghost");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("step 2 (lift ghost box_a left)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"ghost\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(out).good());  // nothing written
}

// A robot 3 m from the pile: the plan's reach checks find nothing reachable (no plan, exit 10,
// naming the goals and a step left out); with them off, the executor's reach check stops the
// run at its first step (exit 6).
// A pile (sim pile --seed 5000 --objects 10) whose two boxes hold each other up: the safe step
// that breaks the pair is feasible only once the boxes around them are gone. The first plan
// uses it (a safe push: --clear-with-pushes); the loop's deadlock check must not call the pair
// a deadlock because the deferred checks left that step unchecked (it did: "no plan: box_8,
// box_9: each may hold up the next").
TEST(SimCli, AMutualPairThatLaterStepsFreeIsNoDeadlock) {
  const auto r =
      run_cli("sim run --scene " + source_path("tests/data/scenes/mutual_pair_in_a_pile.json") +
                  kRobot + kDomain + " --strategy eq --clear --max-steps 2 --clear-with-pushes",
              "sim_mutual_pair");
  EXPECT_EQ(r.exit_code, 15) << r.err;  // the step limit, after two steps
  EXPECT_EQ(r.err.find("each may hold up the next"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("step 2 ("), std::string::npos) << r.out;
}

TEST(SimCli, ARobotThatCannotReachIsAClearError) {
  const std::string base =
      "sim run --scene " + scene("fig3a_stack") + kRobot + kDomain + " --robot-pose \"-3 0 0 0\"";
  const auto planned = run_cli(base, "sim_unreachable_plan");
  EXPECT_EQ(planned.exit_code, 10);
  EXPECT_NE(planned.err.find("never reached: (away box_a) (away box_b) (away box_c)"),
            std::string::npos)
      << planned.err;
  EXPECT_NE(planned.err.find("left out: no IK solution"), std::string::npos) << planned.err;
  const auto r = run_cli(base + " --no-reach-check", "sim_unreachable");
  EXPECT_EQ(r.exit_code, 6);
  EXPECT_NE(r.err.find("step 1 (lift box_c"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no IK solution"), std::string::npos) << r.err;
}

// Time limits no run reaches, even in a sanitizer build beside other tests: a run that reaches
// one ends otherwise, and the two runs compared must end alike.
const std::string kNoLimits = " --time-limit 900 --search-time-limit 600";

TEST(SimCli, BenchTableAsJson) {
  const auto r = run_cli(
      "sim bench --piles 2 --seed 3 --objects 3-4 --strategy a10n+ud "
      "--strategy a0 --jobs 2 --format json" +
          kNoLimits + kRobot + kDomain,
      "sim_bench");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::ordered_json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  const auto& s = j["strategies"];
  ASSERT_EQ(s.size(), 2u);
  int cleared = 0;
  EXPECT_EQ(s.begin().key(), "a10n+ud");  // in the order given
  for (const auto& [name, t] : s.items()) {
    std::vector<std::string> keys;
    for (const auto& [k, v] : t.items()) keys.push_back(k);
    EXPECT_EQ(keys, (std::vector<std::string>{"piles", "cleared", "lifts", "safe_steps", "replans",
                                              "unintended_falls", "falls_by_size", "seconds"}))
        << name;
    const auto& size = t["falls_by_size"];
    EXPECT_EQ(size["shifted"].get<int>() + size["toppled"].get<int>() + size["lost"].get<int>(),
              t["unintended_falls"].get<int>())
        << name;
    EXPECT_EQ(t["piles"], 2);
    EXPECT_LE(t["cleared"].get<int>(), 2);
    EXPECT_GE(t["lifts"].get<int>(), t["cleared"].get<int>());  // a cleared pile lifted something
    cleared += t["cleared"].get<int>();
  }
  EXPECT_GE(cleared, 1);
  // The same piles and strategies give the same table (seconds aside).
  const auto again = run_cli(
      "sim bench --piles 2 --seed 3 --objects 3-4 --strategy a10n+ud "
      "--strategy a0 --jobs 1 --format json" +
          kNoLimits + kRobot + kDomain,
      "sim_bench_again");
  const auto k = nlohmann::ordered_json::parse(again.out);
  auto strip = [](nlohmann::ordered_json d) {
    for (auto& [name, t] : d["strategies"].items()) t.erase("seconds");
    return d;
  };
  EXPECT_EQ(strip(j), strip(k));
}

// A pile not cleared is named on stderr with the run's outcome and why.
TEST(SimCli, BenchSaysWhyAPileWasNotCleared) {
  const auto r = run_cli(
      "sim bench --piles 1 --seed 3 --objects 3-4 --strategy a10n+ud --jobs 1 --time-limit 0.001" +
          kRobot + kDomain,
      "sim_bench_why");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string head = "pile 0 (seed 3), a10n+ud: time-limit (";
  const auto at = r.err.find(head);
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string why = r.err.substr(at + head.size(), r.err.find('\n', at) - at - head.size());
  EXPECT_NE(why.find("time"), std::string::npos) << why;  // the run's own message
  EXPECT_EQ(why.back(), ')') << why;
}

TEST(SimCli, BadBenchStrategyIsAUsageError) {
  const auto r = run_cli("sim bench --piles 1 --strategy a20" + kRobot + kDomain, "sim_bench_bad");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("a20"), std::string::npos);
}

// Fig. 1 without UD drops the container (lifting the filters it was thought to hold up): the
// step's JSON says why, and the bench counts it (seed 29's 3-5 objects pile drops two under
// a10n, which misses what held them up).
TEST(SimCli, FallsAreExplainedOnRequest) {
  const auto r = run_cli("sim run --scene " + scene("fig1_coffee_filters") + kDomain + kRobot +
                             " --clear --strategy a10n --no-ud --explain-falls --format json",
                         "sim_explain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::ordered_json::parse(r.out);
  int explained = 0;
  for (const auto& s : j["steps"]) {
    ASSERT_EQ(s["falls_explained"].size(), s["unintended_falls"].size()) << s.dump();
    for (const auto& e : s["falls_explained"]) {
      if (e["id"] != "container") continue;
      EXPECT_EQ(e["truth"], "falls");
      EXPECT_EQ(e["graph"], "reversed");
      ++explained;
    }
  }
  EXPECT_EQ(explained, 1) << r.out;
  const auto b = run_cli(
      "sim bench --piles 1 --seed 29 --objects 3-5 --strategy a10n "
      "--explain-falls --jobs 1 --format json" +
          kRobot + kDomain,
      "sim_bench_explain");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto t = nlohmann::ordered_json::parse(b.out)["strategies"]["a10n"];
  int counted = 0;
  for (const auto& e : t["falls_explained"]) counted += e["falls"].get<int>();
  EXPECT_GE(t["unintended_falls"].get<int>(), 1) << b.out;
  EXPECT_EQ(counted, t["unintended_falls"].get<int>()) << b.out;
  const auto& size = t["falls_by_size"];
  EXPECT_EQ(size["shifted"].get<int>() + size["toppled"].get<int>() + size["lost"].get<int>(),
            t["unintended_falls"].get<int>())
      << b.out;
  const auto text = run_cli(
      "sim bench --piles 1 --seed 29 --objects 3-5 --strategy a10n "
      "--explain-falls --jobs 1" +
          kRobot + kDomain,
      "sim_bench_explain_text");
  EXPECT_NE(text.out.find("unintended falls by removal truth / planning graph:\na10n: falls/"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("unintended falls by size (shifted: < 30 deg and < 5 cm; toppled; lost: "
                          "off the table):\na10n: shifted "),
            std::string::npos)
      << text.out;
  // The pile that dropped something is named on stderr, with the step and what fell.
  EXPECT_NE(text.err.find("pile 0 (seed 29), a10n: goal-reached; unintended falls at step "),
            std::string::npos)
      << text.err;
  EXPECT_NE(text.err.find(" (lift "), std::string::npos) << text.err;
  EXPECT_NE(text.err.find(" (falls/"), std::string::npos) << text.err;
  const bool sized = text.err.find(" shifted (") != std::string::npos ||
                     text.err.find(" toppled (") != std::string::npos ||
                     text.err.find(" lost (") != std::string::npos;
  EXPECT_TRUE(sized) << text.err;
}

// The support options reach every strategy of the bench, checked as everywhere else.
TEST(SimCli, BenchTakesTheSupportOptions) {
  const auto r = run_cli(
      "sim bench --piles 1 --strategy eq --friction-low 0.9 --friction-high 0.3" + kRobot + kDomain,
      "sim_bench_friction");
  EXPECT_EQ(r.exit_code, 2) << r.err;  // a usage error
  EXPECT_NE(r.err.find("--friction-high"), std::string::npos) << r.err;
  const auto margin =
      run_cli("sim bench --piles 1 --strategy eq --eq-margin -1" + kRobot + kDomain, "sim_bench_m");
  EXPECT_EQ(margin.exit_code, 2) << margin.err;
  EXPECT_NE(margin.err.find("--eq-margin"), std::string::npos) << margin.err;
}

// A robot that walks around the table clears what it cannot reach from its base: the executor
// checks reach and places the hands from the stand the plan names (from the base the far box is
// out of reach, and the executor's check would stop the run).
TEST(SimCli, AWalkingRobotClearsTheFarBoxFromTheStandItsPlanNames) {
  const std::string base = "sim run --scene " +
                           source_path("tests/data/scenes/box_at_the_far_edge.json") + kRobot +
                           kDomain + " --clear --format json";
  const auto stays = run_cli(base, "sim_far_box_base");
  EXPECT_EQ(stays.exit_code, 10) << stays.err;
  const auto walks = run_cli(base + " --walk-around", "sim_far_box_walk");
  ASSERT_EQ(walks.exit_code, 0) << walks.err;
  const auto j = nlohmann::json::parse(walks.out);
  EXPECT_TRUE(j["cleared"].get<bool>());
  EXPECT_EQ(j["unintended_falls"], 0);
  bool far_lift = false;
  for (const auto& s : j["steps"]) {
    if (s["action"] != "lift") continue;
    if (s["object"] == "far_box") {
      far_lift = true;
      ASSERT_TRUE(s["stand"].is_array()) << s.dump();
      EXPECT_GT(std::abs(s["stand"][1].get<double>()) + s["stand"][0].get<double>(), 0.6);
    } else {
      EXPECT_TRUE(s["stand"].is_null()) << s.dump();  // from the base
    }
  }
  EXPECT_TRUE(far_lift) << walks.out;
}

}  // namespace
}  // namespace pileplan::test
