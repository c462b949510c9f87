// Pictures with support edges (pileplan draw): the paper's colours, the truth beside the
// hypothesis, SVG that keeps ids and text, PDF, and plan storyboards with their index page.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "../common/run_cli.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/plan_storyboard.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_drawing.h"
#include "pileplan/grounding/support_analysis.h"
#include "png_pixels.h"

using namespace pileplan::grounding;
using pileplan::test::run_cli;
using pileplan::test::source_path;

namespace {

std::string fig1() {
  return source_path("examples/scenes/fig1_coffee_filters.json");
}

std::string text_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Pixels of the uncertain edges' red (#d7191c), not the filters' own red (#e15759).
int edge_red_pixels(const pileplan::test::Picture& pic) {
  int n = 0;
  for (const auto& p : pic.pixels()) n += p.r > 180 && p.g < 60 && p.b < 60;
  return n;
}

int near_colour(const pileplan::test::Picture& pic, const Rgb& c, int tolerance) {
  int n = 0;
  for (const auto& p : pic.pixels())
    n += std::abs(p.r - c.r * 255) < tolerance && std::abs(p.g - c.g * 255) < tolerance &&
         std::abs(p.b - c.b * 255) < tolerance;
  return n;
}

}  // namespace

TEST(SupportPicture, EdgesComeFromTheGraphWithTheirContactCentres) {
  const Scene scene = load_scene(fig1());
  const SupportResult r = analyse_support(scene);
  const auto edges = drawn_edges(scene, r.graph, r.contacts);
  ASSERT_EQ(edges.size(), r.graph.edges().size());
  const int filters = scene.find("filters"), container = scene.find("container");
  bool uncertain = false;
  for (const DrawnEdge& e : edges) {
    ASSERT_TRUE(e.contact) << "every edge of the analysis joins touching objects";
    if (e.from == filters && e.to == container) {
      uncertain = true;
      EXPECT_EQ(e.label, SupportLabel::kUncertain);
      ASSERT_TRUE(e.support_ratio);
      EXPECT_NEAR(*e.support_ratio, 0.4, 1e-3);
      // The contact lies between the two objects, above the container's centre.
      EXPECT_GT(e.contact->z(), scene.objects[static_cast<std::size_t>(container)].position.z());
    }
  }
  EXPECT_TRUE(uncertain);
  SupportGraph bad({"table", "ghost"});
  bad.add_edge({0, 1, SupportLabel::kCertain, std::nullopt});
  try {
    drawn_edges(scene, bad, {}, "g.json");
    FAIL() << "an object the scene lacks";
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().file, "g.json");
    EXPECT_NE(e.message().find("\"ghost\""), std::string::npos);
  }
}

TEST(SupportPicture, Fig1ShowsTheUncertainEdgeInRed) {
  const std::string with = ::testing::TempDir() + "edges_ud.png";
  const std::string without = ::testing::TempDir() + "edges_no_ud.png";
  ASSERT_EQ(run_cli("draw " + fig1() + " -o " + with, "edges_ud").exit_code, 0);
  const auto r = run_cli("draw " + fig1() + " --no-ud -o " + without, "edges_no_ud");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("7 edges"), std::string::npos) << r.out;
  const pileplan::test::Picture a(pileplan::test::read_bytes(with));
  const pileplan::test::Picture b(pileplan::test::read_bytes(without));
  // UD's edge filters -> container (and its r_s tag) in the paper's red; without UD none.
  EXPECT_GT(edge_red_pixels(a), 150);
  EXPECT_LT(edge_red_pixels(b), 10);
  // Certain edges are black arrows: many near-black pixels that the shapes alone do not have.
  const std::string bare = ::testing::TempDir() + "edges_none.png";
  ASSERT_EQ(run_cli("draw " + fig1() + " --no-edges -o " + bare, "edges_none").exit_code, 0);
  const pileplan::test::Picture c(pileplan::test::read_bytes(bare));
  EXPECT_GT(near_colour(b, edge_colour(SupportLabel::kCertain), 30),
            near_colour(c, edge_colour(SupportLabel::kCertain), 30) + 300);
}

