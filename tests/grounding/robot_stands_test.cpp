// The stands' answers to one step merged into the planner's answer: an unconditional way wins,
// else every stand's way that needs no more than another is offered, each naming its stand.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pileplan/grounding/robot_stands.h"
#include "pileplan/grounding/safe_manipulation.h"

using namespace pileplan;
using pileplan::planner::PluginFact;
using pileplan::planner::StepAnnotation;

namespace {

std::vector<Eigen::Isometry3d> four_stands() {
  return {grounding::robot_pose(0, 0, 0, 0), grounding::robot_pose(1.2, -1.0, 0, 1.57),
          grounding::robot_pose(2.4, 0, 0, 3.14), grounding::robot_pose(1.2, 1.0, 0, -1.57)};
}

StepAnnotation feasible(std::vector<std::string> away) {
  StepAnnotation a;
  a.applicable = true;
  a.details = "{\"grasp\": 1}";
  for (auto& x : away) a.needs.push_back(PluginFact{"away", {x}});
  a.reason = "in the way";
  return a;
}

int stand_of(const std::string& details) {
  return nlohmann::json::parse(details)["stand"]["index"].get<int>();
}

std::vector<std::string> away_of(const std::vector<PluginFact>& needs) {
  std::vector<std::string> out;
  for (const auto& f : needs) out.push_back(f.args[0]);
  return out;
}

}  // namespace

TEST(StandAnswers, AWayThatNeedsNothingIsTheOnlyWay) {
  const auto a = grounding::merge_stand_answers({feasible({"a"}), feasible({})}, four_stands());
  ASSERT_TRUE(a.applicable);
  EXPECT_TRUE(a.needs.empty());
  EXPECT_TRUE(a.alternatives.empty());
  EXPECT_EQ(stand_of(a.details), 1);
}

TEST(StandAnswers, EveryStandsWayThatNeedsNoMoreThanAnotherIsOffered) {
  const auto a = grounding::merge_stand_answers(
      {feasible({"a", "b"}), feasible({"c"}), feasible({"a", "b", "d"}), feasible({"c"})},
      four_stands());
  ASSERT_TRUE(a.applicable);
  // The fewest conditions first: stand 1's; the base's is another way; stand 2's needs all the
  // base's does, stand 3's the same as stand 1's: no ways of their own.
  EXPECT_EQ(away_of(a.needs), std::vector<std::string>{"c"});
  EXPECT_EQ(stand_of(a.details), 1);
  ASSERT_EQ(a.alternatives.size(), 1u);
  EXPECT_EQ(away_of(a.alternatives[0].needs), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(stand_of(a.alternatives[0].details), 0);
  EXPECT_EQ(nlohmann::json::parse(a.alternatives[0].details)["grasp"], 1);
}

TEST(StandAnswers, NoStandCanSaysSoWithTheBasesReason) {
  StepAnnotation no;
  no.reason = "out of reach";
  const auto a = grounding::merge_stand_answers({no, no, no, no}, four_stands());
  EXPECT_FALSE(a.applicable);
  EXPECT_EQ(a.reason, "out of reach (nor from the robot's 3 other stands)");
}

TEST(StandAnswers, OneStandIsTheBasesAnswerAsItIs) {
  const auto a = grounding::merge_stand_answers({feasible({"a"})}, {four_stands()[0]});
  EXPECT_EQ(a.details, "{\"grasp\": 1}");
  EXPECT_EQ(away_of(a.needs), std::vector<std::string>{"a"});
}

// A stand's own other ways (another grasp point) are ways like the other stands' answers.
TEST(StandAnswers, AStandsOtherWaysAreWaysToo) {
  StepAnnotation base = feasible({"a", "b"});
  base.alternatives.push_back({{PluginFact{"away", {"e"}}}, "{\"grasp\": 2}", "in the way"});
  const auto a = grounding::merge_stand_answers({base, feasible({"c"})}, four_stands());
  // {e} (the base's grasp 2) and {c} (stand 1) need one object each: the base's first.
  EXPECT_EQ(away_of(a.needs), std::vector<std::string>{"e"});
  EXPECT_EQ(stand_of(a.details), 0);
  EXPECT_EQ(nlohmann::json::parse(a.details)["grasp"], 2);
  ASSERT_EQ(a.alternatives.size(), 2u);
  EXPECT_EQ(away_of(a.alternatives[0].needs), std::vector<std::string>{"c"});
  EXPECT_EQ(stand_of(a.alternatives[0].details), 1);
  EXPECT_EQ(away_of(a.alternatives[1].needs), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(stand_of(a.alternatives[1].details), 0);
}
