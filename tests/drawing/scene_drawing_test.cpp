// Scene pictures: size, colours where objects project, depth order, overlays, determinism,
// errors. Pixels are read back from the PNG bytes.
#include "pileplan/grounding/scene_drawing.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <numbers>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "png_pixels.h"

namespace pg = pileplan::grounding;
using pileplan::test::Picture;
using pileplan::test::Pixel;

namespace {

pg::Object box(const std::string& id, Eigen::Vector3d extents, Eigen::Vector3d position,
               bool is_static = false) {
  pg::Object o;
  o.id = id;
  o.shape = pg::ShapeType::kBox;
  o.extents = extents;
  o.position = position;
  o.is_static = is_static;
  return o;
}

// A table and two cubes side by side, seen from the robot's side and above.
pg::Scene two_boxes() {
  pg::Scene s;
  s.objects.push_back(box("table", {1.0, 1.0, 0.04}, {0.8, 0, 0.78}, true));
  s.objects.push_back(box("box_a", {0.1, 0.1, 0.1}, {0.7, 0.15, 0.85}));
  s.objects.push_back(box("box_b", {0.1, 0.1, 0.1}, {0.7, -0.15, 0.85}));
  return s;
}

pg::SceneDrawingOptions view(int w = 320, int h = 240) {
  pg::SceneDrawingOptions o;
  o.width = w;
  o.height = h;
  pg::DrawingCamera c;
  c.eye = {0.0, 0, 1.4};
  c.target = {0.75, 0, 0.85};
  c.fov_deg = 40;
  o.camera = c;
  return o;
}

Eigen::Vector2d at(const pg::SceneDrawingOptions& o, const Eigen::Vector3d& p) {
  return *pg::CameraProjection(*o.camera, o.width, o.height).project(p);
}

double hue_of(const pg::Rgb& c) {
  return pileplan::test::hue(c.r, c.g, c.b);
}
int brightness(const Pixel& p) {
  return p.r + p.g + p.b;
}
bool near(const Pixel& p, const pg::Rgb& c, int tol) {
  return std::abs(p.r - c.r * 255) <= tol && std::abs(p.g - c.g * 255) <= tol &&
         std::abs(p.b - c.b * 255) <= tol;
}
bool is_background(const Pixel& p) {
  return near(p, pg::background_colour(), 0);
}

int count(const Picture& pic, const std::function<bool(const Pixel&)>& f, int x0 = 0, int y0 = 0,
          int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = pic.width();
  if (y1 < 0) y1 = pic.height();
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(y1, pic.height()); ++y)
    for (int x = std::max(0, x0); x < std::min(x1, pic.width()); ++x) n += f(pic.at(x, y));
  return n;
}

}  // namespace

TEST(SceneDrawing, PngHasTheAskedSize) {
  const std::vector<std::uint8_t> png = pg::render_scene_png(two_boxes(), view(321, 123));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::string(png.begin() + 1, png.begin() + 4), "PNG");
  const Picture pic(png);
  EXPECT_EQ(pic.width(), 321);
  EXPECT_EQ(pic.height(), 123);
}

TEST(SceneDrawing, ObjectCentresShowTheirColourAndFarOffIsBackground) {
  const pg::Scene s = two_boxes();
  const auto o = view();
  const Picture pic(pg::render_scene_png(s, o));
  for (int i : {1, 2}) {
    const Pixel p = pic.at(at(o, s.objects[i].position).x(), at(o, s.objects[i].position).y());
    EXPECT_LT(pileplan::test::hue_distance(pileplan::test::hue(p), hue_of(pg::object_colour(s, i))),
              8)
        << s.objects[i].id << ": " << p.r << " " << p.g << " " << p.b;
    EXPECT_GT(pileplan::test::saturation(p), 0.3);
  }
  // The two boxes differ in hue; the table is grey.
  EXPECT_GT(pileplan::test::hue_distance(hue_of(pg::object_colour(s, 1)),
                                         hue_of(pg::object_colour(s, 2))),
            30);
  const Eigen::Vector2d t = at(o, {0.9, 0.0, 0.8});
  EXPECT_LT(pileplan::test::saturation(pic.at(t.x(), t.y())), 0.05);
  EXPECT_FALSE(is_background(pic.at(t.x(), t.y())));
  // Above the table's far edge there is nothing.
  for (const auto& [x, y] : {std::pair{1, 1}, {318, 1}, {160, 2}})
    EXPECT_TRUE(is_background(pic.at(x, y))) << x << "," << y;
}