TEST(SupportPicture, SvgKeepsIdsTitlesAndSearchableText) {
  const std::string out = ::testing::TempDir() + "fig1.svg";
  ASSERT_EQ(run_cli("draw " + fig1() + " -o " + out, "svg").exit_code, 0);
  const std::string svg = text_of(out);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("width=\"960px\""), std::string::npos);
  for (const std::string id : {"table", "box_1", "container", "box_2", "filters", "sugar", "cup"}) {
    EXPECT_NE(svg.find("id=\"object-" + id + "\"><title>" + id + "</title>"), std::string::npos)
        << id;
    EXPECT_NE(svg.find(">" + id + "</text>"), std::string::npos) << id;
  }
  EXPECT_NE(svg.find("<title>filters supports container: uncertain (r_s = 0.40)</title>"),
            std::string::npos);
  EXPECT_NE(svg.find("id=\"edge-container-to-filters\""), std::string::npos);
  EXPECT_NE(svg.find(">r_s 0.40</text>"), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

TEST(SupportPicture, PdfIsOneDeterministicDocument) {
  const Scene scene = load_scene(fig1());
  SceneDrawingOptions o;
  o.labels = true;
  const auto a = render_scene_picture(scene, {o}, PictureFormat::kPdf);
  const auto b = render_scene_picture(scene, {o}, PictureFormat::kPdf);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(std::string(a.begin(), a.begin() + 5), "%PDF-");
  EXPECT_EQ(a, b);
  EXPECT_EQ(picture_format_for("x/Y.PDF"), PictureFormat::kPdf);
  EXPECT_THROW(picture_format_for("out.jpg"), pileplan::Error);
}

TEST(SupportPicture, TheTruthBesideTheHypothesisMarksTheMissedEdge) {
  const std::string out = ::testing::TempDir() + "fig1_truth.svg";
  const auto r =
      run_cli("draw " + fig1() + " --strategy a0 --no-ud --size 480x360 --truth " +
                  source_path("examples/scenes/fig1_coffee_filters.truth.json") + " -o " + out,
              "truth");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("960x360"), std::string::npos) << r.out;
  const std::string svg = text_of(out);
  EXPECT_NE(svg.find("hypothesis (a0), precision 1.00, recall 0.88"), std::string::npos);
  EXPECT_NE(svg.find("ground truth (reduced)"), std::string::npos);
  // The edge a0 misses is in the truth's panel, marked.
  EXPECT_NE(svg.find("id=\"panel-2-edge-filters-to-container\"><title>filters supports "
                     "container: certain, missed by the hypothesis</title>"),
            std::string::npos);
  EXPECT_EQ(svg.find("panel-1-edge-filters-to-container"), std::string::npos);
  EXPECT_EQ(svg.find("not in the truth"), std::string::npos);  // precision 1: nothing false
}

TEST(SupportPicture, BadInputGivesAnErrorAndNoFile) {
  const std::string out = ::testing::TempDir() + "bad_edges.png";
  std::remove(out.c_str());
  const std::string graph = ::testing::TempDir() + "ghost_graph.json";
  std::ofstream(graph) << R"({"objects": ["table", "ghost"],
    "edges": [{"from": "table", "to": "ghost", "label": "certain"}]})";
  const auto ghost = run_cli("draw " + fig1() + " --graph " + graph + " -o " + out, "ghost");
  EXPECT_EQ(ghost.exit_code, pileplan::kExitInputError);
  EXPECT_NE(ghost.err.find("ghost"), std::string::npos) << ghost.err;
  EXPECT_NE(ghost.err.find(graph), std::string::npos) << ghost.err;
  const auto jpg = run_cli("draw " + fig1() + " -o " + ::testing::TempDir() + "x.jpg", "jpg");
  EXPECT_EQ(jpg.exit_code, pileplan::kExitInputError);
  EXPECT_NE(jpg.err.find(".png, .svg or .pdf"), std::string::npos) << jpg.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(::testing::TempDir() + "x.jpg"));
}

