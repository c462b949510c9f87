// Instantiation: a relaxed-reachability exploration finds the action bindings and facts
// reachable from the initial state when delete effects and negative conditions are ignored;
// only those are then compiled to ground operators (normalise.h) with static predicates and
// equality evaluated away.
#include "pileplan/planner/instantiate.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <new>
#include <unordered_map>

#include "budget.h"
#include "normalise.h"
#include "pileplan/error.h"

namespace pileplan::planner {

namespace {

using detail::AtomValue;
using detail::Conjunction;
using detail::Dnf;

struct VecHash {
  std::size_t operator()(const std::vector<int>& v) const noexcept {
    std::uint64_t h = 0x9e3779b97f4a7c15ull ^ v.size();
    for (int x : v) {
      // splitmix64 finaliser per element: every input bit reaches every output bit.
      std::uint64_t z = h + static_cast<std::uint32_t>(x) + 0x9e3779b97f4a7c15ull;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      h = z ^ (z >> 31);
    }
    return static_cast<std::size_t>(h);
  }
};

constexpr int kGoalPredicate = -1;  // the fresh fact of a disjunctive goal

using detail::Budget;

// Estimated bytes of one AtomTable entry with a key of n ints: the hash node with its copy
// of the key, a bucket, and the key kept in the deque (each vector with its malloc header).
constexpr std::size_t atom_bytes(std::size_t n) {
  return 64 + 8 + 2 * Budget::vector_bytes(n, sizeof(int));
}
// A binding (action, params...) kept in a vector of vectors that may have doubled.
constexpr std::size_t binding_bytes(std::size_t n) {
  return 2 * 24 + Budget::vector_bytes(n, sizeof(int));
}
// Heap bytes of a string beyond its object (short strings live inside it).
std::size_t string_heap_bytes(const std::string& s) {
  return s.size() > 15 ? s.size() + 1 + 16 : 0;
}

// Ground atoms met during instantiation, numbered in the order they are met. Key: predicate
// followed by the arguments.
class AtomTable {
 public:
  // -1 if absent.
  int find(const std::vector<int>& key) const {
    auto it = ids_.find(key);
    return it == ids_.end() ? -1 : it->second;
  }
  // Returns the id and whether it was new.
  std::pair<int, bool> intern(const std::vector<int>& key) {
    auto [it, fresh] = ids_.emplace(key, static_cast<int>(keys_.size()));
    if (fresh) keys_.push_back(key);
    return {it->second, fresh};
  }
  const std::vector<int>& key(int id) const { return keys_[id]; }
  std::size_t size() const { return keys_.size(); }

 private:
  std::unordered_map<std::vector<int>, int, VecHash> ids_;
  std::deque<std::vector<int>> keys_;  // stable references while growing
};

// The positive atoms at the top level of a precondition (under nested ands only): the atoms
// every applicable binding must match, used to enumerate bindings by joins.
void collect_top_atoms(const Condition& c, std::vector<const Atom*>* out) {
  if (c.kind == Condition::Kind::Atom) out->push_back(&c.atom);
  if (c.kind == Condition::Kind::And)
    for (const Condition& ch : c.children) collect_top_atoms(ch, out);
}

struct GEffect {
  Conjunction cond;
  Literal lit;
};

// True when a condition is a conjunction of positive atoms only (nested ands allowed).
bool only_atoms(const Condition& c) {
  if (c.kind == Condition::Kind::True || c.kind == Condition::Kind::Atom) return true;
  if (c.kind != Condition::Kind::And) return false;
  return std::all_of(c.children.begin(), c.children.end(), only_atoms);
}

class Instantiator {
 public:
  Instantiator(const Domain& d, const Problem& p, Budget* budget) : d_(d), p_(p), budget_(budget) {}

  GroundTask run(InstantiateStats* stats) {
    setup();
    explore();
    GroundTask task = build();
    if (stats) {
      stats->reachable_bindings = reachable_.size();
      stats->operators = task.operators.size();
      stats->auxiliary_operators = 0;
      for (const Operator& op : task.operators) stats->auxiliary_operators += op.auxiliary;
      stats->facts = task.num_facts();
      stats->static_predicates = 0;
      for (bool s : static_) stats->static_predicates += s;
      stats->estimated_bytes = budget_->peak_bytes();
    }
    return task;
  }

 private:
  // --- setup -------------------------------------------------------------------------------

