// Removal truth: the Fig. 3 scenes give the physically right relations; the reduction over
// clusters of mutual support; static surfaces; scenes that are not fit to simulate.
#include <gtest/gtest.h>

#include <set>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/equilibrium_support.h"
#include "pileplan/grounding/removal_truth.h"
#include "stability_scenes.h"

namespace {

using namespace pileplan::grounding;
using pileplan::test::sim_box;
using Edges = std::set<std::pair<std::string, std::string>>;

Edges truth_of(const std::string& example) {
  const Scene s = load_scene(pileplan::test::source_path("examples/scenes/" + example + ".json"));
  const RemovalTruth r = removal_truth(s);
  return Edges(r.truth.support.begin(), r.truth.support.end());
}

std::string error_of(const Scene& s) {
  try {
    removal_truth(s, {}, "scene.json");
  } catch (const pileplan::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RemovalTruth, Fig3aStackIsSupportedBottomUp) {
  EXPECT_EQ(truth_of("fig3a_stack"),
            (Edges{{"table", "box_a"}, {"box_a", "box_b"}, {"box_b", "box_c"}}));
}

// Fig. 3b: A overhangs C and stays only because B presses its end down; B lies across D and A.
TEST(RemovalTruth, Fig3bTopDownSupportAndMutualSupport) {
  EXPECT_EQ(
      truth_of("fig3b_top_down"),
      (Edges{{"table", "C"}, {"table", "D"}, {"C", "A"}, {"D", "B"}, {"A", "B"}, {"B", "A"}}));
}

TEST(RemovalTruth, Fig3cSideBySideGivesNoSupport) {
  EXPECT_EQ(truth_of("fig3c_side_by_side"), (Edges{{"table", "A"}, {"table", "C"}, {"A", "B"}}));
}

// The filters fall when box_2 is taken away and knock the cup over, which stands on the table
// 4 cm from box_2 and touches nothing else: no support, unless knock-on is asked for.
TEST(RemovalTruth, KnockOnIsNotSupport) {
  const Scene s =
      load_scene(pileplan::test::source_path("examples/scenes/fig1_coffee_filters.json"));
  const int box_2 = s.find("box_2"), cup = s.find("cup");
  const RemovalTruth r = removal_truth(s);
  EXPECT_EQ(r.knocked[std::size_t(box_2)], std::vector<int>{cup});
  const Edges t(r.truth.support.begin(), r.truth.support.end());
  EXPECT_TRUE(t.count({"table", "cup"}));
  EXPECT_FALSE(t.count({"box_2", "cup"}));
  RemovalTruthParams all;
  all.count_knock_on = true;
  const auto k = removal_truth(s, all).truth.support;
  const Edges with(k.begin(), k.end());
  EXPECT_TRUE(with.count({"box_2", "cup"}));
  EXPECT_FALSE(with.count({"table", "cup"}));  // reduced away through box_2
}

// A static stand that a board leans on is taken away like any object (the table, a surface
// things rest on, is not).
TEST(RemovalTruth, AStaticStandIsRemovedTooTheTableIsNot) {
  const Scene s =
      load_scene(pileplan::test::source_path("examples/scenes/hard_board_against_stand.json"));
  const RemovalTruth r = removal_truth(s);
  const Edges t(r.truth.support.begin(), r.truth.support.end());
  EXPECT_TRUE(t.count({"stand", "board"}));
  EXPECT_TRUE(t.count({"table", "board"}));
  EXPECT_EQ(r.simulated[std::size_t(s.find("table"))], 0);
  EXPECT_GT(r.simulated[std::size_t(s.find("stand"))], 0);
}

TEST(RemovalTruth, RecordsWhatEachRemovalMoved) {
  const Scene s = pileplan::test::plank_on_pillars();
  const RemovalTruth r = removal_truth(s);
  ASSERT_EQ(r.moved.size(), 4u);
  EXPECT_TRUE(r.moved[0].empty());  // the table is never removed
  EXPECT_EQ(r.moved[1], std::vector<int>{3});
  EXPECT_EQ(r.moved[2], std::vector<int>{3});
  EXPECT_TRUE(r.moved[3].empty());
  EXPECT_TRUE(r.rest.at_rest);
  EXPECT_EQ(r.simulated[0], 0);
  EXPECT_GE(r.simulated[3], 0.5);  // the early stop waits at least min_seconds
  EXPECT_LE(r.simulated[1], 3 + 1e-9);
}

TEST(RemovalTruth, EarlyStopGivesTheFullTimesTruth) {
  const Scene s =
      load_scene(pileplan::test::source_path("examples/scenes/fig1_coffee_filters.json"));
  RemovalTruthParams full;
  full.stop_when_calm = false;
  const RemovalTruth a = removal_truth(s), b = removal_truth(s, full);
  EXPECT_EQ(a.truth.support, b.truth.support);
  double early = 0, whole = 0;
  for (double t : a.simulated) early += t;
  for (double t : b.simulated) whole += t;
  EXPECT_LT(early, whole / 2);
}

TEST(RemovalTruth, SameSceneSameTruthBytes) {
  const Scene s = load_scene(pileplan::test::source_path("examples/scenes/fig3b_top_down.json"));
  EXPECT_EQ(ground_truth_to_json(removal_truth(s).truth),
            ground_truth_to_json(removal_truth(s).truth));
  const std::string text = ground_truth_to_json(removal_truth(s).truth);
  EXPECT_EQ(parse_ground_truth(text, "t").support, removal_truth(s).truth.support);
}

TEST(RemovalTruth, ASceneThatIsNotAtRestIsRefusedNamingTheObject) {
  Scene s = pileplan::test::two_box_stack();
  s.objects[2].position.z() += 0.05;  // the upper box hovers 5 cm above the lower one
  const std::string e = error_of(s);
  EXPECT_NE(e.find("scene.json"), std::string::npos) << e;
  EXPECT_NE(e.find("objects[2] \"upper\""), std::string::npos) << e;
  EXPECT_NE(e.find("not at rest"), std::string::npos) << e;
}

TEST(RemovalTruth, OverlappingObjectsAreRefusedNamingBoth) {
  Scene s = pileplan::test::sim_table_scene();
  s.objects.push_back(sim_box("left", {0.1, 0.1, 0.1}, {0.6, 0, 0.85}));
  s.objects.push_back(sim_box("right", {0.1, 0.1, 0.1}, {0.6, 0.09, 0.85}));  // 1 cm into left
  const std::string e = error_of(s);
  EXPECT_NE(e.find("objects[1] \"left\""), std::string::npos) << e;
  EXPECT_NE(e.find("\"right\""), std::string::npos) << e;
  EXPECT_NE(e.find("overlaps"), std::string::npos) << e;
  EXPECT_NE(e.find("10.0 mm"), std::string::npos) << e;
}

TEST(RemovalTruth, InvalidParametersAreRejected) {
  RemovalTruthParams p;
  p.seconds = 0;
  EXPECT_THROW(removal_truth(pileplan::test::two_box_stack(), p), pileplan::Error);
}

TEST(SurfaceSupport, TheTableSupportsWhatRestsOnIt) {
  Scene s = pileplan::test::two_box_stack();
  s.objects.push_back(sim_box("hover", {0.05, 0.05, 0.05}, {0.9, 0.3, 0.83}));   // 5 mm up
  s.objects.push_back(sim_box("near", {0.05, 0.05, 0.05}, {0.9, -0.3, 0.827}));  // 2 mm up
  Object ball;
  ball.id = "ball";
  ball.shape = ShapeType::kSphere;
  ball.radius = 0.03;
  ball.position = {1.0, 0, 0.83};
  s.objects.push_back(ball);
  Object lying;
  lying.id = "lying";
  lying.shape = ShapeType::kCylinder;
  lying.radius = 0.02;
  lying.height = 0.2;
  lying.position = {0.9, 0.1, 0.82};
  lying.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  s.objects.push_back(lying);
  Object off_table = sim_box("beside", {0.05, 0.05, 0.05}, {1.5, 0, 0.825});  // beyond its edge
  s.objects.push_back(off_table);
  const auto e = surface_support(s, 0.003);
  EXPECT_EQ(e, (std::vector<std::pair<int, int>>{{0, 1}, {0, 4}, {0, 5}, {0, 6}}));
}

TEST(ReduceSupport, ChainsAreReduced) {
  // 0 -> 1 -> 2 and the shortcut 0 -> 2.
  EXPECT_EQ(reduce_support_clusters(3, {{0, 1}, {1, 2}, {0, 2}}, {{0, 1}, {1, 2}}),
            (std::vector<std::pair<int, int>>{{0, 1}, {1, 2}}));
}

TEST(ReduceSupport, MutualSupportStaysAndContactChoosesTheEntry) {
  // 1 and 2 hold each other up (a tent); 0 touches only 1, yet removing 0 drops both.
  const auto r = reduce_support_clusters(3, {{0, 1}, {0, 2}, {1, 2}, {2, 1}}, {{0, 1}, {1, 2}});
  EXPECT_EQ(r, (std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 1}}));
  // Without any contact to choose by, every edge between the two clusters stays.
  EXPECT_EQ(reduce_support_clusters(3, {{0, 1}, {0, 2}, {1, 2}, {2, 1}}, {}),
            (std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {1, 2}, {2, 1}}));
}

TEST(ReduceSupport, ACycleOfThreeKeepsTheTouchingEdgesThatHoldItTogether) {
  // 1, 2, 3 each drop the other two; 1-3 do not touch.
  const std::vector<std::pair<int, int>> all{{1, 2}, {1, 3}, {2, 1}, {2, 3}, {3, 1}, {3, 2}};
  EXPECT_EQ(reduce_support_clusters(4, all, {{1, 2}, {2, 3}}),
            (std::vector<std::pair<int, int>>{{1, 2}, {2, 1}, {2, 3}, {3, 2}}));
  // When the touching edges alone do not connect the cluster, all of its edges stay.
  EXPECT_EQ(reduce_support_clusters(4, all, {{1, 2}}), all);
}
