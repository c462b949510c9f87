// The ground task in the form the search reads: operators split into unconditional and
// conditional effects for fast application, the initial state packed, the goal as literals.
#pragma once

#include <vector>

#include "packed_state.h"

namespace pileplan::planner::search {

class SearchTask {
 public:
  explicit SearchTask(const GroundTask& task);

  const GroundTask& task() const { return *task_; }
  std::size_t num_facts() const { return task_->num_facts(); }
  std::size_t num_operators() const { return task_->operators.size(); }
  std::size_t num_words() const { return words_; }
  std::int64_t cost(OpId op) const { return task_->operators[op].cost; }

  const std::vector<Word>& initial_state() const { return initial_; }
  bool is_goal(const Word* s) const { return holds_all(s, task_->goal); }
  bool applicable(const Word* s, OpId op) const {
    return holds_all(s, task_->operators[op].precondition);
  }

  // Writes the successor of `s` under `op` into `out` (num_words() words). Effect conditions
  // are evaluated in `s`; deletes are applied before adds, so an add wins.
  void apply(const Word* s, OpId op, Word* out) const;

 private:
  struct CompiledOp {
    std::vector<FactId> adds, deletes;       // unconditional
    std::vector<const Effect*> conditional;  // into the GroundTask
  };
  const GroundTask* task_;
  std::size_t words_;
  std::vector<Word> initial_;
  std::vector<CompiledOp> ops_;
};

}  // namespace pileplan::planner::search
