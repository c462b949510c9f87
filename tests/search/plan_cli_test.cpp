// The `pileplan plan` command: plan output, plan and statistics files, exit codes.
#include <gtest/gtest.h>

#include <fstream>

#include "../common/run_cli.h"
#include "../common/test_paths.h"

namespace pileplan::test {
namespace {

std::string ipc(const std::string& rel) {
  return shared_path("data/pddl/ipc/" + rel);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// 2^22 reachable states with the goal out of reach (x and y both need the one token) but
// reachable in the relaxation, so no heuristic prunes it: any search must wade through.
const char* kBitsDomain = R"((define (domain bits)
  (:requirements :strips :negative-preconditions)
  (:predicates (on ?b) (token) (x) (y))
  (:action set :parameters (?b) :precondition (not (on ?b)) :effect (on ?b))
  (:action unset :parameters (?b) :precondition (on ?b) :effect (not (on ?b)))
  (:action make-x :parameters () :precondition (token) :effect (and (x) (not (token))))
  (:action make-y :parameters () :precondition (token) :effect (and (y) (not (token))))))";
const char* kBitsProblem = R"((define (problem bits22) (:domain bits)
  (:objects b0 b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11 b12 b13 b14 b15 b16 b17 b18 b19 b20 b21)
  (:init (token))
  (:goal (and (x) (y)))))";
const char* kTinyProblem = R"((define (problem bits2) (:domain bits)
  (:objects b0 b1)
  (:init (token))
  (:goal (and (x) (y)))))";

std::string bits_args(const char* problem, const char* tag) {
  return "plan --domain " + write_temp("bits_domain.pddl", kBitsDomain) + " --problem " +
         write_temp(std::string(tag) + ".pddl", problem);
}

TEST(PlanCommand, PrintsAnIpcPlanAndStatistics) {
  const CliResult r = run_cli("plan --domain " + ipc("blocks/domain.pddl") + " --problem " +
                                  ipc("blocks/probBLOCKS-4-0.pddl"),
                              "plan_blocks");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("(", 0), 0u);
  const std::size_t last = r.out.rfind("; cost = ");
  ASSERT_NE(last, std::string::npos);
  EXPECT_NE(r.out.find("(unit cost)", last), std::string::npos);
  EXPECT_NE(r.err.find("expanded"), std::string::npos);
  EXPECT_NE(r.err.find("instantiate"), std::string::npos);
}

TEST(PlanCommand, WritesPlanAndStatsFiles) {
  const std::string plan = ::testing::TempDir() + "elevators.plan";
  const std::string stats = ::testing::TempDir() + "elevators.json";
  const CliResult r = run_cli("plan --domain " + ipc("elevators-sat08-strips/domain.pddl") +
                                  " --problem " + ipc("elevators-sat08-strips/p01.pddl") +
                                  " --plan-file " + plan + " --stats " + stats,
                              "plan_files");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const std::string p = slurp(plan), s = slurp(stats);
  EXPECT_NE(p.find("(general cost)"), std::string::npos);
  EXPECT_NE(s.find("\"status\": \"solved\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"optimal\": false"), std::string::npos) << s;  // greedy search
  EXPECT_NE(s.find("\"search_seconds\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"parse_seconds\""), std::string::npos) << s;
}

TEST(PlanCommand, OptimalSearchIsReportedOptimal) {
  const std::string stats = ::testing::TempDir() + "blocks.json";
  const CliResult r =
      run_cli("plan --domain " + ipc("blocks/domain.pddl") + " --problem " +
                  ipc("blocks/probBLOCKS-4-0.pddl") + " --search astar-lmcut --stats " + stats,
              "plan_optimal");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = slurp(stats);
  EXPECT_NE(s.find("\"optimal\": true"), std::string::npos) << s;
  EXPECT_NE(s.find("\"plan_cost\": 6"), std::string::npos) << s;  // the optimum, as blind finds
  EXPECT_NE(r.out.find("; cost = 6 (unit cost)"), std::string::npos) << r.out;
}

TEST(PlanCommand, ExitCodes) {
  EXPECT_EQ(run_cli(bits_args(kTinyProblem, "tiny"), "plan_unsolvable").exit_code, 10);
  const CliResult t = run_cli(bits_args(kBitsProblem, "hard") + " --time-limit 0.3", "plan_time");
  EXPECT_EQ(t.exit_code, 12) << t.err;
  EXPECT_NE(t.err.find("time limit"), std::string::npos);
  const CliResult m = run_cli(bits_args(kBitsProblem, "hard") + " --memory-limit 40", "plan_mem");
  EXPECT_EQ(m.exit_code, 13) << m.err;
  EXPECT_NE(m.err.find("memory limit"), std::string::npos);
  EXPECT_EQ(run_cli(bits_args(kTinyProblem, "tiny") + " --search dfs-ff", "plan_usage").exit_code,
            2);
  EXPECT_EQ(run_cli("plan --domain /nonexistent.pddl --problem /nonexistent2.pddl", "plan_input")
                .exit_code,
            3);
}

TEST(PlanCommand, SameInputSamePlan) {
  const std::string args = "plan --domain " + ipc("logistics00/domain.pddl") + " --problem " +
                           ipc("logistics00/probLOGISTICS-5-0.pddl");
  const CliResult a = run_cli(args, "plan_det_a"), b = run_cli(args, "plan_det_b");
  ASSERT_EQ(a.exit_code, 0);
  EXPECT_EQ(a.out, b.out);
}

}  // namespace
}  // namespace pileplan::test
