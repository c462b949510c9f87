// Contact patches, the static-equilibrium LP and the removal test of the `eq` strategy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "../common/random_pile.h"
#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/equilibrium_support.h"
#include "pileplan/grounding/static_equilibrium.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_deadlocks.h"

using namespace pileplan::grounding;

namespace {

Object box(const std::string& id, Eigen::Vector3d size, Eigen::Vector3d pos,
           Eigen::Quaterniond q = Eigen::Quaterniond::Identity()) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kBox;
  o.extents = size;
  o.position = pos;
  o.orientation = q;
  return o;
}

Object ball(const std::string& id, double r, Eigen::Vector3d pos) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kSphere;
  o.radius = r;
  o.position = pos;
  return o;
}

Object table() {
  Object t = box("table", {1.2, 0.8, 0.04}, {0, 0, 0.70});
  t.is_static = true;
  return t;
}
constexpr double kTop = 0.72;

Eigen::Quaterniond about_x(double deg) {
  return Eigen::Quaterniond(
      Eigen::AngleAxisd(deg * std::numbers::pi / 180, Eigen::Vector3d::UnitX()));
}

// Area of a planar convex polygon given by its vertices in any order, in the plane of `n`.
double patch_area(const ContactPatch& p) {
  if (p.points.size() < 3) return 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& q : p.points) c += q;
  c /= static_cast<double>(p.points.size());
  const Eigen::Vector3d u = p.normal.unitOrthogonal(), w = p.normal.cross(u);
  std::vector<std::pair<double, Eigen::Vector2d>> pts;
  for (const auto& q : p.points) {
    const Eigen::Vector2d v(u.dot(q - c), w.dot(q - c));
    pts.push_back({std::atan2(v.y(), v.x()), v});
  }
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double area = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& a = pts[i].second;
    const auto& b = pts[(i + 1) % pts.size()].second;
    area += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::abs(area);
}

// Whether every movable object of s can be at rest at friction 0.9, the whole pile solved.
bool rests(const Scene& s, double rolling = ContactPatchParams{}.rolling_resistance) {
  ContactPatchParams cp;
  cp.rolling_resistance = rolling;
  const auto patches = find_contact_patches(s, cp);
  EquilibriumProblem pr;
  pr.scene = &s;
  pr.patches = &patches;
  for (const auto& o : s.objects) pr.masses.push_back(o.mass_or(500));
  pr.roles.assign(s.objects.size(), EquilibriumProblem::Role::kSolved);
  EquilibriumParams ep;
  ep.friction = 0.9;
  return solve_equilibrium(pr, ep).cannot_rest.empty();
}

const ContactPatch* patch_between(const std::vector<ContactPatch>& ps, int a, int b) {
  for (const auto& p : ps)
    if (p.a == std::min(a, b) && p.b == std::max(a, b)) return &p;
  return nullptr;
}

bool has(const SupportGraph& g, const std::string& a, const std::string& b) {
  return g.find(a) >= 0 && g.find(b) >= 0 && g.has_edge(g.find(a), g.find(b));
}
SupportLabel label(const SupportGraph& g, const std::string& a, const std::string& b) {
  return g.edge(g.find(a), g.find(b))->label;
}

}  // namespace

TEST(ContactPatches, BoxOnTableIsItsFootprintFacingUp) {
  Scene s;
  s.objects = {table(), box("b", {0.2, 0.1, 0.05}, {0.1, 0, kTop + 0.025})};
  const auto patches = find_contact_patches(s);
  ASSERT_EQ(patches.size(), 1u);
  const ContactPatch& p = patches[0];
  EXPECT_EQ(p.a, 0);
  EXPECT_EQ(p.b, 1);
  EXPECT_NEAR(p.normal.z(), 1.0, 1e-6);  // from the table into the box
  EXPECT_NEAR(patch_area(p), 0.2 * 0.1, 1e-6);
  for (const auto& q : p.points) EXPECT_NEAR(q.z(), kTop, 1e-3);
}

TEST(ContactPatches, OffsetBoxesTouchInTheirOverlap) {
  Scene s;
  s.objects = {table(), box("lower", {0.2, 0.2, 0.1}, {0, 0, kTop + 0.05}),
               box("upper", {0.2, 0.2, 0.1}, {0.15, 0.05, kTop + 0.15})};
  const auto patches = find_contact_patches(s);
  const ContactPatch* p = patch_between(patches, 1, 2);
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(patch_area(*p), 0.05 * 0.15, 1e-6);
  for (const auto& q : p->points) {
    EXPECT_GE(q.x(), 0.05 - 1e-6);
    EXPECT_LE(q.x(), 0.10 + 1e-6);
  }
}

