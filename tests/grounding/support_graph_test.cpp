#include "pileplan/grounding/support_graph.h"

#include <gtest/gtest.h>

using namespace pileplan::grounding;

namespace {
using Pairs = std::vector<std::pair<std::string, std::string>>;
Pairs pairs(const SupportGraph& g) {
  Pairs out;
  for (const auto& e : g.edges()) out.emplace_back(g.name(e.from), g.name(e.to));
  return out;
}
SupportGraph chain_with_shortcut() {
  // t -> a -> b -> c, plus the redundant t -> b and t -> c.
  SupportGraph g({"t", "a", "b", "c"});
  g.add_edge({0, 1, SupportLabel::kCertain, {}});
  g.add_edge({1, 2, SupportLabel::kCertain, {}});
  g.add_edge({2, 3, SupportLabel::kUncertain, 0.5});
  g.add_edge({0, 2, SupportLabel::kCertain, {}});
  g.add_edge({0, 3, SupportLabel::kCertain, {}});
  return g;
}
}  // namespace

TEST(SupportGraph, EdgesAreUniqueAndSorted) {
  SupportGraph g({"a", "b"});
  EXPECT_TRUE(g.add_edge({1, 0, SupportLabel::kCertain, {}}));
  EXPECT_FALSE(g.add_edge({1, 0, SupportLabel::kUncertain, {}}));
  EXPECT_TRUE(g.add_edge({0, 1, SupportLabel::kUnknown, {}}));
  EXPECT_EQ(pairs(g), (Pairs{{"a", "b"}, {"b", "a"}}));
  EXPECT_EQ(g.edge(1, 0)->label, SupportLabel::kCertain);
  EXPECT_TRUE(g.remove_edge(1, 0));
  EXPECT_FALSE(g.has_edge(1, 0));
  EXPECT_EQ(g.supporters(1), std::vector<int>{0});
}

TEST(SupportGraph, TransitiveReductionOfAChain) {
  const auto r = chain_with_shortcut().transitive_reduction();
  EXPECT_EQ(pairs(r), (Pairs{{"t", "a"}, {"a", "b"}, {"b", "c"}}));
  EXPECT_EQ(r.edge(2, 3)->label, SupportLabel::kUncertain);
  EXPECT_DOUBLE_EQ(*r.edge(2, 3)->support_ratio, 0.5);
}

TEST(SupportGraph, TransitiveClosureLabelsDerivedEdgesByTheirSurestPath) {
  const auto c = chain_with_shortcut().transitive_closure();
  EXPECT_EQ(pairs(c),
            (Pairs{{"t", "a"}, {"t", "b"}, {"t", "c"}, {"a", "b"}, {"a", "c"}, {"b", "c"}}));
  EXPECT_EQ(c.edge(0, 3)->label, SupportLabel::kCertain);    // the direct t -> c
  EXPECT_EQ(c.edge(1, 3)->label, SupportLabel::kUncertain);  // only through b -> c
  EXPECT_EQ(c.edge(0, 2)->label, SupportLabel::kCertain);
}

TEST(SupportGraph, ReductionKeepsReachabilityOnCycles) {
  // a <-> b, both support c: either a -> c or b -> c is redundant, never both.
  SupportGraph g({"a", "b", "c"});
  g.add_edge({0, 1, SupportLabel::kUncertain, {}});
  g.add_edge({1, 0, SupportLabel::kCertain, {}});
  g.add_edge({0, 2, SupportLabel::kCertain, {}});
  g.add_edge({1, 2, SupportLabel::kCertain, {}});
  const auto r = g.transitive_reduction();
  EXPECT_EQ(pairs(r), (Pairs{{"a", "b"}, {"b", "a"}, {"b", "c"}}));
  EXPECT_EQ(pairs(r.transitive_closure()), pairs(g.transitive_closure()));
}

TEST(SupportGraph, ClosureOfADiamond) {
  SupportGraph g({"t", "l", "r", "top"});
  g.add_edge({0, 1, SupportLabel::kCertain, {}});
  g.add_edge({0, 2, SupportLabel::kCertain, {}});
  g.add_edge({1, 3, SupportLabel::kCertain, {}});
  g.add_edge({2, 3, SupportLabel::kUnknown, {}});
  const auto c = g.transitive_closure();
  EXPECT_EQ(c.edges().size(), 5u);
  EXPECT_EQ(c.edge(0, 3)->label, SupportLabel::kCertain);
  EXPECT_EQ(pairs(g.transitive_reduction()), pairs(g));  // nothing redundant
}
