// pileplan view as a user runs it (the page it writes, exit codes, errors that name the file),
// and the page in a real browser: headless Chromium builds the three.js scene, reports what it
// built in the DOM, and its screenshot shows the pile in its colours.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>

#include "../common/run_cli.h"
#include "pileplan/exit_codes.h"
#include "png_pixels.h"
#include "viewer_page.h"

using pileplan::test::page_data;
using pileplan::test::run_cli;
using pileplan::test::source_path;

namespace {

std::string fig1() {
  return source_path("examples/scenes/fig1_coffee_filters.json");
}
std::string tmp(const std::string& name) {
  return ::testing::TempDir() + name;
}
std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
void spit(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A fig. 1 clearing plan of `pileplan plan --clear` (11 steps, the fifth safe, the sugar and
// the cup put away before it), kept fixed so that these tests do not follow the planner's
// heuristics.
std::string fig1_plan() {
  return source_path("tests/data/plans/fig1_clear.json");
}

// The index of the plan's first safe step, 1-based as the slider counts.
int first_safe_step(const nlohmann::json& data) {
  for (std::size_t k = 0; k < data["steps"].size(); ++k)
    if (!data["steps"][k]["hands"].empty()) return static_cast<int>(k);
  return -1;
}

}  // namespace

TEST(ViewCli, WritesOnePageWithTheSceneItsGraphAndThePlan) {
  const std::string out = tmp("view_cli.html");
  std::filesystem::remove(out);
  const auto r = run_cli("view " + fig1() + " --plan " + fig1_plan() + " -o " + out, "view_ok");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("7 objects"), std::string::npos) << r.out;
  const std::string html = slurp(out);
  const auto data = page_data(html);
  EXPECT_EQ(data["objects"].size(), 7u);
  EXPECT_EQ(data["title"], "pileplan view: fig1_coffee_filters.json");
  const auto plan = nlohmann::json::parse(slurp(fig1_plan()));
  ASSERT_EQ(data["steps"].size(), plan["steps"].size() + 1);
  const int safe = first_safe_step(data);
  ASSERT_GT(safe, 0);
  EXPECT_TRUE(plan["steps"][safe - 1]["safe"].get<bool>());
  // The default graph is `pileplan support`'s.
  const std::string graph = tmp("view_cli_graph.json");
  ASSERT_EQ(run_cli("support " + fig1() + " --format json -o " + graph, "view_support").exit_code,
            0);
  const auto g = nlohmann::json::parse(slurp(graph));
  EXPECT_EQ(data["edges"].size(), g["edges"].size());
  // The same graph from a file gives the same page; another strategy another one.
  const std::string given = tmp("view_cli_given.html");
  ASSERT_EQ(
      run_cli("view " + fig1() + " --plan " + fig1_plan() + " --graph " + graph + " -o " + given,
              "view_given")
          .exit_code,
      0);
  EXPECT_EQ(slurp(given), html);
  const std::string a10s = tmp("view_cli_a10s.html");
  ASSERT_EQ(run_cli("view " + fig1() + " --strategy a10s -o " + a10s, "view_a10s").exit_code, 0);
  EXPECT_GT(page_data(slurp(a10s))["edges"].size(), 0u);
  EXPECT_NE(slurp(a10s), html);
}

TEST(ViewCli, ErrorsNameTheFileAndLeaveNoPage) {
  const std::string out = tmp("view_bad.html");
  std::filesystem::remove(out);
  EXPECT_EQ(run_cli("view " + fig1(), "view_no_out").exit_code, pileplan::kExitUsage);
  EXPECT_EQ(run_cli("view " + fig1() + " --cloud-frame up -o " + out, "view_frame").exit_code,
            pileplan::kExitUsage);
  EXPECT_EQ(
      run_cli("view " + fig1() + " --robot-pose \"0 0 nan 0\" -o " + out, "view_nan").exit_code,
      pileplan::kExitUsage);
  const auto missing = run_cli("view no_such_scene.json -o " + out, "view_missing");
  EXPECT_EQ(missing.exit_code, pileplan::kExitInputError);
  EXPECT_NE(missing.err.find("no_such_scene.json"), std::string::npos) << missing.err;

  // A graph naming an object that the scene lacks.
  const std::string graph = tmp("view_ghost_graph.json");
  spit(graph, R"({"objects": ["table", "box_1", "ghost"],
                  "edges": [{"from": "table", "to": "box_1", "label": "certain"},
                            {"from": "box_1", "to": "ghost", "label": "certain"}]})");
  const auto ghost = run_cli("view " + fig1() + " --graph " + graph + " -o " + out, "view_ghost");
  EXPECT_EQ(ghost.exit_code, pileplan::kExitInputError);
  EXPECT_NE(ghost.err.find(graph), std::string::npos) << ghost.err;
  EXPECT_NE(ghost.err.find("\"ghost\""), std::string::npos) << ghost.err;

