// The `pileplan plan` command: plan output, plan and statistics files, exit codes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <chrono>
#include <fstream>
#include <thread>
#include <vector>

#include "../common/run_cli.h"
#include "../common/test_paths.h"

namespace pileplan::test {
namespace {

std::string ipc(const std::string& rel) {
  return data_path("pddl/ipc/" + rel);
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

// --- limits during instantiation -------------------------------------------------------------

// AddressSanitizer reserves terabytes of shadow address space (an address-space cap stops it
// at start-up) and keeps freed memory in quarantine (peak sizes say nothing about the limit):
// under ASan the cap is off and peak sizes are not compared. The Release suite checks both.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// A run of the program with what the kernel measured: wall-clock time and peak resident size.
struct MeasuredRun {
  int exit_code = -1;  // -1: killed (by a signal, or by us at the deadline)
  double seconds = 0;
  long max_rss_mb = 0;
  std::string err;
};

// Runs pileplan with `args` (no shell), killing it after `deadline` seconds; the address space
// is capped at `max_address_mb` so that a broken limit cannot take the machine's memory.
MeasuredRun run_measured(const std::vector<std::string>& args, double deadline, long max_address_mb,
                         const std::string& tag) {
  const std::string err_path = ::testing::TempDir() + "pileplan_" + tag + ".err";
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit as{static_cast<rlim_t>(max_address_mb) << 20, static_cast<rlim_t>(max_address_mb)
                                                                   << 20};
    if (!kAddressSanitizer) setrlimit(RLIMIT_AS, &as);
    const int null = open("/dev/null", O_WRONLY);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(null, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    const std::string bin = pileplan::test::pileplan_binary();
    argv.push_back(const_cast<char*>(bin.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  MeasuredRun r;
  int status = 0;
  rusage ru{};
  while (true) {
    const pid_t w = wait4(pid, &status, WNOHANG, &ru);
    if (w == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > deadline) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &ru);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  r.max_rss_mb = kAddressSanitizer ? 0 : ru.ru_maxrss / 1024;  // kilobytes on Linux
  r.err = slurp(err_path);
  return r;
}

// Finding 7 of docs/fuzzing.md: one action of 7 parameters constrained only by an inequality and
// a negative literal; all 20^7 bindings are relaxed-reachable.
const char* kFreeDomain = R"((define (domain free)
  (:requirements :strips :negative-preconditions :equality)
  (:predicates (p ?x))
  (:action a :parameters (?x1 ?x2 ?x3 ?x4 ?x5 ?x6 ?x7)
    :precondition (and (not (= ?x1 ?x2)) (not (p ?x3)))
    :effect (p ?x1))))";
// 20^8 bindings that equality rejects: pure enumeration time, nothing stored.
const char* kNeverDomain = R"((define (domain free)
  (:requirements :strips :negative-preconditions :equality)
  (:predicates (p ?x))
  (:action a :parameters (?x1 ?x2 ?x3 ?x4 ?x5 ?x6 ?x7 ?x8)
    :precondition (not (= ?x1 ?x1))
    :effect (p ?x1))))";
const char* kFreeProblem = R"((define (problem free-20) (:domain free)
  (:objects o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11 o12 o13 o14 o15 o16 o17 o18 o19 o20)
  (:init)
  (:goal (p o1))))";

std::vector<std::string> plan_args(const char* domain, const char* tag) {
  return {"plan", "--domain", write_temp(std::string(tag) + "_domain.pddl", domain), "--problem",
          write_temp("free_problem.pddl", kFreeProblem)};
}

// The program on a tiny task: its start-up time and resident size (the shared libraries it
// loads), measured once, so that the bounds below count only what the task adds.
const MeasuredRun& baseline() {
  static const MeasuredRun r = [] {
    MeasuredRun best;
    for (int i = 0; i < 2; ++i) {  // the faster of two: the first may load files from disk
      const MeasuredRun m = run_measured({"plan", "--domain", ipc("blocks/domain.pddl"),
                                          "--problem", ipc("blocks/probBLOCKS-4-0.pddl")},
                                         60, 8192, "baseline");
      EXPECT_EQ(m.exit_code, 0) << m.err;
      if (i == 0 || m.seconds < best.seconds) best = m;
    }
    return best;
  }();
  return r;
}

