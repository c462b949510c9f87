// Regression over examples/scenes: every scene loads, and the paper's constellations give the
// support graph the paper describes under the recommended strategy (α10N + UD).
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/test_paths.h"
#include "pileplan/grounding/evaluation.h"
#include "pileplan/grounding/support_analysis.h"

using namespace pileplan::grounding;
using pileplan::test::source_path;

namespace {
SupportGraph graph_of(const std::string& name) {
  return analyse_support(load_scene(source_path("examples/scenes/" + name + ".json"))).graph;
}
std::optional<SupportLabel> label(const SupportGraph& g, const std::string& a,
                                  const std::string& b) {
  const auto e = g.edge(g.find(a), g.find(b));
  return e ? std::optional(e->label) : std::nullopt;
}
}  // namespace

TEST(ExampleScenes, EveryScenePairsWithItsTruth) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("examples/scenes"))) {
    const std::string p = entry.path().string();
    if (entry.path().extension() != ".json" || p.ends_with(".truth.json")) continue;
    const Scene s = load_scene(p);
    const std::string truth = p.substr(0, p.size() - 5) + ".truth.json";
    ASSERT_TRUE(std::filesystem::exists(truth)) << truth;
    const auto t = load_ground_truth(truth);
    EXPECT_FALSE(t.why.empty()) << truth;
    EXPECT_NO_THROW(truth_graph(t, s)) << truth;
    ++scenes;
  }
  EXPECT_GE(scenes, 12);
}

TEST(ExampleScenes, Fig1FiltersMayHoldUpTheContainer) {
  const auto g = graph_of("fig1_coffee_filters");
  EXPECT_EQ(label(g, "container", "filters"), SupportLabel::kCertain);
  EXPECT_EQ(label(g, "filters", "container"), SupportLabel::kUncertain);
  const auto ok = graph_of("fig1_container_supported");
  EXPECT_EQ(label(ok, "container", "filters"), SupportLabel::kCertain);
  EXPECT_FALSE(label(ok, "filters", "container").has_value());
}

TEST(ExampleScenes, RecommendedStrategyRecoversThePapersConstellations) {
  for (const char* name :
       {"fig3a_stack", "fig3b_top_down", "fig3c_side_by_side", "fig1_coffee_filters"}) {
    const std::string base = source_path(std::string("examples/scenes/") + name);
    const Scene s = load_scene(base + ".json");
    const auto e =
        evaluate(analyse_support(s).graph, truth_graph(load_ground_truth(base + ".truth.json"), s));
    EXPECT_DOUBLE_EQ(e.precision, 1.0) << name;
    EXPECT_DOUBLE_EQ(e.recall, 1.0) << name;
  }
}