// A lying cylinder touches along the line under its axis, wherever the faces of the prism that
// stands in for it happen to lie (turned about its own axis here); a sphere in a point. With
// rolling resistance the line is a strip and the point a square that far to each side.
TEST(ContactPatches, LyingCylinderTouchesAlongASegmentAndASphereInAPoint) {
  Scene s;
  Object cyl;
  cyl.id = "roll";
  cyl.shape = ShapeType::kCylinder;
  cyl.radius = 0.03;
  cyl.height = 0.14;
  cyl.position = {0, 0.2, kTop + 0.03};
  const Object sphere = ball("ball", 0.04, {0.3, 0, kTop + 0.04});
  for (double spin : {0.0, 7.0, 13.0}) {
    SCOPED_TRACE(spin);
    // axis along y, turned about it by `spin` degrees
    cyl.orientation = about_x(90) * Eigen::Quaterniond(Eigen::AngleAxisd(
                                        spin * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()));
    s.objects = {table(), cyl, sphere};
    ContactPatchParams line;
    line.rolling_resistance = 0;
    const auto patches = find_contact_patches(s, line);
    const ContactPatch* roll = patch_between(patches, 0, 1);
    ASSERT_NE(roll, nullptr);
    ASSERT_EQ(roll->points.size(), 2u);
    EXPECT_NEAR(std::abs(roll->points[0].y() - roll->points[1].y()), 0.14, 1e-6);
    for (const auto& q : roll->points) EXPECT_NEAR(q.x(), 0, 1e-6);
    const ContactPatch* b = patch_between(patches, 0, 2);
    ASSERT_NE(b, nullptr);
    ASSERT_EQ(b->points.size(), 1u);
    EXPECT_NEAR((b->points[0] - Eigen::Vector3d(0.3, 0, kTop)).norm(), 0, 1e-6);

    const auto strips = find_contact_patches(s);  // 2 mm rolling resistance
    const ContactPatch* strip = patch_between(strips, 0, 1);
    ASSERT_NE(strip, nullptr);
    ASSERT_EQ(strip->points.size(), 4u);
    EXPECT_NEAR(patch_area(*strip), 0.14 * 0.004, 1e-6);
    for (const auto& q : strip->points) EXPECT_NEAR(std::abs(q.x()), 0.002, 1e-6);
    const ContactPatch* square = patch_between(strips, 0, 2);
    ASSERT_NE(square, nullptr);
    ASSERT_EQ(square->points.size(), 4u);
    EXPECT_NEAR(patch_area(*square), 0.004 * 0.004, 1e-9);
  }
}

// A cylinder tilted on its rim touches the table in the rim's lowest point (widened by the
// rolling resistance), not along the prism faces near it; alone it cannot rest (it would drop
// onto its cap or its side), while one standing on its cap, or tilted less than flat_cap_deg,
// can. Tilted past 45° it still stands on its rim, not on a line of its side (a puck leaning
// on a box rested there without the box).
TEST(ContactPatches, ATiltedCylinderStandsOnOnePointOfItsRim) {
  auto standing = [](double deg) {
    Object cyl;
    cyl.id = "can";
    cyl.shape = ShapeType::kCylinder;
    cyl.radius = 0.04;
    cyl.height = 0.2;
    cyl.orientation = about_x(deg);
    // The rim's lowest point, by sampling the rim (independent of the code under test).
    const Eigen::Matrix3d r = cyl.orientation.toRotationMatrix();
    Eigen::Vector3d low(0, 0, 1e9);
    for (int k = 0; k < 3600; ++k) {
      const double a = 2 * std::numbers::pi * k / 3600;
      const Eigen::Vector3d p = r * Eigen::Vector3d(0.04 * std::cos(a), 0.04 * std::sin(a), -0.1);
      if (p.z() < low.z()) low = p;
    }
    cyl.position = {0, 0, kTop - low.z()};
    Scene s;
    s.objects = {table(), cyl};
    return std::pair{s, Eigen::Vector3d(low + cyl.position)};
  };
  for (double deg : {5.0, 20.0, 35.0, 50.0, 70.0}) {
    SCOPED_TRACE(deg);
    const auto [s, rim] = standing(deg);
    const auto patches = find_contact_patches(s);
    const ContactPatch* p = patch_between(patches, 0, 1);
    ASSERT_NE(p, nullptr);
    ASSERT_EQ(p->points.size(), 4u);
    for (const auto& q : p->points) EXPECT_LT((q - rim).norm(), 0.0029) << q.transpose();
    EXPECT_NEAR(patch_area(*p), 0.004 * 0.004, 1e-8);
    EXPECT_FALSE(rests(s));
  }
  EXPECT_TRUE(rests(standing(0).first));
  EXPECT_TRUE(rests(standing(2).first));  // within flat_cap_deg: the cap touches
}