TEST(SceneDrawing, TopFacesAreLitMoreThanFrontFaces) {
  const pg::Scene s = two_boxes();
  const auto o = view();
  const Picture pic(pg::render_scene_png(s, o));
  const Eigen::Vector2d top = at(o, {0.72, 0.15, 0.9}), front = at(o, {0.65, 0.15, 0.84});
  const Pixel pt = pic.at(top.x(), top.y()), pf = pic.at(front.x(), front.y());
  EXPECT_GT(brightness(pt), brightness(pf) + 30);
  EXPECT_LT(pileplan::test::hue_distance(pileplan::test::hue(pt), pileplan::test::hue(pf)), 8);
}

TEST(SceneDrawing, NearerObjectHidesTheOneBehindWhateverTheirOrderInTheScene) {
  for (bool near_first : {false, true}) {
    pg::Scene s;
    const pg::Object far_box = box("far", {0.1, 0.1, 0.1}, {0.9, 0, 0.9});
    const pg::Object near_box = box("near", {0.04, 0.04, 0.04}, {0.5, 0, 0.9});
    s.objects = near_first ? std::vector{near_box, far_box} : std::vector{far_box, near_box};
    pg::SceneDrawingOptions o = view();
    o.camera->eye = {0, 0, 0.9};
    o.camera->target = {1, 0, 0.9};
    const Picture pic(pg::render_scene_png(s, o));
    const Eigen::Vector2d c = at(o, {0.9, 0, 0.9});
    const int near_index = near_first ? 0 : 1;
    const Pixel p = pic.at(c.x(), c.y());
    EXPECT_LT(pileplan::test::hue_distance(pileplan::test::hue(p),
                                           hue_of(pg::object_colour(s, near_index))),
              8);
    // The far box still shows around the near one.
    const Eigen::Vector2d side = at(o, {0.85, 0.046, 0.9});
    EXPECT_LT(pileplan::test::hue_distance(pileplan::test::hue(pic.at(side.x(), side.y())),
                                           hue_of(pg::object_colour(s, 1 - near_index))),
              8);
  }
}

TEST(SceneDrawing, BoxAtTheFarEndOfALongTableIsNotCoveredByIt) {
  // The table's centre is nearer to the eye than the box: sorting by centres would paint the
  // table last, over the box.
  pg::Scene s;
  s.objects.push_back(box("table", {3.0, 0.6, 0.04}, {1.5, 0, 0.78}, true));
  s.objects.push_back(box("box", {0.1, 0.1, 0.1}, {2.6, 0, 0.85}));
  pg::SceneDrawingOptions o = view();
  o.camera->eye = {-0.3, 0, 1.2};
  o.camera->target = {2.5, 0, 0.8};
  const Picture pic(pg::render_scene_png(s, o));
  const Eigen::Vector2d c = at(o, {2.6, 0, 0.85});
  const Pixel p = pic.at(c.x(), c.y());
  EXPECT_LT(pileplan::test::hue_distance(pileplan::test::hue(p), hue_of(pg::object_colour(s, 1))),
            8);
  EXPECT_GT(pileplan::test::saturation(p), 0.3);
}

TEST(SceneDrawing, RoundShapesCoverTheirCentres) {
  pg::Scene s = two_boxes();
  s.objects[1].shape = pg::ShapeType::kCylinder;
  s.objects[1].radius = 0.05;
  s.objects[1].height = 0.1;
  s.objects[2].shape = pg::ShapeType::kSphere;
  s.objects[2].radius = 0.05;
  const auto o = view();
  const Picture pic(pg::render_scene_png(s, o));
  for (int i : {1, 2}) {
    const Eigen::Vector2d c = at(o, s.objects[i].position);
    EXPECT_LT(pileplan::test::hue_distance(pileplan::test::hue(pic.at(c.x(), c.y())),
                                           hue_of(pg::object_colour(s, i))),
              8);
    // Just outside the radius (sideways, at the centre's height) is the table or background.
    const Eigen::Vector2d out = at(o, s.objects[i].position + Eigen::Vector3d(0, 0.065, 0));
    EXPECT_LT(pileplan::test::saturation(pic.at(out.x(), out.y())), 0.05);
  }
}