  void setup() {
    const std::size_t nt = d_.types.size();
    objects_of_type_.assign(nt, {});
    for (ObjectId o = 0; o < static_cast<ObjectId>(p_.objects.size()); ++o)
      for (TypeId t = p_.objects[o].type; t >= 0; t = d_.types[t].parent)
        objects_of_type_[t].push_back(o);
    static_.assign(d_.predicates.size(), true);
    for (const Action& a : d_.actions)
      for (const LiftedEffect& e : a.effects) static_[e.atom.predicate] = false;
    // Safe bimanual variants (safe_variants.h) change uncertain atoms and free hands.
    if (d_.uncertainty) {
      static_[d_.uncertainty->predicate] = false;
      static_[d_.uncertainty->free_hand_predicate] = false;
    }
    for (const auto& objs : objects_of_type_)
      budget_->charge(Budget::vector_bytes(objs.size(), sizeof(ObjectId)));
    for (const GroundAtom& g : p_.init) {
      budget_->tick();
      if (init_.intern(key(g.predicate, g.args)).second)
        budget_->charge(atom_bytes(g.args.size() + 1));
    }
    by_pred_.assign(d_.predicates.size(), {});
    by_arg_.assign(d_.predicates.size(), {});
    top_atoms_.assign(d_.actions.size(), {});
    uncovered_.assign(d_.actions.size(), {});
    triggers_.assign(d_.predicates.size(), {});
    for (std::size_t a = 0; a < d_.actions.size(); ++a) {
      const Action& act = d_.actions[a];
      collect_top_atoms(act.precondition, &top_atoms_[a]);
      join_decides_.push_back(only_atoms(act.precondition));
      std::vector<bool> covered(act.num_parameters, false);
      for (std::size_t i = 0; i < top_atoms_[a].size(); ++i) {
        triggers_[top_atoms_[a][i]->predicate].emplace_back(static_cast<int>(a),
                                                            static_cast<int>(i));
        for (const Term& t : top_atoms_[a][i]->args)
          if (t.kind == Term::Kind::Variable) covered[t.index] = true;
      }
      for (int v = 0; v < act.num_parameters; ++v)
        if (!covered[v]) uncovered_[a].push_back(v);
    }
    // Only predicates that joins look at are indexed by argument.
    for (std::size_t i = 0; i < d_.predicates.size(); ++i)
      if (!triggers_[i].empty()) {
        const std::size_t arity = d_.predicates[i].params.size();
        budget_->charge(arity * Budget::vector_bytes(p_.objects.size(), 24));
        by_arg_[i].assign(arity, std::vector<std::vector<int>>(p_.objects.size()));
      }
  }

  static std::vector<int> key(int pred, const std::vector<ObjectId>& args) {
    std::vector<int> k;
    k.reserve(args.size() + 1);
    k.push_back(pred);
    k.insert(k.end(), args.begin(), args.end());
    return k;
  }

  bool in_init(int pred, const std::vector<ObjectId>& args) const {
    scratch_.assign(1, pred);
    scratch_.insert(scratch_.end(), args.begin(), args.end());
    return init_.find(scratch_) >= 0;
  }
  bool is_reached(int pred, const std::vector<ObjectId>& args) const {
    scratch_.assign(1, pred);
    scratch_.insert(scratch_.end(), args.begin(), args.end());
    return reached_.find(scratch_) >= 0;
  }
  bool has_type(ObjectId o, TypeId t) const { return d_.is_subtype(p_.objects[o].type, t); }

  // --- exploration -------------------------------------------------------------------------

  void reach(const std::vector<int>& k) {
    if (reached_.find(k) >= 0) return;
    // The atom, its queue entry, and its entries in the join indexes (vectors that may have
    // doubled: 2 ints per index entry).
    budget_->charge(atom_bytes(k.size()) + sizeof(int) + 2 * sizeof(int) * k.size());
    reached_.intern(k);
    queue_.push_back(static_cast<int>(reached_.size()) - 1);
  }

  void explore() {
    for (const GroundAtom& g : p_.init) reach(key(g.predicate, g.args));
    // Actions without top-level atoms are enumerated once over their parameters' types.
    for (std::size_t a = 0; a < d_.actions.size(); ++a)
      if (top_atoms_[a].empty()) {
        std::vector<ObjectId> b(d_.actions[a].variables.size(), -1);
        enumerate_uncovered(static_cast<int>(a), 0, b);
      }
    while (true) {
      while (!queue_.empty()) {
        const int f = queue_.front();
        queue_.pop_front();
        process_fact(f);
      }
      if (!recheck_pending()) break;
    }
  }

