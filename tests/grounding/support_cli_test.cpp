// The support and eval subcommands as a user runs them: outputs, exit codes, error messages.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../common/run_cli.h"
#include "../common/test_paths.h"
#include "pileplan/exit_codes.h"

using pileplan::test::run_cli;

namespace {

// Fig. 3b of the paper: A rests with a small part on C, B lies on A and on D.
const char* kFig3b = R"({"objects": [
 {"id": "table", "shape": "box", "extents": [1.2, 0.8, 0.04], "position": [0, 0, -0.02], "static": true},
 {"id": "C", "shape": "box", "extents": [0.15, 0.2, 0.1], "position": [-0.225, 0, 0.05]},
 {"id": "A", "shape": "box", "extents": [0.4, 0.2, 0.05], "position": [0, 0, 0.125]},
 {"id": "D", "shape": "box", "extents": [0.1, 0.2, 0.15], "position": [0.3, 0, 0.075]},
 {"id": "B", "shape": "box", "extents": [0.2, 0.1, 0.05], "position": [0.2, 0, 0.175]}]})";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// `support --format json` output reads back as a graph: `correct` takes it (exit code).
int correct_reads(const std::string& json, const std::string& target, const std::string& secured,
                  const std::string& tag) {
  const auto graph = write_temp(tag + "_graph.json", json);
  return run_cli("correct " + graph + " --target " + target + " --secured " + secured +
                     " --hand left --no-fall",
                 tag + "_read")
      .exit_code;
}

}  // namespace

TEST(SupportCli, JsonListsEdgesWithLabels) {
  const auto scene = write_temp("fig3b.json", kFig3b);
  const auto r = run_cli("support " + scene + " --format json", "support_json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::tuple<std::string, std::string, std::string>> edges;
  for (const auto& e : j["edges"]) edges.emplace(e["from"], e["to"], e["label"]);
  EXPECT_TRUE(edges.count({"B", "A", "uncertain"}));
  EXPECT_TRUE(edges.count({"C", "A", "certain"}));
  EXPECT_EQ(edges.size(), 6u);
  EXPECT_EQ(j["parameters"]["strategy"], "a10n");
}

TEST(SupportCli, OptionsReachTheAnalysis) {
  const auto scene = write_temp("fig3b_opts.json", kFig3b);
  const auto no_ud = run_cli("support " + scene + " --no-ud --format json", "support_noud");
  ASSERT_EQ(no_ud.exit_code, 0) << no_ud.err;
  EXPECT_EQ(nlohmann::json::parse(no_ud.out)["edges"].size(), 5u);
  const auto low =
      run_cli("support " + scene + " --min-support-ratio 0.1 --format json", "support_low");
  EXPECT_EQ(nlohmann::json::parse(low.out)["edges"].size(), 5u);  // r_s = 0.125 >= 0.1
  const auto far = run_cli("support " + scene + " --margin 0 --format json", "support_margin");
  EXPECT_EQ(nlohmann::json::parse(far.out)["parameters"]["contact_margin"], 0.0);
}

TEST(SupportCli, DotUsesThePapersColours) {
  const auto scene = write_temp("fig3b_dot.json", kFig3b);
  const auto r = run_cli("support " + scene + " --format dot", "support_dot");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("\"B\" -> \"A\" [color=red"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"C\" -> \"A\" [color=black"), std::string::npos);
}

TEST(SupportCli, SvgNeedsGraphvizAndSaysSo) {
  const auto scene = write_temp("fig3b_svg.json", kFig3b);
  const std::string out = ::testing::TempDir() + "g.svg";
  std::remove(out.c_str());
  const auto missing = run_cli("support " + scene + " --format svg -o " + out, "svg_missing");
  // Run again with an empty PATH, where dot cannot be found.
  const std::string cmd = "PATH=/nonexistent " + pileplan::test::pileplan_binary() + " support " +
                          scene + " --format svg -o " + out + ".2 2>" + ::testing::TempDir() +
                          "svg.err";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), pileplan::kExitToolMissing);
  std::ifstream err(::testing::TempDir() + "svg.err");
  std::string msg((std::istreambuf_iterator<char>(err)), {});
  EXPECT_NE(msg.find("Graphviz 'dot' was not found"), std::string::npos) << msg;
  EXPECT_FALSE(std::ifstream(out + ".2").good());
  if (missing.exit_code == 0) {  // dot is installed here
    std::ifstream svg(out);
    std::string text((std::istreambuf_iterator<char>(svg)), {});
    EXPECT_NE(text.find("<svg"), std::string::npos);
  }
}

