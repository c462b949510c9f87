// The viewer's page as data: objects, edges and steps embedded in it, three.js inlined byte for
// byte, the same bytes for the same input, errors that name the file and field.
#include "pileplan/grounding/scene_viewer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "viewer_page.h"

namespace pg = pileplan::grounding;
using pileplan::test::page_data;
using pileplan::test::source_path;

namespace {

pg::Scene fig1() {
  return pg::load_scene(source_path("examples/scenes/fig1_coffee_filters.json"));
}

pg::ScenePlanStep step(const std::string& action, std::vector<std::string> args) {
  pg::ScenePlanStep s;
  s.action = action;
  s.arguments = std::move(args);
  return s;
}

// The first steps of the fig. 1 plan (pileplan plan --clear), the fifth one safe.
std::vector<pg::ScenePlanStep> fig1_plan() {
  std::vector<pg::ScenePlanStep> plan{step("lift", {"sugar", "table", "left"}),
                                      step("lift", {"cup", "table", "right"}),
                                      step("put-away", {"left", "sugar"}),
                                      step("put-away", {"right", "cup"}),
                                      step("lift", {"filters", "container", "right"}),
                                      step("put-away", {"left", "container"})};
  pg::ScenePlanStep& safe = plan[4];
  safe.safe = true;
  safe.acting_hand = "right";
  safe.securing_hand = "left";
  safe.secured = "container";
  safe.supporter = "filters";
  safe.details = R"({"target": "filters", "secured": "container",
      "acting_pre_pose": {"position": [0.6, -0.03, 1.2], "approach": [0, 0, -2]},
      "secure_pose": {"position": [0.5, 0.1, 0.96], "approach": [0.98, 0.196, 0]}})";
  return plan;
}

pg::SceneViewerOptions with_graph(const pg::Scene& s) {
  pg::SceneViewerOptions o;
  pg::SupportResult r = pg::analyse_support(s);
  o.graph = r.graph;
  o.contacts = r.contacts;
  return o;
}

std::string hex(const pg::Rgb& c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", static_cast<int>(std::lround(c.r * 255)),
                static_cast<int>(std::lround(c.g * 255)), static_cast<int>(std::lround(c.b * 255)));
  return s;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(SceneViewer, EmbedsEveryObjectInItsPictureColour) {
  const pg::Scene s = fig1();
  const auto data = page_data(pg::scene_viewer_html(s, {}));
  ASSERT_EQ(data.at("objects").size(), s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const auto& o = data["objects"][i];
    EXPECT_EQ(o["id"], s.objects[i].id);
    EXPECT_EQ(o["colour"], hex(pg::object_colour(s, static_cast<int>(i)))) << o["id"];
    EXPECT_EQ(o["static"], s.objects[i].is_static);
  }
  EXPECT_EQ(data["objects"][0]["colour"], "#cdcdcd");  // the table, grey
  EXPECT_EQ(data["objects"][6]["shape"], "cylinder");
  EXPECT_EQ(data["objects"][6]["size"], nlohmann::json::parse("[0.04, 0.1]"));
  EXPECT_EQ(data["objects"][1]["position"], nlohmann::json::parse("[0.6, 0.04, 0.86]"));
  // No graph, no plan: no edges, one slider position.
  EXPECT_TRUE(data["edges"].empty());
  ASSERT_EQ(data["steps"].size(), 1u);
}

