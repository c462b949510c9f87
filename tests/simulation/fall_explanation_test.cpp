// explain_falls: the removal truth of the scene before a step beside the planning graph.
#include "pileplan/grounding/fall_explanation.h"

#include <gtest/gtest.h>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {
namespace {

// A box on a box on the table, and a ball on the table beside them.
Scene stack_and_ball() {
  return parse_scene(R"({"objects": [
    {"id": "table", "shape": "box", "extents": [1.0, 1.0, 0.04], "position": [0, 0, 0.7],
     "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}, "static": true},
    {"id": "low", "shape": "box", "extents": [0.2, 0.2, 0.1], "position": [0, 0, 0.77],
     "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}},
    {"id": "high", "shape": "box", "extents": [0.1, 0.1, 0.1], "position": [0, 0, 0.87],
     "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}},
    {"id": "ball", "shape": "sphere", "radius": 0.04, "position": [0.3, 0.3, 0.76],
     "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}}]})",
                     "stack_and_ball");
}

SupportGraph graph_with(const std::vector<std::pair<std::string, std::string>>& edges,
                        SupportLabel label = SupportLabel::kCertain) {
  SupportGraph g({"table", "low", "high", "ball"});
  for (const auto& [a, b] : edges) g.add_edge({g.find(a), g.find(b), label, {}});
  return g;
}

TEST(FallExplanation, SaysWhatPhysicsAndTheGraphSaidOfEachFall) {
  const Scene s = stack_and_ball();
  // The graph misses low -> high: physics says high falls without low.
  auto e = explain_falls(s, graph_with({{"table", "low"}}), "low", {"high"});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].id, "high");
  EXPECT_EQ(e[0].truth, FallTruth::kFalls);
  EXPECT_EQ(e[0].graph, FallGraph::kNone);
  // The graph had it the other way round; then as an uncertain edge; then through the table.
  e = explain_falls(s, graph_with({{"high", "low"}}), "low", {"high"});
  EXPECT_EQ(e[0].graph, FallGraph::kReversed);
  e = explain_falls(s, graph_with({{"low", "high"}}, SupportLabel::kUncertain), "low", {"high"});
  EXPECT_EQ(e[0].graph, FallGraph::kUncertain);
  e = explain_falls(s, graph_with({{"low", "ball"}, {"ball", "high"}}), "low", {"high"});
  EXPECT_EQ(e[0].graph, FallGraph::kPath);
  // The ball stays without low: what moved it was the step, not lost support.
  e = explain_falls(s, graph_with({{"table", "low"}}), "low", {"ball", "nothing"});
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].truth, FallTruth::kStays);
  EXPECT_EQ(e[1].truth, FallTruth::kUnknown);  // no such object
  EXPECT_EQ(e[1].graph, FallGraph::kNone);
  EXPECT_STREQ(to_string(FallTruth::kKnockedOn), "knocked-on");
  EXPECT_STREQ(to_string(FallGraph::kPath), "path");
}

TEST(FallExplanation, AScenePhysicsCannotTestIsUnknown) {
  Scene s = stack_and_ball();
  s.objects[2].position.z() = 1.2;  // high hangs in the air: the scene is not at rest
  const auto e = explain_falls(s, graph_with({{"low", "high"}}), "low", {"high"});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].truth, FallTruth::kUnknown);
  EXPECT_EQ(e[0].graph, FallGraph::kCertain);
}

}  // namespace
// A fall's size: off the table is lost whatever it did; over 30° or 5 cm toppled; less shifted.
TEST(FallSize, ShiftedToppledOrLost) {
  auto d = [](double distance, double angle) {
    Displacement x;
    x.distance = distance;
    x.angle_deg = angle;
    return x;
  };
  EXPECT_EQ(fall_size(d(0.008, 5.5), false), FallSize::kShifted);  // a board settling flat
  EXPECT_EQ(fall_size(d(0.049, 29), false), FallSize::kShifted);
  EXPECT_EQ(fall_size(d(0.01, 31), false), FallSize::kToppled);
  EXPECT_EQ(fall_size(d(0.06, 1), false), FallSize::kToppled);  // slid or rolled away
  EXPECT_EQ(fall_size(d(0.008, 5.5), true), FallSize::kLost);
  EXPECT_STREQ(to_string(FallSize::kShifted), "shifted");
  EXPECT_STREQ(to_string(FallSize::kToppled), "toppled");
  EXPECT_STREQ(to_string(FallSize::kLost), "lost");
}

}  // namespace pileplan::grounding
