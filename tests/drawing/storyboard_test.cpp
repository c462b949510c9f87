// Storyboards: one page per step, objects in their colours, the taken one as a ghost where it
// was, later pages without it, one fixed view.
#include "pileplan/grounding/storyboard.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "png_pixels.h"

namespace pg = pileplan::grounding;

namespace {

pg::Scene without(pg::Scene s, const std::string& id) {
  s.objects.erase(s.objects.begin() + s.find(id));
  return s;
}

// Fig. 3a cleared top down: box_c, then box_b (box_a knocked 3 cm aside as it goes).
TEST(Storyboard, PagesShowWhatLeftAndWhatFellFromOneView) {
  const pg::Scene s =
      pg::load_scene(pileplan::test::source_path("examples/scenes/fig3a_stack.json"));
  const std::string dir = ::testing::TempDir() + "storyboard_fig3a";
  std::filesystem::remove_all(dir);
  pg::Storyboard board(s, dir);

  pg::StoryboardStep one;
  one.summary = {1, "lift", "box_c", pg::Hand::kLeft, std::nullopt, "", {}, ""};
  one.object = "box_c";
  one.scene_after = without(s, "box_c");
  one.acting_target = pg::target_pose(s.objects[s.find("box_c")], pg::Approach::kFromAbove,
                                      Eigen::Isometry3d::Identity());
  pg::Scene drawn;
  const pg::SceneDrawingOptions o1 = board.page_options(one, drawn);
  EXPECT_EQ(o1.removed, std::vector<int>{s.find("box_c")});      // a ghost where it was
  EXPECT_EQ(o1.highlighted, std::vector<int>{s.find("box_c")});  // and the object acted on
  EXPECT_TRUE(o1.hidden.empty());
  EXPECT_EQ(o1.hands.size(), 1u);
  EXPECT_EQ(o1.title, "step 1: lift box_c (left)");
  const std::string p1 = board.add(one);
  EXPECT_EQ(std::filesystem::path(p1).filename(), "step_001.png");

  pg::StoryboardStep two;
  two.summary = {2, "lift", "box_b", pg::Hand::kLeft, std::nullopt, "", {"box_a"}, ""};
  two.object = "box_b";
  two.scene_after = without(one.scene_after, "box_b");
  two.scene_after.objects[static_cast<std::size_t>(two.scene_after.find("box_a"))].position.x() +=
      0.03;
  const pg::SceneDrawingOptions o2 = board.page_options(two, drawn);
  EXPECT_EQ(o2.hidden, std::vector<int>{s.find("box_c")});  // gone in an earlier step
  EXPECT_EQ(o2.removed, std::vector<int>{s.find("box_b")});
  EXPECT_EQ(o2.fallen, std::vector<int>{s.find("box_a")});
  EXPECT_NEAR(drawn.objects[static_cast<std::size_t>(s.find("box_a"))].position.x(), 0.63, 1e-9);
  const std::string p2 = board.add(two);
  EXPECT_EQ(std::filesystem::path(p2).filename(), "step_002.png");

  // Both pages are pictures, and the view stayed put: along a row near the top, above the
  // stack and clear of the legend, the two pages are the same.
  const pileplan::test::Picture a(pileplan::test::read_bytes(p1)),
      b(pileplan::test::read_bytes(p2));
  EXPECT_EQ(a.width(), b.width());
  int same = 0, total = 0;
  for (int x = 0; x < a.width(); x += 16) {
    const auto pa = a.at(x, 60), pb = b.at(x, 60);
    same += pa.r == pb.r && pa.g == pb.g && pa.b == pb.b;
    ++total;
  }
  EXPECT_GT(same, total * 9 / 10);
}

TEST(Storyboard, ADirectoryThatCannotBeMadeIsNamed) {
  const std::string file = ::testing::TempDir() + "storyboard_not_a_dir";
  std::ofstream(file) << "x";
  try {
    pg::Storyboard board(pg::Scene{}, file + "/pages");
    FAIL() << "made a directory inside a file";
  } catch (const pileplan::Error& e) {
    EXPECT_NE(std::string(e.what()).find("storyboard_not_a_dir/pages"), std::string::npos);
  }
}

}  // namespace
