// The ground planning task: what the PDDL front end produces and every search component reads.
// Propositional facts only; the lifted structure (types, quantifiers, disjunctions, static
// predicates) has been compiled away by the front end.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pileplan::planner {

using FactId = std::uint32_t;

// A condition or an effect on one fact: value == true means "holds" / "is added".
struct Literal {
  FactId fact = 0;
  bool value = true;
  friend bool operator==(const Literal&, const Literal&) = default;
};

// One (possibly conditional) effect. The conditions are evaluated in the state *before* the
// operator is applied (PDDL semantics). When an add and a delete of the same fact fire together,
// the add wins (delete-then-add, as in PDDL 2.1 and Fast Downward).
struct Effect {
  std::vector<Literal> conditions;  // empty: unconditional
  Literal literal;                  // value == true: add, false: delete
};

struct Operator {
  std::string name;                   // lower-case action name, e.g. "pick-up"
  std::vector<std::string> args;      // lower-case object names, in parameter order
  std::vector<Literal> precondition;  // a conjunction of literals
  std::vector<Effect> effects;
  std::int64_t cost = 1;  // 1 without :action-costs; otherwise the ground (increase total-cost)
  // Operators the front end adds for its own bookkeeping (e.g. a goal that is a disjunction)
  // do not appear in plans.
  bool auxiliary = false;

  // "(name arg1 arg2)", the IPC plan-line form.
  std::string ipc_string() const;
};

struct GroundTask {
  std::vector<std::string> fact_names;  // "(on a b)"; indexed by FactId
  std::vector<FactId> initial;          // facts true initially; all others false
  std::vector<Literal> goal;            // a conjunction of literals
  std::vector<Operator> operators;
  bool uses_action_costs = false;  // the problem has :metric minimize (total-cost)

  std::size_t num_facts() const { return fact_names.size(); }
};

}  // namespace pileplan::planner
