#include "pileplan/planner/plugin_task.h"

#include <map>

#include "pileplan/error.h"
#include "pileplan/planner/instantiate.h"
#include "sexpr.h"

namespace pileplan::planner {

namespace {

std::string to_text(const detail::SExpr& e) {
  if (!e.is_list) return e.symbol;
  std::string s = "(";
  for (std::size_t i = 0; i < e.items.size(); ++i) s += (i ? " " : "") + to_text(e.items[i]);
  return s + ")";
}

// The sections of an extra problem file as text to splice into the generated problem.
struct Extra {
  std::string objects, init, goal;
};

Extra read_extra(const std::string& text, const std::string& file, const Domain& domain) {
  Extra x;
  if (file.empty()) return x;
  const auto top = detail::read_sexprs(text, file);
  auto bad = [&](TextPos at, const std::string& m) {
    throw Error(SourceLocation{file, at.line, at.column, ""}, m);
  };
  if (top.size() != 1 || !top[0].is_list || top[0].items.empty() ||
      top[0].items[0].symbol != "define")
    bad(top.empty() ? TextPos{1, 1} : top[0].pos, "expected '(define (problem NAME) ...)'");
  for (std::size_t i = 1; i < top[0].items.size(); ++i) {
    const auto& sec = top[0].items[i];
    if (!sec.is_list || sec.items.empty()) bad(sec.pos, "expected a section");
    const std::string& k = sec.items[0].symbol;
    if (k == "problem") continue;
    if (k == ":domain") {
      if (sec.items.size() != 2 || sec.items[1].symbol != domain.name)
        bad(sec.pos, "the problem is for another domain than '" + domain.name + "'");
      continue;
    }
    std::string body;
    for (std::size_t j = 1; j < sec.items.size(); ++j) body += " " + to_text(sec.items[j]);
    if (k == ":objects")
      x.objects += body;
    else if (k == ":init")
      x.init += body;
    else if (k == ":goal")
      x.goal += body;
    else
      bad(sec.items[0].pos, "a problem added to a scene may only have :objects, :init and :goal");
  }
  return x;
}

}  // namespace

PluginTask build_plugin_task(const Domain& domain, GroundingPlugin& plugin, const std::string& goal,
                             const std::string& goal_source) {
  return build_plugin_task(domain, plugin, goal, goal_source, "", "");
}

PluginTask build_plugin_task(const Domain& domain, GroundingPlugin& plugin, const std::string& goal,
                             const std::string& goal_source, const std::string& extra_problem_text,
                             const std::string& extra_problem_file,
                             const InstantiateLimits& limits) {
  PluginTask t;
  const Extra extra = read_extra(extra_problem_text, extra_problem_file, domain);
  std::string text = "(define (problem plugin-task) (:domain " + domain.name + ")\n(:objects";
  for (const auto& o : plugin.objects()) text += " " + o.name + " - " + o.type;
  text += extra.objects + ")\n(:init";
  std::vector<std::string> uncertain_names;
  for (const auto& f : plugin.initial_facts()) {
    std::string atom = "(" + f.predicate;
    for (const auto& a : f.args) atom += " " + a;
    atom += ")";
    // Uncertain atoms may hold: they are in the initial state, and expand_safe_variants decides
    // how operators that need them absent can still run.
    text += " " + atom;
    if (f.certainty == Certainty::kUncertain) uncertain_names.push_back(atom);
  }
  text += extra.init + ")\n";
  const int goal_line = 5;
  if (goal.empty() && extra.goal.empty())
    throw Error(SourceLocation{goal_source, 0, 0, ""}, "no goal given");
  // The goal stands alone on line 5, so that errors in it can be mapped back to --goal.
  if (extra.goal.empty())
    text += "(:goal\n" + goal + "\n)\n)\n";
  else
    text += "(:goal (and\n" + goal + "\n" + extra.goal + "))\n)\n";
  t.problem_text = text;
  const std::string source = extra_problem_file.empty()
                                 ? "(scene problem)"
                                 : "(scene problem with " + extra_problem_file + ")";
  try {
    t.problem = parse_problem(text, source, domain);
  } catch (const Error& e) {
    // Errors on the goal's line are the user's: name the goal's source and column.
    if (e.where().line == goal_line)
      throw Error(SourceLocation{goal_source, 1, e.where().column, ""}, e.message());
    throw;
  }
  t.task = instantiate(domain, t.problem, nullptr, limits);
  std::map<std::string, FactId> ids;
  for (FactId f = 0; f < t.task.fact_names.size(); ++f) ids.emplace(t.task.fact_names[f], f);
  for (const auto& n : uncertain_names)
    if (auto it = ids.find(n); it != ids.end()) t.uncertain.push_back(it->second);
  SafeExpansion plain;
  check_plain_steps(t.task, domain, t.problem, plugin, plain);
  t.expansion =
      expand_safe_variants(t.task, domain, t.problem, t.uncertain, plugin, plain.other_ways);
  t.expansion.unreachable = std::move(plain.unreachable);
  t.expansion.step_details = std::move(plain.step_details);
  t.expansion.other_ways = std::move(plain.other_ways);
  t.expansion.conditions.insert(t.expansion.conditions.begin(), plain.conditions.begin(),
                                plain.conditions.end());
  return t;
}

}  // namespace pileplan::planner