  // A plan step naming an unknown object.
  const std::string plan = tmp("view_bad_plan.json");
  spit(plan, R"({"steps": [{"action": "lift", "arguments": ["box_9", "table", "left"],
                            "safe": false}], "cost": 1})");
  const auto bad_plan = run_cli("view " + fig1() + " --plan " + plan + " -o " + out, "view_plan9");
  EXPECT_EQ(bad_plan.exit_code, pileplan::kExitInputError);
  EXPECT_NE(bad_plan.err.find(plan), std::string::npos) << bad_plan.err;
  EXPECT_NE(bad_plan.err.find("steps[0].arguments[0]"), std::string::npos) << bad_plan.err;
  EXPECT_NE(bad_plan.err.find("box_9"), std::string::npos) << bad_plan.err;

  const std::string nowhere = tmp("no_such_dir/view.html");
  const auto unwritable = run_cli("view " + fig1() + " -o " + nowhere, "view_unwritable");
  EXPECT_EQ(unwritable.exit_code, pileplan::kExitInputError);
  EXPECT_NE(unwritable.err.find(nowhere), std::string::npos) << unwritable.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
}

// A cloud of the depth camera (camera frame) and the scene with that camera's pose: the points
// land on the objects in the world.
TEST(ViewCli, CloudInTheCameraFrameLandsOnTheScene) {
  const std::string cloud = tmp("view_cloud.pcd");
  ASSERT_EQ(run_cli("render " + fig1() +
                        " --camera \"0 0 1.6 0.6 0 0.9\" --width 80 --height 60 --fx 66 --fy 66 "
                        "--no-noise -o " +
                        cloud,
                    "view_render")
                .exit_code,
            0);
  // The camera's pose, from the cloud's comment line, into a copy of the scene.
  std::istringstream pcd(slurp(cloud));
  std::string line;
  std::vector<double> pose;
  while (std::getline(pcd, line))
    if (line.rfind("# camera_in_world ", 0) == 0) {
      std::istringstream words(line.substr(18));
      for (double v; words >> v;) pose.push_back(v);
    }
  ASSERT_EQ(pose.size(), 7u);
  auto scene = nlohmann::json::parse(slurp(fig1()));
  scene["camera_pose"] = {
      {"position", {pose[0], pose[1], pose[2]}},
      {"orientation", {{"w", pose[3]}, {"x", pose[4]}, {"y", pose[5]}, {"z", pose[6]}}}};
  const std::string scene_file = tmp("view_cloud_scene.json");
  spit(scene_file, scene.dump());

  const std::string out = tmp("view_cloud.html");
  const auto r = run_cli("view " + scene_file + " --cloud " + cloud + " -o " + out, "view_cloud");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto data = page_data(slurp(out));
  const int count = data["cloud"]["count"];
  ASSERT_GT(count, 200);
  const std::string xyz = pileplan::test::base64_decode(data["cloud"]["positions"]);
  ASSERT_EQ(xyz.size(), 12u * static_cast<std::size_t>(count));
  int on_pile = 0;
  for (int i = 0; i < count; ++i) {
    float p[3];
    std::memcpy(p, xyz.data() + 12 * i, 12);
    // On the table top or an object: above 0.79 m, over the table.
    on_pile += p[2] > 0.79f && p[2] < 1.11f && p[0] > 0.39f && p[0] < 1.21f;
  }
  EXPECT_GT(on_pile, count * 95 / 100);
  // --max-points thins it; a camera frame needs a camera pose.
  ASSERT_EQ(run_cli("view " + scene_file + " --cloud " + cloud + " --max-points 100 -o " + out,
                    "view_thin")
                .exit_code,
            0);
  EXPECT_LE(page_data(slurp(out))["cloud"]["count"].get<int>(), 100);
  const auto no_pose = run_cli(
      "view " + fig1() + " --cloud " + cloud + " --cloud-frame camera -o " + out, "view_no_pose");
  EXPECT_EQ(no_pose.exit_code, pileplan::kExitInputError);
  EXPECT_NE(no_pose.err.find("camera_pose"), std::string::npos) << no_pose.err;
}

