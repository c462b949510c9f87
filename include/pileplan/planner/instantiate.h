// Grounding of a lifted PDDL task into the propositional GroundTask that search reads.
#pragma once

#include <cstddef>

#include "pileplan/planner/pddl.h"
#include "pileplan/planner/task.h"

namespace pileplan::planner {

struct InstantiateStats {
  std::size_t reachable_bindings = 0;  // action bindings found relaxed-reachable
  std::size_t operators = 0;           // operators in the task (incl. auxiliary, after splits)
  std::size_t auxiliary_operators = 0;
  std::size_t facts = 0;
  std::size_t static_predicates = 0;  // predicates no action changes, evaluated away
  double seconds = 0.0;               // wall-clock time of instantiate()
};

// Builds the ground task. Static predicates and equality are evaluated away, quantifiers are
// expanded over the typed objects, disjunctive preconditions split an action into several
// operators with the same name and arguments, and a disjunctive goal becomes one auxiliary
// operator per disjunct that adds a fresh goal fact. Only operators reachable in the delete
// relaxation from the initial state are built. Deterministic: facts are ordered by predicate
// then arguments, operators by action then arguments. Throws pileplan::Error (e.g. an action
// cost that the problem's :init leaves undefined, or a condition too disjunctive to compile).
GroundTask instantiate(const Domain& d, const Problem& p, InstantiateStats* stats = nullptr);

}  // namespace pileplan::planner
