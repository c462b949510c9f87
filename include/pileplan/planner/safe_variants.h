// The generic safe bimanual expansion (DESIGN.md, "The planner's semantics for uncertain facts").
//
// A domain declares `(:uncertain (supp ?x ?y) :at-risk ?y :free-hand free)`. Uncertain atoms
// are in the initial state (they may hold), so an operator with the precondition
// `(not (supp X Y))` cannot run as it is while the atom is uncertain. For every such operator,
// every uncertain atom of that form it needs absent, and every other hand H, the expansion adds
// a *safe variant* when the plugin finds it feasible: the same action, with `(not (supp X Y))`
// replaced by `(supp X Y)` and `(free H)`, and with the pessimistic outcome added to its effects:
// Y now rests in the securing hand — `(supp H Y)`, `(not (free H))`, `(not (supp X Y))`. Only one
// atom is secured per step: another uncertain atom the operator needs absent stays a
// precondition of the variant, which then cannot run.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pileplan/planner/grounding_plugin.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/task.h"

namespace pileplan::planner {

struct SafeVariant {
  std::size_t op = 0;        // the variant in GroundTask::operators
  std::size_t original = 0;  // the operator it was made from
  FactId uncertain = 0;      // the atom that is secured against
  std::string acting_hand, securing_hand, supporter, secured;
  std::string details;  // the plugin's annotation
};

struct SafeExpansion {
  std::vector<SafeVariant> variants;  // sorted by `op`
  // Candidates the plugin found infeasible, with its reason (for "why is there no plan").
  std::vector<std::pair<SafeStepQuery, std::string>> rejected;
  std::size_t candidates = 0;
  // Plain steps the plugin found infeasible (left out of the task), with its reason; and the
  // plugin's annotation of the plain steps it kept, by operator (each way of a step is an
  // operator of its own, StepAnnotation::alternatives).
  std::vector<std::pair<StepQuery, std::string>> unreachable;
  std::map<std::size_t, std::string> step_details;
  // Operators that are another way of taking the plain step before them (sorted).
  std::vector<std::size_t> other_ways;
  // Steps kept on a condition the plugin added (StepAnnotation::needs), for people: "(lift a
  // b right) needs (away c): <the plugin's reason>"; says why a task may have no plan.
  std::vector<std::string> conditions;

  const SafeVariant* find(std::size_t op) const;
};

// Asks the plugin about every operator with a hand argument (a problem object of the
// free-hand predicate's type) and removes those it finds infeasible; their queries and reasons
// go to `out.unreachable`, the kept ones' annotations to `out.step_details`. A step the plugin
// can take in more than one way becomes one operator per way, its first way's in its place and
// the others right after it (`out.other_ways`). Run before expand_safe_variants (which adds to
// the operators). Does nothing without (:uncertain ...).
void check_plain_steps(GroundTask& task, const Domain& domain, const Problem& problem,
                       GroundingPlugin& plugin, SafeExpansion& out);

// Adds the safe variants of `task`'s operators. `uncertain` are the facts the plugin labelled
// uncertain (they must be in the initial state). Does nothing when the domain has no
// (:uncertain ...) declaration. Throws pileplan::Error when it has one but an uncertain fact is
// not of the declared predicate. `other_ways` (check_plain_steps' out.other_ways) are not
// expanded: the safe variants of their step's first way stand for them, as a plain step's
// conditions and a safe variant's are the plugin's answers to two different questions.
SafeExpansion expand_safe_variants(GroundTask& task, const Domain& domain, const Problem& problem,
                                   const std::vector<FactId>& uncertain, GroundingPlugin& plugin,
                                   const std::vector<std::size_t>& other_ways = {});

}  // namespace pileplan::planner
