#include "pileplan/planner/plugin_task.h"

#include <map>

#include "pileplan/error.h"
#include "pileplan/planner/instantiate.h"

namespace pileplan::planner {

PluginTask build_plugin_task(const Domain& domain, GroundingPlugin& plugin, const std::string& goal,
                             const std::string& goal_source) {
  PluginTask t;
  std::string text = "(define (problem plugin-task) (:domain " + domain.name + ")\n(:objects";
  for (const auto& o : plugin.objects()) text += " " + o.name + " - " + o.type;
  text += ")\n(:init";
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
  text += ")\n";
  const int goal_line = 5;  // the goal stands alone on this line of the generated text
  text += "(:goal\n" + goal + "\n))\n";
  t.problem_text = text;
  try {
    t.problem = parse_problem(text, "(plugin problem)", domain);
  } catch (const Error& e) {
    // Errors on the goal's line are the user's: name the goal's source and column.
    if (e.where().line == goal_line)
      throw Error(SourceLocation{goal_source, 1, e.where().column, ""}, e.message());
    throw;
  }
  t.task = instantiate(domain, t.problem);
  std::map<std::string, FactId> ids;
  for (FactId f = 0; f < t.task.fact_names.size(); ++f) ids.emplace(t.task.fact_names[f], f);
  for (const auto& n : uncertain_names)
    if (auto it = ids.find(n); it != ids.end()) t.uncertain.push_back(it->second);
  t.expansion = expand_safe_variants(t.task, domain, t.problem, t.uncertain, plugin);
  return t;
}

}  // namespace pileplan::planner
