// The physics simulation: how still piles stay under each solver setting, what removal truth
// and the pile generator cost, and how often generated piles stand (docs/simulation.md).
// Run: build/tests/benchmarks/simulation_bench --benchmark_filter=...
#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "../simulation/stability_scenes.h"
#include "pileplan/error.h"
#include "pileplan/grounding/physics_world.h"
#include "pileplan/grounding/pile_generator.h"
#include "pileplan/grounding/removal_truth.h"
#include "pileplan/grounding/rest_check.h"

namespace {

using namespace pileplan::grounding;

struct Variant {
  const char* name;
  std::function<void(PhysicsParams&)> change;
};

// Bullet's own defaults as a program gets them without setting anything.
void bullet_defaults(PhysicsParams& p) {
  p.time_step = 1.0 / 60;
  p.solver_iterations = 10;
  p.friction = 0.25;  // 0.5 per body, combined as a product
  p.rolling_friction = 0;
  p.spinning_friction = 0;
  p.collision_margin = 0.04;
  p.linear_damping = 0;
  p.angular_damping = 0;
  p.two_friction_directions = false;
  p.warm_starting_factor = 0.85;
  p.split_impulse_threshold = -0.04;
  p.sleeping = true;
}

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {
      {"pileplan", [](PhysicsParams&) {}},
      {"bullet_defaults", bullet_defaults},
      {"one_friction_direction", [](PhysicsParams& p) { p.two_friction_directions = false; }},
      {"warm_start_0.85", [](PhysicsParams& p) { p.warm_starting_factor = 0.85; }},
      {"no_warm_start", [](PhysicsParams& p) { p.warm_starting_factor = 0; }},
      {"no_split_impulse", [](PhysicsParams& p) { p.split_impulse = false; }},
      {"split_threshold_4cm", [](PhysicsParams& p) { p.split_impulse_threshold = -0.04; }},
      {"margin_4mm", [](PhysicsParams& p) { p.collision_margin = 0.004; }},
      {"margin_1cm", [](PhysicsParams& p) { p.collision_margin = 0.01; }},
      {"iterations_10", [](PhysicsParams& p) { p.solver_iterations = 10; }},
      {"iterations_20", [](PhysicsParams& p) { p.solver_iterations = 20; }},
      {"step_1/60", [](PhysicsParams& p) { p.time_step = 1.0 / 60; }},
      {"step_1/120", [](PhysicsParams& p) { p.time_step = 1.0 / 120; }},
      {"sleeping", [](PhysicsParams& p) { p.sleeping = true; }},
      {"no_damping", [](PhysicsParams& p) { p.linear_damping = p.angular_damping = 0; }},
      {"interleave_friction", [](PhysicsParams& p) { p.interleave_friction = true; }},
      {"no_friction_direction_caching",
       [](PhysicsParams& p) { p.friction_direction_caching = false; }},
      {"round_cylinders", [](PhysicsParams& p) { p.cylinder_sides = 0; }},
      {"iterations_100", [](PhysicsParams& p) { p.solver_iterations = 100; }},
      {"step_1/480", [](PhysicsParams& p) { p.time_step = 1.0 / 480; }},
      {"no_rolling_friction",
       [](PhysicsParams& p) { p.rolling_friction = p.spinning_friction = 0; }},
  };
  return v;
}

struct NamedScene {
  const char* name;
  Scene (*make)();
};
const NamedScene kStabilityScenes[] = {
    {"two_box_stack", pileplan::test::two_box_stack},
    {"plank_on_pillars", pileplan::test::plank_on_pillars},
    {"board_leaning_on_wall", pileplan::test::board_leaning_on_wall},
};

void worst_of(const std::vector<Displacement>& motion, double& mm, double& deg) {
  for (const auto& d : motion) {
    mm = std::max(mm, d.distance * 1000);
    deg = std::max(deg, d.angle_deg);
  }
}

