// Support analysis against the paper's constellations (Fig. 3, Fig. 4) and its strategies.
#include "pileplan/grounding/support_analysis.h"

#include <gtest/gtest.h>

#include "../common/random_pile.h"
#include "pileplan/error.h"
#include "pileplan/grounding/support_polygon.h"

using namespace pileplan;
using namespace pileplan::grounding;

namespace {

Object box(const std::string& id, Eigen::Vector3d extents, Eigen::Vector3d centre,
           bool is_static = false) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kBox;
  o.extents = extents;
  o.position = centre;
  o.is_static = is_static;
  return o;
}

Object table() {
  return box("table", {2, 2, 0.04}, {0, 0, -0.02}, true);
}

// A box of footprint [x0,x1]×[y0,y1] from z0 to z1.
Object slab(const std::string& id, double x0, double x1, double y0, double y1, double z0,
            double z1) {
  return box(id, {x1 - x0, y1 - y0, z1 - z0}, {(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2});
}

struct Labelled {
  std::string from, to;
  SupportLabel label;
  friend bool operator==(const Labelled&, const Labelled&) = default;
};

std::vector<Labelled> labelled_edges(const SupportGraph& g) {
  std::vector<Labelled> out;
  for (const auto& e : g.edges()) out.push_back({g.name(e.from), g.name(e.to), e.label});
  return out;
}

void PrintTo(const Labelled& l, std::ostream* os) {
  *os << l.from << "->" << l.to << "(" << to_string(l.label) << ")";
}

SupportParams strategy(SupportStrategy s, bool ud) {
  SupportParams p;
  p.strategy = s;
  p.uncertainty_detection = ud;
  return p;
}

// Fig. 3a: a stack, every object fully on the one below.
Scene fig3a() {
  return {{table(), slab("A", -0.1, 0.1, -0.1, 0.1, 0, 0.1),
           slab("B", -0.05, 0.05, -0.05, 0.05, 0.1, 0.15)},
          {},
          "",
          {}};
}

// Fig. 3b: A rests with a small part on C and carries B, which also lies on the tall D: B may
// hold A up from above.
Scene fig3b() {
  return {{table(), slab("C", -0.3, -0.15, -0.1, 0.1, 0, 0.1),
           slab("A", -0.2, 0.2, -0.1, 0.1, 0.1, 0.15), slab("D", 0.25, 0.35, -0.1, 0.1, 0, 0.15),
           slab("B", 0.1, 0.3, -0.05, 0.05, 0.15, 0.2)},
          {},
          "",
          {}};
}

// Fig. 3c: A and C side by side on the table (a vertical separating plane), B on A.
Scene fig3c() {
  return {{table(), slab("A", -0.1, 0, -0.1, 0.1, 0, 0.1), slab("C", 0, 0.1, -0.1, 0.1, 0, 0.1),
           slab("B", -0.09, -0.01, -0.05, 0.05, 0.1, 0.15)},
          {},
          "",
          {}};
}

// Fig. 4: A supports B and is supported by C and D, which hold only parts of its footprint.
// P_A = [-0.2,0.2]×[-0.1,0.1]; P_A∩P_C = [-0.2,-0.1]×[-0.1,0.1]; P_A∩P_D = [0.15,0.2]×[-0.01,0.01].
// Their convex hull has the vertices (-0.2,±0.1), (-0.1,±0.1), (0.2,±0.01): a 0.1 × 0.2 rectangle
// plus a trapezoid 0.3 long with parallel sides 0.2 and 0.02, area 0.02 + 0.033 = 0.053.
// r_s = 0.053 / 0.08 = 0.6625.
Scene fig4() {
  return {{table(), slab("C", -0.25, -0.1, -0.1, 0.1, 0, 0.1),
           slab("D", 0.15, 0.25, -0.01, 0.01, 0, 0.1), slab("A", -0.2, 0.2, -0.1, 0.1, 0.1, 0.15),
           slab("B", -0.05, 0.05, -0.05, 0.05, 0.15, 0.2)},
          {},
          "",
          {}};
}

}  // namespace

TEST(SupportAnalysis, Fig3aAllSupportIsCertain) {
  for (auto s : {SupportStrategy::kAlpha0, SupportStrategy::kAlphaNoSupport,
                 SupportStrategy::kAlphaSupport}) {
    const auto r = analyse_support(fig3a(), strategy(s, true));
    EXPECT_EQ(labelled_edges(r.graph),
              (std::vector<Labelled>{{"table", "A", SupportLabel::kCertain},
                                     {"A", "B", SupportLabel::kCertain}}))
        << to_string(s);
  }
}

