// Grounding of a lifted PDDL task into the propositional GroundTask that search reads.
#pragma once

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/task.h"

namespace pileplan::planner {

struct InstantiateStats {
  std::size_t reachable_bindings = 0;  // action bindings found relaxed-reachable
  std::size_t operators = 0;           // operators in the task (incl. auxiliary, after splits)
  std::size_t auxiliary_operators = 0;
  std::size_t facts = 0;
  std::size_t static_predicates = 0;  // predicates no action changes, evaluated away
  double seconds = 0.0;               // wall-clock time of instantiate()
  // The largest estimate of stored bytes that InstantiateLimits::memory_limit_bytes was
  // compared with: a limit of at least this lets the same task through, a smaller one stops it.
  std::size_t estimated_bytes = 0;
};

// Bounds on one instantiate() call. The number of bindings and ground atoms can be exponential
// in the action arity, so a large task has to be stopped rather than left to run out of memory.
struct InstantiateLimits {
  // Wall-clock seconds from the start of the call; checked every few thousand steps of every
  // enumeration loop (bindings, joins, quantifiers, effects, normalisation).
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  // 0: none. Compared with a count of the bytes that instantiation stores (ground atoms,
  // bindings, indexes, operators, fact names), estimated from their sizes with allocator
  // overhead, not with the process's resident size: the same task and limit always stop at
  // the same point.
  std::size_t memory_limit_bytes = 0;
};

// Thrown by instantiate() when a limit of InstantiateLimits is reached (or an allocation
// failed: kMemoryLimit). Not a pileplan::Error: the input is valid, the task too large for the
// limits. status() is PlanStatus::kTimeLimit or kMemoryLimit.
class LimitReached : public std::runtime_error {
 public:
  LimitReached(PlanStatus status, const std::string& what)
      : std::runtime_error(what), status_(status) {}
  PlanStatus status() const noexcept { return status_; }

 private:
  PlanStatus status_;
};

// Builds the ground task. Static predicates and equality are evaluated away, quantifiers are
// expanded over the typed objects, disjunctive preconditions split an action into several
// operators with the same name and arguments, and a disjunctive goal becomes one auxiliary
// operator per disjunct that adds a fresh goal fact. Only operators reachable in the delete
// relaxation from the initial state are built. Deterministic: facts are ordered by predicate
// then arguments, operators by action then arguments. Throws pileplan::Error (e.g. an action
// cost that the problem's :init leaves undefined, or a condition too disjunctive to compile),
// and LimitReached when `limits` are reached.
GroundTask instantiate(const Domain& d, const Problem& p, InstantiateStats* stats = nullptr,
                       const InstantiateLimits& limits = {});

}  // namespace pileplan::planner
