// End-to-end on third-party IPC tasks: parse, instantiate, search, and check every plan with
// the front end's validator (which works on the lifted PDDL, independent of instantiation).
// A* costs on small tasks are checked against blind search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "../common/test_paths.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/validate.h"

namespace pileplan::planner {
namespace {

namespace fs = std::filesystem;

// "s2-0" < "s10-0": digit runs compare as numbers, as `sort -V` does.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      const unsigned long x = std::stoul(a.substr(i, i2 - i)), y = std::stoul(b.substr(j, j2 - j));
      if (x != y) return x < y;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<std::string> first_problems(const std::string& domain_dir, std::size_t n) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(domain_dir)) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() == ".pddl" && f.rfind("domain", 0) != 0) names.push_back(f);
  }
  std::sort(names.begin(), names.end(), natural_less);
  if (names.size() > n) names.resize(n);
  return names;
}

const char* const kDomains[] = {"blocks",
                                "depot",
                                "elevators-sat08-strips",
                                "gripper",
                                "logistics00",
                                "miconic",
                                "miconic-simpleadl",
                                "mprime",
                                "satellite",
                                "visitall-sat11-strips"};

struct Solved {
  PlanResult result;
  ValidationResult validation;
};

Solved solve_and_validate(const std::string& dir, const std::string& problem,
                          const std::string& search) {
  const Domain d = load_domain(dir + "/domain.pddl");
  const Problem p = load_problem(dir + "/" + problem, d);
  const GroundTask task = instantiate(d, p);
  SearchOptions o;
  o.search = search;
  o.time_limit_seconds = 60;  // a safety net only; these tasks take milliseconds
  Solved s;
  s.result = plan(task, o);
  if (s.result.status == PlanStatus::kSolved) {
    const std::string text = format_ipc_plan(task, s.result.plan);
    s.validation = validate_plan(d, p, parse_plan(text, problem + ".plan"));
  }
  return s;
}

// A domain written for the planner's benchmarks (tests/data/pddl/generated): locked doors make
// their keys landmarks, and landmark count guides the search to them.
TEST(GeneratedDomains, KeysGridIsSolvedWithAValidPlanAndLandmarksGuideTheSearch) {
  const std::string dir = test::data_path("pddl/generated/keys-grid");
  const Solved lama = solve_and_validate(dir, "keys-10-30-6-6-1.pddl", "lama");
  ASSERT_EQ(lama.result.status, PlanStatus::kSolved);
  EXPECT_TRUE(lama.validation.valid) << lama.validation.message;
  const Solved goalcount = solve_and_validate(dir, "keys-10-30-6-6-1.pddl", "gbfs-ff+goalcount");
  ASSERT_EQ(goalcount.result.status, PlanStatus::kSolved);
  EXPECT_LT(2 * lama.result.stats.expanded, goalcount.result.stats.expanded);
}

TEST(IpcDomains, DefaultSearchSolvesTheFirstProblemsWithValidPlans) {
  for (const char* domain : kDomains) {
    const std::string dir = test::data_path(std::string("pddl/ipc/") + domain);
    for (const auto& problem : first_problems(dir, 5)) {
      SCOPED_TRACE(std::string(domain) + "/" + problem);
      const Solved s = solve_and_validate(dir, problem, SearchOptions{}.search);
      ASSERT_EQ(s.result.status, PlanStatus::kSolved);
      EXPECT_TRUE(s.validation.valid) << s.validation.message;
      EXPECT_EQ(s.validation.cost, s.result.cost);
    }
  }
}

// Either landmark generator (Zhu-Givan is the default's): valid plans for the first problems.
TEST(IpcDomains, BothLandmarkGeneratorsSolveTheFirstProblemsWithValidPlans) {
  for (const char* search : {"lama:landmarks=rhw", "lama:landmarks=zg"})
    for (const char* domain : kDomains) {
      const std::string dir = test::data_path(std::string("pddl/ipc/") + domain);
      for (const auto& problem : first_problems(dir, 5)) {
        SCOPED_TRACE(std::string(domain) + "/" + problem + " " + search);
        const Solved s = solve_and_validate(dir, problem, search);
        ASSERT_EQ(s.result.status, PlanStatus::kSolved);
        EXPECT_NE(s.result.config.find(std::string(search).substr(5)), std::string::npos);
        EXPECT_TRUE(s.validation.valid) << s.validation.message;
        EXPECT_EQ(s.validation.cost, s.result.cost);
      }
    }
}

TEST(IpcDomains, OtherConfigurationsGiveValidPlans) {
  for (const char* domain : {"blocks", "gripper", "miconic-simpleadl", "elevators-sat08-strips"}) {
    const std::string dir = test::data_path(std::string("pddl/ipc/") + domain);
    const std::string problem = first_problems(dir, 1).front();
    for (const char* search : {"gbfs-ff", "eager-gbfs-ff", "wastar-ff:w=3", "gbfs-add", "lama"}) {
      SCOPED_TRACE(std::string(domain) + "/" + problem + " " + search);
      const Solved s = solve_and_validate(dir, problem, search);
      ASSERT_EQ(s.result.status, PlanStatus::kSolved);
      EXPECT_TRUE(s.validation.valid) << s.validation.message;
    }
  }
}

TEST(IpcDomains, AStarCostsAreOptimalOnSmallTasks) {
  const std::pair<const char*, const char*> small[] = {
      {"blocks", "probBLOCKS-4-0.pddl"},  {"blocks", "probBLOCKS-4-2.pddl"},
      {"gripper", "prob01.pddl"},         {"miconic", "s2-0.pddl"},
      {"miconic-simpleadl", "s2-1.pddl"}, {"logistics00", "probLOGISTICS-4-0.pddl"},
      {"satellite", "p01-pfile1.pddl"},   {"depot", "p01.pddl"},
      {"mprime", "prob01.pddl"}};
  for (const auto& [domain, problem] : small) {
    SCOPED_TRACE(std::string(domain) + "/" + problem);
    const std::string dir = test::data_path(std::string("pddl/ipc/") + domain);
    const Solved blind = solve_and_validate(dir, problem, "blind");
    ASSERT_EQ(blind.result.status, PlanStatus::kSolved);
    for (const char* search : {"astar-lmcut", "astar-hmax"}) {
      const Solved s = solve_and_validate(dir, problem, search);
      ASSERT_EQ(s.result.status, PlanStatus::kSolved) << search;
      EXPECT_TRUE(s.validation.valid) << search << ": " << s.validation.message;
      EXPECT_EQ(s.result.cost, blind.result.cost) << search;
      EXPECT_TRUE(s.result.optimal) << search;
    }
  }
}

}  // namespace
}  // namespace pileplan::planner
