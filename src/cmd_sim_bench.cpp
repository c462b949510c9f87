// pileplan sim bench: random piles, each cleared by the closed loop under every strategy given,
// in forked workers (Ipopt's MUMPS is not thread-safe), summed up per strategy.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "cmd_sim.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/closed_loop.h"
#include "pileplan/grounding/fall_explanation.h"
#include "pileplan/grounding/pile_generator.h"
#include "pileplan/planner/pddl.h"
#include "worker_pool.h"

namespace pileplan::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct BenchOptions {
  int piles = 0;
  std::uint64_t seed = 1;
  std::string objects = "4-15";
  std::vector<std::string> strategies;
  int jobs = 0;  // 0: one per core
  std::string format = "text", domain = "domains/pile.pddl";
  RobotOptions robot;
  double time_limit = 60;            // seconds per run
  double search_time_limit = 10;     // seconds per search: an unsolvable pile is proved so slowly
  grounding::SupportParams support;  // every strategy's other parameters (margin, eq's cases)
  bool explain_falls = false;
};

struct Strategy {
  std::string name;
  grounding::SupportParams support;
};

// "a0", "a10n", "a10s", each optionally with "+ud" (uncertainty detection; off without it), and
// "eq" (static equilibrium).
Strategy parse_strategy(const std::string& s, const grounding::SupportParams& rest) {
  Strategy st{s, rest};
  std::string base = s;
  st.support.uncertainty_detection = false;
  if (const auto plus = s.find('+'); plus != std::string::npos) {
    if (s.substr(plus) != "+ud")
      throw Error(SourceLocation{"", 0, 0, "--strategy"},
                  "\"" + s + "\": expected NAME or NAME+ud");
    base = s.substr(0, plus);
    st.support.uncertainty_detection = true;
  }
  using grounding::SupportStrategy;
  static const std::map<std::string, SupportStrategy> names{
      {"a0", SupportStrategy::kAlpha0},
      {"a10n", SupportStrategy::kAlphaNoSupport},
      {"a10s", SupportStrategy::kAlphaSupport},
      {"eq", SupportStrategy::kEquilibrium}};
  const auto it = names.find(base);
  if (it == names.end())
    throw Error(
        SourceLocation{"", 0, 0, "--strategy"},
        "\"" + s + "\": the strategies are a0, a10n, a10s, each with or without +ud, and eq");
  st.support.strategy = it->second;
  return st;
}

std::pair<int, int> parse_objects(const std::string& s) {
  int lo = 0, hi = 0;
  char dash = 0;
  std::istringstream in(s);
  in >> lo;
  if (in.peek() == '-') {
    in >> dash >> hi;
  } else {
    hi = lo;
  }
  if (!in || !in.eof() || lo < 1 || hi < lo)
    throw Error(SourceLocation{"", 0, 0, "--objects"},
                "\"" + s + "\": expected N or LO-HI, 1 <= LO <= HI");
  return {lo, hi};
}

// The number of objects of pile `seed`: a fixed function of the seed (splitmix64).
int pile_objects(std::uint64_t seed, std::pair<int, int> range) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const auto span = static_cast<std::uint64_t>(range.second - range.first + 1);
  return range.first + static_cast<int>(z % span);
}

struct Totals {
  int piles = 0, cleared = 0, lifts = 0, safe_steps = 0, replans = 0, falls = 0;
  double seconds = 0;
  // (removal truth, planning graph) -> falls (--explain-falls)
  std::map<std::pair<std::string, std::string>, int> explained;
  int shifted = 0, toppled = 0, lost = 0;  // the unintended falls by size (fall_size)
};

void progress(int done, int n) {
  static const bool tty = ::isatty(2);
  const int width = 30, filled = n ? done * width / n : width;
  if (tty) {
    std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done << "/"
              << n << " piles" << (done == n ? "\n" : "") << std::flush;
  } else if (n && (done == n || done * 10 / n != (done - 1) * 10 / n)) {
    std::cerr << "pileplan sim bench: " << done << "/" << n << " piles\n";
  }
}

