#include "pileplan/planner/deferred_checks.h"

#include <algorithm>
#include <chrono>

#include "pileplan/planner/ground_validate.h"

namespace pileplan::planner {

namespace {

// A step's answer: the checked one, else applicable until unchecked steps are dropped.
template <class Query>
StepAnnotation answer(const Query& q, std::set<Query>& asked,
                      const std::map<Query, StepAnnotation>& checked, bool drop_unchecked) {
  asked.insert(q);
  if (auto it = checked.find(q); it != checked.end()) return it->second;
  StepAnnotation a;
  a.applicable = !drop_unchecked;
  if (drop_unchecked) a.reason = DeferredChecks::kNotChecked;
  return a;
}

// Asks the plugin about a step asked about but not checked yet; 1 when it did.
template <class Query, class Ask>
std::size_t check_once(const Query& q, const std::set<Query>& asked,
                       std::map<Query, StepAnnotation>& checked, Ask ask) {
  if (!asked.count(q) || checked.count(q)) return 0;
  checked.emplace(q, ask(q));
  return 1;
}

}  // namespace

StepAnnotation DeferredChecks::check_safe_step(const SafeStepQuery& q) {
  return answer(q, asked_safe_, safe_, drop_unchecked_);
}

StepAnnotation DeferredChecks::check_step(const StepQuery& q) {
  return answer(q, asked_plain_, plain_, drop_unchecked_);
}

std::size_t DeferredChecks::check(const SafeStepQuery& q) {
  return check_once(q, asked_safe_, safe_,
                    [&](const auto& x) { return inner_.check_safe_step(x); });
}

std::size_t DeferredChecks::check(const StepQuery& q) {
  return check_once(q, asked_plain_, plain_, [&](const auto& x) { return inner_.check_step(x); });
}

std::size_t DeferredChecks::check_plan(const PluginTask& t, const std::vector<std::size_t>& plan) {
  // The plan's steps asked about and not checked yet, in plan order, each once.
  std::vector<StepQuery> plain;
  std::vector<SafeStepQuery> safe;
  auto add_plain = [&](const StepQuery& q) {
    if (!plain_.count(q) && std::find(plain.begin(), plain.end(), q) == plain.end())
      plain.push_back(q);
  };
  // A plain step was asked about with its first hand argument as the acting hand: the asked
  // queries of an operator are those with its name and arguments (adjacent in the set).
  auto plain_of = [&](const Operator& op) {
    for (auto it = asked_plain_.lower_bound(StepQuery{op.name, op.args, ""});
         it != asked_plain_.end() && it->action == op.name && it->args == op.args; ++it)
      add_plain(*it);
  };
  for (std::size_t i : plan) {
    const Operator& op = t.task.operators[i];
    if (const SafeVariant* v = t.expansion.find(i)) {
      const Operator& original = t.task.operators[v->original];
      const SafeStepQuery q{original.name,    original.args, v->acting_hand,
                            v->securing_hand, v->supporter,  v->secured};
      if (asked_safe_.count(q) && !safe_.count(q) &&
          std::find(safe.begin(), safe.end(), q) == safe.end())
        safe.push_back(q);
      plain_of(original);
    } else {
      plain_of(op);
    }
  }
  return check(plain, safe);
}

std::size_t DeferredChecks::check_all() {
  std::vector<StepQuery> plain;
  std::vector<SafeStepQuery> safe;
  for (const auto& q : asked_plain_)
    if (!plain_.count(q)) plain.push_back(q);
  for (const auto& q : asked_safe_)
    if (!safe_.count(q)) safe.push_back(q);
  return check(plain, safe);
}

std::size_t DeferredChecks::check(const std::vector<StepQuery>& plain,
                                  const std::vector<SafeStepQuery>& safe) {
  if (plain.empty() && safe.empty()) return 0;
  inner_.prepare(plain, safe);
  std::size_t n = 0;
  for (const auto& q : safe) n += check(q);
  for (const auto& q : plain) n += check(q);
  return n;
}

namespace {

// The steps left out because no plan needed them are not findings: out of the lists of
// rejected and unreachable steps.
void forget_unchecked(SafeExpansion& x) {
  auto unchecked = [](const auto& entry) { return entry.second == DeferredChecks::kNotChecked; };
  x.rejected.erase(std::remove_if(x.rejected.begin(), x.rejected.end(), unchecked),
                   x.rejected.end());
  x.unreachable.erase(std::remove_if(x.unreachable.begin(), x.unreachable.end(), unchecked),
                      x.unreachable.end());
}

}  // namespace

DeferredTask build_with_deferred_checks(const std::function<PluginTask(GroundingPlugin&)>& build,
                                        GroundingPlugin& plugin, const SearchOptions& search,
                                        const CandidatePlan& candidate) {
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  double optimistic_seconds = 0;
  DeferredChecks d(plugin);
  DeferredTask out;
  bool try_candidate = static_cast<bool>(candidate);
  for (;;) {
    PluginTask t = build(d);
    PlanResult r;
    if (try_candidate) {
      const auto ops = candidate(t);
      try_candidate = ops && validate_ground_plan(t.task, *ops).valid;
      if (try_candidate) {
        r.status = PlanStatus::kSolved;
        r.plan = *ops;
      }
    }
    bool over_budget = false;
    if (!try_candidate) {
      // The searches of the optimistic tasks share a budget: a task whose search space is
      // large (or has no plan but a relaxed one) is searched once, fully checked, below.
      SearchOptions s = search;
      // The rounds' searches share the search's time limit; the checks between them (IK, for a
      // scene) do not count, so that a slow or busy machine does not turn a plan into none.
      const double left = search.time_limit_seconds - optimistic_seconds;
      const double budget = kOptimisticSearchSeconds - optimistic_seconds;
      s.time_limit_seconds = std::min(left, budget);
      r.status = PlanStatus::kTimeLimit;
      const auto t0 = Clock::now();
      if (s.time_limit_seconds > 0) r = plan(t.task, s);
      optimistic_seconds += seconds_since(t0);
      over_budget = r.status == PlanStatus::kTimeLimit && budget < left;
      ++out.searches;
    }
    if (r.status == PlanStatus::kSolved && d.check_plan(t, r.plan) > 0) continue;
    if (r.status == PlanStatus::kUnsolvable || over_budget) {
      // Every reason, for "why is there no plan"; or the search is the caller's.
      out.task = d.check_all() > 0 ? build(d) : std::move(t);
    } else {
      // A plan of checked steps, or a limit reached: what was not checked is left out.
      d.drop_unchecked(true);
      out.task = build(d);
      forget_unchecked(out.task.expansion);
    }
    out.checked = d.checked();
    out.unchecked = d.unchecked();
    return out;
  }
}

}  // namespace pileplan::planner
