#include "landmark_count_heuristic.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <string>

namespace pileplan::planner::search {

LandmarkCountHeuristic::LandmarkCountHeuristic(const SearchTask& task, CostType costs,
                                               LandmarkGenerator generator)
    : RelaxationHeuristic(task, costs) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<FactId> initial;
  const Word* s0 = task.initial_state().data();
  for (FactId p = 0; p < num_props(); ++p)
    if (prop_holds(s0, p)) initial.push_back(p);
  graph_ = generator == LandmarkGenerator::kRHW
               ? rhw_landmarks(num_props(), relaxed_, facts_, initial, goal_facts_, rhw_input())
               : zhu_givan_landmarks(num_props(), relaxed_, facts_, initial, goal_facts_);
  generation_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const Landmark& l : graph_.landmarks) {
    std::int64_t c = l.achievers.empty() ? 0 : kInfinity;
    for (std::uint32_t u : l.achievers) c = std::min(c, relaxed_[u].base_cost);
    cost_.push_back(c);
  }
  words_ = words_for(graph_.landmarks.size());
  scratch_.assign(words_, 0);
}

RhwInput LandmarkCountHeuristic::rhw_input() const {
  const GroundTask& t = task_->task();
  const std::size_t facts = t.num_facts();
  RhwInput in;
  in.complement.assign(num_props(), -1);
  for (std::size_t k = 0; k < complemented_.size(); ++k) {
    in.complement[complemented_[k]] = static_cast<std::int64_t>(facts + k);
    in.complement[facts + k] = complemented_[k];
  }
  // Disjunction classes: the predicate of "(on a b)", and "not on" for its complements.
  std::map<std::string, std::int32_t> classes;
  auto cls = [&](const std::string& pred) {
    return classes.emplace(pred, static_cast<std::int32_t>(classes.size())).first->second;
  };
  auto predicate = [&](FactId f) {
    const std::string& n = t.fact_names[f];
    const std::size_t b = n.empty() || n[0] != '(' ? 0 : 1;
    return n.substr(b, n.find_first_of(" )", b) - b);
  };
  in.disjunction_class.resize(num_props());
  for (FactId p = 0; p < num_props(); ++p)
    in.disjunction_class[p] =
        p < facts ? cls(predicate(p)) : cls("not " + predicate(complemented_[p - facts]));
  in.falsified.resize(t.operators.size());
  std::vector<std::uint8_t> added(facts, 0);
  for (OpId o = 0; o < t.operators.size(); ++o) {
    auto& f = in.falsified[o];
    for (const Effect& e : t.operators[o].effects)
      if (e.conditions.empty() && e.literal.value) added[e.literal.fact] = 1;
    for (const Effect& e : t.operators[o].effects) {
      if (!e.conditions.empty()) continue;
      const FactId x = e.literal.fact;
      if (!e.literal.value && !added[x]) f.push_back(x);  // the add wins
      if (e.literal.value && in.complement[x] >= 0)
        f.push_back(static_cast<FactId>(in.complement[x]));
    }
    for (const Effect& e : t.operators[o].effects) added[e.literal.fact] = 0;
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
  }
  return in;
}

Word* LandmarkCountHeuristic::reached(StateId id) {
  const std::size_t end = (static_cast<std::size_t>(id) + 1) * words_;
  if (reached_.size() < end) reached_.resize(std::max(end, 2 * reached_.size()), 0);
  return reached_.data() + static_cast<std::size_t>(id) * words_;
}

void LandmarkCountHeuristic::holding(const Word* s, Word* out) const {
  std::fill(out, out + words_, 0);
  for (FactId i = 0; i < graph_.landmarks.size(); ++i)
    if (holds(s, graph_.landmarks[i])) set_fact(out, i);
}

void LandmarkCountHeuristic::reached_initial(StateId id, const Word* s) {
  holding(s, reached(id));
}

void LandmarkCountHeuristic::reached_by(StateId parent, OpId, StateId child, const Word* s) {
  reached(std::max(parent, child));  // may move reached_: take pointers after
  const Word* p = reached(parent);
  Word* c = reached(child);
  std::copy(p, p + words_, c);
  // A landmark counts as reached when it holds and everything ordered before it was reached
  // on the way: made true too early, it will have to be made true again. Reasonable orderings
  // count too: Fast Downward keeps such a landmark "future" until it is made true again after
  // its reasonable predecessors, which is what not accepting it until then amounts to here.
  for (FactId i = 0; i < graph_.landmarks.size(); ++i) {
    const Landmark& l = graph_.landmarks[i];
    if (!test_fact(p, i) && holds(s, l) && predecessors_reached(p, l)) set_fact(c, i);
  }
}

std::int64_t LandmarkCountHeuristic::evaluate(const Word* s, std::vector<OpId>* preferred) {
  holding(s, scratch_.data());
  return count(scratch_.data(), s, preferred);
}

std::int64_t LandmarkCountHeuristic::evaluate_state(StateId id, const Word* s,
                                                    std::vector<OpId>* preferred) {
  return count(reached(id), s, preferred);
}

std::int64_t LandmarkCountHeuristic::count(const Word* r, const Word* s,
                                           std::vector<OpId>* preferred) {
  if (!graph_.relaxed_solvable) return kInfinity;
  const auto& lms = graph_.landmarks;
  // Needed again: reached, false now, and a goal or due just before a landmark still to come.
  std::vector<std::uint8_t>& again = needed_again_;
  again.assign(lms.size(), 0);
  for (FactId i = 0; i < lms.size(); ++i) {
    if (test_fact(r, i)) {
      if (lms[i].goal && !holds(s, lms[i])) again[i] = 1;
      continue;
    }
    for (std::uint32_t j : lms[i].just_before)
      if (test_fact(r, j) && !holds(s, lms[j])) again[j] = 1;
  }
  std::int64_t h = 0;
  for (FactId i = 0; i < lms.size(); ++i) {
    const bool open = !test_fact(r, i) || again[i];
    if (!open) continue;
    if (lms[i].achievers.empty()) return kInfinity;  // needed, and nothing makes it true
    h += cost_[i];
  }
  if (preferred) {
    for (FactId i = 0; i < lms.size(); ++i) {
      const bool due = !test_fact(r, i) && predecessors_reached(r, lms[i]);
      if (!due && !again[i]) continue;
      for (std::uint32_t u : lms[i].achievers) {
        const RelaxedOperator& o = relaxed_[u];
        bool applicable = true;
        for (std::uint32_t k = o.pre_begin; k < o.pre_end && applicable; ++k)
          applicable = prop_holds(s, facts_[k]);
        if (applicable) preferred->push_back(o.op);
      }
    }
  }
  return h;
}

}  // namespace pileplan::planner::search
