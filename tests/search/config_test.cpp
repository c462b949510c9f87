// Search configuration names.
#include <gtest/gtest.h>

#include "pileplan/error.h"
#include "pileplan/planner/planner.h"

namespace pileplan::planner {
namespace {

using Engine = SearchConfig::Engine;

TEST(SearchConfigNames, DefaultsPerEngine) {
  const SearchConfig g = parse_search_config("gbfs-ff");
  EXPECT_EQ(g.engine, Engine::kLazyGreedy);
  EXPECT_EQ(g.heuristic, "ff");
  EXPECT_TRUE(g.preferred);
  const SearchConfig w = parse_search_config("wastar-ff");
  EXPECT_EQ(w.engine, Engine::kWeightedAStar);
  EXPECT_EQ(w.weight, 2);
  EXPECT_EQ(parse_search_config("wastar-ff:w=5").weight, 5);
  const SearchConfig a = parse_search_config("astar-hmax");
  EXPECT_EQ(a.engine, Engine::kAStar);
  EXPECT_EQ(a.heuristic, "max");
  EXPECT_FALSE(a.preferred);
  const SearchConfig b = parse_search_config("blind");
  EXPECT_EQ(b.engine, Engine::kAStar);
  EXPECT_EQ(b.heuristic, "blind");
  EXPECT_EQ(parse_search_config("eager-gbfs-add").engine, Engine::kEagerGreedy);
  EXPECT_FALSE(parse_search_config("gbfs-ff:pref=false").preferred);
  EXPECT_EQ(parse_search_config("gbfs-ff:costs=normal,boost=0").costs, "normal");
  EXPECT_EQ(parse_search_config("gbfs-ff").costs, "one");  // greedy: guidance ignores costs
  EXPECT_EQ(parse_search_config("wastar-ff").costs, "normal");
  const SearchConfig multi = parse_search_config("gbfs-hff+goalcount");
  EXPECT_EQ(multi.heuristic, "ff+goalcount");
  EXPECT_TRUE(multi.preferred);
  EXPECT_EQ(parse_search_config(SearchOptions{}.search).heuristic, "ff+lmcount");  // lama
  // LAMA's first iteration: lazy greedy, FF and landmark count, preferred operators, unit costs.
  for (const char* name : {"lama", "lama-first", "gbfs-ff+lmcount"}) {
    const SearchConfig l = parse_search_config(name);
    EXPECT_EQ(l.engine, Engine::kLazyGreedy) << name;
    EXPECT_EQ(l.heuristic, "ff+lmcount") << name;
    EXPECT_TRUE(l.preferred) << name;
    EXPECT_EQ(l.costs, "one") << name;
  }
  EXPECT_TRUE(parse_search_config("gbfs-lmcount").preferred);  // its own preferred operators
  // Landmark generation: Zhu-Givan (the default) or RHW, in the canonical form too.
  EXPECT_EQ(parse_search_config("lama").landmarks, "zg");
  EXPECT_NE(parse_search_config("lama").canonical.find("landmarks=zg"), std::string::npos);
  const SearchConfig rhw = parse_search_config("lama:landmarks=rhw");
  EXPECT_EQ(rhw.landmarks, "rhw");
  EXPECT_NE(rhw.canonical.find("landmarks=rhw"), std::string::npos) << rhw.canonical;
  EXPECT_EQ(parse_search_config(rhw.canonical).landmarks, "rhw");
  EXPECT_EQ(parse_search_config("gbfs-lmcount:lm=zg").landmarks, "zg");
  EXPECT_EQ(parse_search_config("gbfs-ff").canonical.find("landmarks"), std::string::npos);
}

TEST(SearchConfigNames, CanonicalFormParsesToTheSameConfiguration) {
  for (const auto& name : search_config_examples()) {
    const SearchConfig c = parse_search_config(name);
    const SearchConfig d = parse_search_config(c.canonical);
    EXPECT_EQ(d.canonical, c.canonical) << name;
    EXPECT_EQ(d.engine, c.engine) << name;
    EXPECT_EQ(d.weight, c.weight) << name;
  }
}

TEST(SearchConfigNames, BadNamesAreRejected) {
  for (const char* bad :
       {"", "dfs-ff", "gbfs-foo", "astar-lmcut:w=2", "wastar-ff:w=0", "wastar-ff:w=x",
        "gbfs-ff:pref", "gbfs-ff:pref=maybe", "gbfs-ff:costs=free", "gbfs-ff:colour=red",
        "astar-lmcut+max", "gbfs-ff+", "gbfs-ff+nope", "astar-lmcount", "eager-gbfs-lmcount",
        "wastar-lmcount", "gbfs-ff:landmarks=rhw", "lama:landmarks=hm"})
    EXPECT_THROW(parse_search_config(bad), Error) << bad;
}

}  // namespace
}  // namespace pileplan::planner