// ---- In a real browser ----

namespace {

std::optional<std::string> chromium_program() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::string p = dir + "/" + name;
      if (::access(p.c_str(), X_OK) == 0) return p;
    }
  return std::nullopt;
}

struct BrowserRun {
  int status = -1;
  std::string dom, err;
  std::vector<std::uint8_t> png;
};

// One headless Chromium run: the DOM after the page's scripts ran and a screenshot, within a
// time limit, with a fresh profile.
BrowserRun load_in_chromium(const std::string& program, const std::string& url,
                            const std::string& tag) {
  std::string profile = tmp("chromium_" + tag + "_XXXXXX");
  if (!::mkdtemp(profile.data())) return {};
  const std::string png = profile + "/shot.png", dom = profile + ".dom", err = profile + ".err";
  const std::string cmd =
      "timeout -k 5 60 " + program +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --use-angle=swiftshader --enable-unsafe-swiftshader --hide-scrollbars"
      " --user-data-dir=" +
      profile + " --window-size=800,600 --virtual-time-budget=5000" + " --screenshot=" + png +
      " --dump-dom '" + url + "' >" + dom + " 2>" + err;
  BrowserRun r;
  r.status = std::system(cmd.c_str());
  r.dom = slurp(dom);
  r.err = slurp(err);
  r.png = pileplan::test::read_bytes(png);
  std::filesystem::remove_all(profile);
  std::filesystem::remove(dom);
  std::filesystem::remove(err);
  return r;
}

// <body data-NAME="VALUE" ...> of the dumped DOM.
std::string body_attribute(const std::string& dom, const std::string& name) {
  const std::size_t body = dom.find("<body");
  if (body == std::string::npos) return "";
  const std::string tag = dom.substr(body, dom.find('>', body) - body);
  std::smatch m;
  if (std::regex_search(tag, m, std::regex(" data-" + name + "=\"([^\"]*)\""))) return m[1];
  return "";
}

// Pixels whose colour is near `hex` (hue within 12 degrees, saturation within `tolerance`):
// shading changes brightness, hardly hue and saturation.
int pixels_like(const pileplan::test::Picture& pic, const std::string& hex,
                double tolerance = 0.25) {
  const unsigned v = std::stoul(hex.substr(1), nullptr, 16);
  const double r = (v >> 16) & 0xff, g = (v >> 8) & 0xff, b = v & 0xff;
  const double h = pileplan::test::hue(r, g, b), s = pileplan::test::saturation(r, g, b);
  int n = 0;
  for (const auto& p : pic.pixels()) {
    const double ps = pileplan::test::saturation(p);
    n += ps > 0.2 && std::abs(ps - s) < tolerance &&
         pileplan::test::hue_distance(pileplan::test::hue(p), h) < 12;
  }
  return n;
}

std::string fig1_page() {
  static const std::string path = [] {
    const std::string p = tmp("view_browser.html");
    const auto r = run_cli("view " + fig1() + " --plan " + fig1_plan() + " -o " + p, "view_page");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }();
  return path;
}

}  // namespace

