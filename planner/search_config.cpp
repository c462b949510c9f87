// Parsing of search configuration names such as "gbfs-ff", "wastar-ff:w=3", "astar-lmcut".
#include <map>

#include "pileplan/error.h"
#include "pileplan/planner/planner.h"

namespace pileplan::planner {

namespace {
using Engine = SearchConfig::Engine;

std::string heuristic_name(const std::string& h) {
  static const std::map<std::string, std::string> aliases = {{"ff", "ff"},
                                                             {"hff", "ff"},
                                                             {"add", "add"},
                                                             {"hadd", "add"},
                                                             {"max", "max"},
                                                             {"hmax", "max"},
                                                             {"lmcut", "lmcut"},
                                                             {"lm-cut", "lmcut"},
                                                             {"lmcount", "lmcount"},
                                                             {"lm-count", "lmcount"},
                                                             {"goalcount", "goalcount"},
                                                             {"blind", "blind"}};
  const auto it = aliases.find(h);
  return it == aliases.end() ? std::string() : it->second;
}

bool parse_bool(const std::string& key, const std::string& v) {
  if (v == "true" || v == "on" || v == "1") return true;
  if (v == "false" || v == "off" || v == "0") return false;
  throw Error("search option " + key + ": expected true or false, got '" + v + "'");
}

int parse_int(const std::string& key, const std::string& v, int min) {
  std::size_t used = 0;
  int x = 0;
  try {
    x = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty() || x < min)
    throw Error("search option " + key + ": expected an integer >= " + std::to_string(min) +
                ", got '" + v + "'");
  return x;
}
}  // namespace

SearchConfig parse_search_config(const std::string& text) {
  SearchConfig c;
  const std::size_t colon = text.find(':');
  std::string name = text.substr(0, colon);
  const std::string opts = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (name == "blind") name = "astar-blind";
  // LAMA's first iteration (Fast Downward's lama-first): lazy greedy search alternating FF and
  // landmark count, both with preferred operators, unit costs.
  if (name == "lama" || name == "lama-first") name = "gbfs-ff+lmcount";
  static const std::vector<std::pair<std::string, Engine>> engines = {
      {"lazy-gbfs-", Engine::kLazyGreedy},
      {"eager-gbfs-", Engine::kEagerGreedy},
      {"gbfs-", Engine::kLazyGreedy},
      {"wastar-", Engine::kWeightedAStar},
      {"astar-", Engine::kAStar}};
  bool matched = false;
  for (const auto& [prefix, engine] : engines) {
    if (name.rfind(prefix, 0) != 0) continue;
    c.engine = engine;
    // "H1+H2": several heuristics, alternated (lazy greedy search only).
    const std::string hs = name.substr(prefix.size());
    c.heuristic.clear();
    for (std::size_t pos = 0; pos <= hs.size();) {
      std::size_t end = hs.find('+', pos);
      if (end == std::string::npos) end = hs.size();
      const std::string h = heuristic_name(hs.substr(pos, end - pos));
      if (h.empty())
        throw Error("search '" + text + "': unknown heuristic '" + hs.substr(pos, end - pos) +
                    "' (ff, add, max, lmcut, lmcount, goalcount, blind)");
      c.heuristic += (c.heuristic.empty() ? "" : "+") + h;
      pos = end + 1;
    }
    if (c.heuristic.find('+') != std::string::npos && engine != Engine::kLazyGreedy)
      throw Error("search '" + text + "': only gbfs (lazy greedy) combines several heuristics");
    if (c.heuristic.find("lmcount") != std::string::npos && engine != Engine::kLazyGreedy)
      throw Error("search '" + text +
                  "': lmcount depends on the path to a state; only gbfs (lazy greedy) uses it");
    matched = true;
    break;
  }
  if (!matched)
    throw Error("unknown search '" + text +
                "' (expected gbfs-H, eager-gbfs-H, wastar-H, astar-H or blind)");
  if (c.engine == Engine::kWeightedAStar) c.weight = 2;
  if (c.engine == Engine::kEagerGreedy) c.reopen = false;
  c.preferred = (c.heuristic.find("ff") != std::string::npos ||
                 c.heuristic.find("lmcount") != std::string::npos) &&
                c.engine != Engine::kAStar;
  // Greedy search ignores costs for guidance by default, as LAMA's first iteration does: on
  // tasks with costs, cost-aware FF misleads it far more often than it helps.
  if (c.engine == Engine::kLazyGreedy || c.engine == Engine::kEagerGreedy) c.costs = "one";

  std::size_t pos = 0;
  while (pos < opts.size()) {
    std::size_t end = opts.find(',', pos);
    if (end == std::string::npos) end = opts.size();
    const std::string kv = opts.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos) throw Error("search option '" + kv + "': expected key=value");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    if (key == "w" || key == "weight") {
      if (c.engine != Engine::kWeightedAStar)
        throw Error("search option w: only weighted A* (wastar-H) has a weight");
      c.weight = parse_int(key, value, 1);
    } else if (key == "pref" || key == "preferred") {
      c.preferred = parse_bool(key, value);
    } else if (key == "boost") {
      c.boost = parse_int(key, value, 0);
    } else if (key == "reopen") {
      c.reopen = parse_bool(key, value);
    } else if (key == "costs" || key == "cost_type") {
      if (value != "normal" && value != "one" && value != "plusone")
        throw Error("search option costs: expected normal, one or plusone, got '" + value + "'");
      c.costs = value;
    } else if (key == "landmarks" || key == "lm") {
      if (c.heuristic.find("lmcount") == std::string::npos)
        throw Error("search option landmarks: only lmcount (and lama) has landmarks");
      if (value != "zg" && value != "rhw")
        throw Error("search option landmarks: expected zg or rhw, got '" + value + "'");
      c.landmarks = value;
    } else {
      throw Error("unknown search option '" + key + "' (w, pref, costs, boost, reopen, landmarks)");
    }
  }
  static const std::map<Engine, std::string> engine_names = {{Engine::kLazyGreedy, "gbfs"},
                                                             {Engine::kEagerGreedy, "eager-gbfs"},
                                                             {Engine::kWeightedAStar, "wastar"},
                                                             {Engine::kAStar, "astar"}};
  c.canonical = engine_names.at(c.engine) + "-" + c.heuristic + ":";
  if (c.engine == Engine::kWeightedAStar) c.canonical += "w=" + std::to_string(c.weight) + ",";
  c.canonical += std::string("pref=") + (c.preferred ? "true" : "false") + ",costs=" + c.costs;
  if (c.engine != Engine::kLazyGreedy)
    c.canonical += std::string(",reopen=") + (c.reopen ? "true" : "false");
  if (c.preferred) c.canonical += ",boost=" + std::to_string(c.boost);
  if (c.heuristic.find("lmcount") != std::string::npos) c.canonical += ",landmarks=" + c.landmarks;
  return c;
}

std::vector<std::string> search_config_examples() {
  return {"gbfs-ff+goalcount", "lama",        "gbfs-ff",    "eager-gbfs-ff", "wastar-ff:w=2",
          "gbfs-add",          "astar-lmcut", "astar-hmax", "blind"};
}

}  // namespace pileplan::planner
