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

// A tent: two boards hold each other up and both stand on the table. The truth keeps both
// table edges (the boards form one cluster that the table holds), whatever order they come in.
TEST(Evaluation, MutualSupportKeepsEveryEdgeIntoTheCluster) {
  for (bool table_edges_first : {true, false}) {
    SupportGraph truth;
    for (const char* v : {"table", "a", "b", "c"}) truth.add_vertex(v);
    const std::vector<std::pair<int, int>> tent = {{1, 2}, {2, 1}, {2, 3}},
                                           table = {{0, 1}, {0, 2}, {0, 3}};
    for (const auto& part : table_edges_first ? std::vector{table, tent} : std::vector{tent, table})
      for (const auto& [a, b] : part) truth.add_edge({a, b, SupportLabel::kCertain, {}});
    // table -> c is implied by table -> b -> c: reduced away; b -> c and the tent stay.
    const SupportGraph r = reduced_truth(truth);
    EXPECT_EQ(r.edges().size(), 5u);
    EXPECT_TRUE(r.has_edge(0, 1));
    EXPECT_TRUE(r.has_edge(0, 2));
    EXPECT_FALSE(r.has_edge(0, 3));
    EXPECT_TRUE(r.has_edge(1, 2) && r.has_edge(2, 1) && r.has_edge(2, 3));
    SupportGraph hyp = r;
    EXPECT_DOUBLE_EQ(evaluate(hyp, truth).precision, 1.0);
    EXPECT_DOUBLE_EQ(evaluate(hyp, truth).recall, 1.0);
    EXPECT_TRUE(evaluate(hyp, truth).missed.empty());
    EXPECT_TRUE(evaluate(hyp, truth).false_positives.empty());
    // One board's table edge lost, the implied table -> c claimed: named, in order.
    hyp.remove_edge(0, 2);
    hyp.add_edge({0, 3, SupportLabel::kCertain, {}});
    const Evaluation e = evaluate(hyp, truth);
    EXPECT_EQ(e.missed, (std::vector<std::pair<int, int>>{{0, 2}}));
    EXPECT_EQ(e.false_positives, (std::vector<std::pair<int, int>>{{0, 3}}));
    EXPECT_DOUBLE_EQ(e.precision, 4.0 / 5.0);
    EXPECT_DOUBLE_EQ(e.recall, 4.0 / 5.0);
  }
}
