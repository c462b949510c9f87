// Normalisation of lifted conditions under a binding: negations pushed to the atoms,
// implications rewritten, quantifiers expanded over the typed objects, and the result put in
// disjunctive normal form over ground literals.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "pileplan/planner/pddl.h"
#include "pileplan/planner/task.h"

namespace pileplan::planner::detail {

// A conjunction of literals, sorted by fact then value, without duplicates.
using Conjunction = std::vector<Literal>;
// A disjunction of conjunctions, sorted, without duplicates. {} is false, {{}} is true.
using Dnf = std::vector<Conjunction>;

// What a ground atom becomes: decided (static facts, equality, unreachable facts) or a literal.
struct AtomValue {
  enum class Kind { False, True, Literal };
  Kind kind = Kind::False;
  Literal literal;
};

// Evaluates a ground atom occurring with the given polarity (`positive` = not negated).
using AtomEvaluator =
    std::function<AtomValue(int predicate, const std::vector<ObjectId>& args, bool positive)>;

class Budget;  // budget.h

// Disjunct limit; beyond it the condition is rejected (an Error at `where`).
inline constexpr std::size_t kMaxDisjuncts = 4096;

struct DnfContext {
  const Domain* domain = nullptr;
  const std::vector<std::vector<ObjectId>>* objects_of_type = nullptr;  // by TypeId
  const std::vector<TypedName>* slots = nullptr;  // the types of the binding's slots
  AtomEvaluator evaluate;
  std::string file;  // for the disjunct-limit error
  TextPos where;
  std::string what;          // e.g. "precondition of action 'stop'"
  Budget* budget = nullptr;  // ticked and checked while expanding; nullptr: unlimited
};

// `binding` maps slots to objects (-1 = unbound); quantifiers bind their slots temporarily.
Dnf to_dnf(const Condition& c, bool positive, std::vector<ObjectId>& binding,
           const DnfContext& ctx);

}  // namespace pileplan::planner::detail