TEST(SceneDrawing, HandMarkersAppearWhereTheTargetsProject) {
  const pg::Scene s = two_boxes();
  pg::SceneDrawingOptions o = view();
  const Eigen::Vector3d acting(0.7, 0.15, 0.92), securing(0.63, -0.15, 0.85);
  const Eigen::Vector2d pa = at(o, acting), ps = at(o, securing);
  const Picture plain(pg::render_scene_png(s, o));
  EXPECT_FALSE(near(plain.at(pa.x(), pa.y()), pg::hand_colour(pg::HandRole::kActing), 30));
  o.hands.push_back({pg::Hand::kRight, pg::HandRole::kActing, {acting, -Eigen::Vector3d::UnitZ()}});
  o.hands.push_back(
      {pg::Hand::kLeft, pg::HandRole::kSecuring, {securing, Eigen::Vector3d::UnitX()}});
  const Picture marked(pg::render_scene_png(s, o));
  EXPECT_TRUE(near(marked.at(pa.x(), pa.y()), pg::hand_colour(pg::HandRole::kActing), 6));
  EXPECT_TRUE(near(marked.at(ps.x(), ps.y()), pg::hand_colour(pg::HandRole::kSecuring), 6));
  // The acting arrow comes from above: the hand colour shows above the target too.
  EXPECT_GT(count(
                marked,
                [](const Pixel& p) { return near(p, pg::hand_colour(pg::HandRole::kActing), 10); },
                int(pa.x()) - 6, int(pa.y()) - 40, int(pa.x()) + 6, int(pa.y()) - 8),
            20);
}

TEST(SceneDrawing, FallenObjectsAreOutlinedRemovedOnesFadedHiddenOnesGone) {
  const pg::Scene s = two_boxes();
  pg::SceneDrawingOptions o = view();
  const auto red = [](const Pixel& p) { return near(p, pg::fell_colour(), 12); };
  const Picture plain(pg::render_scene_png(s, o));
  EXPECT_EQ(count(plain, red), 0);
  o.fallen = {2};
  o.removed = {1};
  const Picture marked(pg::render_scene_png(s, o));
  EXPECT_GT(count(marked, red), 50);
  // The red outline surrounds box_b, not box_a.
  const Eigen::Vector2d a = at(o, s.objects[1].position), b = at(o, s.objects[2].position);
  EXPECT_GT(count(marked, red, int(b.x()) - 40, int(b.y()) - 40, int(b.x()) + 40, int(b.y()) + 40),
            50);
  EXPECT_EQ(count(marked, red, int(a.x()) - 25, int(a.y()) - 25, int(a.x()) + 25, int(a.y()) + 25),
            0);
  // The ghost keeps its hue but is lighter, between the object and the table behind it.
  const Pixel ghost = marked.at(a.x(), a.y()), solid = plain.at(a.x(), a.y());
  EXPECT_GT(brightness(ghost), brightness(solid) + 40);
  EXPECT_LT(pileplan::test::hue_distance(pileplan::test::hue(ghost), pileplan::test::hue(solid)),
            12);
  EXPECT_GT(pileplan::test::saturation(ghost), 0.08);
  o = view();
  o.hidden = {1};
  const Picture hidden(pg::render_scene_png(s, o));
  EXPECT_LT(pileplan::test::saturation(hidden.at(a.x(), a.y())), 0.05);  // the table behind
}

TEST(SceneDrawing, LabelsAndTitleAreWritten) {
  const pg::Scene s = two_boxes();
  pg::SceneDrawingOptions o = view(960, 720);
  const auto ink = [](const Pixel& p) { return p.r < 45 && p.g < 45 && p.b < 45; };
  const Picture plain(pg::render_scene_png(s, o));
  const Eigen::Vector2d a = at(o, s.objects[1].position);
  const int x0 = int(a.x()) - 60, y0 = int(a.y()) - 50, x1 = int(a.x()) + 60, y1 = int(a.y()) + 50;
  EXPECT_EQ(count(plain, ink, x0, y0, x1, y1), 0);
  EXPECT_EQ(count(plain, ink, 0, 0, 960, 32), 0);
  o.labels = true;
  o.title = "step 1: lift box_a (right)";
  const Picture labelled(pg::render_scene_png(s, o));
  EXPECT_GT(count(labelled, ink, x0, y0, x1, y1), 10);  // "box_a" on box_a
  EXPECT_GT(count(labelled, ink, 0, 0, 960, 32), 60);
}