  void process_fact(int f) {
    const std::vector<int>& k = reached_.key(f);
    const int pred = k[0];
    if (triggers_[pred].empty()) return;
    by_pred_[pred].push_back(f);
    for (std::size_t i = 1; i < k.size(); ++i) by_arg_[pred][i - 1][k[i]].push_back(f);
    for (const auto& [a, i] : triggers_[pred]) {
      budget_->tick();
      const Action& act = d_.actions[a];
      current_slots_ = &act.variables;
      std::vector<ObjectId> b(act.variables.size(), -1);
      std::vector<int> bound;
      if (!unify(*top_atoms_[a][i], k, b, &bound)) continue;
      std::vector<bool> done(top_atoms_[a].size(), false);
      done[i] = true;
      trigger_atom_ = i;
      trigger_key_ = &k;
      join(a, done, 1, b);
    }
  }

  // Matches an atom against a fact key, binding free variables (type-checked). The slots it
  // bound are appended to `bound` so that the caller can undo them.
  bool unify(const Atom& atom, const std::vector<int>& k, std::vector<ObjectId>& b,
             std::vector<int>* bound) const {
    for (std::size_t j = 0; j < atom.args.size(); ++j) {
      const Term& t = atom.args[j];
      const ObjectId o = k[j + 1];
      if (t.kind == Term::Kind::Object) {
        if (t.index != o) return undo(b, bound, false);
      } else if (b[t.index] < 0) {
        if (!has_type(o, current_slots_->at(t.index).type)) return undo(b, bound, false);
        b[t.index] = o;
        bound->push_back(t.index);
      } else if (b[t.index] != o) {
        return undo(b, bound, false);
      }
    }
    return true;
  }
  static bool matches(const Atom& atom, const std::vector<int>& k, const std::vector<ObjectId>& b) {
    if (atom.predicate != k[0]) return false;
    for (std::size_t j = 0; j < atom.args.size(); ++j) {
      const Term& t = atom.args[j];
      if ((t.kind == Term::Kind::Variable ? b[t.index] : t.index) != k[j + 1]) return false;
    }
    return true;
  }
  static bool undo(std::vector<ObjectId>& b, std::vector<int>* bound, bool r) {
    for (int s : *bound) b[s] = -1;
    bound->clear();
    return r;
  }

  // Joins the remaining top-level atoms against the facts processed so far, always taking
  // next the atom with the most bound arguments and the shortest candidate list.
  void join(int a, std::vector<bool>& done, std::size_t ndone, std::vector<ObjectId>& b) {
    const std::vector<const Atom*>& atoms = top_atoms_[a];
    if (ndone == atoms.size()) {
      // A binding whose atoms match the new fact more than once is found once per match;
      // only the match of the lowest atom counts, so that no binding is tried twice.
      for (int j = 0; j < trigger_atom_; ++j)
        if (matches(*atoms[j], *trigger_key_, b)) return;
      enumerate_uncovered(a, 0, b);
      return;
    }
    int best = -1;
    const std::vector<int>* best_list = nullptr;
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      if (done[i]) continue;
      const std::vector<int>* list = &by_pred_[atoms[i]->predicate];
      for (std::size_t j = 0; j < atoms[i]->args.size(); ++j) {
        const Term& t = atoms[i]->args[j];
        const ObjectId o = t.kind == Term::Kind::Object ? t.index : b[t.index];
        if (o < 0) continue;
        const std::vector<int>* l = &by_arg_[atoms[i]->predicate][j][o];
        if (l->size() < list->size()) list = l;
      }
      if (!best_list || list->size() < best_list->size()) {
        best = static_cast<int>(i);
        best_list = list;
      }
    }
    if (best_list->empty()) return;
    done[best] = true;
    // Facts are indexed only in process_fact, never during a join: the list is stable here.
    const std::size_t n = best_list->size();
    std::vector<int> bound;
    for (std::size_t idx = 0; idx < n; ++idx) {
      budget_->tick();
      const int f = (*best_list)[idx];
      if (!unify(*atoms[best], reached_.key(f), b, &bound)) continue;
      join(a, done, ndone + 1, b);
      undo(b, &bound, true);
    }
    done[best] = false;
  }