// The falls per (removal truth, planning graph), most first (ties in name order).
std::vector<std::pair<std::pair<std::string, std::string>, int>> explained(const Totals& t) {
  std::vector<std::pair<std::pair<std::string, std::string>, int>> v(t.explained.begin(),
                                                                     t.explained.end());
  std::stable_sort(v.begin(), v.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return v;
}

std::string table(const std::vector<Strategy>& strategies, const std::vector<Totals>& t,
                  const std::string& format, bool explain) {
  std::ostringstream out;
  if (format == "json") {
    nlohmann::ordered_json j;
    j["strategies"] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < strategies.size(); ++k) {
      auto& s = j["strategies"][strategies[k].name];
      s = {{"piles", t[k].piles},
           {"cleared", t[k].cleared},
           {"lifts", t[k].lifts},
           {"safe_steps", t[k].safe_steps},
           {"replans", t[k].replans},
           {"unintended_falls", t[k].falls},
           {"falls_by_size",
            {{"shifted", t[k].shifted}, {"toppled", t[k].toppled}, {"lost", t[k].lost}}},
           {"seconds", std::round(t[k].seconds * 100) / 100}};
      if (explain) {
        s["falls_explained"] = nlohmann::ordered_json::array();
        for (const auto& [key, n] : explained(t[k]))
          s["falls_explained"].push_back(
              {{"truth", key.first}, {"graph", key.second}, {"falls", n}});
      }
    }
    return j.dump(2) + "\n";
  }
  const std::vector<std::string> head{
      "strategy",   "piles",   "cleared",          "lifts",
      "safe steps", "replans", "unintended falls", "falls per 100 lifts",
      "seconds"};
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < strategies.size(); ++k) {
    std::ostringstream per100, secs;
    per100 << std::fixed << std::setprecision(2)
           << (t[k].lifts ? 100.0 * t[k].falls / t[k].lifts : 0.0);
    secs << std::fixed << std::setprecision(1) << t[k].seconds;
    rows.push_back({strategies[k].name, std::to_string(t[k].piles), std::to_string(t[k].cleared),
                    std::to_string(t[k].lifts), std::to_string(t[k].safe_steps),
                    std::to_string(t[k].replans), std::to_string(t[k].falls), per100.str(),
                    secs.str()});
  }
  std::ostringstream why_out;
  bool any_falls = false;
  for (const Totals& x : t) any_falls = any_falls || x.falls > 0;
  if (any_falls) {
    why_out << "\nunintended falls by size (shifted: < 30 deg and < 5 cm; toppled; lost: off the "
               "table):\n";
    for (std::size_t k = 0; k < strategies.size(); ++k)
      why_out << strategies[k].name << ": shifted " << t[k].shifted << " toppled " << t[k].toppled
              << " lost " << t[k].lost << "\n";
  }
  if (explain) {
    // Why each unintended fall happened: the removal truth of the scene before the step, and
    // what the planning graph said of acting object -> fallen one.
    why_out << "\nunintended falls by removal truth / planning graph:\n";
    for (std::size_t k = 0; k < strategies.size(); ++k) {
      why_out << strategies[k].name << ":";
      for (const auto& [key, n] : explained(t[k]))
        why_out << " " << key.first << "/" << key.second << " " << n;
      why_out << "\n";
    }
  }
  const std::string why = why_out.str();
  if (format == "markdown") {
    auto line = [&](const std::vector<std::string>& cells) {
      out << "|";
      for (const auto& c : cells) out << " " << c << " |";
      out << "\n";
    };
    line(head);
    out << "|";
    for (std::size_t c = 0; c < head.size(); ++c) out << (c ? "---:|" : "---|");
    out << "\n";
    for (const auto& r : rows) line(r);
    return out.str() + why;
  }
  std::vector<std::size_t> w(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) {
    w[c] = head[c].size();
    for (const auto& r : rows) w[c] = std::max(w[c], r[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c)
      out << (c ? "  " : "") << (c ? std::right : std::left) << std::setw(static_cast<int>(w[c]))
          << cells[c];
    out << "\n";
  };
  line(head);
  for (const auto& r : rows) line(r);
  return out.str() + why;
}