TEST(SupportAnalysis, Fig3bUncertaintyDetectionAddsTopDownSupport) {
  const auto without = analyse_support(fig3b(), strategy(SupportStrategy::kAlphaNoSupport, false));
  EXPECT_EQ(labelled_edges(without.graph),
            (std::vector<Labelled>{{"table", "C", SupportLabel::kCertain},
                                   {"table", "D", SupportLabel::kCertain},
                                   {"C", "A", SupportLabel::kCertain},
                                   {"A", "B", SupportLabel::kCertain},
                                   {"D", "B", SupportLabel::kCertain}}));
  const auto with = analyse_support(fig3b(), strategy(SupportStrategy::kAlphaNoSupport, true));
  const auto e = with.graph.edge(with.graph.find("B"), with.graph.find("A"));
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->label, SupportLabel::kUncertain);
  ASSERT_TRUE(e->support_ratio.has_value());
  // A = [-0.2,0.2]: only [-0.2,-0.15] lies on C, r_s = 0.05 / 0.4.
  EXPECT_NEAR(*e->support_ratio, 0.125, 1e-9);
  EXPECT_EQ(with.graph.edges().size(), 6u);  // nothing else added: B is fully on A and D
}

TEST(SupportAnalysis, Fig3cNearVerticalPlaneGivesNoSupportUnderA10N) {
  const auto r = analyse_support(fig3c(), strategy(SupportStrategy::kAlphaNoSupport, true));
  const int a = r.graph.find("A"), c = r.graph.find("C");
  EXPECT_FALSE(r.graph.has_edge(a, c));
  EXPECT_FALSE(r.graph.has_edge(c, a));
  EXPECT_TRUE(r.graph.has_edge(a, r.graph.find("B")));
  // The A–C contact was found, and its plane is vertical.
  bool found = false;
  for (const auto& p : r.contacts)
    if ((p.a == a && p.b == c) || (p.a == c && p.b == a)) {
      found = true;
      EXPECT_LT(p.plane_angle_deg, 1.0);
    }
  EXPECT_TRUE(found);
}

TEST(SupportAnalysis, A10SAddsUnknownEdgesInBothDirections) {
  const auto r = analyse_support(fig3c(), strategy(SupportStrategy::kAlphaSupport, false));
  const int a = r.graph.find("A"), c = r.graph.find("C");
  ASSERT_TRUE(r.graph.has_edge(a, c));
  ASSERT_TRUE(r.graph.has_edge(c, a));
  EXPECT_EQ(r.graph.edge(a, c)->label, SupportLabel::kUnknown);
  EXPECT_EQ(r.graph.edge(c, a)->label, SupportLabel::kUnknown);
  // B touches C's side too (B spans x ∈ [-0.09, -0.01], 0.01 from C): unknown both ways as well.
  EXPECT_EQ(r.graph.edge(a, r.graph.find("B"))->label, SupportLabel::kCertain);
}

TEST(SupportAnalysis, A0TurnsAnAlmostVerticalPlaneIntoAnActRelation) {
  // B leans on A through a plane 5° from vertical: α0 decides who acts, α10N calls it unknown.
  Scene s{{table(), slab("A", -0.1, 0, -0.1, 0.1, 0, 0.2)}, {}, "", {}};
  Object b = box("B", {0.05, 0.2, 0.2}, {0, 0, 0});
  const double tilt = 5 * M_PI / 180;
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()));
  // Rest its lower-left edge on A's right face: centre to the right and up.
  b.position = {0.025 * std::cos(tilt) + 0.1 * std::sin(tilt) + 0.001, 0,
                0.1 * std::cos(tilt) + 0.05};
  s.objects.push_back(b);
  const auto a0 = analyse_support(s, strategy(SupportStrategy::kAlpha0, false));
  const auto a10 = analyse_support(s, strategy(SupportStrategy::kAlphaNoSupport, false));
  const int ia = a0.graph.find("A"), ib = a0.graph.find("B");
  EXPECT_TRUE(a0.graph.has_edge(ia, ib) || a0.graph.has_edge(ib, ia));
  EXPECT_FALSE(a10.graph.has_edge(ia, ib) || a10.graph.has_edge(ib, ia));
}

TEST(SupportPolygon, Fig4RatioMatchesTheHandComputation) {
  const Scene s = fig4();
  const auto& o = s.objects;
  EXPECT_NEAR(support_area_ratio(o[3], {&o[1], &o[2]}, 32), 0.053 / 0.08, 1e-9);
  EXPECT_NEAR(polygon_area(ground_projection(o[3], 32)), 0.08, 1e-12);
  // Through the analysis: C and D support A, A's r_s < 0.7, so B may support A.
  const auto r = analyse_support(s);
  const auto e = r.graph.edge(r.graph.find("B"), r.graph.find("A"));
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->label, SupportLabel::kUncertain);
  EXPECT_NEAR(*e->support_ratio, 0.6625, 1e-9);
  // With r_s,min below r_s nothing is added.
  SupportParams lenient;
  lenient.min_support_ratio = 0.6;
  EXPECT_FALSE(analyse_support(s, lenient).graph.has_edge(r.graph.find("B"), r.graph.find("A")));
}