TEST(SupportCli, BadSceneNamesFileAndFieldAndExits3) {
  const auto scene = write_temp(
      "bad.json",
      R"({"objects": [{"id": "b", "shape": "box", "extents": [1, -1, 1], "position": [0,0,0]}]})");
  const auto r = run_cli("support " + scene, "support_bad");
  EXPECT_EQ(r.exit_code, pileplan::kExitInputError);
  EXPECT_NE(r.err.find(scene + ": error: objects[0] \"b\".extents: every extent must be positive"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(SupportCli, BadOptionExits2) {
  const auto scene = write_temp("fig3b_badopt.json", kFig3b);
  EXPECT_EQ(run_cli("support " + scene + " --strategy a20", "badopt").exit_code,
            pileplan::kExitUsage);
  EXPECT_EQ(run_cli("support " + scene + " --min-support-ratio 2", "badopt2").exit_code,
            pileplan::kExitUsage);
  EXPECT_EQ(run_cli("support", "badopt3").exit_code, pileplan::kExitUsage);
}

TEST(SupportCli, FailedWriteLeavesNoFile) {
  const auto scene = write_temp("fig3b_w.json", kFig3b);
  const auto r = run_cli("support " + scene + " -o /nonexistent/dir/out.json", "write_fail");
  EXPECT_EQ(r.exit_code, pileplan::kExitInputError);
  EXPECT_NE(r.err.find("/nonexistent/dir/out.json"), std::string::npos);
}

TEST(EvalCli, PrecisionAndRecallAgainstReducedTruth) {
  const auto scene = write_temp("fig3b_eval.json", kFig3b);
  // The truth holds a redundant edge (table -> A through C): it is reduced away before comparing.
  const auto truth = write_temp(
      "fig3b_eval.truth.json",
      R"({"why": "test", "support": [["table","C"],["C","A"],["table","A"],["table","D"],["D","B"],["A","B"],["B","A"]]})");
  const auto r = run_cli("eval " + scene + " " + truth + " --format json", "eval_json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // Reduced truth: table->C, C->A, table->D, D->B, A->B, B->A (table->A is implied): 6 edges.
  EXPECT_EQ(j["truth_edges"], 6);
  EXPECT_EQ(j["hypothesis_edges"], 6);
  EXPECT_DOUBLE_EQ(j["precision"], 1.0);
  EXPECT_DOUBLE_EQ(j["recall"], 1.0);
  const auto no_ud = run_cli("eval " + scene + " " + truth + " --no-ud --format json", "eval_noud");
  const auto k = nlohmann::json::parse(no_ud.out);
  EXPECT_DOUBLE_EQ(k["recall"], 5.0 / 6.0);
  EXPECT_EQ(k["missed"][0][0], "B");
}

TEST(EvalCli, UnknownIdInTruthIsNamed) {
  const auto scene = write_temp("fig3b_eval2.json", kFig3b);
  const auto truth = write_temp("bad.truth.json", R"({"support": [["table","C"],["C","Z"]]})");
  const auto r = run_cli("eval " + scene + " " + truth, "eval_bad");
  EXPECT_EQ(r.exit_code, pileplan::kExitInputError);
  EXPECT_NE(r.err.find("support[1][1]: \"Z\" is not in the scene"), std::string::npos) << r.err;
}

TEST(EvalCli, TableCoversEveryStrategyAndScene) {
  const std::string dir = ::testing::TempDir() + "evaltable";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::ofstream(dir + "/one.json") << kFig3b;
  std::ofstream(dir + "/one.truth.json")
      << R"({"support": [["table","C"],["C","A"],["table","D"],["D","B"],["A","B"],["B","A"]]})";
  std::ofstream(dir + "/lonely.json") << kFig3b;  // no truth: not in the table
  const auto r = run_cli("eval --table " + dir + " --format json", "eval_table");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenes"], nlohmann::json::array({"one"}));
  EXPECT_EQ(j["strategies"].size(), 7u);
  EXPECT_DOUBLE_EQ(j["strategies"]["a10N+UD"]["mean_recall"], 1.0);
  // This A cannot rest at all (its centre 15 cm beyond C, B pressing its far end down): eq
  // finds no support that holds it, only the uncertain one of what it lies on (C -> A), where
  // the rules read more from the geometry. D -> B it finds only with gravity tilted (B rests
  // on A, which cannot rest, and on D): uncertain.
  EXPECT_DOUBLE_EQ(j["strategies"]["eq"]["mean_recall"], 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(j["strategies"]["a10N"]["mean_recall"], 5.0 / 6.0);
  const auto text = run_cli("eval --table " + dir, "eval_table_text");
  EXPECT_NE(text.out.find("a10N+UD"), std::string::npos);
  EXPECT_NE(text.out.find("S1 = one"), std::string::npos);
  EXPECT_EQ(run_cli("eval --table /nonexistent", "eval_table_bad").exit_code,
            pileplan::kExitInputError);
  EXPECT_EQ(run_cli("eval", "eval_noargs").exit_code, pileplan::kExitUsage);
}

// --strategy eq: static equilibrium; an edge that holds at one friction and not at the other is
// uncertain, and the JSON says why.
TEST(SupportCli, EquilibriumStrategyGivesReasons) {
  // A board leans on a static wall at 45°; a heavy block stops its foot from sliding.
  const auto scene = write_temp("ladder.json", R"({"objects": [
 {"id": "table", "shape": "box", "extents": [1.2, 0.8, 0.04], "position": [0, 0, 0.7], "static": true},
 {"id": "wall", "shape": "box", "extents": [0.4, 0.05, 0.6], "position": [0, 0.025, 1.02], "static": true},
 {"id": "board", "shape": "box", "extents": [0.2, 0.02, 0.4], "position": [0, -0.14192, 0.862627],
  "orientation": {"w": 0.9238795, "x": -0.3826834, "y": 0, "z": 0}},
 {"id": "block", "shape": "box", "extents": [0.2, 0.04, 0.03], "position": [0, -0.3067, 0.735], "mass": 5}]})");
  const auto r = run_cli("support " + scene + " --strategy eq --format json", "support_eq");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameters"]["strategy"], "eq");
  bool found = false;
  for (const auto& e : j["edges"])
    if (e["from"] == "block" && e["to"] == "board") {
      found = true;
      EXPECT_EQ(e["label"], "uncertain");
      EXPECT_NE(e["reason"].get<std::string>().find("stays at friction 0.9"), std::string::npos);
    }
  EXPECT_TRUE(found) << r.out;
  // With one friction only, nothing is left to be unsure about.
  const auto one = run_cli("support " + scene +
                               " --strategy eq --friction-low 0.3 --friction-high 0.3 "
                               "--mass-perturbation 0 --format json",
                           "support_eq_one");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  // Kept in a variable: a range-for over a member of a temporary would read freed memory.
  const auto one_json = nlohmann::json::parse(one.out);
  for (const auto& e : one_json["edges"]) EXPECT_EQ(e["label"], "certain");
  const auto bad =
      run_cli("support " + scene + " --strategy eq --friction-low 0.5 --friction-high 0.2",
              "support_eq_bad");
  EXPECT_EQ(bad.exit_code, pileplan::kExitUsage) << bad.err;
  EXPECT_NE(bad.err.find("friction-high"), std::string::npos) << bad.err;
}

// eq names what cannot be at rest (this A: its centre 15 cm beyond C) in JSON and text; the
// JSON still reads back as a graph. The rules have no such notion: no key.
TEST(SupportCli, EquilibriumNamesObjectsThatCannotRest) {
  const auto scene = write_temp("fig3b_unstable.json", kFig3b);
  const auto j = run_cli("support " + scene + " --strategy eq --format json", "support_unstable");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["unstable"], nlohmann::json::array({"A"}));
  EXPECT_EQ(correct_reads(j.out, "C", "A", "support_unstable"), 0);
  const auto t = run_cli("support " + scene + " --strategy eq", "support_unstable_text");
  EXPECT_NE(t.out.find("cannot be at rest in the analysis: A\n"), std::string::npos) << t.out;
  const auto rules = run_cli("support " + scene + " --format json", "support_rules");
  EXPECT_FALSE(nlohmann::json::parse(rules.out).contains("unstable"));
}

// a10n: a lying cylinder in the middle of the table rests on it (FCL's cylinder-box normal
// pointed sideways there, and the edge was lost).
TEST(SupportCli, LyingCylinderRestsOnTheTableUnderA10n) {
  for (const char* x : {"0.4", "0.5", "-0.5"}) {
    const auto scene = write_temp(std::string("roll") + x + ".json", std::string(R"({"objects": [
 {"id": "table", "shape": "box", "extents": [1.2, 0.8, 0.04], "position": [0, 0, 0.7],
  "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}, "static": true},
 {"id": "c", "shape": "cylinder", "radius": 0.03, "height": 0.14, "position": [)") +
                                                                         x +
                                                                         R"(, 0.2, 0.75],
  "orientation": {"w": 0.7071068, "x": 0.7071068, "y": 0, "z": 0}}]})");
    const auto r = run_cli("support " + scene + " --format json", "support_roll");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["edges"].size(), 1u) << x << r.out;
    EXPECT_EQ(j["edges"][0]["from"], "table");
  }
}

// Fig. 3b as the examples have it (A at rest because B holds its end down): eq finds every
// true edge, B -> A included, and nothing else.
TEST(EvalCli, EquilibriumFindsTopDownSupport) {
  const std::string dir = pileplan::test::source_path("examples/scenes/");
  const auto r = run_cli(
      "eval " + dir + "fig3b_top_down.json " + dir + "fig3b_top_down.truth.json --strategy eq",
      "eval_eq");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("precision 1.00 (6/6)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("recall    1.00 (6/6)"), std::string::npos) << r.out;
}

// eq says what a safe lift would still drop, apart from the graph; reading the graph back
// accepts it.
TEST(SupportCli, EquilibriumSaysWhatASafeLiftWouldStillDrop) {
  const std::string scene = pileplan::test::source_path("tests/data/scenes/held_and_lifted.json");
  // The margin of the run the scene came from (see EquilibriumSupport.WhatASafeLiftWould…).
  const auto j =
      run_cli("support " + scene + " --strategy eq --eq-margin 0.01 --format json", "support_held");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  ASSERT_EQ(doc["held_falls"].size(), 1u) << j.out;
  EXPECT_EQ(doc["held_falls"][0]["from"], "box_6");
  EXPECT_EQ(doc["held_falls"][0]["to"], "box_8");
  EXPECT_EQ(doc["held_falls"][0]["label"], "uncertain");
  EXPECT_EQ(doc["edges"].size(), 3u);
  EXPECT_EQ(correct_reads(j.out, "box_6", "cyl_2", "support_held"), 0);
  EXPECT_EQ(doc["parameters"]["eq_margin"], 0.01);
  const auto t =
      run_cli("support " + scene + " --strategy eq --eq-margin 0.01", "support_held_text");
  EXPECT_NE(t.out.find("a safe lift would still drop: box_6 -> box_8  (box_8 falls without box_6 "
                       "even while cyl_2 is held"),
            std::string::npos)
      << t.out;
  const auto rules = run_cli("support " + scene + " --format json", "support_held_rules");
  EXPECT_FALSE(nlohmann::json::parse(rules.out).contains("held_falls"));
}

// --rest-friction-steps 0 turns the case at the friction the pile needs off.
TEST(SupportCli, EquilibriumTestsWhatRestsOnlyAtAHigherFrictionWhereItRests) {
  const std::string scene =
      pileplan::test::source_path("tests/data/scenes/rests_at_higher_friction.json");
  const auto on = run_cli("support " + scene + " --strategy eq", "support_rest_friction");
  const auto off =
      run_cli("support " + scene + " --strategy eq --rest-friction-steps 0", "support_rest_off");
  ASSERT_EQ(on.exit_code, 0) << on.err;
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_NE(on.out.find("box_6 -> box_9  uncertain  (falls without box_6 at friction 0.5"),
            std::string::npos)
      << on.out;
  EXPECT_EQ(off.out.find("box_6 -> box_9"), std::string::npos) << off.out;
  const auto bad =
      run_cli("support " + scene + " --strategy eq --rest-friction-steps -2", "support_rest_bad");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

// What rests on the table only through others: beside the graph in the JSON and the text, and a
// graph file read back for planning keeps it (without it, "nothing supports it").
TEST(SupportCli, EquilibriumGroundsWhatRestsOnTheTableOnlyThroughOthers) {
  const std::string scene =
      pileplan::test::source_path("tests/data/scenes/block_across_three.json");
  const auto j = run_cli("support " + scene + " --strategy eq --format json", "support_grounded");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["edges"].size(), 3u) << j.out;
  ASSERT_EQ(doc["grounded"].size(), 1u) << j.out;
  EXPECT_EQ(doc["grounded"][0]["from"], "table");
  EXPECT_EQ(doc["grounded"][0]["to"], "top");
  const auto t = run_cli("support " + scene + " --strategy eq", "support_grounded_text");
  EXPECT_NE(t.out.find("rests on a surface only through others: table -> top  (top rests on "
                       "table through a, b, c, none of which it needs alone)"),
            std::string::npos)
      << t.out;
  const std::string plan = "plan --domain " + pileplan::test::source_path("domains/pile.pddl") +
                           " --scene " + scene + " --robot " +
                           pileplan::test::source_path("examples/robots/armar3_upper_body.urdf") +
                           " --clear --graph ";
  const auto with = run_cli(plan + write_temp("grounded_graph.json", j.out), "plan_grounded");
  EXPECT_EQ(with.exit_code, 0) << with.err;
  auto without = doc;
  without.erase("grounded");
  const auto lost =
      run_cli(plan + write_temp("ungrounded_graph.json", without.dump()), "plan_ungrounded");
  EXPECT_EQ(lost.exit_code, 10) << lost.err;
  EXPECT_NE(lost.err.find("top: nothing supports it"), std::string::npos) << lost.err;
  // A bad edge beside the graph is named like one in it.
  auto bad = doc;
  bad["grounded"][0]["to"] = "nowhere";
  const auto b = run_cli(plan + write_temp("bad_grounded.json", bad.dump()), "plan_bad_grounded");
  EXPECT_EQ(b.exit_code, 3) << b.err;
  EXPECT_NE(b.err.find("grounded[0].to"), std::string::npos) << b.err;
}

// B lies on A, which cannot rest at any friction, and on D: only with gravity tilted does B
// fall without D (upright it stays, held by A), so the edge is uncertain and says in which case
// it holds. No friction lets A rest, so none is ruled out: the cases start at 0.3.
TEST(SupportCli, WhatOnlyTiltedGravityFindsIsUncertain) {
  const auto scene = write_temp("fig3b_tilt.json", kFig3b);
  const auto t = run_cli("support " + scene + " --strategy eq", "support_tilt");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("D -> B  uncertain  (falls without D at friction 0.3, nominal masses, "
                       "gravity tilted 2 deg towards +x;"),
            std::string::npos)
      << t.out;
  const auto level = run_cli("support " + scene + " --strategy eq --tilt 0", "support_level");
  EXPECT_EQ(level.out.find("D -> B"), std::string::npos) << level.out;
  EXPECT_EQ(run_cli("support " + scene + " --strategy eq --tilt 25", "support_tilt_bad").exit_code,
            pileplan::kExitUsage);
}
