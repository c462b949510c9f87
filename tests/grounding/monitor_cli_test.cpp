// pileplan monitor and pileplan correct as a user runs them.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "../common/run_cli.h"
#include "pileplan/exit_codes.h"

using pileplan::test::run_cli;

namespace {
std::string write_trace(const std::string& name, double step) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream f(path);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.03);
  f << "time,fx,fy,fz\n";
  for (int k = 0; k < 500; ++k) {
    const double t = k / 100.0;
    f << t << ",0.1,0.0," << -(2 + 0.05 * t + noise(rng) + (t >= 2.5 ? step : 0)) << "\n";
  }
  return path;
}
const char* kGraph = R"({"objects": ["table", "box_1", "container", "filters"], "edges": [
  {"from": "table", "to": "box_1", "label": "certain"},
  {"from": "box_1", "to": "container", "label": "certain"},
  {"from": "container", "to": "filters", "label": "certain"},
  {"from": "filters", "to": "container", "label": "uncertain", "support_ratio": 0.4}]})";
}  // namespace

TEST(MonitorCli, ReportsWhenTheObjectFell) {
  const auto r = run_cli("monitor " + write_trace("fall.csv", 1.0) + " --format json", "mon1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["fell"]);
  EXPECT_GE(j["time"].get<double>(), 2.5);
  EXPECT_LT(j["time"].get<double>(), 2.6);
  const auto quiet = run_cli("monitor " + write_trace("quiet.csv", 0.0), "mon2");
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_NE(quiet.out.find("no fall detected"), std::string::npos) << quiet.out;
  // The gravity direction matters for 4-column traces: along +z the step points up.
  const auto up = run_cli(
      "monitor " + write_trace("fall2.csv", 1.0) + " --gravity '0 0 1' --format json", "mon3");
  EXPECT_FALSE(nlohmann::json::parse(up.out)["fell"]);
}

TEST(MonitorCli, BadTraceExits3WithLine) {
  const std::string path = ::testing::TempDir() + "bad.csv";
  std::ofstream(path) << "0,1\n0.1,oops\n";
  const auto r = run_cli("monitor " + path, "mon_bad");
  EXPECT_EQ(r.exit_code, pileplan::kExitInputError);
  EXPECT_NE(r.err.find(path + ":2: error:"), std::string::npos) << r.err;
  EXPECT_EQ(run_cli("monitor " + path + " --long-window 3", "mon_bad2").exit_code,
            pileplan::kExitInputError);
}

TEST(CorrectCli, BothVerdictsFromFlagsAndFromATrace) {
  const std::string g = ::testing::TempDir() + "g.json";
  std::ofstream(g) << kGraph;
  const std::string step = " --target filters --secured container --hand left";
  const auto fell =
      run_cli("correct " + g + step + " --ft " + write_trace("fall3.csv", 1.0), "cor1");
  ASSERT_EQ(fell.exit_code, 0) << fell.err;
  const auto j = nlohmann::json::parse(fell.out);
  EXPECT_TRUE(j["fell"]);
  bool hand_edge = false;
  for (const auto& e : j["resulting"]["edges"])
    hand_edge = hand_edge || (e["from"] == "left" && e["to"] == "container");
  EXPECT_TRUE(hand_edge);
  const auto kept = run_cli("correct " + g + step + " --no-fall", "cor2");
  const auto k = nlohmann::json::parse(kept.out);
  EXPECT_FALSE(k["fell"]);
  EXPECT_EQ(k["corrected_initial"]["edges"].size(), 3u);
  EXPECT_EQ(run_cli("correct " + g + step, "cor3").exit_code, pileplan::kExitUsage);
  EXPECT_EQ(
      run_cli("correct " + g + " --target box_1 --secured container --hand left --fell", "cor4")
          .exit_code,
      pileplan::kExitInputError);  // box_1 -> container is no uncertain edge to validate
}