int run_bench(const BenchOptions& o) {
  std::vector<Strategy> strategies;
  for (const auto& s : o.strategies.empty()
                           ? std::vector<std::string>{"a0", "a10n", "a10n+ud", "a10s+ud"}
                           : o.strategies)
    strategies.push_back(parse_strategy(s, o.support));
  const auto range = parse_objects(o.objects);
  // Read once in the parent, so that bad input fails before any work; the children inherit.
  const planner::Domain domain = planner::load_domain(o.domain);
  const LoadedRobot robot = load_robot(o.robot);
  const int jobs =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
  // Generating the pile, then every strategy's run with its time limit, and some slack.
  const double deadline = 60 + static_cast<double>(strategies.size()) * (o.time_limit + 10);

  const auto job = [&](int i, const Emit& emit) {
    grounding::PileParams pp;
    pp.seed = o.seed + static_cast<std::uint64_t>(i);
    pp.objects = pile_objects(pp.seed, range);
    const grounding::Pile pile = grounding::generate_pile(pp);
    for (std::size_t k = 0; k < strategies.size(); ++k) {
      grounding::ClosedLoopOptions lo;
      lo.execution.support = strategies[k].support;
      apply_robot(robot, pile.scene, lo.planning);
      // The worker processes have the cores already.
      lo.planning.plugin.ik_threads = robot.ik_threads > 0 ? robot.ik_threads : jobs > 1 ? 1 : 0;
      lo.planning.clear = true;
      lo.time_limit_seconds = o.time_limit;
      lo.search.time_limit_seconds = o.search_time_limit;
      lo.explain_falls = o.explain_falls;
      const auto t0 = Clock::now();
      const auto r = grounding::run_closed_loop(domain, pile.scene, robot.model, robot.config, lo);
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      // Each unintended fall once: its size for the totals, and for the pile's line on stderr
      // the step that dropped it (how far, and with --explain-falls truth/graph).
      int sizes[3] = {0, 0, 0};  // FallSize order: shifted, toppled, lost
      std::ostringstream steps;
      for (std::size_t n = 0; n < r.steps.size(); ++n) {
        const grounding::LoopStep& ls = r.steps[n];
        for (const auto& e : ls.falls_explained)
          steps << "E " << k << " " << to_string(e.truth) << " " << to_string(e.graph) << "\n";
        std::ostringstream fell;
        for (const auto& m : ls.record.moved) {
          if (!m.unintended) continue;
          const grounding::FallSize size = grounding::fall_size(m.displacement, m.lost);
          ++sizes[static_cast<int>(size)];
          fell << " " << m.id << " " << to_string(size);
          for (const auto& e : ls.falls_explained)
            if (e.id == m.id)
              fell << " (" << to_string(e.truth) << "/" << to_string(e.graph) << ")";
        }
        if (fell.tellp() == 0) continue;
        steps << "F " << k << " step " << n + 1 << " (" << ls.record.step.action;
        for (const auto& a : ls.record.step.arguments) steps << " " << a;
        steps << "):" << fell.str() << "\n";
      }
      std::ostringstream line;
      line << k << " " << r.cleared << " " << r.lifts << " " << r.safe_steps << " " << r.replans
           << " " << r.unintended_falls << " " << sizes[0] << " " << sizes[1] << " " << sizes[2]
           << " " << s << " " << to_string(r.outcome) << "\n";
      if (r.outcome != grounding::LoopOutcome::kGoalReached) {
        // Why, on one line, for the pile's line on stderr.
        std::string why = r.message;
        std::replace(why.begin(), why.end(), '\n', ' ');
        line << "M " << k << " " << why << "\n";
      }
      line << steps.str();
      emit(line.str());
    }
  };
  const auto start = Clock::now();
  const auto results = run_in_children(o.piles, jobs, deadline, job, progress);

  std::vector<Totals> totals(strategies.size());
  for (int i = 0; i < o.piles; ++i) {
    const JobResult& jr = results[static_cast<std::size_t>(i)];
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(i);
    std::vector<bool> seen(strategies.size(), false);
    std::vector<std::string> falls_of(strategies.size());  // "step n (...): ids" per strategy
    std::vector<std::string> outcomes(strategies.size());
    std::vector<std::string> messages(strategies.size());  // why a run did not clear the pile
    std::istringstream lines(jr.output);
    std::string text;
    while (std::getline(lines, text)) {
      std::istringstream in(text);
      std::size_t k;
      int cleared, lifts, safe, replans, falls, shifted, toppled, lost;
      double secs;
      std::string outcome;
      if (text.rfind("M ", 0) == 0) {
        std::string m;
        if (in >> m >> k && k < strategies.size()) {
          std::getline(in, messages[k]);
          if (!messages[k].empty() && messages[k][0] == ' ') messages[k].erase(0, 1);
        }
        continue;
      }
      if (text.rfind("F ", 0) == 0) {
        std::string f;
        if (in >> f >> k && k < strategies.size()) {
          std::string rest;
          std::getline(in, rest);
          falls_of[k] += (falls_of[k].empty() ? "" : ";") + rest;
        }
        continue;
      }
      if (text.rfind("E ", 0) == 0) {
        std::string e, truth, graph;
        if (in >> e >> k >> truth >> graph && k < strategies.size())
          ++totals[k].explained[{truth, graph}];
        continue;
      }
      if (!(in >> k >> cleared >> lifts >> safe >> replans >> falls >> shifted >> toppled >> lost >>
            secs >> outcome))
        break;
      if (k >= strategies.size()) break;
      Totals& t = totals[k];
      ++t.piles;
      t.cleared += cleared;
      t.lifts += lifts;
      t.safe_steps += safe;
      t.replans += replans;
      t.falls += falls;
      t.shifted += shifted;
      t.toppled += toppled;
      t.lost += lost;
      t.seconds += secs;
      seen[k] = true;
      outcomes[k] = outcome;
    }
    // The piles worth a look: not cleared, or something fell that the plan did not move.
    for (std::size_t s = 0; s < strategies.size(); ++s)
      if (seen[s] && (outcomes[s] != "goal-reached" || !falls_of[s].empty()))
        std::cerr << "pileplan sim bench: pile " << i << " (seed " << seed << "), "
                  << strategies[s].name << ": " << outcomes[s]
                  << (messages[s].empty() ? "" : " (" + messages[s] + ")")
                  << (falls_of[s].empty() ? "" : "; unintended falls at") << falls_of[s] << "\n";
    if (!jr.finished && jr.output.empty() && !jr.killed) {
      // The pile itself could not be made (or the run failed before any result): not counted.
      std::cerr << "pileplan sim bench: pile " << i << " (seed " << seed
                << ") skipped: " << jr.error << "\n";
      continue;
    }
    for (std::size_t s = 0; s < strategies.size(); ++s) {
      if (seen[s]) continue;
      // Killed or failed before this strategy's result: a pile not cleared, its time spent.
      ++totals[s].piles;
      totals[s].seconds += jr.killed ? o.time_limit : 0;
      std::cerr << "pileplan sim bench: pile " << i << " (seed " << seed << "), "
                << strategies[s].name << ": " << (jr.error.empty() ? "no result" : jr.error)
                << "\n";
    }
  }
  std::cout << table(strategies, totals, o.format, o.explain_falls) << std::flush;
  std::cerr << "pileplan sim bench: " << o.piles << " piles in "
            << std::chrono::duration<double>(Clock::now() - start).count() << " s on " << jobs
            << " workers\n";
  return kExitOk;
}

}  // namespace

