// The `pileplan validate` command: output and exit codes.
#include <gtest/gtest.h>

#include <fstream>

#include "../common/run_cli.h"
#include "pddl_test_util.h"
#include "pileplan/exit_codes.h"

namespace pileplan {
namespace {

std::string write_plan(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

const std::string kArgs =
    test::ipc("blocks/domain.pddl") + " " + test::ipc("blocks/probBLOCKS-4-0.pddl") + " ";

TEST(ValidateCli, ValidPlan) {
  const std::string plan =
      write_plan("valid.plan",
                 "(pick-up b)\n(stack b a)\n(pick-up c)\n(stack c b)\n(pick-up d)\n(stack d c)\n");
  const auto r = test::run_cli("validate " + kArgs + plan, "validate_ok");
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_EQ(r.out, "plan valid, cost 6\n");
}

TEST(ValidateCli, InvalidPlan) {
  const std::string plan = write_plan("invalid.plan", "(pick-up b)\n(unstack a b)\n");
  const auto r = test::run_cli("validate " + kArgs + plan, "validate_bad");
  EXPECT_EQ(r.exit_code, kExitPlanInvalid);
  EXPECT_NE(r.out.find("step 2 (unstack a b): precondition (on a b) is false"), std::string::npos)
      << r.out;
}

TEST(ValidateCli, PlanSyntaxErrorIsInputError) {
  const std::string plan = write_plan("syntax.plan", "(pick-up b)\n(stack b\n");
  const auto r = test::run_cli("validate " + kArgs + plan, "validate_syntax");
  EXPECT_EQ(r.exit_code, kExitInputError);
  EXPECT_NE(r.err.find(plan + ":2:1: error:"), std::string::npos) << r.err;
}

TEST(ValidateCli, MissingFileAndUsage) {
  const auto r = test::run_cli("validate " + kArgs + "/nonexistent.plan", "validate_missing");
  EXPECT_EQ(r.exit_code, kExitInputError);
  EXPECT_NE(r.err.find("/nonexistent.plan"), std::string::npos) << r.err;
  const auto u = test::run_cli("validate " + test::ipc("blocks/domain.pddl"), "validate_usage");
  EXPECT_EQ(u.exit_code, kExitUsage);
}

}  // namespace
}  // namespace pileplan
