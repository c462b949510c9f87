// Same input, same output: support analysis, scene planning with IK, and IK itself give
// byte-identical results across runs (IK's wall-clock "seconds" aside).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../common/run_cli.h"
#include "../common/test_paths.h"

using pileplan::test::run_cli;
using pileplan::test::source_path;

namespace {
void expect_identical_runs(const std::string& args, const std::string& tag) {
  const auto a = run_cli(args, tag + "_a");
  const auto b = run_cli(args, tag + "_b");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_FALSE(a.out.empty());
  EXPECT_EQ(a.out, b.out) << args;
}
}  // namespace

TEST(Determinism, SupportAnalysis) {
  for (const char* s : {"pile_of_ten", "hard_noisy_fig1", "spheres_on_and_between"})
    expect_identical_runs("support " + source_path(std::string("examples/scenes/") + s + ".json") +
                              " --strategy a10s --format json",
                          std::string("det_support_") + s);
}

TEST(Determinism, ScenePlanWithSafeSteps) {
  expect_identical_runs("plan --domain " + source_path("domains/pile.pddl") + " --scene " +
                            source_path("examples/scenes/pile_of_ten.json") + " --robot " +
                            source_path("examples/robots/armar3_upper_body.urdf") +
                            " --clear --format json",
                        "det_plan");
}

TEST(Determinism, BimanualIk) {
  const std::string args = "ik --robot " + source_path("examples/robots/armar3_upper_body.urdf") +
                           " --left '0.55 0.2 0.95 -1 0 0' --right '0.5 -0.3 1.05' --format json";
  const auto a = run_cli(args, "det_ik_a"), b = run_cli(args, "det_ik_b");
  ASSERT_NE(a.exit_code, -1);
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("seconds");
  jb.erase("seconds");
  EXPECT_EQ(ja.dump(), jb.dump());
}