// Rolling resistance e holds a lying cylinder of radius r on a slope up to tan θ = e / r, and no
// friction holds it beyond: without it the least tilt rolls it.
TEST(StaticEquilibrium, RollingResistanceHoldsALyingCylinderOnAGentleSlope) {
  auto on_board = [](double deg) {
    Scene s;
    const Eigen::Quaterniond tilt = about_x(deg);
    Object board = box("board", {0.4, 0.4, 0.02}, {0, 0, kTop + 0.1}, tilt);
    board.is_static = true;
    Object cyl;
    cyl.id = "roll";
    cyl.shape = ShapeType::kCylinder;
    cyl.radius = 0.03;
    cyl.height = 0.14;
    // axis along x, across the slope; resting on the board's top face
    cyl.orientation = tilt * Eigen::Quaterniond(
                                 Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
    cyl.position = board.position + tilt * Eigen::Vector3d(0, 0, 0.01 + 0.03);
    s.objects = {table(), board, cyl};
    return s;
  };
  // e / r = 0.002 / 0.03: 3.8 degrees
  EXPECT_TRUE(rests(on_board(2), 0.002));
  EXPECT_FALSE(rests(on_board(6), 0.002));
  EXPECT_FALSE(rests(on_board(2), 0));
  EXPECT_TRUE(rests(on_board(0), 0));
}

TEST(StaticEquilibrium, RestingOverhangingAndFloatingObjects) {
  Scene s;
  s.objects = {table(), box("base", {0.1, 0.1, 0.1}, {0, 0, kTop + 0.05}),
               // centre 2 cm inside the base's edge: at rest
               box("fine", {0.2, 0.1, 0.02}, {0.08 - 0.05, 0, kTop + 0.11}),
               box("float", {0.05, 0.05, 0.05}, {0.4, 0.3, kTop + 0.2})};
  const auto patches = find_contact_patches(s);
  EquilibriumProblem pr;
  pr.scene = &s;
  pr.patches = &patches;
  for (const auto& o : s.objects) pr.masses.push_back(o.mass_or(500));
  pr.roles.assign(s.objects.size(), EquilibriumProblem::Role::kSolved);
  const EquilibriumResult r = solve_equilibrium(pr);
  EXPECT_EQ(r.cannot_rest, std::vector<int>{3});
  EXPECT_NEAR(r.residual[1], 0, 1e-6);
  EXPECT_NEAR(r.residual[2], 0, 1e-6);
  EXPECT_GT(r.residual[3], 0.5);  // nothing holds it: its whole weight is missing

  // The same plank with its centre 2 cm beyond the base's edge tips over.
  s.objects[2].position.x() = 0.05 + 0.02;
  const auto tipped = find_contact_patches(s);
  pr.patches = &tipped;
  EXPECT_EQ(solve_equilibrium(pr).cannot_rest, (std::vector<int>{2, 3}));
}

TEST(EquilibriumSupport, StackIsCertainAndReduced) {
  Scene s;
  s.objects = {table(), box("a", {0.1, 0.1, 0.1}, {0, 0, kTop + 0.05}),
               box("b", {0.1, 0.1, 0.1}, {0, 0, kTop + 0.15}),
               box("c", {0.1, 0.1, 0.1}, {0, 0, kTop + 0.25})};
  const EquilibriumSupport r = equilibrium_support(s);
  const auto edges = r.graph.edges();
  ASSERT_EQ(edges.size(), 3u);
  EXPECT_TRUE(has(r.graph, "table", "a"));
  EXPECT_TRUE(has(r.graph, "a", "b"));
  EXPECT_TRUE(has(r.graph, "b", "c"));
  EXPECT_FALSE(has(r.graph, "a", "c"));  // transitive, reduced away
  for (const auto& e : edges) EXPECT_EQ(e.label, SupportLabel::kCertain);
  EXPECT_TRUE(r.unstable.empty()) << scene_to_json(s);
  EXPECT_TRUE(r.grounded.empty());  // every object has a supporter
}

// A block lying across three (a Jenga layer): none of the three is needed alone, so nothing in
// the pile supports it — as in the removal truth, which does not take the table away either.
// Planning still gets a supporter for it: the table, through the three (`grounded`).
TEST(EquilibriumSupport, WhatRestsOnTheTableOnlyThroughOthersIsGroundedBesideTheGraph) {
  Scene s;
  s.objects = {table(), box("a", {0.144, 0.048, 0.03}, {0, -0.048, kTop + 0.015}),
               box("b", {0.144, 0.048, 0.03}, {0, 0, kTop + 0.015}),
               box("c", {0.144, 0.048, 0.03}, {0, 0.048, kTop + 0.015}),
               box("top", {0.048, 0.144, 0.03}, {-0.045, 0.004, kTop + 0.045})};
  const EquilibriumSupport r = equilibrium_support(s);
  EXPECT_EQ(r.graph.edges().size(), 3u);
  for (const char* id : {"a", "b", "c"}) EXPECT_TRUE(has(r.graph, "table", id)) << id;
  const int top = r.graph.find("top");
  EXPECT_TRUE(r.graph.supporters(top).empty());
  ASSERT_EQ(r.grounded.size(), 1u);
  EXPECT_EQ(r.grounded[0].from, r.graph.find("table"));
  EXPECT_EQ(r.grounded[0].to, top);
  EXPECT_EQ(r.grounded[0].label, SupportLabel::kCertain);
  EXPECT_EQ(r.grounded[0].reason,
            "top rests on table through a, b, c, none of which it needs alone");

  SupportParams p;
  p.strategy = SupportStrategy::kEquilibrium;
  const SupportResult a = analyse_support(s, p);
  EXPECT_FALSE(a.graph.has_edge(r.graph.find("table"), top));
  const SupportGraph g = planning_graph(a);
  EXPECT_TRUE(g.has_edge(r.graph.find("table"), top));
  EXPECT_TRUE(find_support_deadlocks(s, g).empty());
  EXPECT_FALSE(find_support_deadlocks(s, a.graph).empty());  // without it: "nothing supports it"
}

// Fig. 3b: A overhangs C and is held down by B from above: B supports A, which the geometric
// rules only guess (UD's uncertain edge).
TEST(EquilibriumSupport, TopDownSupportOfFig3b) {
  const Scene s = load_scene(pileplan::test::source_path("examples/scenes/fig3b_top_down.json"));
  const EquilibriumSupport r = equilibrium_support(s);
  EXPECT_TRUE(r.unstable.empty()) << scene_to_json(s);
  EXPECT_TRUE(has(r.graph, "B", "A"));
  EXPECT_TRUE(has(r.graph, "C", "A"));
  EXPECT_TRUE(has(r.graph, "D", "B"));
  EXPECT_TRUE(has(r.graph, "table", "C"));
  EXPECT_TRUE(has(r.graph, "table", "D"));
}

// Corners of a box, and moving it so that its lowest corner is on the table (0.5 mm above:
// contact within the margin, no overlap).
std::vector<Eigen::Vector3d> corners(const Object& o) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 8; ++i)
    out.push_back(o.position +
                  o.orientation * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * o.extents.x(),
                                                  (i & 2 ? 0.5 : -0.5) * o.extents.y(),
                                                  (i & 4 ? 0.5 : -0.5) * o.extents.z()));
  return out;
}
void set_on_table(Object& o) {
  double minz = 1e9;
  for (const auto& c : corners(o)) minz = std::min(minz, c.z());
  o.position.z() += kTop + 0.0005 - minz;
}
// Moves `o` along y so that its largest y is `y` (or its smallest, with `from_below` false).
void set_max_y(Object& o, double y) {
  double maxy = -1e9;
  for (const auto& c : corners(o)) maxy = std::max(maxy, c.y());
  o.position.y() += y - maxy;
}
void set_min_y(Object& o, double y) {
  double miny = 1e9;
  for (const auto& c : corners(o)) miny = std::min(miny, c.y());
  o.position.y() += y - miny;
}

