#include "search_task.h"

#include <algorithm>
#include <cstring>

#include "pileplan/error.h"

namespace pileplan::planner::search {

SearchTask::SearchTask(const GroundTask& task)
    : task_(&task), words_(std::max<std::size_t>(1, words_for(task.num_facts()))) {
  const std::size_t n = task.num_facts();
  auto check = [n](FactId f, const char* what) {
    if (f >= n)
      throw Error({}, std::string("ground task: ") + what + " refers to fact " + std::to_string(f) +
                          " of " + std::to_string(n));
  };
  initial_.assign(words_, 0);
  for (FactId f : task.initial) {
    check(f, "initial state");
    set_fact(initial_.data(), f);
  }
  for (const Literal& l : task.goal) check(l.fact, "goal");
  ops_.resize(task.operators.size());
  for (std::size_t i = 0; i < task.operators.size(); ++i) {
    const Operator& op = task.operators[i];
    for (const Literal& l : op.precondition) check(l.fact, "precondition");
    if (op.cost < 0)
      throw Error({}, "ground task: operator " + op.ipc_string() + " has negative cost");
    for (const Effect& e : op.effects) {
      check(e.literal.fact, "effect");
      for (const Literal& c : e.conditions) check(c.fact, "effect condition");
      if (!e.conditions.empty())
        ops_[i].conditional.push_back(&e);
      else if (e.literal.value)
        ops_[i].adds.push_back(e.literal.fact);
      else
        ops_[i].deletes.push_back(e.literal.fact);
    }
  }
}

void SearchTask::apply(const Word* s, OpId op, Word* out) const {
  std::memcpy(out, s, words_ * sizeof(Word));
  const CompiledOp& c = ops_[op];
  for (FactId f : c.deletes) clear_fact(out, f);
  if (c.conditional.empty()) {
    for (FactId f : c.adds) set_fact(out, f);
    return;
  }
  for (const Effect* e : c.conditional)
    if (!e->literal.value && holds_all(s, e->conditions)) clear_fact(out, e->literal.fact);
  for (FactId f : c.adds) set_fact(out, f);
  for (const Effect* e : c.conditional)
    if (e->literal.value && holds_all(s, e->conditions)) set_fact(out, e->literal.fact);
}

}  // namespace pileplan::planner::search
