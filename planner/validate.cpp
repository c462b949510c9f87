// Plan validation on the lifted task: states are sets of ground atoms, conditions are
// evaluated recursively with quantifiers ranging over the typed objects. Nothing here uses the
// instantiator, so that the two can check each other.
#include "pileplan/planner/validate.h"

#include <map>
#include <set>

#include "pileplan/error.h"
#include "sexpr.h"

namespace pileplan::planner {

std::vector<PlanStep> parse_plan(const std::string& text, const std::string& file) {
  std::vector<PlanStep> plan;
  for (const detail::SExpr& e : detail::read_sexprs(text, file)) {
    auto fail = [&](TextPos at, const std::string& msg) {
      throw Error(SourceLocation{file, at.line, at.column, ""}, msg);
    };
    if (!e.is_list)
      fail(e.pos, "expected a plan step '(action arg ...)', found '" + e.symbol + "'");
    if (e.items.empty()) fail(e.pos, "empty plan step '()'");
    PlanStep step;
    step.line = e.pos.line;
    step.column = e.pos.column;
    for (std::size_t i = 0; i < e.items.size(); ++i) {
      const detail::SExpr& it = e.items[i];
      if (it.is_list) fail(it.pos, "nested parentheses in a plan step");
      if (i == 0)
        step.action = it.symbol;
      else
        step.args.push_back(it.symbol);
    }
    plan.push_back(std::move(step));
  }
  return plan;
}

namespace {

using State = std::set<std::vector<int>>;  // (predicate, args...)

class Validator {
 public:
  Validator(const Domain& d, const Problem& p) : d_(d), p_(p) {
    for (std::size_t i = 0; i < p.objects.size(); ++i)
      objects_.emplace(p.objects[i].name, static_cast<ObjectId>(i));
    for (std::size_t i = 0; i < d.actions.size(); ++i)
      actions_.emplace(d.actions[i].name, static_cast<int>(i));
    objects_of_type_.assign(d.types.size(), {});
    for (ObjectId o = 0; o < static_cast<ObjectId>(p.objects.size()); ++o)
      for (TypeId t = p.objects[o].type; t >= 0; t = d.types[t].parent)
        objects_of_type_[t].push_back(o);
    for (const GroundAtom& g : p.init) state_.insert(key(g.predicate, g.args));
  }

  ValidationResult run(const std::vector<PlanStep>& plan) {
    ValidationResult r;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      std::string why;
      std::int64_t cost = 0;
      if (!apply(plan[i], &why, &cost)) {
        r.failed_step = static_cast<int>(i) + 1;
        r.message = "step " + std::to_string(i + 1) + " " + step_string(plan[i]) + ": " + why;
        return r;
      }
      r.cost += cost;
    }
    slots_ = &p_.goal_variables;
    std::vector<ObjectId> b(p_.goal_variables.size(), -1);
    if (!holds(p_.goal, b)) {
      r.message = "goal " + explain(p_.goal, b) + " is false after the last step";
      return r;
    }
    r.valid = true;
    return r;
  }

 private:
  static std::string step_string(const PlanStep& s) {
    std::string out = "(" + s.action;
    for (const std::string& a : s.args) out += " " + a;
    return out + ")";
  }

  static std::vector<int> key(int pred, const std::vector<ObjectId>& args) {
    std::vector<int> k{pred};
    k.insert(k.end(), args.begin(), args.end());
    return k;
  }

  static ObjectId value(const Term& t, const std::vector<ObjectId>& b) {
    return t.kind == Term::Kind::Variable ? b[t.index] : t.index;
  }

  std::vector<int> atom_key(const Atom& a, const std::vector<ObjectId>& b) const {
    std::vector<int> k{a.predicate};
    for (const Term& t : a.args) k.push_back(value(t, b));
    return k;
  }

  bool holds(const Condition& c, std::vector<ObjectId>& b) const {
    using K = Condition::Kind;
    switch (c.kind) {
      case K::True:
        return true;
      case K::Atom:
        return state_.count(atom_key(c.atom, b)) > 0;
      case K::Equals:
        return value(c.atom.args[0], b) == value(c.atom.args[1], b);
      case K::Not:
        return !holds(c.children[0], b);
      case K::And:
        for (const Condition& ch : c.children)
          if (!holds(ch, b)) return false;
        return true;
      case K::Or:
        for (const Condition& ch : c.children)
          if (holds(ch, b)) return true;
        return false;
      case K::Imply:
        return !holds(c.children[0], b) || holds(c.children[1], b);
      case K::Exists:
      case K::Forall: {
        const bool all = c.kind == K::Forall;
        const bool r = quantified(c, 0, b, all);
        for (int s : c.variables) b[s] = -1;
        return r;
      }
    }
    return false;
  }

  bool quantified(const Condition& c, std::size_t k, std::vector<ObjectId>& b, bool all) const {
    if (k == c.variables.size()) return holds(c.children[0], b);
    const int slot = c.variables[k];
    for (ObjectId o : objects_of_type_[(*slots_)[slot].type]) {
      b[slot] = o;
      if (quantified(c, k + 1, b, all) != all) return !all;
    }
    return all;
  }