// A board leaning against a box: the box supports it (α10N drops that near-vertical contact).
TEST(EquilibriumSupport, LeaningBoardIsHeldByWhatItLeansOn) {
  Scene s;
  Object board = box("board", {0.2, 0.02, 0.3}, {0, 0, 1}, about_x(-20));  // top towards +y
  set_on_table(board);
  set_max_y(board, 0.0);
  Object support = box("box", {0.2, 0.1, 0.35}, {0, 0, kTop + 0.175});
  set_min_y(support, 0.0005);
  s.objects = {table(), board, support};
  const EquilibriumSupport r = equilibrium_support(s);
  EXPECT_TRUE(r.unstable.empty()) << scene_to_json(s);
  EXPECT_TRUE(has(r.graph, "box", "board"));
  EXPECT_TRUE(has(r.graph, "table", "box"));
  // The board stands on the table too, but table -> box -> board implies it (reduced).
  EXPECT_FALSE(has(r.graph, "table", "board"));
  EXPECT_FALSE(has(r.graph, "board", "box"));
}

// A tent of two boards leaning on each other: mutual support, uncertain both ways so that the
// planner can secure one while it lifts the other.
TEST(EquilibriumSupport, TentIsMutualSupport) {
  Scene s;
  Object left = box("left", {0.2, 0.02, 0.3}, {0, 0, 1}, about_x(-25));  // top towards +y
  Object right = box("right", {0.2, 0.02, 0.3}, {0, 0, 1}, about_x(25));
  set_on_table(left);
  set_on_table(right);
  set_max_y(left, 0.0);
  set_min_y(right, 0.0005);
  s.objects = {table(), left, right};
  const EquilibriumSupport r = equilibrium_support(s);
  EXPECT_TRUE(r.unstable.empty()) << scene_to_json(s);
  ASSERT_TRUE(has(r.graph, "left", "right"));
  ASSERT_TRUE(has(r.graph, "right", "left"));
  EXPECT_EQ(label(r.graph, "left", "right"), SupportLabel::kUncertain);
  bool mutual_reason = false;
  for (const auto& [e, why] : r.reasons)
    mutual_reason = mutual_reason || why.find("mutual support") != std::string::npos;
  EXPECT_TRUE(mutual_reason);
}

// A board leaning on a static wall at 45° with a block at its foot: without the block it slides
// when friction is 0.3 and stays when it is 0.9, so the block's support is uncertain.
TEST(EquilibriumSupport, FrictionDecidesALadderAgainstAWall) {
  Scene s;
  Object wall = box("wall", {0.4, 0.05, 0.6}, {0, 0.025, kTop + 0.3});
  wall.is_static = true;
  Object board = box("board", {0.2, 0.02, 0.4}, {0, 0, 1}, about_x(-45));  // top towards +y
  set_on_table(board);
  set_max_y(board, -0.0005);
  double foot = 1e9;
  for (const auto& c : corners(board)) foot = std::min(foot, c.y());
  Object block = box("block", {0.2, 0.04, 0.03}, {0, 0, kTop + 0.015});
  block.mass = 5;  // heavy enough to stop the foot by its friction on the table
  set_max_y(block, foot - 0.0005);
  s.objects = {table(), wall, board, block};
  const EquilibriumSupport r = equilibrium_support(s);
  ASSERT_TRUE(r.unstable.empty()) << scene_to_json(s);
  ASSERT_TRUE(has(r.graph, "block", "board"));
  EXPECT_EQ(label(r.graph, "block", "board"), SupportLabel::kUncertain);
  std::string why;
  for (const auto& [e, w] : r.reasons)
    if (s.objects[static_cast<std::size_t>(e.first)].id == "block") why = w;
  EXPECT_NE(why.find("falls without block at friction 0.3"), std::string::npos) << why;
  EXPECT_NE(why.find("stays at friction 0.9"), std::string::npos) << why;
}

