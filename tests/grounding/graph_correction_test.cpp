#include "pileplan/grounding/graph_correction.h"

#include <gtest/gtest.h>

#include "pileplan/error.h"
#include "pileplan/grounding/support_graph_io.h"

using namespace pileplan;
using namespace pileplan::grounding;

namespace {
// The Fig. 1 situation: box_1 holds the container, the filters lie on it and on box_2, and may
// hold the container up from above.
SupportGraph fig1() {
  SupportGraph g({"table", "box_1", "box_2", "container", "filters"});
  g.add_edge({0, 1, SupportLabel::kCertain, {}});
  g.add_edge({0, 2, SupportLabel::kCertain, {}});
  g.add_edge({1, 3, SupportLabel::kCertain, {}});
  g.add_edge({3, 4, SupportLabel::kCertain, {}});
  g.add_edge({2, 4, SupportLabel::kCertain, {}});
  g.add_edge({4, 3, SupportLabel::kUncertain, 0.4});
  return g;
}
const SafeStepRecord kLift{"filters", "container", "left"};
}  // namespace

TEST(GraphCorrection, AFallAddsTheHandAndConfirmsTheEdge) {
  const auto c = correct_support_graph(fig1(), kLift, true);
  const int hand = c.resulting.find("left");
  ASSERT_GE(hand, 0);
  EXPECT_EQ(c.resulting.edge(hand, 3)->label, SupportLabel::kCertain);
  EXPECT_EQ(c.corrected_initial.edge(4, 3)->label, SupportLabel::kCertain);
  EXPECT_EQ(c.corrected_initial.find("left"), -1);
  EXPECT_EQ(c.corrected_initial.edges().size(), 6u);
  EXPECT_EQ(c.resulting.edges().size(), 7u);
}

TEST(GraphCorrection, NoFallRemovesTheUncertainEdge) {
  const auto c = correct_support_graph(fig1(), kLift, false);
  EXPECT_FALSE(c.corrected_initial.has_edge(4, 3));
  EXPECT_EQ(c.corrected_initial.edges().size(), 5u);
  EXPECT_EQ(c.resulting.find("left"), -1);
  EXPECT_EQ(c.resulting.edges().size(), 5u);
}

TEST(GraphCorrection, RejectsAStepThatDoesNotFitTheGraph) {
  EXPECT_THROW(correct_support_graph(fig1(), {"nothing", "container", "left"}, true), Error);
  EXPECT_THROW(correct_support_graph(fig1(), {"box_2", "container", "left"}, true), Error);
  EXPECT_THROW(correct_support_graph(fig1(), {"container", "filters", "left"}, true), Error);
  EXPECT_THROW(correct_support_graph(fig1(), {"filters", "container", ""}, true), Error);
}

TEST(SupportGraphJson, RoundTrips) {
  const auto g = fig1();
  const auto h = parse_support_graph_json(support_graph_to_json(g), "g.json");
  ASSERT_EQ(h.num_vertices(), g.num_vertices());
  const auto a = g.edges(), b = h.edges();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].from, b[i].from);
    EXPECT_EQ(a[i].to, b[i].to);
    EXPECT_EQ(a[i].label, b[i].label);
    EXPECT_EQ(a[i].support_ratio, b[i].support_ratio);
  }
}

TEST(SupportGraphJson, RejectsBadGraphs) {
  auto msg = [](const std::string& text) {
    try {
      parse_support_graph_json(text, "g.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg(R"({"objects": ["a"], "edges": [{"from": "a", "to": "b", "label": "certain"}]})")
                .find("g.json: error: edges[0].to: \"b\" is not in \"objects\""),
            std::string::npos);
  EXPECT_NE(msg(R"({"objects": ["a", "b"], "edges": [{"from": "a", "to": "b", "label": "red"}]})")
                .find("edges[0].label"),
            std::string::npos);
  EXPECT_NE(msg(R"({"objects": ["a", "a"], "edges": []})").find("objects[1]: duplicate id"),
            std::string::npos);
}