  void enumerate_uncovered(int a, std::size_t k, std::vector<ObjectId>& b) {
    const Action& act = d_.actions[a];
    current_slots_ = &act.variables;
    if (k == uncovered_[a].size()) {
      try_binding(a, b);
      return;
    }
    const int slot = uncovered_[a][k];
    for (ObjectId o : objects_of_type_[act.variables[slot].type]) {
      budget_->tick();
      b[slot] = o;
      enumerate_uncovered(a, k + 1, b);
    }
    b[slot] = -1;
  }

  // Each binding arrives here once (see join). When the precondition is a conjunction of the
  // atoms the join matched, it holds already.
  void try_binding(int a, std::vector<ObjectId>& b) {
    std::vector<int> k;
    k.reserve(d_.actions[a].num_parameters + 1);
    k.push_back(a);
    k.insert(k.end(), b.begin(), b.begin() + d_.actions[a].num_parameters);
    if (join_decides_[a] || relaxed(d_.actions[a].precondition, true, b)) {
      budget_->charge(binding_bytes(k.size()));
      reachable_.push_back(std::move(k));
      fire_effects(a, b);
    } else if (relaxed(d_.actions[a].precondition, true, b, true)) {
      budget_->charge(binding_bytes(k.size()));
      pending_.push_back(std::move(k));
    }
    // Otherwise the precondition fails on static atoms or equality and never becomes true:
    // the binding is not kept.
  }

  // Truth in the relaxed state: fluent atoms are true when reached and their negations are
  // always true; static atoms and equality are exact. `optimistic` takes every fluent atom as
  // true: false then means false in every state the exploration can reach.
  bool relaxed(const Condition& c, bool positive, std::vector<ObjectId>& b,
               bool optimistic = false) const {
    using K = Condition::Kind;
    switch (c.kind) {
      case K::True:
        return positive;
      case K::Atom: {
        const bool is_static = static_[c.atom.predicate];
        if (!is_static && (!positive || optimistic)) return true;
        scratch_.assign(1, c.atom.predicate);
        for (const Term& t : c.atom.args)
          scratch_.push_back(t.kind == Term::Kind::Variable ? b[t.index] : t.index);
        if (is_static) return (init_.find(scratch_) >= 0) == positive;
        return reached_.find(scratch_) >= 0;
      }
      case K::Equals: {
        auto val = [&](const Term& t) {
          return t.kind == Term::Kind::Variable ? b[t.index] : t.index;
        };
        return (val(c.atom.args[0]) == val(c.atom.args[1])) == positive;
      }
      case K::Not:
        return relaxed(c.children[0], !positive, b, optimistic);
      case K::And:
      case K::Or: {
        const bool all = (c.kind == K::And) == positive;
        for (const Condition& ch : c.children)
          if (relaxed(ch, positive, b, optimistic) != all) return !all;
        return all;
      }
      case K::Imply:
        if (positive)
          return relaxed(c.children[0], false, b, optimistic) ||
                 relaxed(c.children[1], true, b, optimistic);
        return relaxed(c.children[0], true, b, optimistic) &&
               relaxed(c.children[1], false, b, optimistic);
      case K::Exists:
      case K::Forall: {
        const bool all = (c.kind == K::Forall) == positive;
        const bool r = quantified(c, 0, positive, b, all, optimistic);
        for (int s : c.variables) b[s] = -1;
        return r;
      }
    }
    return false;
  }

  bool quantified(const Condition& c, std::size_t k, bool positive, std::vector<ObjectId>& b,
                  bool all, bool optimistic) const {
    if (k == c.variables.size()) return relaxed(c.children[0], positive, b, optimistic);
    const int slot = c.variables[k];
    for (ObjectId o : objects_of_type_[(*current_slots_)[slot].type]) {
      budget_->tick();
      b[slot] = o;
      if (quantified(c, k + 1, positive, b, all, optimistic) != all) return !all;
    }
    return all;
  }

  void fire_effects(int a, std::vector<ObjectId>& b) {
    const Action& act = d_.actions[a];
    for (std::size_t e = 0; e < act.effects.size(); ++e)
      if (act.effects[e].add) fire_effect(a, static_cast<int>(e), 0, b);
  }

