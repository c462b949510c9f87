// pileplan sim pile and sim truth as a user runs them: files, determinism, what eval makes of
// the truth, bad input with its exit code and no file left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/run_cli.h"
#include "../common/test_paths.h"
#include "pileplan/exit_codes.h"

using pileplan::test::run_cli;
using pileplan::test::source_path;

namespace {

std::string temp(const std::string& name) {
  return ::testing::TempDir() + name;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string write_temp(const std::string& name, const std::string& text) {
  std::ofstream(temp(name)) << text;
  return temp(name);
}

}  // namespace

TEST(SimCli, PileThenTruthThenEval) {
  const std::string scene = temp("cli_pile.json"), truth = temp("cli_pile.truth.json");
  const auto pile = run_cli("sim pile --seed 7 --objects 4 --kind stack -o " + scene, "sim_pile");
  ASSERT_EQ(pile.exit_code, 0) << pile.err;
  const auto j = nlohmann::json::parse(slurp(scene));
  ASSERT_EQ(j["objects"].size(), 5u);
  EXPECT_EQ(j["objects"][0]["id"], "table");
  EXPECT_EQ(j["objects"][1]["id"], "box_1");
  const auto t = run_cli("sim truth " + scene + " -o " + truth, "sim_truth");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.err.find("support relations"), std::string::npos) << t.err;
  const auto tj = nlohmann::json::parse(slurp(truth));
  EXPECT_FALSE(tj["support"].empty());
  EXPECT_TRUE(tj["why"].is_string());
  // eval takes the truth as it is.
  const auto e = run_cli("eval " + scene + " " + truth, "sim_eval");
  EXPECT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("precision"), std::string::npos);
}

TEST(SimCli, SameSeedSameBytes) {
  const auto a = run_cli("sim pile --seed 21 --objects 3", "sim_det_a");
  const auto b = run_cli("sim pile --seed 21 --objects 3", "sim_det_b");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  const std::string scene = write_temp("cli_det.json", a.out);
  const auto ta = run_cli("sim truth " + scene, "sim_det_ta");
  const auto tb = run_cli("sim truth " + scene, "sim_det_tb");
  ASSERT_EQ(ta.exit_code, 0) << ta.err;
  EXPECT_EQ(ta.out, tb.out);
}

TEST(SimCli, TruthOfFig3bHasTheTopDownSupport) {
  const auto r = run_cli("sim truth " + source_path("examples/scenes/fig3b_top_down.json") + " -v",
                         "sim_fig3b");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool b_holds_a = false;
  for (const auto& e : j["support"]) b_holds_a = b_holds_a || (e[0] == "B" && e[1] == "A");
  EXPECT_TRUE(b_holds_a) << r.out;
  EXPECT_NE(r.err.find("without B: A"), std::string::npos) << r.err;  // the verbose report
}

TEST(SimCli, ASceneNotAtRestExits3NamingTheObjectAndWritesNothing) {
  const std::string scene = write_temp("cli_floating.json", R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "floater", "shape": "box", "extents": [0.1, 0.1, 0.1], "position": [0.6, 0, 0.95]}]})");
  const std::string out = temp("cli_floating.truth.json");
  std::filesystem::remove(out);
  const auto r = run_cli("sim truth " + scene + " -o " + out, "sim_floating");
  EXPECT_EQ(r.exit_code, pileplan::kExitInputError);
  EXPECT_NE(r.err.find(scene + ": error: objects[1] \"floater\": the scene is not at rest"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
}

TEST(SimCli, OverlappingObjectsExit3NamingBoth) {
  const std::string scene = write_temp("cli_overlap.json", R"({"objects": [
    {"id": "table", "shape": "box", "extents": [0.8, 1.2, 0.04], "position": [0.8, 0, 0.78], "static": true},
    {"id": "a", "shape": "box", "extents": [0.1, 0.1, 0.1], "position": [0.6, 0, 0.85]},
    {"id": "b", "shape": "sphere", "radius": 0.05, "position": [0.6, 0.07, 0.85]}]})");
  const auto r = run_cli("sim truth " + scene, "sim_overlap");
  EXPECT_EQ(r.exit_code, pileplan::kExitInputError);
  EXPECT_NE(r.err.find("objects[1] \"a\": overlaps \"b\""), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(SimCli, BadInputAndBadOptions) {
  const auto missing = run_cli("sim truth " + temp("no_such_scene.json"), "sim_missing");
  EXPECT_EQ(missing.exit_code, pileplan::kExitInputError);
  EXPECT_NE(missing.err.find("no_such_scene.json"), std::string::npos) << missing.err;
  EXPECT_EQ(run_cli("sim pile --kind heap", "sim_kind").exit_code, pileplan::kExitUsage);
  EXPECT_EQ(run_cli("sim pile --objects two", "sim_count").exit_code, pileplan::kExitUsage);
  EXPECT_EQ(run_cli("sim", "sim_none").exit_code, pileplan::kExitUsage);
  const auto too_few = run_cli("sim pile --kind overhang --objects 2", "sim_few");
  EXPECT_EQ(too_few.exit_code, pileplan::kExitInputError);
  EXPECT_NE(too_few.err.find("4 to 9 objects"), std::string::npos) << too_few.err;
  EXPECT_EQ(run_cli("sim truth " + source_path("examples/scenes/fig3a_stack.json") + " --seconds 0",
                    "sim_secs")
                .exit_code,
            pileplan::kExitUsage);
}

TEST(SimCli, NoPileWithinTheAttemptsHasItsOwnExitCode) {
  // One attempt at a rest check that nothing passes.
  const auto r =
      run_cli("sim pile --kind tower --objects 2 --attempts 1 --rest-distance 1e-9", "sim_nopile");
  EXPECT_EQ(r.exit_code, pileplan::kExitNoPile) << r.err;
  EXPECT_NE(r.err.find("seed 1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no tower pile of 2 objects at rest"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}