  // The smallest false part of a false condition, printed ground: the first false conjunct,
  // descending through conjunctions and through universal quantifiers (at the first
  // counterexample).
  std::string explain(const Condition& c, std::vector<ObjectId>& b) const {
    if (c.kind == Condition::Kind::And) {
      for (const Condition& ch : c.children)
        if (!holds(ch, b)) return explain(ch, b);
    }
    if (c.kind == Condition::Kind::Forall) {
      std::string out;
      if (counterexample(c, 0, b, &out)) return out;
    }
    return to_string(d_, &p_, c, &b);
  }

  bool counterexample(const Condition& c, std::size_t k, std::vector<ObjectId>& b,
                      std::string* out) const {
    const int slot = c.variables[k];
    for (ObjectId o : objects_of_type_[(*slots_)[slot].type]) {
      b[slot] = o;
      const bool found =
          k + 1 < c.variables.size() ? counterexample(c, k + 1, b, out) : !holds(c.children[0], b);
      if (found) {
        if (k + 1 == c.variables.size()) *out = explain(c.children[0], b);
        b[slot] = -1;
        return true;
      }
    }
    b[slot] = -1;
    return false;
  }

  void collect_effects(const Action& a, const LiftedEffect& e, std::size_t k,
                       std::vector<ObjectId>& b, std::vector<std::vector<int>>* adds,
                       std::vector<std::vector<int>>* dels) const {
    if (k < e.variables.size()) {
      const int slot = e.variables[k];
      for (ObjectId o : objects_of_type_[a.variables[slot].type]) {
        b[slot] = o;
        collect_effects(a, e, k + 1, b, adds, dels);
      }
      b[slot] = -1;
      return;
    }
    if (!holds(e.condition, b)) return;
    (e.add ? adds : dels)->push_back(atom_key(e.atom, b));
  }

  std::int64_t cost_of(const Action& a, const std::vector<ObjectId>& b) const {
    if (!p_.minimize_total_cost) return 1;
    std::int64_t cost = 0;
    for (const CostTerm& ct : a.cost) {
      if (ct.function < 0) {
        cost += ct.constant;
        continue;
      }
      std::vector<ObjectId> args;
      for (const Term& t : ct.args) args.push_back(value(t, b));
      auto it = p_.function_values.find(std::make_pair(ct.function, args));
      if (it == p_.function_values.end()) {
        std::string s = "(" + d_.functions[ct.function].name;
        for (ObjectId o : args) s += " " + p_.objects[o].name;
        // Where the value is missing, and where the action asks for it.
        throw Error(SourceLocation{p_.file, p_.init_pos.line, p_.init_pos.column, ""},
                    "cost " + s + ") of action '" + a.name + "' (" + d_.file + ":" +
                        std::to_string(ct.pos.line) + ":" + std::to_string(ct.pos.column) +
                        ") is not defined in :init");
      }
      cost += it->second;
    }
    return cost;
  }

  bool apply(const PlanStep& step, std::string* why, std::int64_t* cost) {
    auto ai = actions_.find(step.action);
    if (ai == actions_.end()) {
      *why = "unknown action '" + step.action + "'";
      return false;
    }
    const Action& a = d_.actions[ai->second];
    if (static_cast<int>(step.args.size()) != a.num_parameters) {
      *why = "action '" + a.name + "' takes " + std::to_string(a.num_parameters) + " argument" +
             (a.num_parameters == 1 ? "" : "s") + ", got " + std::to_string(step.args.size());
      return false;
    }
    std::vector<ObjectId> b(a.variables.size(), -1);
    for (int i = 0; i < a.num_parameters; ++i) {
      auto oi = objects_.find(step.args[i]);
      if (oi == objects_.end()) {
        *why = "unknown object '" + step.args[i] + "'";
        return false;
      }
      const TypeId want = a.variables[i].type;
      if (!d_.is_subtype(p_.objects[oi->second].type, want)) {
        *why = "object '" + step.args[i] + "' is not of type '" + d_.types[want].name +
               "' (parameter " + a.variables[i].name + ")";
        return false;
      }
      b[i] = oi->second;
    }
    slots_ = &a.variables;
    if (!holds(a.precondition, b)) {
      *why = "precondition " + explain(a.precondition, b) + " is false";
      return false;
    }
    // Effects see the state before the step; deletes first, then adds (add wins).
    std::vector<std::vector<int>> adds, dels;
    for (const LiftedEffect& e : a.effects) collect_effects(a, e, 0, b, &adds, &dels);
    for (const auto& k : dels) state_.erase(k);
    for (auto& k : adds) state_.insert(std::move(k));
    *cost = cost_of(a, b);
    return true;
  }

  const Domain& d_;
  const Problem& p_;
  std::map<std::string, ObjectId> objects_;
  std::map<std::string, int> actions_;
  std::vector<std::vector<ObjectId>> objects_of_type_;
  const std::vector<TypedName>* slots_ = nullptr;  // types of the current binding's slots
  State state_;
};

}  // namespace

ValidationResult validate_plan(const Domain& domain, const Problem& problem,
                               const std::vector<PlanStep>& plan) {
  return Validator(domain, problem).run(plan);
}

}  // namespace pileplan::planner