  void fire_effect(int a, int e, std::size_t k, std::vector<ObjectId>& b) {
    const LiftedEffect& eff = d_.actions[a].effects[e];
    if (k < eff.variables.size()) {
      const int slot = eff.variables[k];
      for (ObjectId o : objects_of_type_[d_.actions[a].variables[slot].type]) {
        budget_->tick();
        b[slot] = o;
        fire_effect(a, e, k + 1, b);
      }
      b[slot] = -1;
      return;
    }
    if (eff.condition.kind != Condition::Kind::True && !relaxed(eff.condition, true, b)) {
      if (!relaxed(eff.condition, true, b, true)) return;  // can never fire
      budget_->charge(binding_bytes(b.size()) + sizeof(PendingEffect));
      PendingEffect pe{a, e, b};
      pending_effects_.push_back(std::move(pe));
      return;
    }
    effect_key_.assign(1, eff.atom.predicate);
    for (const Term& t : eff.atom.args)
      effect_key_.push_back(t.kind == Term::Kind::Variable ? b[t.index] : t.index);
    reach(effect_key_);
  }

  // Re-evaluates the bindings and conditional effects that were false; true if any became
  // true (and so may have reached new facts).
  bool recheck_pending() {
    bool progress = false;
    std::vector<std::vector<int>> still;
    for (std::vector<int>& k : pending_) {
      budget_->tick();
      const int a = k[0];
      const Action& act = d_.actions[a];
      current_slots_ = &act.variables;
      std::vector<ObjectId> b(act.variables.size(), -1);
      std::copy(k.begin() + 1, k.end(), b.begin());
      if (relaxed(act.precondition, true, b)) {
        reachable_.push_back(std::move(k));
        fire_effects(a, b);
        progress = true;
      } else {
        still.push_back(std::move(k));
      }
    }
    pending_ = std::move(still);
    std::vector<PendingEffect> effects = std::move(pending_effects_);
    pending_effects_.clear();
    for (PendingEffect& pe : effects) {
      budget_->tick();
      const LiftedEffect& eff = d_.actions[pe.action].effects[pe.effect];
      current_slots_ = &d_.actions[pe.action].variables;
      if (relaxed(eff.condition, true, pe.binding)) {
        std::vector<int> k2;
        k2.push_back(eff.atom.predicate);
        for (const Term& t : eff.atom.args)
          k2.push_back(t.kind == Term::Kind::Variable ? pe.binding[t.index] : t.index);
        reach(k2);
        progress = true;
      } else {
        pending_effects_.push_back(std::move(pe));
      }
    }
    return progress || !queue_.empty();
  }

  // --- building the ground task ------------------------------------------------------------

  // Literals during building refer to atoms of `used_` (task facts before renumbering).
  Literal literal_for(int pred, const std::vector<ObjectId>& args, bool positive) {
    scratch_.assign(1, pred);
    scratch_.insert(scratch_.end(), args.begin(), args.end());
    int id = used_.find(scratch_);
    if (id < 0) {
      budget_->charge(atom_bytes(scratch_.size()));
      id = used_.intern(scratch_).first;
    }
    return Literal{static_cast<FactId>(id), positive};
  }

  detail::DnfContext context(const std::vector<TypedName>* slots, const std::string& file,
                             TextPos where, const std::string& what, bool goal) {
    detail::DnfContext ctx;
    ctx.domain = &d_;
    ctx.objects_of_type = &objects_of_type_;
    ctx.slots = slots;
    ctx.file = file;
    ctx.where = where;
    ctx.what = what;
    ctx.budget = budget_;
    ctx.evaluate = [this, goal](int pred, const std::vector<ObjectId>& args,
                                bool positive) -> AtomValue {
      if (static_[pred]) {
        const bool holds = in_init(pred, args);
        if (holds == positive) return AtomValue{AtomValue::Kind::True, {}};
        // A false static goal literal stays as a fact no operator changes, so that the task
        // is visibly unsolvable instead of silently different.
        if (goal) return AtomValue{AtomValue::Kind::Literal, literal_for(pred, args, positive)};
        return AtomValue{AtomValue::Kind::False, {}};
      }
      if (!is_reached(pred, args)) {
        if (!positive) return AtomValue{AtomValue::Kind::True, {}};
        if (!goal) return AtomValue{AtomValue::Kind::False, {}};
      }
      return AtomValue{AtomValue::Kind::Literal, literal_for(pred, args, positive)};
    };
    return ctx;
  }