TEST(SceneDrawing, SameInputGivesTheSameBytes) {
  const pg::Scene s =
      pg::load_scene(pileplan::test::source_path("examples/scenes/pile_of_ten.json"));
  pg::SceneDrawingOptions o;
  o.width = 400;
  o.height = 300;
  o.labels = true;
  o.title = "determinism";
  o.fallen = {3};
  o.removed = {5};
  o.hands.push_back(
      {pg::Hand::kRight, pg::HandRole::kActing, {{0.7, -0.18, 1.05}, -Eigen::Vector3d::UnitZ()}});
  const auto first = pg::render_scene_png(s, o);
  EXPECT_EQ(pg::render_scene_png(s, o), first);
  o.labels = false;
  EXPECT_NE(pg::render_scene_png(s, o), first);
}

TEST(SceneDrawing, WritesAtomicallyAndNamesTheFileOnFailure) {
  const pg::Scene s = two_boxes();
  const std::string ok = ::testing::TempDir() + "drawing_ok.png";
  pg::write_scene_png(s, view(), ok);
  EXPECT_EQ(pileplan::test::read_bytes(ok), pg::render_scene_png(s, view()));

  const std::string missing = ::testing::TempDir() + "no_such_dir/picture.png";
  try {
    pg::write_scene_png(s, view(), missing);
    FAIL() << "no error";
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().file, missing);
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  // A directory in the way: the rename fails, and nothing is left beside it.
  const std::filesystem::path dir = ::testing::TempDir() + "drawing_is_a_dir";
  std::filesystem::create_directories(dir / "x");
  EXPECT_THROW(pg::write_scene_png(s, view(), dir.string()), pileplan::Error);
  for (const auto& entry : std::filesystem::directory_iterator(dir.parent_path()))
    EXPECT_EQ(entry.path().filename().string().find("drawing_is_a_dir.tmp"), std::string::npos);
}

TEST(SceneDrawing, RejectsBadOptions) {
  const pg::Scene s = two_boxes();
  auto message = [&](const pg::SceneDrawingOptions& o) -> std::string {
    try {
      pg::render_scene_png(s, o);
    } catch (const pileplan::Error& e) {
      return e.what();
    }
    return "";
  };
  pg::SceneDrawingOptions o = view();
  o.fallen = {7};
  EXPECT_NE(message(o).find("fallen[0]: no object with index 7"), std::string::npos);
  o = view();
  o.camera->eye = {0.7, 0.15, 0.85};  // inside box_a
  EXPECT_NE(message(o).find("inside object \"box_a\""), std::string::npos);
  o = view();
  o.camera->target = o.camera->eye;
  EXPECT_NE(message(o).find("coincide"), std::string::npos);
  o = view(8, 8);
  EXPECT_NE(message(o).find("picture size"), std::string::npos);
  o = view();
  o.hands.push_back({pg::Hand::kLeft, pg::HandRole::kActing, {{0, 0, 0}, {0, 0, 0}}});
  EXPECT_NE(message(o).find("hands[0]"), std::string::npos);
}

TEST(SceneDrawing, ColoursAreStableDistinctAndGreyForStaticObjects) {
  pg::Scene s;
  s.objects.push_back(box("table", {1, 1, 0.04}, {0, 0, 0}, true));
  for (int i = 0; i < 30; ++i)
    s.objects.push_back(box("b" + std::to_string(i), {0.1, 0.1, 0.1}, {0, 0, 0}));
  const pg::Rgb grey = pg::object_colour(s, 0);
  EXPECT_EQ(grey.r, grey.g);
  EXPECT_EQ(grey.g, grey.b);
  for (int i = 1; i <= 30; ++i) {
    const pg::Rgb c = pg::object_colour(s, i);
    EXPECT_GT(pileplan::test::saturation(c.r, c.g, c.b), 0.2) << i;
    if (i > 1) {  // neighbours differ
      const pg::Rgb d = pg::object_colour(s, i - 1);
      EXPECT_GT(std::abs(c.r - d.r) + std::abs(c.g - d.g) + std::abs(c.b - d.b), 0.2) << i;
    }
  }
  EXPECT_THROW(pg::object_colour(s, 31), pileplan::Error);
}