TEST(EquilibriumSupport, SameSceneSameGraph) {
  const Scene s = load_scene(pileplan::test::source_path("examples/scenes/pile_of_ten.json"));
  const EquilibriumSupport a = equilibrium_support(s), b = equilibrium_support(s);
  ASSERT_EQ(a.graph.edges().size(), b.graph.edges().size());
  const auto ea = a.graph.edges(), eb = b.graph.edges();
  for (std::size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ea[i].from, eb[i].from);
    EXPECT_EQ(ea[i].to, eb[i].to);
    EXPECT_EQ(ea[i].label, eb[i].label);
  }
  EXPECT_EQ(a.reasons, b.reasons);
}

TEST(EquilibriumSupport, BadParametersAreNamed) {
  EquilibriumSupportParams p;
  p.friction_high = 0.1;
  try {
    equilibrium_support(Scene{}, p);
    FAIL();
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().field, "friction_high");
  }
}

// Before planning: an object nothing supports, and certain mutual support, are named at once;
// eq's tent (uncertain mutual support) is no deadlock.
TEST(SupportDeadlocks, UnsupportedObjectsAndCertainCyclesAreNamed) {
  Scene s;
  s.objects = {table(), box("a", {0.1, 0.1, 0.1}, {0, 0, kTop + 0.05}),
               box("b", {0.1, 0.1, 0.1}, {0.3, 0, kTop + 0.05}),
               box("c", {0.1, 0.1, 0.1}, {-0.3, 0, kTop + 0.05}),
               box("loose", {0.1, 0.1, 0.1}, {0, 0.3, kTop + 0.3})};
  SupportGraph g({"table", "a", "b", "c", "loose"});
  g.add_edge({0, 1, SupportLabel::kCertain, {}});
  g.add_edge({0, 2, SupportLabel::kCertain, {}});
  g.add_edge({0, 3, SupportLabel::kCertain, {}});
  g.add_edge({2, 3, SupportLabel::kCertain, {}});
  g.add_edge({3, 2, SupportLabel::kCertain, {}});
  const auto d = find_support_deadlocks(s, g);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].objects, (std::vector<std::string>{"b", "c"}));
  EXPECT_NE(d[0].reason.find("each other"), std::string::npos);
  EXPECT_EQ(d[1].objects, std::vector<std::string>{"loose"});
  EXPECT_NE(d[1].reason.find("nothing supports it"), std::string::npos);
  // One of the two edges uncertain: a safe step can break the cycle.
  g.remove_edge(3, 2);
  g.add_edge({3, 2, SupportLabel::kUncertain, {}});
  EXPECT_EQ(find_support_deadlocks(s, g).size(), 1u);
}

// Several mass cases in one LP give what separate LPs with those masses give; a pinned object
// keeps the reference's forces, so what rested on it keeps resting and what it rested on does
// not feel its loss.
TEST(EquilibriumLp, MassCasesAndPinnedObjectsAgreeWithSeparateSolves) {
  const Scene s = load_scene(pileplan::test::source_path("examples/scenes/fig3b_top_down.json"));
  const auto patches = find_contact_patches(s);
  const std::size_t n = s.objects.size();
  std::vector<double> nominal;
  for (const auto& o : s.objects) nominal.push_back(o.mass_or(500));
  std::vector<std::vector<double>> cases{nominal, nominal, nominal};
  const int a = s.find("A"), b = s.find("B");
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  cases[1][static_cast<std::size_t>(a)] *= 4;  // A outweighs B: it tips even with B on it
  cases[2][static_cast<std::size_t>(b)] *= 4;
  EquilibriumLp together(s, patches, cases, EquilibriumParams{});
  using Role = EquilibriumProblem::Role;
  std::vector<Role> roles(n, Role::kSolved);
  const auto all = together.solve(roles, std::vector<int>{0, 1, 2});
  ASSERT_EQ(all.size(), 3u);
  // Which of A and B an infeasible balance blames depends on the simplex path; whether the
  // pair can rest does not.
  for (int c = 0; c < 3; ++c) {
    EquilibriumLp alone(s, patches, cases[static_cast<std::size_t>(c)], EquilibriumParams{});
    EXPECT_EQ(alone.solve(roles).cannot_rest.empty(),
              all[static_cast<std::size_t>(c)].cannot_rest.empty())
        << c;
  }
  EXPECT_TRUE(all[0].cannot_rest.empty());
  EXPECT_TRUE(all[2].cannot_rest.empty());
  ASSERT_EQ(all[1].cannot_rest.size(), 1u);  // its own case says so, the others not
  EXPECT_TRUE(all[1].cannot_rest[0] == a || all[1].cannot_rest[0] == b);

  // Pinned objects need the reference first.
  roles.assign(n, Role::kPinned);
  roles[static_cast<std::size_t>(a)] = Role::kSolved;
  EXPECT_THROW(together.solve(roles, 0), pileplan::Error);
  together.solve_reference({0});
  // A alone, everything else pinned to the reference: A rests (the reference is a solution).
  EXPECT_TRUE(together.solve(roles, 0).cannot_rest.empty());
  // B gone and A solved with the rest pinned: A tips, as when B is gone and all are solved.
  roles[static_cast<std::size_t>(b)] = Role::kGone;
  EXPECT_EQ(together.solve(roles, 0).cannot_rest, std::vector<int>{a});
}

