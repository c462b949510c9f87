// Checks of a plugin's steps made only for the steps a plan uses, as lazy collision checking
// does in motion planning (docs/safe-plans.md, "Deferred checks"): the task is built with every
// step taken as feasible until checked, searched, the steps of the plan that were not checked
// are checked, and the task is built and searched again until a plan uses checked steps only
// or there is none. Every plan of the fully checked task is a plan of the optimistic one, so
// "no plan" is the same answer; the plan found may differ from the fully checked task's.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "pileplan/planner/grounding_plugin.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/plugin_task.h"

namespace pileplan::planner {

// A plugin in front of another that puts its checks off: an unchecked step is applicable
// (optimistic) or, once `drop_unchecked` is set, inapplicable with reason kNotChecked.
class DeferredChecks : public GroundingPlugin {
 public:
  static constexpr const char* kNotChecked = "not checked: no plan needed the step";

  explicit DeferredChecks(GroundingPlugin& inner) : inner_(inner) {}
  std::vector<PluginObject> objects() const override { return inner_.objects(); }
  std::vector<PluginFact> initial_facts() const override { return inner_.initial_facts(); }
  StepAnnotation check_safe_step(const SafeStepQuery& q) override;
  StepAnnotation check_step(const StepQuery& q) override;

  // Checks the steps of `plan` (operators of `t.task`) asked about but not checked yet, a safe
  // variant with the plain step it was made from; returns how many it checked.
  std::size_t check_plan(const PluginTask& t, const std::vector<std::size_t>& plan);
  // Checks every step asked about so far; returns how many it checked.
  std::size_t check_all();
  void drop_unchecked(bool drop) { drop_unchecked_ = drop; }

  std::size_t checked() const { return safe_.size() + plain_.size(); }
  std::size_t unchecked() const { return asked_safe_.size() + asked_plain_.size() - checked(); }

 private:
  std::size_t check(const SafeStepQuery& q);
  std::size_t check(const StepQuery& q);
  // Checks these (asked, not checked, each once), prepared together (GroundingPlugin::prepare).
  std::size_t check(const std::vector<StepQuery>& plain, const std::vector<SafeStepQuery>& safe);

  GroundingPlugin& inner_;
  std::map<SafeStepQuery, StepAnnotation> safe_;  // checked
  std::map<StepQuery, StepAnnotation> plain_;
  std::set<SafeStepQuery> asked_safe_;
  std::set<StepQuery> asked_plain_;
  bool drop_unchecked_ = false;
};

struct DeferredTask {
  PluginTask task;  // the last task built: steps no plan needed are left out (kNotChecked)
  int searches = 0;
  std::size_t checked = 0, unchecked = 0;
};

// What the searches of the optimistic tasks may take together; past it, every step is checked
// and the fully checked task is returned for the caller's search.
inline constexpr double kOptimisticSearchSeconds = 2.0;

// A plan to try before any search, as operators of the task built (none: no such plan).
using CandidatePlan =
    std::function<std::optional<std::vector<std::size_t>>(const PluginTask& task)>;

// Builds the task with `build` (given the plugin to ask) and searches it with `search` until a
// plan uses checked steps only; then builds it once more without the unchecked steps, so that
// any plan of the returned task is checked. When the task is unsolvable, or its searches take
// more than kOptimisticSearchSeconds, every step is checked and the task is the fully checked
// one, with every reason; at the caller's limits (time, memory) the unchecked steps are left
// out. `search.time_limit_seconds` bounds the rounds' searches together, not the plugin's
// checks between them. A `candidate` plan is checked first and kept while it is a
// plan of the task; once it is not, the searches take over. Throws what `build` throws.
DeferredTask build_with_deferred_checks(const std::function<PluginTask(GroundingPlugin&)>& build,
                                        GroundingPlugin& plugin, const SearchOptions& search,
                                        const CandidatePlan& candidate = {});

}  // namespace pileplan::planner