TEST(SceneDrawing, StepTitles) {
  pg::StepSummary st;
  st.step = 3;
  st.action = "lift";
  st.object = "box_2";
  st.acting = pg::Hand::kRight;
  st.securing = pg::Hand::kLeft;
  st.secured = "box_4";
  st.fallen = {"box_7"};
  EXPECT_EQ(pg::step_title(st), "step 3: lift box_2 (right), left secures box_4 \u2014 box_7 fell");
  pg::StepSummary plain;
  plain.step = 1;
  plain.action = "push";
  plain.object = "cup";
  plain.acting = pg::Hand::kLeft;
  EXPECT_EQ(pg::step_title(plain), "step 1: push cup (left)");
  plain.note = "blocked: box_12 above cup";
  EXPECT_EQ(pg::step_title(plain), "step 1: push cup (left) \u2014 blocked: box_12 above cup");
}

// Storyboard pictures as plan execution draws them, written to the test directory for a person
// to look at: Fig. 1 after the safe step that lifts the filters while the left hand secures the
// container, the cup knocked over; the pile of ten after lifting the book while the left hand
// secures the board, which tipped anyway, the tea gone in an earlier step.
TEST(SceneDrawing, StoryboardSteps) {
  struct Case {
    std::string scene, target, secured, fell, hidden, picture;
    Eigen::Vector3d fell_at;
    Eigen::AngleAxisd fell_turn;
  };
  const std::vector<Case> cases{{"fig1_coffee_filters",
                                 "filters",
                                 "container",
                                 "cup",
                                 "",
                                 "storyboard_fig1.png",
                                 {0.62, -0.3, 0.84},
                                 Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX())},
                                {"pile_of_ten",
                                 "book",
                                 "board",
                                 "board",
                                 "tea",
                                 "storyboard_pile_of_ten.png",
                                 {0.53, 0.11, 0.88},
                                 Eigen::AngleAxisd(-0.35, Eigen::Vector3d::UnitX())}};
  for (const Case& k : cases) {
    pg::Scene s =
        pg::load_scene(pileplan::test::source_path("examples/scenes/" + k.scene + ".json"));
    const int target = s.find(k.target), secured = s.find(k.secured), fell = s.find(k.fell);
    ASSERT_TRUE(target >= 0 && secured >= 0 && fell >= 0) << k.scene;
    const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    pg::SceneDrawingOptions o;
    o.labels = true;
    o.removed = {target};
    o.fallen = {fell};
    if (!k.hidden.empty()) o.hidden = {s.find(k.hidden)};
    const pg::HandTarget lift = pg::target_pose(s.objects[target], pg::Approach::kFromAbove, base);
    const pg::HandTarget secure = pg::secure_pose(s.objects[secured], base);
    o.hands = {{pg::Hand::kRight, pg::HandRole::kActing, lift},
               {pg::Hand::kLeft, pg::HandRole::kSecuring, secure}};
    s.objects[fell].orientation = Eigen::Quaterniond(k.fell_turn);
    s.objects[fell].position = k.fell_at;
    const pg::StepSummary st{1,         "lift",   k.target, pg::Hand::kRight, pg::Hand::kLeft,
                             k.secured, {k.fell}, ""};
    o.title = pg::step_title(st);
    const std::string path = ::testing::TempDir() + k.picture;
    pg::write_scene_png(s, o, path);
    const Picture pic(pileplan::test::read_bytes(path));
    const pg::CameraProjection proj(pg::picture_camera(s, o), o.width, o.height);
    // The default view frames the arrows too: the acting hand's comes from 12 cm above.
    EXPECT_GT(proj.project(lift.position + Eigen::Vector3d(0, 0, 0.12))->y(), 0);
    const Eigen::Vector2d a = *proj.project(lift.position), b = *proj.project(secure.position);
    EXPECT_TRUE(near(pic.at(a.x(), a.y()), pg::hand_colour(pg::HandRole::kActing), 6)) << k.scene;
    EXPECT_TRUE(near(pic.at(b.x(), b.y()), pg::hand_colour(pg::HandRole::kSecuring), 6)) << k.scene;
    EXPECT_GT(count(pic, [](const Pixel& p) { return near(p, pg::fell_colour(), 12); }), 100);
  }
}
