#include "pileplan/grounding/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pileplan/error.h"

using namespace pileplan;
using namespace pileplan::grounding;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "s.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scene, ParsesTheIssueExample) {
  const Scene s = parse_scene(R"({ "objects": [
    {"id": "table", "shape": "box", "extents": [1.2, 0.8, 0.04],
     "position": [0, 0, 0.70], "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}, "static": true},
    {"id": "can", "shape": "cylinder", "radius": 0.035, "height": 0.12,
     "position": [0.1, 0, 0.78], "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}},
    {"id": "ball", "shape": "sphere", "radius": 0.05, "position": [0.3, 0, 0.77]} ] })",
                              "s.json");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_TRUE(s.objects[0].is_static);
  EXPECT_EQ(s.objects[0].extents, Eigen::Vector3d(1.2, 0.8, 0.04));
  EXPECT_EQ(s.objects[1].shape, ShapeType::kCylinder);
  EXPECT_DOUBLE_EQ(s.objects[1].height, 0.12);
  EXPECT_EQ(s.objects[2].shape, ShapeType::kSphere);
  EXPECT_FALSE(s.objects[2].is_static);
  EXPECT_TRUE(s.objects[2].orientation.isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_EQ(s.find("can"), 1);
  EXPECT_EQ(s.find("nothing"), -1);
}

TEST(Scene, NormalisesANonUnitQuaternion) {
  const Scene s = parse_scene(R"({"objects": [{"id": "b", "shape": "box", "extents": [1, 1, 1],
    "position": [0, 0, 0], "orientation": {"w": 2, "x": 0, "y": 0, "z": 2}}]})",
                              "s.json");
  EXPECT_NEAR(s.objects[0].orientation.norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.objects[0].orientation.w(), std::sqrt(0.5), 1e-12);
}

TEST(Scene, RoundTripsThroughJson) {
  const Scene s = parse_scene(R"({"objects": [{"id": "c", "shape": "cylinder", "radius": 0.1,
    "height": 0.3, "position": [1, 2, 3], "static": true}],
    "camera_pose": {"position": [0, 0, 1], "orientation": {"w": 0, "x": 1, "y": 0, "z": 0}}})",
                              "s.json");
  const Scene t = parse_scene(scene_to_json(s), "t.json");
  ASSERT_EQ(t.objects.size(), 1u);
  EXPECT_EQ(t.objects[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(t.objects[0].is_static);
  ASSERT_TRUE(t.camera_pose.has_value());
  EXPECT_DOUBLE_EQ(t.camera_pose->orientation.x(), 1.0);
}

// Masses: given, from a density, or from the default density; written back as given.
TEST(Scene, MassFromMassDensityOrDefault) {
  const Scene s = parse_scene(R"({"objects": [
    {"id": "m", "shape": "box", "extents": [0.1, 0.2, 0.5], "position": [0,0,0], "mass": 2.5},
    {"id": "d", "shape": "sphere", "radius": 0.1, "position": [1,0,0], "density": 1000},
    {"id": "n", "shape": "cylinder", "radius": 0.1, "height": 0.2, "position": [2,0,0]}]})",
                              "s.json");
  EXPECT_DOUBLE_EQ(s.objects[0].mass_or(500), 2.5);
  EXPECT_NEAR(s.objects[1].mass_or(500), 1000 * 4.0 / 3.0 * std::numbers::pi * 0.001, 1e-12);
  EXPECT_NEAR(s.objects[2].mass_or(500), 500 * std::numbers::pi * 0.01 * 0.2, 1e-12);
  EXPECT_NEAR(s.objects[0].volume(), 0.01, 1e-15);
  const Scene back = parse_scene(scene_to_json(s), "back.json");
  EXPECT_EQ(back.objects[0].mass, 2.5);
  EXPECT_EQ(back.objects[1].density, 1000);
  EXPECT_FALSE(back.objects[2].mass || back.objects[2].density);
}