  std::int64_t cost_of(const Action& act, const std::vector<ObjectId>& b) const {
    if (!p_.minimize_total_cost) return 1;
    std::int64_t cost = 0;
    for (const CostTerm& ct : act.cost) {
      if (ct.function < 0) {
        cost += ct.constant;
        continue;
      }
      std::vector<ObjectId> args;
      for (const Term& t : ct.args)
        args.push_back(t.kind == Term::Kind::Variable ? b[t.index] : t.index);
      auto it = p_.function_values.find(std::make_pair(ct.function, args));
      if (it == p_.function_values.end()) {
        std::string s = "(" + d_.functions[ct.function].name;
        for (ObjectId o : args) s += " " + p_.objects[o].name;
        // Where the value is missing, and where the action asks for it.
        throw Error(SourceLocation{p_.file, p_.init_pos.line, p_.init_pos.column, ""},
                    "cost " + s + ") of action '" + act.name + "' (" + d_.file + ":" +
                        std::to_string(ct.pos.line) + ":" + std::to_string(ct.pos.column) +
                        ") is not defined in :init");
      }
      cost += it->second;
    }
    return cost;
  }

  void build_operators(int a, const std::vector<ObjectId>& params, std::vector<Operator>* out) {
    const Action& act = d_.actions[a];
    current_slots_ = &act.variables;
    std::vector<ObjectId>& b = binding_buffer_;
    b.assign(act.variables.size(), -1);
    std::copy(params.begin(), params.end(), b.begin());
    const Dnf pre = detail::to_dnf(act.precondition, true, b, pre_ctx_[a]);
    if (pre.empty()) return;

    // Ground effects once; each precondition disjunct then simplifies them.
    std::vector<GEffect>& effects = effect_buffer_;
    effects.clear();
    for (const LiftedEffect& e : act.effects) ground_effect(e, 0, b, eff_ctx_[a], &effects);

    Operator base;
    base.name = act.name;
    for (ObjectId o : params) base.args.push_back(p_.objects[o].name);
    base.cost = cost_of(act, params);
    for (const Conjunction& pc : pre) {
      Operator op = pre.size() == 1 ? std::move(base) : base;
      op.precondition = pc;
      auto holds = [&](const Literal& l) {
        return std::binary_search(pc.begin(), pc.end(), l, [](const Literal& x, const Literal& y) {
          return x.fact != y.fact ? x.fact < y.fact : x.value < y.value;
        });
      };
      for (const GEffect& ge : effects) {
        Effect eff;
        eff.literal = ge.lit;
        bool possible = true;
        for (const Literal& c : ge.cond) {
          if (holds(c)) continue;  // implied by the precondition
          if (holds(Literal{c.fact, !c.value})) {
            possible = false;  // contradicts the precondition: never fires
            break;
          }
          eff.conditions.push_back(c);
        }
        if (possible) op.effects.push_back(std::move(eff));
      }
      simplify_effects(&op);
      budget_->charge(operator_bytes(op));
      out->push_back(std::move(op));
    }
  }

  // Estimated bytes of an operator in the task: the object, its strings and vectors (the
  // object itself twice: the operator vector may have doubled).
  static std::size_t operator_bytes(const Operator& op) {
    std::size_t n = 2 * sizeof(Operator) + string_heap_bytes(op.name) +
                    Budget::vector_bytes(op.args.size(), sizeof(std::string)) +
                    Budget::vector_bytes(op.precondition.size(), sizeof(Literal)) +
                    Budget::vector_bytes(op.effects.size(), sizeof(Effect));
    for (const std::string& a : op.args) n += string_heap_bytes(a);
    for (const Effect& e : op.effects)
      if (!e.conditions.empty()) n += Budget::vector_bytes(e.conditions.size(), sizeof(Literal));
    return n;
  }

  void ground_effect(const LiftedEffect& e, std::size_t k, std::vector<ObjectId>& b,
                     const detail::DnfContext& ctx, std::vector<GEffect>* out) {
    if (k < e.variables.size()) {
      const int slot = e.variables[k];
      for (ObjectId o : objects_of_type_[(*ctx.slots)[slot].type]) {
        budget_->tick();
        // The effects of one binding are held until its operators are built.
        budget_->check_transient(out->capacity() * sizeof(GEffect));
        b[slot] = o;
        ground_effect(e, k + 1, b, ctx, out);
      }
      b[slot] = -1;
      return;
    }
    std::vector<ObjectId> args;
    for (const Term& t : e.atom.args)
      args.push_back(t.kind == Term::Kind::Variable ? b[t.index] : t.index);
    // Deleting an atom that can never be true changes nothing.
    if (!e.add && !is_reached(e.atom.predicate, args)) return;
    if (e.condition.kind == Condition::Kind::True) {
      out->push_back(GEffect{{}, literal_for(e.atom.predicate, args, e.add)});
      return;
    }
    const Dnf cond = detail::to_dnf(e.condition, true, b, ctx);
    if (cond.empty()) return;
    const Literal lit = literal_for(e.atom.predicate, args, e.add);
    // A disjunctive condition becomes one conditional effect per disjunct.
    for (const Conjunction& c : cond) out->push_back(GEffect{c, lit});
  }

