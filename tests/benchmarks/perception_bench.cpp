// Perception benchmark (not a test): one 640×480 cloud to a scene, with the time of every stage
// as counters (ms per frame). Run on one core: taskset -c 0 build/tests/benchmarks/perception_bench
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/perception.h"
#include "pileplan/grounding/point_cloud.h"
#include "pileplan/grounding/scene.h"

namespace {

using namespace pileplan::grounding;

std::string source(const std::string& rel) {
  return std::string(PILEPLAN_SOURCE_DIR) + "/" + rel;
}

PointCloud simulated(const std::string& scene_file) {
  const Scene scene = load_scene(source(scene_file));
  const LabelledCloud r = render_depth(scene, look_at({0.1, -0.15, 1.5}, {0.7, 0.0, 0.82}));
  PointCloud c;
  c.width = r.width;
  c.height = r.height;
  c.points = r.points;
  return c;
}

void run(benchmark::State& state, const PointCloud& cloud) {
  std::map<std::string, double> total;
  std::size_t objects = 0;
  for (auto _ : state) {
    const PerceptionResult r = perceive(cloud);
    for (const StageTime& t : r.times) total[t.stage] += t.seconds;
    objects = r.scene.objects.size();
    benchmark::DoNotOptimize(objects);
  }
  const double n = static_cast<double>(state.iterations());
  for (const auto& [stage, seconds] : total) {
    std::string name = stage;
    for (char& ch : name)
      if (ch == ' ') ch = '_';
    state.counters[name + "_ms"] = seconds / n * 1e3;
  }
  state.counters["objects"] = static_cast<double>(objects);
}

void BM_PerceiveSimulatedPile(benchmark::State& state) {
  static const PointCloud cloud = simulated("examples/perception/scenes/s11_pile_of_four.json");
  run(state, cloud);
}
BENCHMARK(BM_PerceiveSimulatedPile)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PerceiveSimulatedThreeShapes(benchmark::State& state) {
  static const PointCloud cloud = simulated("examples/perception/scenes/s12_three_shapes.json");
  run(state, cloud);
}
BENCHMARK(BM_PerceiveSimulatedThreeShapes)->Unit(benchmark::kMillisecond)->UseRealTime();

// A real Kinect frame of mOSD: stacked boxes.
void BM_PerceiveMosd(benchmark::State& state, const char* name) {
  const PointCloud cloud =
      load_point_cloud(source(std::string("tests/data/pointclouds/mosd/") + name + ".pcd"));
  run(state, cloud);
}
BENCHMARK_CAPTURE(BM_PerceiveMosd, learn20, "learn20")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_PerceiveMosd, learn33, "learn33")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