TEST(PlanStoryboard, OnePicturePerStepAndAnIndexPage) {
  const std::string dir = ::testing::TempDir() + "plan_storyboard_fig1";
  const std::string plan = ::testing::TempDir() + "plan_storyboard_plan.json";
  std::filesystem::remove_all(dir);
  const auto r =
      run_cli("plan --domain " + source_path("domains/pile.pddl") + " --scene " + fig1() +
                  " --robot " + source_path("examples/robots/armar3_upper_body.urdf") +
                  " --clear --format json --plan-file " + plan + " --stats " +
                  ::testing::TempDir() + "plan_storyboard_stats.json --storyboard " + dir,
              "plan_storyboard");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto steps = parse_scene_plan_json(text_of(plan), plan);
  ASSERT_EQ(steps.size(), 11u);
  EXPECT_NE(r.err.find("index.html (11 pictures)"), std::string::npos) << r.err;
  int safe = 0, lift = 0;  // 1-based: the safe step, and a plain lift
  for (std::size_t k = 0; k < steps.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/step_%03zu.png", k + 1);
    EXPECT_TRUE(std::filesystem::exists(dir + name)) << name;
    if (steps[k].safe && !safe) safe = static_cast<int>(k + 1);
    if (!steps[k].safe && steps[k].action == "lift" && !lift) lift = static_cast<int>(k + 1);
  }
  ASSERT_GT(safe, 0);
  ASSERT_GT(lift, 0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/step_012.png"));
  char safe_png[32], lift_png[32];
  std::snprintf(safe_png, sizeof safe_png, "step_%03d.png", safe);
  std::snprintf(lift_png, sizeof lift_png, "step_%03d.png", lift);
  const std::string index = text_of(dir + "/index.html");
  EXPECT_NE(index.find("<img src=\"" + std::string(safe_png) + "\""), std::string::npos);
  EXPECT_NE(
      index.find("step " + std::to_string(safe) + ": lift filters (right), left secures container"),
      std::string::npos);
  EXPECT_NE(index.find("safe bimanual step — the right hand acts, the left hand secures "
                       "container, which filters may support"),
            std::string::npos);
  EXPECT_NE(index.find("bimanual IK feasible"), std::string::npos);
  // The safe step's page: both hands and the doubted edge; a plain lift's: the acting hand only.
  const pileplan::test::Picture page(pileplan::test::read_bytes(dir + "/" + safe_png));
  EXPECT_GT(near_colour(page, hand_colour(HandRole::kSecuring), 20), 100);
  EXPECT_GT(near_colour(page, hand_colour(HandRole::kActing), 20), 100);
  EXPECT_GT(edge_red_pixels(page), 80);
  const pileplan::test::Picture plain(pileplan::test::read_bytes(dir + "/" + lift_png));
  EXPECT_GT(near_colour(plain, hand_colour(HandRole::kActing), 20), 100);
  EXPECT_LT(near_colour(plain, hand_colour(HandRole::kSecuring), 20), 10);
}

TEST(PlanStoryboard, AStepNamingAnUnknownObjectOrAnUnwritableDirectoryIsAnError) {
  const Scene scene = load_scene(fig1());
  ScenePlanStep step;
  step.action = "lift";
  step.arguments = {"ghost", "table", "left"};
  const std::string dir = ::testing::TempDir() + "plan_storyboard_ghost";
  EXPECT_THROW(write_plan_storyboard(scene, {step}, Eigen::Isometry3d::Identity(), dir),
               pileplan::Error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/index.html"));
  const std::string file = ::testing::TempDir() + "plan_storyboard_file";
  std::ofstream(file) << "x";
  step.arguments = {"cup", "table", "right"};
  EXPECT_THROW(write_plan_storyboard(scene, {step}, Eigen::Isometry3d::Identity(), file + "/sb"),
               pileplan::Error);
}

TEST(SupportPicture, ThePerceivedCloudLiesUnderTheShapes) {
  // pileplan draw --cloud runs in pileplan-perceive, the one program with a cloud reader.
  const std::string cloud = source_path("tests/data/pointclouds/mosd/learn17.pcd");
  const std::string scene = ::testing::TempDir() + "learn17_scene.json";
  ASSERT_EQ(run_cli("perceive " + cloud + " -o " + scene, "cloud_perceive").exit_code, 0);
  const std::string with = ::testing::TempDir() + "learn17_cloud.png";
  const std::string without = ::testing::TempDir() + "learn17_bare.png";
  const auto r =
      run_cli("draw " + scene + " --size 320x240 --cloud " + cloud + " -o " + with, "cloud_draw");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(run_cli("draw " + scene + " --size 320x240 -o " + without, "cloud_bare").exit_code, 0);
  const pileplan::test::Picture a(pileplan::test::read_bytes(with));
  const pileplan::test::Picture b(pileplan::test::read_bytes(without));
  ASSERT_EQ(a.pixels().size(), b.pixels().size());
  // The points show through the half-transparent shapes: most of the picture changes, and the
  // flat shading of the bare picture gives way to the cloud's texture (many more colours).
  int changed = 0;
  for (std::size_t i = 0; i < a.pixels().size(); ++i) {
    const auto &p = a.pixels()[i], &q = b.pixels()[i];
    changed += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b) > 30;
  }
  EXPECT_GT(changed, static_cast<int>(a.pixels().size() / 5));
  auto colours = [](const pileplan::test::Picture& p) {
    std::set<int> c;
    for (const auto& x : p.pixels()) c.insert((x.r / 8) << 10 | (x.g / 8) << 5 | (x.b / 8));
    return c.size();
  };
  EXPECT_GT(colours(a), 2 * colours(b));
  const auto missing =
      run_cli("draw " + scene + " --cloud no_such.pcd -o " + with + ".x.png", "cloud_missing");
  EXPECT_EQ(missing.exit_code, pileplan::kExitInputError);
  EXPECT_NE(missing.err.find("no_such.pcd"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(with + ".x.png"));
}