// Slack for a loaded machine and sanitizer builds; before the fix these runs did not end.
constexpr double kStopMarginSeconds = 2.0;
constexpr long kRssMarginMb = 24;

TEST(PlanCommand, InstantiationStopsAtTheTimeLimit) {
  const MeasuredRun& base = baseline();
  auto args = plan_args(kNeverDomain, "never");
  args.insert(args.end(), {"--time-limit", "1"});
  const MeasuredRun r = run_measured(args, 60, 2048, "inst_time");
  EXPECT_EQ(r.exit_code, 12) << r.err;
  EXPECT_NE(r.err.find("time limit of 1 s reached while instantiating the task"), std::string::npos)
      << r.err;
  EXPECT_GE(r.seconds, 1.0);
  EXPECT_LT(r.seconds, base.seconds + 1.0 + kStopMarginSeconds);
  // Rejected bindings are not kept: nothing grows.
  EXPECT_LT(r.max_rss_mb, base.max_rss_mb + kRssMarginMb);
}

TEST(PlanCommand, InstantiationStopsAtTheMemoryLimit) {
  const MeasuredRun& base = baseline();
  auto args = plan_args(kFreeDomain, "free");
  args.insert(args.end(), {"--memory-limit", "100"});
  // The address-space cap is far above the limit (and the ~110 MB the libraries map): the
  // limit, not the cap, has to stop it.
  const MeasuredRun r = run_measured(args, 60, 2048, "inst_mem");
  EXPECT_EQ(r.exit_code, 13) << r.err;
  EXPECT_NE(r.err.find("memory limit of 100 MB reached while instantiating the task"),
            std::string::npos)
      << r.err;
  EXPECT_LT(r.max_rss_mb, base.max_rss_mb + 100 + kRssMarginMb);
  EXPECT_LT(r.seconds, base.seconds + 10.0);
}

TEST(PlanCommand, InstantiationStopsAtWhicheverLimitComesFirst) {
  const MeasuredRun& base = baseline();
  // The same blow-up with a time limit that comes first and a memory limit that comes first.
  const auto args = plan_args(kFreeDomain, "free");
  auto timed = args;
  timed.insert(timed.end(), {"--time-limit", "0.5", "--memory-limit", "2000"});
  const MeasuredRun t = run_measured(timed, 60, 4096, "inst_both_time");
  EXPECT_EQ(t.exit_code, 12) << t.err;
  EXPECT_LT(t.seconds, base.seconds + 0.5 + kStopMarginSeconds);
  EXPECT_LT(t.max_rss_mb, base.max_rss_mb + 2000 + kRssMarginMb);
  auto capped = args;
  capped.insert(capped.end(), {"--time-limit", "60", "--memory-limit", "50"});
  const MeasuredRun m = run_measured(capped, 60, 2048, "inst_both_mem");
  EXPECT_EQ(m.exit_code, 13) << m.err;
  EXPECT_LT(m.max_rss_mb, base.max_rss_mb + 50 + kRssMarginMb);
  EXPECT_LT(m.seconds, base.seconds + 10.0);
}