struct BadScene {
  const char* name;
  const char* text;
  const char* expected;  // a fragment of the message
};

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, IsRejectedWithFileAndField) {
  const std::string msg = error_of(GetParam().text);
  ASSERT_FALSE(msg.empty()) << "accepted: " << GetParam().text;
  EXPECT_NE(msg.find("s.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find(GetParam().expected), std::string::npos) << msg;
}

#define BOX_PREFIX R"({"objects": [{"id": "b", "shape": "box", )"
INSTANTIATE_TEST_SUITE_P(
    Scene, BadSceneTest,
    ::testing::Values(
        BadScene{"unparsable", "{\"objects\": [\n  {\"id\": }]}", "s.json:2:"},
        BadScene{"empty", "", "invalid JSON"},
        BadScene{"no_objects", R"({})", "missing field \"objects\""},
        BadScene{"objects_not_array", R"({"objects": 3})", "objects: must be an array"},
        BadScene{"unknown_top", R"({"objects": [], "color": 1})", "unknown field \"color\""},
        BadScene{"missing_id", R"({"objects": [{"shape": "box"}]})",
                 "objects[0]: missing field \"id\""},
        BadScene{"bad_id", R"({"objects": [{"id": "1x", "shape": "box"}]})", "objects[0].id"},
        BadScene{"unknown_shape", R"({"objects": [{"id": "b", "shape": "cone"}]})",
                 "objects[0] \"b\".shape: unknown shape"},
        BadScene{"missing_extents", BOX_PREFIX R"("position": [0,0,0]}]})",
                 "missing field \"extents\""},
        BadScene{"zero_extent", BOX_PREFIX R"("extents": [1, 0, 1], "position": [0,0,0]}]})",
                 "objects[0] \"b\".extents: every extent must be positive"},
        BadScene{
            "negative_radius",
            R"({"objects": [{"id": "s", "shape": "sphere", "radius": -1, "position": [0,0,0]}]})",
            "objects[0] \"s\".radius: must be positive"},
        BadScene{"radius_on_box",
                 BOX_PREFIX R"("extents": [1,1,1], "radius": 1, "position": [0,0,0]}]})",
                 "unknown field \"radius\""},
        BadScene{"string_number", BOX_PREFIX R"("extents": [1,"1",1], "position": [0,0,0]}]})",
                 "extents[1]: must be a number"},
        BadScene{"overflow", BOX_PREFIX R"("extents": [1,1,1], "position": [0,0,1e999]}]})",
                 "s.json"},
        BadScene{"huge_position", BOX_PREFIX R"("extents": [1,1,1], "position": [0,0,1E184]}]})",
                 "objects[0] \"b\".position: must lie within"},
        BadScene{"huge_extent", BOX_PREFIX R"("extents": [1,1e9,1], "position": [0,0,0]}]})",
                 "objects[0] \"b\".extents: must be positive and at most"},
        BadScene{"short_position", BOX_PREFIX R"("extents": [1,1,1], "position": [0,0]}]})",
                 "position: must be an array of three numbers"},
        BadScene{
            "zero_quaternion",
            BOX_PREFIX
            R"("extents": [1,1,1], "position": [0,0,0], "orientation": {"w":0,"x":0,"y":0,"z":0}}]})",
            "orientation: the quaternion must not be zero"},
        BadScene{
            "quaternion_missing_w",
            BOX_PREFIX
            R"("extents": [1,1,1], "position": [0,0,0], "orientation": {"x":0,"y":0,"z":1}}]})",
            "missing field \"w\""},
        BadScene{"static_not_bool",
                 BOX_PREFIX R"("extents": [1,1,1], "position": [0,0,0], "static": 1}]})",
                 "static: must be true or false"},
        BadScene{"duplicate_id",
                 R"({"objects": [{"id": "a", "shape": "sphere", "radius": 1, "position": [0,0,0]},
                                 {"id": "A", "shape": "sphere", "radius": 1, "position": [0,0,3]}]})",
                 "objects[1].id: duplicate id \"A\""},
        BadScene{"duplicate_key",
                 BOX_PREFIX R"("extents": [1,1,1], "extents": [2,2,2], "position": [0,0,0]}]})",
                 "duplicate key \"extents\""},
        BadScene{"deep_nesting",
                 "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]"
                 "]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]",
                 "nesting deeper"},
        BadScene{"mass_and_density",
                 BOX_PREFIX
                 R"("extents": [1,1,1], "position": [0,0,0], "mass": 1, "density": 2}]})",
                 "objects[0] \"b\".mass: give mass or density, not both"},
        BadScene{"zero_mass", BOX_PREFIX R"("extents": [1,1,1], "position": [0,0,0], "mass": 0}]})",
                 "objects[0] \"b\".mass: must be positive"},
        BadScene{"bad_utf8", "{\"objects\": [{\"id\": \"\xff\xfe\"}]}", "invalid JSON"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Scene, MissingFileIsNamed) {
  try {
    load_scene("does/not/exist.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "does/not/exist.json: error: cannot open file");
  }
}