namespace {

// The removal test done the plain way: every remaining movable object in one LP, each time.
std::set<std::pair<int, int>> plain_removal_relation(const Scene& s,
                                                     const std::vector<ContactPatch>& patches,
                                                     const EquilibriumParams& eq) {
  using Role = EquilibriumProblem::Role;
  const std::size_t n = s.objects.size();
  EquilibriumProblem pr;
  pr.scene = &s;
  pr.patches = &patches;
  for (const auto& o : s.objects) pr.masses.push_back(o.mass_or(eq.default_density));
  pr.roles.assign(n, Role::kSolved);
  const auto base = solve_equilibrium(pr, eq).cannot_rest;
  std::set<std::pair<int, int>> relation;
  for (std::size_t x = 0; x < n; ++x) {
    pr.roles.assign(n, Role::kSolved);
    pr.roles[x] = Role::kGone;
    for (;;) {
      std::vector<int> falls;
      for (int y : solve_equilibrium(pr, eq).cannot_rest)
        if (!std::binary_search(base.begin(), base.end(), y)) falls.push_back(y);
      if (falls.empty()) break;
      for (int y : falls) {
        pr.roles[static_cast<std::size_t>(y)] = Role::kGone;
        relation.insert({static_cast<int>(x), y});
      }
    }
  }
  return relation;
}

}  // namespace

// The removal test's shortcuts (the pinned neighbourhood, walls, shared cases, remembered
// components) change its cost, not its answer: the same support graph as the plain test on
// seeded random piles.
TEST(EquilibriumSupport, ShortcutsGiveThePlainRemovalTestsAnswer) {
  for (unsigned seed : {3u, 4u, 5u, 6u}) {
    const Scene s = pileplan::test::random_pile(12, seed);
    EquilibriumSupportParams p;
    p.friction_low = p.friction_high = 0.5;
    p.mass_perturbation = 0;
    p.equilibrium.friction = 0.5;
    const EquilibriumSupport r = equilibrium_support(s, p);
    const auto relation = plain_removal_relation(s, r.patches, p.equilibrium);
    std::vector<std::pair<int, int>> edges, touching;
    std::set<std::pair<int, int>> surface;
    for (const ContactPatch& c : r.patches) {
      touching.emplace_back(c.a, c.b);
      const bool sa = s.objects[static_cast<std::size_t>(c.a)].is_static;
      const bool sb = s.objects[static_cast<std::size_t>(c.b)].is_static;
      if (sa && !sb && c.normal.z() > 0.5) surface.insert({c.a, c.b});
      if (sb && !sa && -c.normal.z() > 0.5) surface.insert({c.b, c.a});
    }
    edges.assign(surface.begin(), surface.end());
    edges.insert(edges.end(), relation.begin(), relation.end());
    const auto expected =
        reduce_support_clusters(static_cast<int>(s.objects.size()), edges, touching);
    std::vector<std::pair<int, int>> got;
    for (const auto& e : r.graph.edges()) got.emplace_back(e.from, e.to);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected) << "seed " << seed;
    EXPECT_GE(relation.size(), 4u) << "seed " << seed;  // the piles have stacks to fall
  }
}

// A box tipping over one edge of the pedestal it stands on cannot be at rest; it still lies on
// the pedestal, which then supports it uncertainly (with the reason), so that a plan has a
// supporter for it. A floating box gets nothing.
TEST(EquilibriumSupport, AnObjectThatCannotRestLiesUncertainlyOnWhatIsBelowIt) {
  Scene s;
  Object tipping = box("tipping", {0.1, 0.1, 0.1}, {0, 0, 0}, about_x(30));
  set_on_table(tipping);
  tipping.position.z() += 0.1;  // on the pedestal's top
  s.objects = {table(), box("pedestal", {0.1, 0.1, 0.1}, {0, 0, kTop + 0.05}), tipping,
               box("floating", {0.05, 0.05, 0.05}, {0.4, 0.3, kTop + 0.2})};
  const EquilibriumSupport r = equilibrium_support(s);
  EXPECT_EQ(r.unstable, (std::vector<int>{2, 3}));
  // No friction lets them rest, so none is ruled out: the cases start at the lowest.
  ASSERT_FALSE(r.cases.empty());
  EXPECT_NEAR(r.cases.front().friction, 0.3, 1e-9);
  ASSERT_TRUE(has(r.graph, "pedestal", "tipping"));
  EXPECT_EQ(label(r.graph, "pedestal", "tipping"), SupportLabel::kUncertain);
  EXPECT_NE(r.graph.edge(1, 2)->reason.find("cannot be at rest"), std::string::npos);
  EXPECT_TRUE(r.graph.supporters(3).empty());
}

