// The pile generator: N objects on the table, ids by shape, at rest as written, the same bytes
// from the same seed, the shape each hand-made kind promises.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "pileplan/error.h"
#include "pileplan/grounding/pile_generator.h"
#include "pileplan/grounding/removal_truth.h"

namespace {

using namespace pileplan::grounding;

Pile make(PileKind kind, int objects, std::uint64_t seed) {
  PileParams p;
  p.kind = kind;
  p.objects = objects;
  p.seed = seed;
  return generate_pile(p);
}

// Invariants every pile keeps: the table first, then N movable objects with ids box_1, cyl_2,
// sph_3, ... in order; the scene as its JSON reads back; at rest when rebuilt from it; on the
// table within reach of the robot.
void expect_invariants(const Pile& pile, int objects, std::uint64_t seed) {
  const Scene& s = pile.scene;
  ASSERT_EQ(static_cast<int>(s.objects.size()), objects + 1);
  EXPECT_EQ(s.objects[0].id, "table");
  EXPECT_TRUE(s.objects[0].is_static);
  const std::regex id("(box|cyl|sph)_([0-9]+)");
  for (int i = 1; i <= objects; ++i) {
    const Object& o = s.objects[std::size_t(i)];
    std::smatch m;
    ASSERT_TRUE(std::regex_match(o.id, m, id)) << o.id;
    EXPECT_EQ(std::stoi(m[2]), i);
    EXPECT_EQ(m[1], o.shape == ShapeType::kBox        ? "box"
                    : o.shape == ShapeType::kCylinder ? "cyl"
                                                      : "sph");
    EXPECT_FALSE(o.is_static);
    EXPECT_GT(o.position.z(), 0.8) << o.id;  // above the table's top
    EXPECT_LT(std::abs(o.position.x() - 0.6), 0.35) << o.id;
    EXPECT_LT(std::abs(o.position.y()), 0.4) << o.id;
  }
  const Scene read = parse_scene(pile.json, "p");  // what a reader gets is what was checked
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    EXPECT_EQ(read.objects[i].position, s.objects[i].position);
    EXPECT_EQ(read.objects[i].orientation.coeffs(), s.objects[i].orientation.coeffs());
  }
  EXPECT_FALSE(std::regex_search(pile.json, std::regex("[0-9]\\.[0-9]{8}")))
      << "sizes and poses are rounded";
  const RestCheck rest = check_rest(parse_scene(pile.json, "p"));
  EXPECT_TRUE(rest.at_rest) << s.objects[std::size_t(std::max(rest.object, 0))].id << " moved "
                            << rest.motion.distance << " m";
  EXPECT_TRUE(find_overlaps(s, 0.001).empty());
  EXPECT_GE(pile.attempts, 1);
  EXPECT_EQ(pile.seed, pile_retry_seed(seed, pile.attempts - 1));
}

std::set<std::pair<std::string, std::string>> truth_set(const Scene& s) {
  const auto t = removal_truth(s).truth.support;
  return {t.begin(), t.end()};
}

}  // namespace

TEST(PileGenerator, RandomPileKeepsTheInvariants) {
  const Pile pile = make(PileKind::kRandom, 6, 3);
  expect_invariants(pile, 6, 3);
  EXPECT_NE(pile.json.find("--seed 3"), std::string::npos) << "the description names the seed";
}

TEST(PileGenerator, SameSeedSameBytesOtherSeedOtherPile) {
  const Pile a = make(PileKind::kRandom, 5, 11), b = make(PileKind::kRandom, 5, 11);
  EXPECT_EQ(a.json, b.json);
  EXPECT_EQ(ground_truth_to_json(removal_truth(a.scene).truth),
            ground_truth_to_json(removal_truth(b.scene).truth));
  EXPECT_NE(make(PileKind::kRandom, 5, 12).json, a.json);
}

class HandShapedPile : public ::testing::TestWithParam<std::pair<PileKind, int>> {};

TEST_P(HandShapedPile, KeepsTheInvariants) {
  const auto [kind, n] = GetParam();
  expect_invariants(make(kind, n, 1), n, 1);
}

