// The way a hand takes an object out of the pile: never through another object.
#include <gtest/gtest.h>

#include "../../grounding/contacts.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/way_out.h"

namespace pileplan::grounding {
namespace {

Object box(const std::string& id, Eigen::Vector3d size, Eigen::Vector3d pos, bool fixed = false) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kBox;
  o.extents = size;
  o.position = pos;
  o.is_static = fixed;
  return o;
}

// Table top at z = 0.8; a small box on it at x = 0.6.
Scene base() {
  Scene s;
  s.objects = {box("table", {0.8, 1.2, 0.04}, {0.8, 0, 0.78}, true),
               box("low", {0.06, 0.06, 0.06}, {0.6, 0, 0.83})};
  return s;
}

// Sampled along the legs, the object (shrunk by `shrink` on each side, as way_out shrinks it
// against what it touches) meets nothing.
bool path_is_free(Scene s, int object, const std::vector<Eigen::Vector3d>& legs,
                  double shrink = 0.003) {
  s.objects[static_cast<std::size_t>(object)].extents.array() -= 2 * shrink;
  Eigen::Vector3d at = s.objects[static_cast<std::size_t>(object)].position;
  for (const auto& leg : legs) {
    for (int k = 1; k <= 100; ++k) {
      s.objects[static_cast<std::size_t>(object)].position = at + leg * (k / 100.0);
      for (const auto& c : find_contacts(s, 0.0))
        if (c.a == object || c.b == object) return false;
    }
    at += leg;
  }
  return true;
}

TEST(WayOut, NothingAboveGoesStraightUp) {
  const Scene s = base();
  const WayOut w = way_out(s, 1, {1, 0});
  ASSERT_EQ(w.legs.size(), 1u);
  EXPECT_TRUE(w.legs[0].isApprox(Eigen::Vector3d(0, 0, 0.3)));
  EXPECT_TRUE(w.above.empty());
}

// A plank 3 cm above the box: the way out slides level from under it (45° up and out meets the
// plank), then goes up, and meets nothing.
TEST(WayOut, UnderAnOverhangItSlidesOutFirst) {
  Scene s = base();
  s.objects.push_back(box("plank", {0.2, 0.3, 0.02}, {0.56, 0, 0.90}, true));
  const WayOut w = way_out(s, 1, {-1, 0});
  ASSERT_EQ(w.legs.size(), 2u);
  EXPECT_EQ(w.above, std::vector<int>{2});
  EXPECT_NEAR(w.legs[0].z(), 0, 1e-9);  // level: 45° up and out meets the plank
  EXPECT_GE(w.legs[0].head<2>().norm(), 0.03);
  EXPECT_TRUE(w.legs[1].isApprox(Eigen::Vector3d(0, 0, 0.3)));
  EXPECT_TRUE(path_is_free(s, 1, w.legs));
}

// Under a lid wider than the longest way out there is no way; the lid is what is above.
TEST(WayOut, EnclosedHasNoWayAndNamesWhatIsAbove) {
  Scene s = base();
  s.objects.push_back(box("lid", {0.6, 0.6, 0.02}, {0.6, 0, 0.90}));
  const WayOut w = way_out(s, 1, {1, 0});
  EXPECT_TRUE(w.legs.empty());
  EXPECT_EQ(w.above, std::vector<int>{2});
}

// A board resting on the box and on a pillar beside it would be dragged along if the box were
// pulled out from under it: blocked, unless the other hand holds the board.
TEST(WayOut, WhatRestsOnItBlocksEveryWayButUpUnlessHeld) {
  Scene s = base();
  s.objects.push_back(box("pillar", {0.06, 0.06, 0.06}, {0.5, 0, 0.83}));
  s.objects.push_back(box("board", {0.2, 0.08, 0.02}, {0.55, 0, 0.87}));
  const WayOut blocked = way_out(s, 1, {1, 0});
  EXPECT_TRUE(blocked.legs.empty());
  EXPECT_EQ(blocked.above, std::vector<int>{3});
  const WayOut secured = way_out(s, 1, {1, 0}, {}, {3});
  ASSERT_EQ(secured.legs.size(), 2u);
  EXPECT_NEAR(secured.legs[0].z(), 0, 1e-9);  // slides out from under the held board
  EXPECT_TRUE(path_is_free(s, 1, secured.legs));
}

// A shelf 3 cm above the box overhangs its top by 2 mm, less than the 3 mm the sweep shrinks
// the box by: shrunk, the box would go straight up; at its full size it grazes the shelf (a
// kinematic body flings what it grazes). What it does not touch now is cleared at full size.
TEST(WayOut, WhatItDoesNotTouchIsClearedAtItsFullSize) {
  Scene s = base();  // the low box spans x 0.57 to 0.63, its top at 0.86
  s.objects.push_back(box("shelf", {0.2, 0.3, 0.02}, {0.572 - 0.1, 0, 0.90}, true));
  const WayOut w = way_out(s, 1, {1, 0});
  ASSERT_EQ(w.legs.size(), 2u);
  EXPECT_EQ(w.above, std::vector<int>{2});
  EXPECT_GT(w.legs[0].x(), 0);  // out, away from the shelf
  EXPECT_TRUE(path_is_free(s, 1, w.legs, 0.0));
}

}  // namespace
}  // namespace pileplan::grounding