// box_8 lies on cyl_2 and leans on box_6; box_6 may hold up cyl_2 (uncertain). The reduction
// drops box_6 -> box_8 for the path through cyl_2, but a safe lift of box_6 securing cyl_2
// would drop box_8 (PlanExecution.SecuringOneSupporterDoesNotHoldWhatLeansOnTheLifted...):
// planning keeps that edge, the support graph does not.
// The scene came from a run whose analysis let cyl_2 lean on box_6 across a gap of a few
// millimetres (a 1 cm contact margin): box_6 -> cyl_2 uncertain, and a safe lift of box_6 that
// secures cyl_2 still drops box_8. The held-falls rule is tested with that margin.
TEST(EquilibriumSupport, WhatASafeLiftWouldStillDropIsPlannedWith) {
  const Scene s = load_scene(pileplan::test::source_path("tests/data/scenes/held_and_lifted.json"));
  EquilibriumSupportParams wide;
  wide.patches.margin = 0.01;
  const EquilibriumSupport r = equilibrium_support(s, wide);
  const int b6 = r.graph.find("box_6"), c2 = r.graph.find("cyl_2"), b8 = r.graph.find("box_8");
  ASSERT_TRUE(r.graph.edge(b6, c2));
  EXPECT_EQ(r.graph.edge(b6, c2)->label, SupportLabel::kUncertain);
  EXPECT_FALSE(r.graph.edge(b6, b8));  // reduced away, as in the removal truth
  EXPECT_EQ(r.graph.edges().size(), 3u);
  ASSERT_EQ(r.held_falls.size(), 1u);
  EXPECT_EQ(r.held_falls[0].from, b6);
  EXPECT_EQ(r.held_falls[0].to, b8);
  EXPECT_EQ(r.held_falls[0].label, SupportLabel::kUncertain);
  EXPECT_NE(r.held_falls[0].reason.find("falls without box_6 even while cyl_2 is held"),
            std::string::npos)
      << r.held_falls[0].reason;

  SupportParams p;
  p.strategy = SupportStrategy::kEquilibrium;
  p.equilibrium = wide;
  const SupportResult a = analyse_support(s, p);
  EXPECT_FALSE(a.graph.has_edge(b6, b8));
  const SupportGraph g = planning_graph(a);
  ASSERT_TRUE(g.edge(b6, b8));
  EXPECT_EQ(g.edge(b6, b8)->label, SupportLabel::kUncertain);
  EXPECT_EQ(g.edges().size(), 4u);
}

// The same scene with the default margin (2 mm): cyl_2 and box_6 do not touch, and the graph is
// the removal truth's (`pileplan sim truth` on it): box_8 lies on cyl_2 and leans on box_6.
TEST(EquilibriumSupport, ShapesAFewMillimetresApartCarryNoForce) {
  const Scene s = load_scene(pileplan::test::source_path("tests/data/scenes/held_and_lifted.json"));
  const EquilibriumSupport r = equilibrium_support(s);
  std::vector<std::pair<std::string, std::string>> edges;
  for (const SupportEdge& e : r.graph.edges())
    edges.emplace_back(r.graph.name(e.from), r.graph.name(e.to));
  const std::vector<std::pair<std::string, std::string>> truth{
      {"table", "cyl_2"}, {"table", "box_6"}, {"cyl_2", "box_8"}, {"box_6", "box_8"}};
  EXPECT_EQ(edges, truth);
  const int b6 = r.graph.find("box_6"), c2 = r.graph.find("cyl_2");
  for (const ContactPatch& p : r.patches)
    EXPECT_FALSE((p.a == b6 && p.b == c2) || (p.a == c2 && p.b == b6));
  EquilibriumSupportParams wide;
  wide.patches.margin = 0.01;
  EXPECT_TRUE(equilibrium_support(s, wide).graph.has_edge(b6, c2));
}

// box_9 leans on box_1 and box_6 and cannot rest at friction 0.3, and at 0.9 it stays without
// either: no edge to it at all, and the closed loop lifted box_6 plainly and dropped it. It is
// seen at rest, so the friction is at least what holds it (0.5 on the ladder from 0.3 to 0.9):
// the cases start there, where it falls without either, and both edges are uncertain; 0.3 is
// ruled out by what is seen.
TEST(EquilibriumSupport, WhatRestsOnlyAtAHigherFrictionIsTestedWhereItRests) {
  const Scene s =
      load_scene(pileplan::test::source_path("tests/data/scenes/rests_at_higher_friction.json"));
  const EquilibriumSupport r = equilibrium_support(s);
  const int b1 = r.graph.find("box_1"), b6 = r.graph.find("box_6"), b9 = r.graph.find("box_9");
  EXPECT_TRUE(r.unstable.empty());  // at the lowest friction it can rest at, nominal masses
  for (const EquilibriumCase& c : r.cases) EXPECT_GE(c.friction, 0.5 - 1e-9);
  for (int x : {b1, b6}) {
    const auto e = r.graph.edge(x, b9);
    ASSERT_TRUE(e) << r.graph.name(x);
    EXPECT_EQ(e->label, SupportLabel::kUncertain);
    EXPECT_NE(e->reason.find("at friction 0.5, nominal masses"), std::string::npos) << e->reason;
    EXPECT_NE(e->reason.find("stays at friction 0.9"), std::string::npos) << e->reason;
  }
  int at_rest_friction = 0;
  for (const EquilibriumCase& c : r.cases) at_rest_friction += std::abs(c.friction - 0.5) < 1e-9;
  // The three mass cases and the four tilted ones: gravity leans at the friction the pile is
  // seen to rest at too.
  EXPECT_EQ(at_rest_friction, 7);
  for (const EquilibriumCase& c : r.cases) {
    if (!c.tilt.empty()) {
      EXPECT_NEAR(c.friction, 0.5, 1e-9) << c.tilt;
    }
  }
  EquilibriumSupportParams off;
  off.rest_friction_steps = 0;
  const EquilibriumSupport without = equilibrium_support(s, off);
  EXPECT_FALSE(without.graph.has_edge(b6, b9));
  EXPECT_FALSE(without.graph.has_edge(b1, b9));
  off.rest_friction_steps = -1;
  try {
    equilibrium_support(s, off);
    ADD_FAILURE() << "a negative step count was taken";
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().field, "rest_friction_steps");
  }
}

