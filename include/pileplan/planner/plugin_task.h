// A planning task whose objects and initial facts come from a GroundingPlugin: the problem is
// generated from the plugin's answers and a goal, instantiated, and expanded with the safe
// bimanual variants of its operators.
#pragma once

#include <string>
#include <vector>

#include "pileplan/planner/grounding_plugin.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/safe_variants.h"
#include "pileplan/planner/task.h"

namespace pileplan::planner {

struct PluginTask {
  std::string problem_text;  // the generated PDDL problem
  Problem problem;
  GroundTask task;
  std::vector<FactId> uncertain;  // facts the plugin labelled uncertain
  SafeExpansion expansion;
};

// `goal` is a PDDL goal condition over the plugin's object names, e.g. "(away box_4)".
// Throws pileplan::Error for a goal that does not parse (naming `goal_source`) or objects and
// facts that do not fit the domain.
PluginTask build_plugin_task(const Domain& domain, GroundingPlugin& plugin, const std::string& goal,
                             const std::string& goal_source = "--goal");

// The same, with a PDDL problem file that adds objects (:objects), facts (:init) and goals
// (:goal, joined with `goal` by `and`; `goal` may be empty then). Syntax errors of the extra
// problem name its file, line and column. Instantiation stops at `limits` (LimitReached).
PluginTask build_plugin_task(const Domain& domain, GroundingPlugin& plugin, const std::string& goal,
                             const std::string& goal_source, const std::string& extra_problem_text,
                             const std::string& extra_problem_file,
                             const InstantiateLimits& limits = {});

}  // namespace pileplan::planner