TEST(ViewBrowser, ChromiumBuildsTheSceneAndDrawsThePile) {
  const auto chromium = chromium_program();
  if (!chromium) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  const std::string page = fig1_page();
  const auto data = page_data(slurp(page));
  const BrowserRun run = load_in_chromium(*chromium, "file://" + page, "initial");
  ASSERT_EQ(body_attribute(run.dom, "status"), "ready") << run.err.substr(0, 2000);
  EXPECT_EQ(body_attribute(run.dom, "objects"), "7");
  EXPECT_EQ(body_attribute(run.dom, "edges"), std::to_string(data["edges"].size()));
  EXPECT_EQ(body_attribute(run.dom, "steps"), std::to_string(data["steps"].size() - 1));
  EXPECT_EQ(body_attribute(run.dom, "step"), "0");
  EXPECT_EQ(body_attribute(run.dom, "visible"), "7");
  EXPECT_EQ(body_attribute(run.dom, "hands"), "0");
  // Labels: one element per object with its id.
  for (const auto& o : data["objects"])
    EXPECT_NE(run.dom.find(">" + o["id"].get<std::string>() + "</div>"), std::string::npos)
        << o["id"];

  ASSERT_FALSE(run.png.empty()) << "no screenshot";
  const pileplan::test::Picture pic(run.png);
  EXPECT_EQ(pic.width(), 800);
  int drawn = 0;
  for (const auto& p : pic.pixels()) drawn += p.r < 235 || p.g < 235 || p.b < 235;
  EXPECT_GT(drawn, pic.width() * pic.height() / 4) << "the canvas is (nearly) blank";
  // The movable objects' colours (box_1 blue, container orange, box_2 green, filters red, cup
  // yellow; sugar is mostly hidden).
  int colours_seen = 0;
  std::string counts;
  for (const auto& o : data["objects"]) {
    if (o["static"].get<bool>()) continue;
    const int n = pixels_like(pic, o["colour"]);
    counts += o["id"].get<std::string>() + " " + std::to_string(n) + "; ";
    colours_seen += n > 300;
  }
  EXPECT_GE(colours_seen, 5) << counts;
  // No hand markers before the first step (their colours, saturated, hardly occur).
  EXPECT_LT(pixels_like(pic, data["hand_colours"]["acting"], 0.1), 400);
  EXPECT_LT(pixels_like(pic, data["hand_colours"]["securing"], 0.1), 400);
}

TEST(ViewBrowser, TheStepInTheUrlHidesWhatWasPutAwayAndShowsTheHands) {
  const auto chromium = chromium_program();
  if (!chromium) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  const std::string page = fig1_page();
  const auto data = page_data(slurp(page));
  const int safe = first_safe_step(data);
  ASSERT_GT(safe, 0);
  const BrowserRun run =
      load_in_chromium(*chromium, "file://" + page + "#step=" + std::to_string(safe), "safe");
  ASSERT_EQ(body_attribute(run.dom, "status"), "ready") << run.err.substr(0, 2000);
  EXPECT_EQ(body_attribute(run.dom, "step"), std::to_string(safe));
  EXPECT_EQ(body_attribute(run.dom, "hands"), "2");
  const std::size_t gone = data["steps"][safe]["gone"].size();
  EXPECT_GT(gone, 0u);
  EXPECT_EQ(body_attribute(run.dom, "visible"), std::to_string(7 - gone));
  EXPECT_NE(run.dom.find(data["steps"][safe]["title"].get<std::string>()), std::string::npos);

  ASSERT_FALSE(run.png.empty()) << "no screenshot";
  const pileplan::test::Picture pic(run.png);
  // Both hands' markers in their colours; the cup (put away before) is gone.
  EXPECT_GT(pixels_like(pic, data["hand_colours"]["acting"], 0.1), 1000);
  EXPECT_GT(pixels_like(pic, data["hand_colours"]["securing"], 0.1), 600);
  EXPECT_LT(pixels_like(pic, data["objects"][6]["colour"]), 50);  // cup, yellow
}