// A puck tilted 48° from upright stands on its rim and leans on a box (three objects of a
// dropped pile); taken for a cylinder lying on its side, it had a line to rest on and needed no
// box. Removal truth: box -> puck.
TEST(EquilibriumSupport, APuckOnItsRimLeansOnTheBoxBesideIt) {
  const Scene s =
      load_scene(pileplan::test::source_path("tests/data/scenes/puck_on_rim_against_box.json"));
  const EquilibriumSupport r = equilibrium_support(s);
  const int table = r.graph.find("table"), box = r.graph.find("box"), puck = r.graph.find("puck");
  EXPECT_TRUE(r.graph.has_edge(box, puck));
  EXPECT_FALSE(r.graph.has_edge(table, puck));
  EXPECT_TRUE(r.graph.has_edge(table, box));
  EquilibriumSupportParams as_line;
  as_line.patches.side_line_deg = 45;  // a side contact up to 45°: what it was
  const EquilibriumSupport line = equilibrium_support(s, as_line);
  EXPECT_FALSE(line.graph.has_edge(box, puck));
  as_line.patches.side_line_deg = 0;
  try {
    equilibrium_support(s, as_line);
    ADD_FAILURE() << "a side-line angle of 0 was taken";
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().field, "side_line_deg");
  }
}

// A big ball rests on a level table (rolling resistance holds it), but not when gravity leans
// 2°: its weight then acts 3.5 mm beside the contact, more than the 2 mm rolling resistance. A
// box on its face rests either way.
TEST(EquilibriumLp, TiltedGravityFindsWhatRestsOnlyJust) {
  Scene s;
  s.objects = {table(), ball("ball", 0.1, {0, 0, kTop + 0.1}),
               box("box", {0.1, 0.1, 0.1}, {0.4, 0, kTop + 0.05})};
  const auto patches = find_contact_patches(s);
  const double t = std::sin(2 * std::numbers::pi / 180);
  EquilibriumParams p;
  p.friction = 0.3;
  std::vector<double> m;
  for (const auto& o : s.objects) m.push_back(o.mass_or(500));
  EquilibriumLp lp(s, patches, std::vector<std::vector<double>>(3, m), p,
                   {Eigen::Vector2d::Zero(), Eigen::Vector2d(t, 0), Eigen::Vector2d(0, -t)});
  const std::vector<EquilibriumProblem::Role> roles{EquilibriumProblem::Role::kFixed,
                                                    EquilibriumProblem::Role::kSolved,
                                                    EquilibriumProblem::Role::kSolved};
  const auto r = lp.solve(roles, std::vector<int>{0, 1, 2});
  EXPECT_TRUE(r[0].cannot_rest.empty());
  EXPECT_EQ(r[1].cannot_rest, std::vector<int>{1});
  EXPECT_EQ(r[2].cannot_rest, std::vector<int>{1});
  EXPECT_THROW(EquilibriumLp(s, patches, std::vector<std::vector<double>>(2, m), p,
                             {Eigen::Vector2d::Zero()}),
               pileplan::Error);
}

// The ball leans on the box's side: level, it rests alone too, so the box does not support
// it; gravity leaning 2° towards the box rolls it away once the box is gone. The box's edge is
// uncertain, and says why.
TEST(EquilibriumSupport, WhatRestsOnlyJustWithoutXIsUncertainlySupportedByX) {
  Scene s;
  s.objects = {table(), box("box", {0.1, 0.1, 0.1}, {0, 0, kTop + 0.05}),
               ball("ball", 0.1, {0.15, 0, kTop + 0.1})};
  EquilibriumSupportParams level;
  level.tilt_deg = 0;
  EXPECT_FALSE(has(equilibrium_support(s, level).graph, "box", "ball"));
  const EquilibriumSupport r = equilibrium_support(s);  // 2° by default
  ASSERT_TRUE(has(r.graph, "box", "ball"));
  EXPECT_EQ(label(r.graph, "box", "ball"), SupportLabel::kUncertain);
  const auto e = r.graph.edge(r.graph.find("box"), r.graph.find("ball"));
  EXPECT_NE(e->reason.find("gravity tilted 2 deg towards -x"), std::string::npos) << e->reason;
  EXPECT_EQ(e->reason.find("towards +x"), std::string::npos) << e->reason;  // away from the box
  EXPECT_TRUE(r.unstable.empty());
}