void register_sim_bench(CLI::App& sim, CommandTable& table) {
  auto o = std::make_shared<BenchOptions>();
  o->robot.robot = "examples/robots/armar3_upper_body.urdf";
  CLI::App* sub = sim.add_subcommand(
      "bench", "Random piles cleared by the closed loop per strategy: lifts, safe steps, falls");
  sub->add_option("--piles", o->piles, "how many piles")->required()->check(CLI::PositiveNumber);
  sub->add_option("--seed", o->seed, "pile i is made with seed S + i")->capture_default_str();
  sub->add_option("--objects", o->objects, "movable objects per pile: N or LO-HI")
      ->capture_default_str();
  sub->add_option("--strategy", o->strategies,
                  "a0, a10n, a10s, each with +ud for uncertainty detection, or eq; repeatable "
                  "(default: a0 a10n a10n+ud a10s+ud)");
  sub->add_option("--jobs", o->jobs, "worker processes (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--time-limit", o->time_limit, "seconds per closed-loop run")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--search-time-limit", o->search_time_limit,
                  "seconds per search of a run (a search that proves a pile unsolvable can "
                  "take minutes)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--domain", o->domain, "PDDL domain file")->capture_default_str();
  add_support_options(sub, o->support, false);  // the strategies come from --strategy
  sub->add_flag("--explain-falls", o->explain_falls,
                "count the unintended falls by what the removal truth of the scene before the "
                "step and the planning graph said (as sim run --explain-falls)");
  add_robot_options(sub, o->robot, true, nullptr, false);  // generated piles: robot frame
  sub->get_option("--robot")->capture_default_str();
  sub->add_option("--format", o->format, "table format")
      ->check(CLI::IsMember({"text", "markdown", "json"}))
      ->capture_default_str();
  table.add(sub, [o] { return run_bench(*o); });
}

}  // namespace pileplan::cli
