// The planner's per-state costs on large tasks: one h_FF evaluation of the initial state, and
// building the successor generator, on the largest shared IPC tasks (satellite's million
// operators, visitall, depot). Tasks come from the IPC archive the test build unpacks
// (build/tests/data/ipc-all), falling back to tests/data/pddl/ipc.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "search/ff_heuristic.h"
#include "search/landmark_count_heuristic.h"
#include "search/search_task.h"
#include "search/state_registry.h"
#include "search/successor_generator.h"

namespace pp = pileplan::planner;

namespace {

struct Loaded {
  pp::GroundTask task;
  std::unique_ptr<pp::search::SearchTask> search;
};

std::string problem_path(const std::string& domain, const std::string& problem) {
  for (const std::string& dir :
       {std::string(PILEPLAN_IPC_ALL_DIR), std::string(PILEPLAN_IPC_DIR)}) {
    const std::string p = dir + "/" + domain + "/" + problem;
    if (std::filesystem::exists(p)) return p;
  }
  return "";
}

const Loaded* load(const std::string& domain, const std::string& problem) {
  static std::map<std::string, std::unique_ptr<Loaded>> cache;
  const std::string key = domain + "/" + problem;
  auto& slot = cache[key];
  if (!slot) {
    const std::string path = problem_path(domain, problem);
    if (path.empty()) return nullptr;
    const std::string dir = std::filesystem::path(path).parent_path().string();
    const pp::Domain d = pp::load_domain(dir + "/domain.pddl");
    const pp::Problem p = pp::load_problem(path, d);
    slot = std::make_unique<Loaded>();
    slot->task = pp::instantiate(d, p);
    slot->search = std::make_unique<pp::search::SearchTask>(slot->task);
  }
  return slot.get();
}

// The task, or nullptr with the benchmark marked skipped when its file is missing.
const Loaded* load_or_skip(benchmark::State& state, const std::string& domain,
                           const std::string& problem) {
  const Loaded* l = load(domain, problem);
  if (!l)
    state.SkipWithError(("no " + domain + "/" + problem + " (build the tests first)").c_str());
  return l;
}

void ff_initial(benchmark::State& state, const std::string& domain, const std::string& problem) {
  const Loaded* l = load_or_skip(state, domain, problem);
  if (!l) return;
  pp::search::FFHeuristic ff(*l->search, pp::search::CostType::kOne);
  const auto init = l->search->initial_state();
  std::vector<pp::search::OpId> preferred;
  std::int64_t h = 0;
  for (auto _ : state) {
    preferred.clear();
    h = ff.evaluate(init.data(), &preferred);
    benchmark::DoNotOptimize(h);
  }
  state.counters["operators"] = static_cast<double>(l->task.operators.size());
  state.counters["h"] = static_cast<double>(h);
}

// Landmark generation (Zhu-Givan label propagation or RHW back-chaining) for the whole task
// (with the relaxation it reads; "generation_ms" is the generation alone), and one
// landmark-count evaluation of the initial state with preferred operators.
void landmarks(benchmark::State& state, const std::string& domain, const std::string& problem,
               pp::search::LandmarkGenerator generator = pp::search::LandmarkGenerator::kZhuGivan) {
  const Loaded* l = load_or_skip(state, domain, problem);
  if (!l) return;
  std::size_t n = 0, disjunctive = 0, orderings = 0, reasonable = 0;
  double generation = 0;
  for (auto _ : state) {
    pp::search::LandmarkCountHeuristic h(*l->search, pp::search::CostType::kOne, generator);
    n = h.graph().landmarks.size();
    disjunctive = orderings = reasonable = 0;
    for (const auto& lm : h.graph().landmarks) {
      disjunctive += lm.props.size() > 1;
      orderings += lm.before.size() + lm.reasonable_before.size();
      reasonable += lm.reasonable_before.size();
    }
    generation += h.generation_seconds();
    benchmark::DoNotOptimize(n);
  }
  state.counters["landmarks"] = static_cast<double>(n);
  state.counters["disjunctive"] = static_cast<double>(disjunctive);
  state.counters["orderings"] = static_cast<double>(orderings);
  state.counters["reasonable"] = static_cast<double>(reasonable);
  state.counters["generation_ms"] = 1e3 * generation / static_cast<double>(state.iterations());
}

void lmcount_initial(benchmark::State& state, const std::string& domain,
                     const std::string& problem) {
  const Loaded* l = load_or_skip(state, domain, problem);
  if (!l) return;
  pp::search::LandmarkCountHeuristic lm(*l->search, pp::search::CostType::kOne);
  const auto init = l->search->initial_state();
  std::vector<pp::search::OpId> preferred;
  std::int64_t h = 0;
  for (auto _ : state) {
    preferred.clear();
    h = lm.evaluate(init.data(), &preferred);
    benchmark::DoNotOptimize(h);
  }
  state.counters["h"] = static_cast<double>(h);
}

void successor_generator(benchmark::State& state, const std::string& domain,
                         const std::string& problem) {
  const Loaded* l = load_or_skip(state, domain, problem);
  if (!l) return;
  for (auto _ : state) {
    pp::search::SuccessorGenerator g(*l->search);
    benchmark::DoNotOptimize(g.num_nodes());
  }
  state.counters["operators"] = static_cast<double>(l->task.operators.size());
}

}  // namespace

BENCHMARK_CAPTURE(ff_initial, satellite_p33, "satellite", "p33-HC-pfile13.pddl")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ff_initial, satellite_p10, "satellite", "p10-pfile10.pddl")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(ff_initial, visitall_problem30, "visitall-sat11-strips", "problem30.pddl")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(ff_initial, visitall_problem50, "visitall-sat11-strips", "problem50.pddl")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(ff_initial, depot_p10, "depot", "p10.pddl")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(ff_initial, depot_p22, "depot", "p22.pddl")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(successor_generator, satellite_p33, "satellite", "p33-HC-pfile13.pddl")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

BENCHMARK_CAPTURE(landmarks, satellite_p33, "satellite", "p33-HC-pfile13.pddl")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(landmarks, visitall_problem30, "visitall-sat11-strips", "problem30.pddl")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(landmarks, depot_p10, "depot", "p10.pddl")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(landmarks, rhw_satellite_p33, "satellite", "p33-HC-pfile13.pddl",
                  pp::search::LandmarkGenerator::kRHW)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(landmarks, rhw_visitall_problem30, "visitall-sat11-strips", "problem30.pddl",
                  pp::search::LandmarkGenerator::kRHW)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(landmarks, rhw_depot_p10, "depot", "p10.pddl",
                  pp::search::LandmarkGenerator::kRHW)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(lmcount_initial, satellite_p33, "satellite", "p33-HC-pfile13.pddl")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(lmcount_initial, visitall_problem30, "visitall-sat11-strips", "problem30.pddl")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(lmcount_initial, depot_p10, "depot", "p10.pddl")->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
