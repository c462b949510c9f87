// The lifted PDDL task: what the parser produces and the instantiator and validator read.
// Names are lower-case. Every reference is resolved by the parser: predicates, types, constants
// and variables are indices, so that later stages never look names up and never meet an
// undeclared name.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pileplan::planner {

// Index into Domain::types; type 0 is always "object", the root.
using TypeId = int;
// Index into Problem::objects. The domain's constants come first, in declaration order, so
// a constant's index in Domain::constants is also its object index in every problem.
using ObjectId = int;

// A line/column in the file the construct was read from (1-based).
struct TextPos {
  int line = 0;
  int column = 0;
};

struct TypeDecl {
  std::string name;
  TypeId parent = -1;  // -1 only for "object"
};

struct TypedName {
  std::string name;  // "?x" for variables, "a" for objects
  TypeId type = 0;
  TextPos pos;
};

struct PredicateDecl {
  std::string name;
  std::vector<TypedName> params;
};

struct FunctionDecl {
  std::string name;  // "total-cost" or a numeric fluent used in action costs
  std::vector<TypedName> params;
};

// An argument of an atom: a variable (a slot of the enclosing action or goal) or an object.
struct Term {
  enum class Kind { Variable, Object };
  Kind kind = Kind::Object;
  int index = 0;     // Variable: slot; Object: ObjectId (a domain constant inside a domain)
  std::string name;  // as written, for messages: "?x" or "a"
};

struct Atom {
  int predicate = 0;  // index into Domain::predicates
  std::vector<Term> args;
  TextPos pos;
};

// A goal description (precondition, effect condition, goal).
struct Condition {
  enum class Kind { True, Atom, Equals, Not, And, Or, Imply, Exists, Forall };
  Kind kind = Kind::True;
  Atom atom;                        // Atom; Equals uses atom.args (two terms)
  std::vector<Condition> children;  // Not: 1, Imply: 2 (antecedent, consequent), And/Or: any,
                                    // Exists/Forall: 1 (the body)
  std::vector<int> variables;       // Exists/Forall: the slots they bind
  TextPos pos;
};

// One primitive effect with the quantifiers and the condition around it, flattened:
// (forall (vars) (when cond (not atom))) is {variables, cond, atom, add = false}.
struct LiftedEffect {
  std::vector<int> variables;  // forall slots, outermost first; empty: none
  Condition condition;         // Kind::True: unconditional
  Atom atom;
  bool add = true;
  TextPos pos;
};

// A summand of (increase (total-cost) X): a constant, or a numeric fluent whose ground value
// the problem's :init defines.
struct CostTerm {
  std::int64_t constant = 0;
  int function = -1;  // index into Domain::functions; -1: constant
  std::vector<Term> args;
  TextPos pos;
};

struct Action {
  std::string name;
  int num_parameters = 0;            // slots [0, num_parameters) are the parameters
  std::vector<TypedName> variables;  // every slot: parameters first, then quantified ones
  Condition precondition;            // Kind::True when absent
  std::vector<LiftedEffect> effects;
  std::vector<CostTerm> cost;  // summed; empty: cost 0 under the metric
  TextPos pos;
};

// pileplan's extension for uncertain facts (docs/pddl.md):
//   (:uncertain (supp ?x ?y) :at-risk ?y :free-hand free)
// Atoms of `predicate` may be uncertain; an operator that needs one absent may still run as its
// safe bimanual variant, in which a second, free hand (a unary `free_hand_predicate` holds of
// it) secures the argument at `at_risk_arg`, the object that might fall.
struct UncertaintyDecl {
  int predicate = -1;
  int at_risk_arg = -1;  // index into the predicate's parameters
  int free_hand_predicate = -1;
  TextPos pos;
};

struct Domain {
  std::string file;
  std::string name;
  std::vector<std::string> requirements;  // as written, e.g. ":strips"
  std::vector<TypeDecl> types;            // [0] = object
  std::vector<TypedName> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<FunctionDecl> functions;
  std::vector<Action> actions;
  bool has_action_costs = false;               // :action-costs required or total-cost declared
  std::optional<UncertaintyDecl> uncertainty;  // a plain PDDL domain has none

  int find_type(const std::string& name) const;       // -1 if absent
  int find_predicate(const std::string& name) const;  // -1 if absent
  int find_function(const std::string& name) const;   // -1 if absent
  int find_action(const std::string& name) const;     // -1 if absent
  bool is_subtype(TypeId t, TypeId ancestor) const;
};

// A ground atom of the initial state.
struct GroundAtom {
  int predicate = 0;
  std::vector<ObjectId> args;
  friend auto operator<=>(const GroundAtom&, const GroundAtom&) = default;
};

struct Problem {
  std::string file;
  std::string name;
  std::string domain_name;
  std::vector<TypedName> objects;  // domain constants first, then the problem's objects
  std::vector<GroundAtom> init;    // sorted, without duplicates
  // Ground values of numeric fluents from :init, keyed by function then arguments.
  std::map<std::pair<int, std::vector<ObjectId>>, std::int64_t> function_values;
  std::vector<TypedName> goal_variables;  // slots bound by quantifiers in the goal
  Condition goal;
  bool minimize_total_cost = false;  // :metric minimize (total-cost)
  // The '(' of the :init section (of the define when there is none), where messages about
  // missing initial values point.
  TextPos init_pos;

  int find_object(const std::string& name) const;  // -1 if absent
};

// Parses a domain file's text; `file` is used in error messages. Throws pileplan::Error.
Domain parse_domain(const std::string& text, const std::string& file);
// Parses a problem file's text against its domain. Throws pileplan::Error.
Problem parse_problem(const std::string& text, const std::string& file, const Domain& domain);

// Read and parse a file; an unreadable file is a pileplan::Error naming it.
Domain load_domain(const std::string& path);
Problem load_problem(const std::string& path, const Domain& domain);

// Reads a whole file (pileplan::Error naming it if it cannot be read).
std::string read_text_file(const std::string& path);

// "(on a b)" with object names; variables are printed as bound in `binding` (slot → object)
// when given, else by their own name.
std::string to_string(const Domain& d, const Problem* p, const Atom& a,
                      const std::vector<ObjectId>* binding = nullptr);
std::string to_string(const Domain& d, const Problem* p, const Condition& c,
                      const std::vector<ObjectId>* binding = nullptr);

}  // namespace pileplan::planner
