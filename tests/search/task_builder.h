// Hand-made ground tasks for the search tests, and a plan checker that simulates plans
// independently of the search code.
#pragma once

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "pileplan/planner/task.h"

namespace pileplan::planner::test {

class TaskBuilder {
 public:
  FactId fact(const std::string& name) {
    const auto it = ids_.find(name);
    if (it != ids_.end()) return it->second;
    const auto id = static_cast<FactId>(task_.fact_names.size());
    task_.fact_names.push_back("(" + name + ")");
    ids_[name] = id;
    return id;
  }
  TaskBuilder& init(std::initializer_list<const char*> facts) {
    for (const char* f : facts) task_.initial.push_back(fact(f));
    return *this;
  }
  TaskBuilder& goal(std::initializer_list<const char*> facts) {
    for (const char* f : facts) task_.goal.push_back(literal(f));
    return *this;
  }
  // Literals are written "f" (true) or "!f" (false).
  Literal literal(const std::string& s) {
    if (!s.empty() && s[0] == '!') return Literal{fact(s.substr(1)), false};
    return Literal{fact(s), true};
  }
  // Adds an operator; "add"/"del" are unconditional effects.
  Operator& op(const std::string& name, std::initializer_list<const char*> pre,
               std::initializer_list<const char*> add, std::initializer_list<const char*> del,
               std::int64_t cost = 1) {
    Operator o;
    o.name = name;
    for (const char* p : pre) o.precondition.push_back(literal(p));
    for (const char* a : add) o.effects.push_back(Effect{{}, Literal{fact(a), true}});
    for (const char* d : del) o.effects.push_back(Effect{{}, Literal{fact(d), false}});
    o.cost = cost;
    if (cost != 1) task_.uses_action_costs = true;
    task_.operators.push_back(o);
    return task_.operators.back();
  }
  // Adds a conditional effect to the last operator.
  TaskBuilder& when(std::initializer_list<const char*> cond, const char* effect) {
    Effect e;
    for (const char* c : cond) e.conditions.push_back(literal(c));
    e.literal = literal(effect);
    task_.operators.back().effects.push_back(e);
    return *this;
  }
  GroundTask& task() { return task_; }

 private:
  GroundTask task_;
  std::map<std::string, FactId> ids_;
};

// Simulates `plan` with PDDL semantics (conditions in the old state, add after delete).
// Returns true when every step applies and the goal holds at the end.
inline bool plan_solves(const GroundTask& t, const std::vector<std::size_t>& plan,
                        std::int64_t* cost = nullptr) {
  std::vector<bool> s(t.num_facts(), false);
  for (FactId f : t.initial) s[f] = true;
  auto holds = [&](const std::vector<bool>& st, const std::vector<Literal>& ls) {
    return std::all_of(ls.begin(), ls.end(),
                       [&](const Literal& l) { return st[l.fact] == l.value; });
  };
  std::int64_t c = 0;
  for (std::size_t i : plan) {
    const Operator& o = t.operators.at(i);
    if (!holds(s, o.precondition)) return false;
    std::vector<bool> next = s;
    for (const Effect& e : o.effects)
      if (!e.literal.value && holds(s, e.conditions)) next[e.literal.fact] = false;
    for (const Effect& e : o.effects)
      if (e.literal.value && holds(s, e.conditions)) next[e.literal.fact] = true;
    s = next;
    c += o.cost;
  }
  if (cost) *cost = c;
  return holds(s, t.goal);
}

// A random task: `facts` facts, `ops` operators with up to 3 preconditions (some negative),
// up to 3 effects (some conditional, some deletes) and costs 0..4. Deterministic per seed.
inline GroundTask random_task(unsigned seed, int facts, int ops, bool conditional, bool costs) {
  std::mt19937 rng(seed);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  GroundTask t;
  for (int f = 0; f < facts; ++f) t.fact_names.push_back("(p" + std::to_string(f) + ")");
  for (int f = 0; f < facts; ++f)
    if (pick(3) == 0) t.initial.push_back(static_cast<FactId>(f));
  std::set<FactId> goal;
  for (int k = 0; k < 1 + pick(3); ++k) goal.insert(static_cast<FactId>(pick(facts)));
  for (FactId g : goal) t.goal.push_back({g, true});
  for (int i = 0; i < ops; ++i) {
    Operator o;
    o.name = "op" + std::to_string(i);
    std::set<FactId> used;
    for (int k = pick(4); k > 0; --k) {
      const auto f = static_cast<FactId>(pick(facts));
      if (used.insert(f).second) o.precondition.push_back({f, pick(5) != 0});
    }
    for (int k = 1 + pick(3); k > 0; --k) {
      Effect e;
      e.literal = {static_cast<FactId>(pick(facts)), pick(3) != 0};
      if (conditional && pick(3) == 0)
        e.conditions.push_back({static_cast<FactId>(pick(facts)), pick(2) == 0});
      o.effects.push_back(e);
    }
    o.cost = costs ? pick(5) : 1;
    t.operators.push_back(o);
  }
  t.uses_action_costs = costs;
  return t;
}

}  // namespace pileplan::planner::test