// Counters: the largest displacement of any object within 10 s [mm, deg].
void stability(benchmark::State& state, const Variant& variant, const NamedScene& named) {
  PhysicsParams params;
  variant.change(params);
  const Scene scene = named.make();
  std::vector<Displacement> motion;
  for (auto _ : state) {
    PhysicsWorld world(scene, params);
    motion = run_and_track(world, 10);
  }
  double mm = 0, deg = 0;
  worst_of(motion, mm, deg);
  state.counters["drift_mm"] = mm;
  state.counters["turn_deg"] = deg;
}

// The example scenes that stand (not the hard_noisy_* ones, whose fitted boxes overlap).
const char* const kExampleScenes[] = {"cylinders_standing_lying",
                                      "fig1_coffee_filters",
                                      "fig1_container_supported",
                                      "fig3a_stack",
                                      "fig3b_top_down",
                                      "fig3c_side_by_side",
                                      "fig4_partial_supporters",
                                      "hard_board_against_stand",
                                      "hard_bridges",
                                      "hard_leaning_boards",
                                      "hard_near_contacts",
                                      "hard_tilted_on_edge",
                                      "multi_support_boxes",
                                      "multi_support_cans",
                                      "pile_of_ten",
                                      "row_of_boxes",
                                      "spheres_on_and_between"};

// Generated piles (20 random ones of 10 objects, two of each hand-shaped kind at its largest),
// made with the default settings, and the example scenes. Cached: every variant sees the same.
const std::vector<Scene>& survey_piles() {
  static const std::vector<Scene> piles = [] {
    std::vector<Scene> out;
    for (const char* name : kExampleScenes)
      out.push_back(
          load_scene(std::string(PILEPLAN_SOURCE_DIR) + "/examples/scenes/" + name + ".json"));
    for (int i = 0; i < 20; ++i) {
      PileParams p;
      p.objects = 10;
      p.seed = 1000 + 100 * std::uint64_t(i);
      out.push_back(generate_pile(p).scene);
    }
    for (PileKind k : {PileKind::kStack, PileKind::kTower, PileKind::kLean, PileKind::kOverhang,
                       PileKind::kTent})
      for (std::uint64_t seed : {1, 2}) {
        PileParams p;
        p.kind = k;
        p.objects = pile_kind_objects(k).second;
        p.seed = seed;
        out.push_back(generate_pile(p).scene);
      }
    return out;
  }();
  return piles;
}

// Each scene settled for 2 s under the variant, rebuilt from there, then run 10 s: how many
// have something moving more than 2 mm / 2° (a pile at rest that does not stay at rest), and
// the worst motion.
void pile_stability(benchmark::State& state, const Variant& variant) {
  PhysicsParams params;
  variant.change(params);
  int moving = 0;
  double mm = 0, deg = 0;
  for (auto _ : state) {
    moving = 0;
    mm = deg = 0;
    for (const Scene& pile : survey_piles()) {
      PhysicsWorld settle(pile, params);
      settle.run(2);
      PhysicsWorld world(settle.current_scene(), params);
      const auto motion = run_and_track(world, 10);
      double m = 0, d = 0;
      worst_of(motion, m, d);
      if (m > 2 || d > 2) ++moving;
      mm = std::max(mm, m);
      deg = std::max(deg, d);
    }
  }
  state.counters["piles"] = double(survey_piles().size());
  state.counters["moving"] = moving;
  state.counters["worst_mm"] = mm;
  state.counters["worst_deg"] = deg;
}

const bool registered = [] {
  for (const auto& v : variants()) {
    for (const auto& s : kStabilityScenes)
      benchmark::RegisterBenchmark((std::string("BM_Stability/") + v.name + "/" + s.name).c_str(),
                                   [&v, &s](benchmark::State& st) { stability(st, v, s); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("BM_PileStability/") + v.name).c_str(),
                                 [&v](benchmark::State& st) { pile_stability(st, v); })
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
  }
  return true;
}();