  static bool effect_less(const Effect& x, const Effect& y) {
    if (x.literal.fact != y.literal.fact) return x.literal.fact < y.literal.fact;
    if (x.literal.value != y.literal.value) return x.literal.value < y.literal.value;
    return std::lexicographical_compare(
        x.conditions.begin(), x.conditions.end(), y.conditions.begin(), y.conditions.end(),
        [](const Literal& a, const Literal& b) {
          return a.fact != b.fact ? a.fact < b.fact : a.value < b.value;
        });
  }
  static bool effect_equal(const Effect& x, const Effect& y) {
    return x.literal == y.literal && x.conditions == y.conditions;
  }

  // Canonical effect list: sorted, no duplicates, no delete that an unconditional add of
  // the same fact overrides, no delete of a fact the precondition requires false.
  static void simplify_effects(Operator* op) {
    std::vector<Effect>& es = op->effects;
    std::sort(es.begin(), es.end(), effect_less);
    es.erase(std::unique(es.begin(), es.end(), effect_equal), es.end());
    // Sorted by fact, then deletes before adds: an overriding add follows its deletes.
    std::size_t w = 0;
    for (std::size_t i = 0; i < es.size(); ++i) {
      bool drop = false;
      if (!es[i].literal.value) {
        const FactId f = es[i].literal.fact;
        for (std::size_t j = i + 1; j < es.size() && es[j].literal.fact == f && !drop; ++j)
          drop = es[j].literal.value && es[j].conditions.empty();
        for (const Literal& l : op->precondition) drop = drop || l == Literal{f, false};
      }
      if (drop) continue;
      if (w != i) es[w] = std::move(es[i]);
      ++w;
    }
    es.resize(w);
  }

  GroundTask build() {
    // This sort and the facts' below take as long as the task is large: their comparisons
    // tick the clock too (an exception from a comparison leaves the vector valid, and the
    // instantiator is dropped anyway).
    std::sort(reachable_.begin(), reachable_.end(),
              [this](const std::vector<int>& x, const std::vector<int>& y) {
                budget_->tick();
                return x < y;
              });
    for (const Action& act : d_.actions) {
      pre_ctx_.push_back(context(&act.variables, d_.file, act.pos,
                                 "precondition of action '" + act.name + "'", false));
      eff_ctx_.push_back(context(&act.variables, d_.file, act.pos,
                                 "effect condition of action '" + act.name + "'", false));
    }
    std::vector<Operator> ops;
    // Operator objects are charged per operator (operator_bytes); reserving is checked first.
    budget_->check_transient(reachable_.size() * sizeof(Operator));
    ops.reserve(reachable_.size());
    for (const std::vector<int>& k : reachable_) {
      budget_->tick();
      build_operators(k[0], std::vector<ObjectId>(k.begin() + 1, k.end()), &ops);
    }

    std::vector<ObjectId> gb(p_.goal_variables.size(), -1);
    current_slots_ = &p_.goal_variables;
    const detail::DnfContext gctx = context(&p_.goal_variables, p_.file, p_.goal.pos, "goal", true);
    const Dnf goal = detail::to_dnf(p_.goal, true, gb, gctx);
    Conjunction goal_lits;
    if (goal.size() == 1) {
      goal_lits = goal[0];
    } else {
      // A disjunctive (or unsatisfiable) goal: one auxiliary operator per disjunct adds a
      // fresh goal fact; with no disjunct the fact is unreachable and the task unsolvable.
      const Literal g{static_cast<FactId>(used_.intern({kGoalPredicate}).first), true};
      goal_lits = {g};
      for (const Conjunction& c : goal) {
        Operator op;
        op.name = "@reach-goal";
        op.precondition = c;
        op.effects.push_back(Effect{{}, g});
        op.cost = 0;
        op.auxiliary = true;
        ops.push_back(std::move(op));
      }
    }

    // Every reached fluent atom is a fact, whether an operator mentions it or not.
    for (std::size_t f = 0; f < reached_.size(); ++f) {
      budget_->tick();
      const std::vector<int>& k = reached_.key(static_cast<int>(f));
      if (!static_[k[0]] && used_.intern(k).second) budget_->charge(atom_bytes(k.size()));
    }
    // The renumbering below: order and new ids, then the task's names and initial state.
    budget_->charge(used_.size() * (sizeof(int) + sizeof(FactId)));

    // Renumber: facts ordered by predicate, then arguments; the goal fact last.
    std::vector<int> order(used_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      budget_->tick();
      const std::vector<int>& kx = used_.key(x);
      const std::vector<int>& ky = used_.key(y);
      const bool gx = kx[0] == kGoalPredicate;
      const bool gy = ky[0] == kGoalPredicate;
      if (gx != gy) return gy;
      return kx < ky;
    });
    std::vector<FactId> new_id(used_.size());
    GroundTask task;
    for (std::size_t i = 0; i < order.size(); ++i) {
      new_id[order[i]] = static_cast<FactId>(i);
      const std::vector<int>& k = used_.key(order[i]);
      if (k[0] == kGoalPredicate) {
        task.fact_names.push_back("(@goal-reached)");
        continue;
      }
      std::string name = "(" + d_.predicates[k[0]].name;
      for (std::size_t j = 1; j < k.size(); ++j) name += " " + p_.objects[k[j]].name;
      task.fact_names.push_back(name + ")");
      budget_->charge(2 * sizeof(std::string) + string_heap_bytes(task.fact_names.back()) +
                      sizeof(FactId));
      budget_->tick();
      if (init_.find(k) >= 0) task.initial.push_back(static_cast<FactId>(i));
    }
    auto renumber = [&](std::vector<Literal>& ls) {
      for (Literal& l : ls) l.fact = new_id[l.fact];
      std::sort(ls.begin(), ls.end(), [](const Literal& a, const Literal& b) {
        return a.fact != b.fact ? a.fact < b.fact : a.value < b.value;
      });
    };
    for (Operator& op : ops) {
      budget_->tick();
      renumber(op.precondition);
      for (Effect& e : op.effects) {
        e.literal.fact = new_id[e.literal.fact];
        renumber(e.conditions);
      }
      std::sort(op.effects.begin(), op.effects.end(), effect_less);
    }
    renumber(goal_lits);
    task.goal = std::move(goal_lits);
    task.operators = std::move(ops);
    task.uses_action_costs = p_.minimize_total_cost;
    return task;
  }