TEST(PlanCommand, LimitsLeaveSmallTasksAlone) {
  const CliResult r =
      run_cli("plan --domain " + ipc("blocks/domain.pddl") + " --problem " +
                  ipc("blocks/probBLOCKS-4-0.pddl") + " --time-limit 30 --memory-limit 50",
              "plan_small_limits");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(PlanCommand, SameInputSamePlan) {
  const std::string args = "plan --domain " + ipc("logistics00/domain.pddl") + " --problem " +
                           ipc("logistics00/probLOGISTICS-5-0.pddl");
  const CliResult a = run_cli(args, "plan_det_a"), b = run_cli(args, "plan_det_b");
  ASSERT_EQ(a.exit_code, 0);
  EXPECT_EQ(a.out, b.out);
}

// A PDDL task is planned by pileplan itself: none of the libraries that scene commands need is
// loaded (LD_DEBUG=libs names every shared object the process loads, across an exec too).
TEST(PlanCommand, APddlTaskLoadsNoGeometryLibrary) {
  const CliResult r = run_cli("plan --domain " + ipc("blocks/domain.pddl") + " --problem " +
                                  ipc("blocks/probBLOCKS-4-0.pddl"),
                              "plan_libs_reference");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string base = ::testing::TempDir() + "pileplan_plan_libs";
  const std::string cmd =
      "LD_DEBUG=libs " + pileplan_binary() + " plan --domain " + ipc("blocks/domain.pddl") +
      " --problem " + ipc("blocks/probBLOCKS-4-0.pddl") + " >" + base + ".out 2>" + base + ".err";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(slurp(base + ".out"), r.out);
  const std::string loaded = slurp(base + ".err");
  ASSERT_NE(loaded.find("libstdc++"), std::string::npos) << "LD_DEBUG printed nothing";
  for (const char* lib : {"libfcl", "libipopt", "libClp", "libBullet", "libcairo", "liburdfdom"})
    EXPECT_EQ(loaded.find(lib), std::string::npos) << lib << " was loaded";
  // A scene command loads them: the check above can see a library.
  const std::string scene_cmd = "LD_DEBUG=libs " + pileplan_binary() + " support " +
                                source_path("examples/scenes/fig1_coffee_filters.json") + " >" +
                                base + "_scene.out 2>" + base + "_scene.err";
  ASSERT_EQ(std::system(scene_cmd.c_str()), 0);
  EXPECT_NE(slurp(base + "_scene.err").find("libfcl"), std::string::npos);
}

// Scene commands run in pileplan-scene, beside pileplan: a pileplan alone still plans PDDL
// tasks and says what is missing for the rest.
TEST(PlanCommand, ScenePlanningNeedsPileplanSceneBesideIt) {
  const std::string dir = ::testing::TempDir() + "pileplan_alone";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir + " && cp " + pileplan_binary() +
                         " " + dir + "/pileplan")
                            .c_str()),
            0);
  const std::string alone = dir + "/pileplan";
  const std::string out = dir + "/out", err = dir + "/err";
  const auto run = [&](const std::string& args) {
    const int status = std::system((alone + " " + args + " >" + out + " 2>" + err).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run("plan --domain " + ipc("blocks/domain.pddl") + " --problem " +
                ipc("blocks/probBLOCKS-4-0.pddl")),
            0)
      << slurp(err);
  EXPECT_NE(slurp(out).find("(stack"), std::string::npos);
  EXPECT_EQ(
      run("plan --domain " + source_path("domains/pile.pddl") + " --scene " +
          source_path("examples/scenes/fig1_coffee_filters.json") + " --robot r.urdf --clear"),
      5);
  EXPECT_NE(slurp(err).find("needs the program " + dir + "/pileplan-scene"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(run("support x.json"), 5);
}

// An option of scene planning without a scene is pileplan-scene's to reject, with its message.
TEST(PlanCommand, SceneOptionsWithoutASceneAreUsageErrors) {
  const CliResult r = run_cli("plan --domain " + ipc("blocks/domain.pddl") + " --problem " +
                                  ipc("blocks/probBLOCKS-4-0.pddl") + " --goal '(on a b)'",
                              "plan_goal_no_scene");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--goal requires --scene"), std::string::npos) << r.err;
  const CliResult unknown = run_cli("plan --domain " + ipc("blocks/domain.pddl") + " --problem " +
                                        ipc("blocks/probBLOCKS-4-0.pddl") + " --no-such-option",
                                    "plan_unknown_option");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--no-such-option"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace pileplan::test
