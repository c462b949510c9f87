// Support analysis on seeded random piles: α10N + UD with FCL's broad phase against all pairs,
// and static equilibrium (eq), also on a dropped 15-object pile.
// Run: build/tests/benchmarks/support_bench  (see README, "Measured figures").
#include <benchmark/benchmark.h>

#include "../common/random_pile.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"

namespace {

// One support analysis of `scene` per iteration.
void analyse(benchmark::State& state, const pileplan::grounding::Scene& scene,
             const pileplan::grounding::SupportParams& params) {
  std::size_t edges = 0;
  for (auto _ : state) {
    auto result = pileplan::grounding::analyse_support(scene, params);
    edges = result.graph.edges().size();
    benchmark::DoNotOptimize(edges);
  }
  state.counters["objects"] = static_cast<double>(scene.objects.size());
  state.counters["edges"] = static_cast<double>(edges);
}

void run(benchmark::State& state, bool broad_phase) {
  pileplan::grounding::SupportParams params;  // α10N + UD, the defaults
  params.use_broad_phase = broad_phase;
  analyse(state, pileplan::test::random_pile(static_cast<int>(state.range(0)), 42), params);
}

pileplan::grounding::SupportParams equilibrium() {
  pileplan::grounding::SupportParams params;
  params.strategy = pileplan::grounding::SupportStrategy::kEquilibrium;
  return params;
}

// The removal analysis of static equilibrium (--strategy eq): its friction, mass and tilted
// gravity cases.
void BM_SupportEquilibrium(benchmark::State& state) {
  analyse(state, pileplan::test::random_pile(static_cast<int>(state.range(0)), 42), equilibrium());
}

// The same on a pile as `pileplan sim pile --objects 15` drops it: objects lean, lie across
// each other and touch at many points (the stacked columns above have one contact each).
void BM_SupportEquilibriumDroppedPile(benchmark::State& state) {
  analyse(state,
          pileplan::grounding::load_scene(std::string(PILEPLAN_SOURCE_DIR) +
                                          "/tests/data/scenes/dropped_pile_15.json"),
          equilibrium());
}

void BM_SupportBroadPhase(benchmark::State& state) {
  run(state, true);
}
void BM_SupportAllPairs(benchmark::State& state) {
  run(state, false);
}

}  // namespace

BENCHMARK(BM_SupportBroadPhase)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);
// All pairs at 10 000 objects would be 5·10⁷ narrow-phase tests (minutes): up to 1 000 only.
BENCHMARK(BM_SupportAllPairs)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// 1 000 objects take about 15 s today (README); the target is 2 s.
BENCHMARK(BM_SupportEquilibrium)->Arg(15)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SupportEquilibriumDroppedPile)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