TEST(SupportPolygon, RoundShapesArePolygonised) {
  Object c;
  c.shape = ShapeType::kCylinder;
  c.radius = 0.1;
  c.height = 0.3;
  const double n = 64;
  EXPECT_NEAR(polygon_area(ground_projection(c, 64)), 0.5 * n * 0.01 * std::sin(2 * M_PI / n),
              1e-12);
  // Lying along x: the projection is the 0.3 × 0.2 rectangle.
  c.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(polygon_area(ground_projection(c, 64)), 0.06, 1e-3);
  Object s;
  s.shape = ShapeType::kSphere;
  s.radius = 0.1;
  EXPECT_NEAR(polygon_area(ground_projection(s, 3)), 3 * std::sqrt(3) / 4 * 0.01, 1e-12);
}

TEST(SupportAnalysis, StaticSurfacesAreNeverFoundUncertain) {
  // The table holds only a corner of... nothing: it is static, so UD never asks who holds it up.
  const auto r = analyse_support(fig3a());
  for (const auto& e : r.graph.edges()) EXPECT_NE(r.graph.name(e.to), "table");
}

TEST(SupportAnalysis, ContactMarginDecidesWhetherAGapIsContact) {
  // A 15 mm gap: each shape is inflated by δc, so δc = 10 mm closes it and δc = 5 mm does not.
  Scene s{{table(), slab("A", -0.1, 0.1, -0.1, 0.1, 0.015, 0.1)}, {}, "", {}};
  SupportParams p;
  EXPECT_TRUE(analyse_support(s, p).graph.has_edge(0, 1));
  p.contact_margin = 0.005;
  EXPECT_FALSE(analyse_support(s, p).graph.has_edge(0, 1));
}

TEST(SupportAnalysis, BroadPhaseFindsExactlyTheAllPairsContacts) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Scene s = pileplan::test::random_pile(120, seed);
    SupportParams fast, slow;
    slow.use_broad_phase = false;
    const auto a = analyse_support(s, fast), b = analyse_support(s, slow);
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    ASSERT_GT(a.contacts.size(), 100u);
    for (std::size_t i = 0; i < a.contacts.size(); ++i) {
      EXPECT_EQ(a.contacts[i].a, b.contacts[i].a);
      EXPECT_EQ(a.contacts[i].b, b.contacts[i].b);
    }
    const auto ea = a.graph.edges(), eb = b.graph.edges();
    ASSERT_EQ(ea.size(), eb.size());
    for (std::size_t i = 0; i < ea.size(); ++i) {
      EXPECT_EQ(ea[i].from, eb[i].from);
      EXPECT_EQ(ea[i].to, eb[i].to);
    }
  }
}

TEST(SupportAnalysis, RejectsBadParameters) {
  SupportParams p;
  p.min_support_ratio = 1.5;
  EXPECT_THROW(analyse_support(fig3a(), p), Error);
  p = {};
  p.polygon_sides = 2;
  EXPECT_THROW(analyse_support(fig3a(), p), Error);
  p = {};
  p.contact_margin = -1;
  EXPECT_THROW(analyse_support(fig3a(), p), Error);
}

TEST(SupportAnalysis, BoardStandingOnItsEdgeIsSupportedByTheTable) {
  // A board leans at 20° on a static stand, its lower edge on the table; the table's centre is
  // far to the side, above the plane of the board's tilted bottom face.
  Object tab = box("table", {0.8, 1.2, 0.04}, {0.8, 0, 0.78}, true);
  Object stand = box("stand", {0.12, 0.2, 0.2}, {0.74, 0, 0.9}, true);
  Object board = box("board", {0.02, 0.12, 0.28}, {0.645692, 0, 0.934977});
  board.orientation = Eigen::Quaterniond(0.984808, 0, 0.173648, 0).normalized();
  const auto r = analyse_support(Scene{{tab, stand, board}, {}, "", {}});
  EXPECT_EQ(labelled_edges(r.graph),
            (std::vector<Labelled>{{"table", "board", SupportLabel::kCertain},
                                   {"stand", "board", SupportLabel::kCertain}}));
}

TEST(SupportAnalysis, NoEdgeEndsInAStaticObject) {
  // A static stand on a static table: neither can fall, so neither is supported.
  Scene s{{table(), box("stand", {0.1, 0.1, 0.1}, {0, 0, 0.05}, true),
           slab("A", -0.05, 0.05, -0.05, 0.05, 0.1, 0.15)},
          {},
          "",
          {}};
  for (auto st : {SupportStrategy::kAlpha0, SupportStrategy::kAlphaSupport}) {
    const auto r = analyse_support(s, strategy(st, true));
    EXPECT_EQ(labelled_edges(r.graph),
              (std::vector<Labelled>{{"stand", "A", SupportLabel::kCertain}}));
  }
}