Scene random_pile(int objects, std::uint64_t seed) {
  PileParams p;
  p.objects = objects;
  p.seed = seed;
  return generate_pile(p).scene;
}

// Removal truth of a random pile of N objects (seed 1, the next seeds if it does not stand);
// arg 1: 1 = stop a run once nothing moves (the default), 0 = always the full 3 s.
void BM_RemovalTruth(benchmark::State& state) {
  const Scene scene = random_pile(int(state.range(0)), 1);
  RemovalTruthParams params;
  params.stop_when_calm = state.range(1) != 0;
  std::size_t edges = 0;
  for (auto _ : state) {
    edges = removal_truth(scene, params).truth.support.size();
    benchmark::DoNotOptimize(edges);
  }
  state.counters["objects"] = double(scene.objects.size() - 1);
  state.counters["edges"] = double(edges);
}
BENCHMARK(BM_RemovalTruth)
    ->Args({5, 1})
    ->Args({10, 1})
    ->Args({15, 1})
    ->Args({15, 0})
    ->Unit(benchmark::kMillisecond);

// A random pile of N objects from seed 1 (with the retries that takes).
void BM_PileGenerator(benchmark::State& state) {
  int attempts = 0;
  for (auto _ : state) {
    PileParams p;
    p.objects = int(state.range(0));
    p.seed = 1;
    attempts = generate_pile(p).attempts;
  }
  state.counters["attempts"] = attempts;
}
BENCHMARK(BM_PileGenerator)->Arg(5)->Arg(10)->Arg(15)->Unit(benchmark::kMillisecond);

// Early stop against the full 3 s on the survey scenes that removal truth accepts: how many
// truths differ, and the simulated seconds of all removal runs either way.
void BM_EarlyStopAgreement(benchmark::State& state) {
  int differ = 0, refused = 0;
  double early_s = 0, full_s = 0;
  for (auto _ : state) {
    differ = refused = 0;
    early_s = full_s = 0;
    for (const Scene& pile : survey_piles()) {
      RemovalTruthParams early, full;
      full.stop_when_calm = false;
      try {
        const RemovalTruth a = removal_truth(pile, early), b = removal_truth(pile, full);
        if (a.truth.support != b.truth.support) ++differ;
        for (double t : a.simulated) early_s += t;
        for (double t : b.simulated) full_s += t;
      } catch (const pileplan::Error&) {
        ++refused;  // not at rest (multi_support_boxes)
      }
    }
  }
  state.counters["scenes"] = double(survey_piles().size() - std::size_t(refused));
  state.counters["refused"] = refused;
  state.counters["differ"] = differ;
  state.counters["early_sim_s"] = early_s;
  state.counters["full_sim_s"] = full_s;
}
BENCHMARK(BM_EarlyStopAgreement)->Iterations(1)->Unit(benchmark::kSecond);

// How deep settled piles penetrate themselves, and how many seeds a pile takes.
void BM_PileSurvey(benchmark::State& state) {
  std::map<std::string, double> c;
  for (auto _ : state) {
    double deepest = 0, attempts = 0, drift = 0;
    const int n = int(state.range(0));
    for (int i = 0; i < n; ++i) {
      PileParams p;
      p.objects = int(state.range(1));
      p.seed = 1000 + 100 * std::uint64_t(i);
      const Pile pile = generate_pile(p);
      attempts += pile.attempts;
      for (const auto& o : find_overlaps(pile.scene, 1e-6)) deepest = std::max(deepest, o.depth);
      drift = std::max(drift, pile.rest.motion.distance);
    }
    c["piles"] = n;
    c["seeds_per_pile"] = attempts / n;
    c["deepest_mm"] = deepest * 1000;
    c["rest_drift_mm"] = drift * 1000;
  }
  for (const auto& [k, v] : c) state.counters[k] = v;
}
BENCHMARK(BM_PileSurvey)->Args({20, 10})->Args({20, 15})->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