// Counts that make every kind repeat its motif and use its odd-one-out rules.
INSTANTIATE_TEST_SUITE_P(Kinds, HandShapedPile,
                         ::testing::Values(std::pair{PileKind::kStack, 8},
                                           std::pair{PileKind::kTower, 8},
                                           std::pair{PileKind::kLean, 5},
                                           std::pair{PileKind::kOverhang, 7},
                                           std::pair{PileKind::kTent, 5}),
                         [](const auto& info) { return std::string(to_string(info.param.first)); });

TEST(PileGenerator, TheTentsBoardsHoldEachOtherUp) {
  const Pile pile = make(PileKind::kTent, 2, 5);
  EXPECT_EQ(truth_set(pile.scene),
            (std::set<std::pair<std::string, std::string>>{
                {"table", "box_1"}, {"table", "box_2"}, {"box_1", "box_2"}, {"box_2", "box_1"}}));
}

TEST(PileGenerator, TheOverhangNeedsTheBoxOnTop) {
  // Fig. 3b's construction: box_3 (A) overhangs box_1 (C), box_4 (B) holds its end down.
  const auto t = truth_set(make(PileKind::kOverhang, 4, 2).scene);
  EXPECT_TRUE(t.count({"box_4", "box_3"}));
  EXPECT_TRUE(t.count({"box_3", "box_4"}));
  EXPECT_TRUE(t.count({"box_1", "box_3"}));
  EXPECT_TRUE(t.count({"box_2", "box_4"}));
}

TEST(PileGenerator, KindsAndCountsAreChecked) {
  EXPECT_EQ(pile_kind_from_string("tent"), PileKind::kTent);
  EXPECT_FALSE(pile_kind_from_string("heap"));
  for (PileKind k : {PileKind::kRandom, PileKind::kStack, PileKind::kTower, PileKind::kLean,
                     PileKind::kOverhang, PileKind::kTent})
    EXPECT_EQ(pile_kind_from_string(to_string(k)), k);
  PileParams p;
  p.kind = PileKind::kOverhang;
  p.objects = 3;
  EXPECT_THROW(generate_pile(p), pileplan::Error);
  p.kind = PileKind::kRandom;
  p.objects = 0;
  EXPECT_THROW(generate_pile(p), pileplan::Error);
}

TEST(PileGenerator, GivesUpAfterTheAttemptsNamingTheSeeds) {
  // A rest check nothing passes: 0.01 mm in 3 s.
  PileParams p;
  p.kind = PileKind::kTower;
  p.objects = 3;
  p.seed = 40;
  p.max_attempts = 2;
  p.rest.limits.distance = 1e-8;
  std::vector<std::string> log;
  try {
    generate_pile(p, [&](const std::string& line) { log.push_back(line); });
    FAIL() << "a pile passed an impossible rest check";
  } catch (const NoPileError& e) {
    EXPECT_NE(std::string(e.what()).find("from seed 40 and its 1 retry seeds"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(log.size(), 2u);
  EXPECT_NE(log[0].find("seed 40:"), std::string::npos) << log[0];
  const std::string retry = std::to_string(pile_retry_seed(40, 1));
  EXPECT_NE(log[0].find("trying seed " + retry), std::string::npos) << log[0];
  EXPECT_NE(log[1].find("seed " + retry + ":"), std::string::npos) << log[1];
}

// A run over seeds S, S + 1, ... (sim bench, the accuracy script) makes each pile once: the
// retries of one seed are none of the next seeds'.
TEST(PileGenerator, RetrySeedsAreNotTheNextPilesSeeds) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t s = 1000; s < 1200; ++s) {
    EXPECT_EQ(pile_retry_seed(s, 0), s);
    for (int k = 1; k < 50; ++k) {
      const std::uint64_t r = pile_retry_seed(s, k);
      EXPECT_TRUE(r < 1000 || r >= 1200) << s << " retry " << k << " is seed " << r;
      EXPECT_TRUE(seen.insert(r).second) << "retry seed " << r << " twice";
    }
  }
  EXPECT_EQ(pile_retry_seed(1000, 3), pile_retry_seed(1000, 3));  // reproducible
}