  std::vector<std::vector<ObjectId>> objects_of_type_;
  const Domain& d_;
  const Problem& p_;
  Budget* budget_;  // a pointer: const members (relaxed()) tick it too
  std::vector<bool> static_;
  AtomTable init_;
  AtomTable reached_;
  AtomTable used_;
  mutable std::vector<int> scratch_;
  std::deque<int> queue_;
  std::vector<std::vector<int>> by_pred_;
  std::vector<std::vector<std::vector<std::vector<int>>>> by_arg_;  // [pred][pos][object]
  std::vector<std::vector<const Atom*>> top_atoms_;
  std::vector<std::vector<int>> uncovered_;
  std::vector<std::vector<std::pair<int, int>>> triggers_;  // pred → (action, atom)
  const std::vector<TypedName>* current_slots_ = nullptr;
  std::vector<std::vector<int>> reachable_;  // (action, params...)
  std::vector<std::vector<int>> pending_;
  std::vector<bool> join_decides_;  // by action: precondition = the top-level atoms
  int trigger_atom_ = 0;            // the atom the fact being processed was matched to
  const std::vector<int>* trigger_key_ = nullptr;
  std::vector<int> effect_key_;
  struct PendingEffect {
    int action;
    int effect;
    std::vector<ObjectId> binding;
  };
  std::vector<PendingEffect> pending_effects_;
  std::vector<ObjectId> binding_buffer_;  // reused by build_operators
  std::vector<GEffect> effect_buffer_;
  std::vector<detail::DnfContext> pre_ctx_;  // by action
  std::vector<detail::DnfContext> eff_ctx_;
};

}  // namespace

GroundTask instantiate(const Domain& d, const Problem& p, InstantiateStats* stats,
                       const InstantiateLimits& limits) {
  const auto start = std::chrono::steady_clock::now();
  detail::Budget budget(limits);
  GroundTask task;
  try {
    task = Instantiator(d, p, &budget).run(stats);
  } catch (const std::bad_alloc&) {
    // The estimate stayed under the limit (or there was none) but the allocator gave up.
    throw LimitReached(PlanStatus::kMemoryLimit, "instantiation ran out of memory");
  }
  if (stats)
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return task;
}

}  // namespace pileplan::planner