TEST(SceneViewer, EdgesInThePapersColoursThroughTheContacts) {
  const pg::Scene s = fig1();
  const pg::SceneViewerOptions o = with_graph(s);
  const auto data = page_data(pg::scene_viewer_html(s, o));
  ASSERT_EQ(data["edges"].size(), o.graph->edges().size());
  int certain = 0, uncertain = 0;
  for (const auto& e : data["edges"]) {
    const std::string label = e["label"];
    if (label == "certain") {
      ++certain;
      EXPECT_EQ(e["colour"], "#111111");
      EXPECT_TRUE(e["support_ratio"].is_null());
    } else if (label == "uncertain") {
      ++uncertain;
      EXPECT_EQ(e["colour"], "#d7191c");
      ASSERT_TRUE(e["support_ratio"].is_number());
    }
    EXPECT_EQ(e["from_id"], s.objects[e["from"].get<std::size_t>()].id);
  }
  EXPECT_GE(certain, 6);
  EXPECT_GE(uncertain, 1);
  // The table holds box_1 up: the arrow rises through their contact (box_1's bottom, z 0.8).
  const std::vector<pg::ViewerEdge> edges = pg::viewer_edges(s, *o.graph, o.contacts);
  bool found = false, down = false;
  for (const auto& e : edges) {
    if (e.from == s.find("table") && e.to == s.find("box_1")) {
      found = true;
      EXPECT_GT(e.end.z(), e.start.z() + 0.03);
      EXPECT_NEAR((e.start + e.end).z() / 2, 0.80, 0.005);
      EXPECT_NEAR(e.start.x(), 0.6, 0.02);
    }
    // UD's top-down edge: filters may hold the container up, pointing down, r_s 0.4.
    if (e.label == pg::SupportLabel::kUncertain && e.from == s.find("filters") &&
        e.to == s.find("container")) {
      down = e.end.z() < e.start.z();
      ASSERT_TRUE(e.support_ratio);
      EXPECT_NEAR(*e.support_ratio, 0.4, 0.01);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_TRUE(down);
}

TEST(SceneViewer, StepsRemoveWhatWasPutAwayAndShowTheHandsOfSafeSteps) {
  const pg::Scene s = fig1();
  pg::SceneViewerOptions o;
  o.plan = fig1_plan();
  const auto data = page_data(pg::scene_viewer_html(s, o));
  const auto& steps = data["steps"];
  ASSERT_EQ(steps.size(), o.plan.size() + 1);
  EXPECT_EQ(steps[0]["title"], "initial scene (plan of 6 steps)");
  EXPECT_TRUE(steps[0]["gone"].empty());
  EXPECT_EQ(steps[1]["title"], "step 1: lift sugar (left)");
  EXPECT_EQ(steps[1]["acted"], s.find("sugar"));
  // Before step 3 sugar and cup are in the hands; before step 5 both are away.
  EXPECT_EQ(steps[3]["held"], nlohmann::json::array({s.find("sugar"), s.find("cup")}));
  EXPECT_TRUE(steps[3]["gone"].empty());
  EXPECT_EQ(steps[5]["gone"], nlohmann::json::array({s.find("sugar"), s.find("cup")}));
  EXPECT_TRUE(steps[5]["held"].empty());
  EXPECT_EQ(steps[5]["title"], "step 5: lift filters (right), left secures container");
  EXPECT_EQ(steps[5]["acted"], s.find("filters"));
  ASSERT_EQ(steps[5]["hands"].size(), 2u);
  const auto& acting = steps[5]["hands"][0];
  EXPECT_EQ(acting["hand"], "right");
  EXPECT_EQ(acting["role"], "acting");
  EXPECT_EQ(acting["colour"], hex(pg::hand_colour(pg::HandRole::kActing)));
  EXPECT_EQ(acting["position"], nlohmann::json::parse("[0.6, -0.03, 1.2]"));
  EXPECT_EQ(acting["approach"], nlohmann::json::parse("[0.0, 0.0, -1.0]"));  // normalised
  const auto& securing = steps[5]["hands"][1];
  EXPECT_EQ(securing["hand"], "left");
  EXPECT_EQ(securing["role"], "securing");
  EXPECT_EQ(securing["colour"], hex(pg::hand_colour(pg::HandRole::kSecuring)));
  // Unsafe steps have no hand markers; after the safe lift, filters is held.
  for (int k : {1, 2, 3, 4, 6}) EXPECT_TRUE(steps[k]["hands"].empty()) << k;
  EXPECT_EQ(steps[6]["held"], nlohmann::json::array({s.find("filters")}));
}

TEST(SceneViewer, PlanNamesMatchSceneIdsWithoutCase) {
  pg::Scene s = fig1();
  s.objects[s.find("sugar")].id = "Sugar";
  const auto steps = pg::viewer_steps(s, {step("lift", {"sugar", "table", "left"})});
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[1].acted, s.find("Sugar"));
  EXPECT_EQ(steps[1].title, "step 1: lift Sugar (left)");
}

TEST(SceneViewer, InlinesThreeJsAndNeedsNoNetwork) {
  const std::string html = pg::scene_viewer_html(fig1(), with_graph(fig1()));
  const auto imports = pileplan::test::import_map(html);
  ASSERT_TRUE(imports.contains("three"));
  ASSERT_TRUE(imports.contains("three/addons/controls/OrbitControls.js"));
  EXPECT_EQ(pileplan::test::data_url_bytes(imports["three"]),
            read_file(source_path("third_party/three/three.module.min.js")));
  EXPECT_EQ(pileplan::test::data_url_bytes(imports["three/addons/controls/OrbitControls.js"]),
            read_file(source_path("third_party/three/OrbitControls.js")));
  EXPECT_EQ(std::string(pg::viewer_three_version()), "0.170.0");
  // Nothing fetched: no script or style from elsewhere.
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("import { OrbitControls } from 'three/addons/controls/OrbitControls.js'"),
            std::string::npos);
}

TEST(SceneViewer, SameInputSameBytes) {
  const pg::Scene s = fig1();
  pg::SceneViewerOptions o = with_graph(s);
  o.plan = fig1_plan();
  const std::string a = pg::scene_viewer_html(s, o);
  EXPECT_EQ(pg::scene_viewer_html(s, o), a);
  o.plan.pop_back();
  EXPECT_NE(pg::scene_viewer_html(s, o), a);
}

TEST(SceneViewer, TitleAndIdsCannotBreakThePage) {
  pg::Scene s = fig1();
  s.objects[1].id = "</script><b>";
  pg::SceneViewerOptions o;
  o.title = "a <title> & more";
  const std::string html = pg::scene_viewer_html(s, o);
  EXPECT_NE(html.find("<title>a &lt;title&gt; &amp; more</title>"), std::string::npos);
  EXPECT_EQ(html.find("</script><b>"), std::string::npos);
  EXPECT_EQ(page_data(html)["objects"][1]["id"], "</script><b>");
}

TEST(SceneViewer, GraphNamingAnUnknownObjectIsAnErrorNamingTheFile) {
  const pg::Scene s = fig1();
  pg::SupportGraph g({"table", "box_1", "ghost"});
  pg::SupportEdge e;
  e.from = 0;
  e.to = 1;
  g.add_edge(e);
  e.from = 1;
  e.to = 2;
  g.add_edge(e);
  pg::SceneViewerOptions o;
  o.graph = g;
  o.graph_source = "g.json";
  try {
    (void)pg::scene_viewer_html(s, o);
    FAIL() << "no error";
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().file, "g.json");
    EXPECT_EQ(e.where().field, "objects[2]");
    EXPECT_NE(e.message().find("\"ghost\""), std::string::npos) << e.what();
  }
}

TEST(SceneViewer, PlanNamingAnUnknownObjectOrABadPoseIsAnErrorNamingTheField) {
  const pg::Scene s = fig1();
  auto field_of = [&](const std::vector<pg::ScenePlanStep>& plan) -> std::string {
    try {
      (void)pg::viewer_steps(s, plan, "p.json");
    } catch (const pileplan::Error& e) {
      EXPECT_EQ(e.where().file, "p.json");
      return e.where().field;
    }
    return "(no error)";
  };
  EXPECT_EQ(field_of({step("lift", {"sugar", "table", "left"}), step("lift", {"box_9", "table"})}),
            "steps[1].arguments[0]");
  auto plan = fig1_plan();
  plan[4].secured = "nothing";
  EXPECT_EQ(field_of(plan), "steps[4].secured");
  plan = fig1_plan();
  plan[4].securing_hand = "third";
  EXPECT_EQ(field_of(plan), "steps[4].securing_hand");
  plan = fig1_plan();
  plan[4].details = R"({"secure_pose": {"position": [0.5, 0.1], "approach": [1, 0, 0]}})";
  EXPECT_EQ(field_of(plan), "steps[4].details.secure_pose.position");
  plan[4].details = R"({"secure_pose": {"position": [0.5, 0.1, 1], "approach": [0, 0, 0]}})";
  EXPECT_EQ(field_of(plan), "steps[4].details.secure_pose.approach");
  plan[4].details = "[1, 2]";
  EXPECT_EQ(field_of(plan), "steps[4].details");
}

TEST(SceneViewer, CloudMovesIntoTheWorldAndIsThinned) {
  pg::PointCloud c;
  const float nan = std::nanf("");
  c.points = {{0, 0, 1}, {nan, 0, 0}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}};
  c.colours = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}, {13, 14, 15}};
  c.width = 5;
  pg::Pose camera;  // 1 m up, turned 90 degrees about z
  camera.position = {0, 0, 1};
  camera.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const pg::ViewerCloud w = pg::cloud_in_world(c, camera);
  ASSERT_EQ(w.points.size(), 4u);  // the NaN point dropped, its colour too
  EXPECT_NEAR((w.points[1] - Eigen::Vector3f(0, 1, 2)).norm(), 0, 1e-6);
  EXPECT_EQ(w.colours[1], (std::array<std::uint8_t, 3>{7, 8, 9}));
  const pg::ViewerCloud as_given = pg::cloud_in_world(c, std::nullopt);
  EXPECT_NEAR((as_given.points[1] - Eigen::Vector3f(1, 0, 1)).norm(), 0, 1e-6);
  const pg::ViewerCloud half = pg::thin_cloud(w, 2);
  ASSERT_EQ(half.points.size(), 2u);  // every 2nd point
  EXPECT_EQ(half.colours[1], (std::array<std::uint8_t, 3>{10, 11, 12}));
  EXPECT_TRUE(pg::thin_cloud(w, 0).points.empty());

  pg::SceneViewerOptions o;
  o.cloud = w;
  const auto data = page_data(pg::scene_viewer_html(fig1(), o));
  EXPECT_EQ(data["cloud"]["count"], 4);
  // 4 points x 3 float32, base64.
  EXPECT_EQ(pileplan::test::base64_decode(data["cloud"]["positions"]).size(), 48u);
  EXPECT_EQ(pileplan::test::base64_decode(data["cloud"]["colours"]).size(), 12u);
}

TEST(SceneViewer, WritesBesideTheFileAndNamesAnUnwritableOne) {
  const std::string out = ::testing::TempDir() + "viewer_lib.html";
  std::filesystem::remove(out);
  pg::write_scene_viewer(fig1(), {}, out);
  EXPECT_EQ(read_file(out), pg::scene_viewer_html(fig1(), {}));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
  const std::string nowhere = ::testing::TempDir() + "no_such_dir/viewer.html";
  try {
    pg::write_scene_viewer(fig1(), {}, nowhere);
    FAIL() << "no error";
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().file, nowhere);
  }
}
