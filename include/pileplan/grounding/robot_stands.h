// A robot that may walk around the table: each step is checked from the robot's stands in turn
// (its base first), and taken from the first that can do it. The planner still sees one plugin;
// the stand a step is taken from is in its details, where the executor finds it.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pileplan/grounding/pile_plugin.h"
#include "pileplan/planner/grounding_plugin.h"

namespace pileplan::grounding {

class StandsPlugin : public planner::GroundingPlugin {
 public:
  // `stands`: the bases in the world frame, the robot's own first (at least one). `make`: the
  // pile plugin at a stand; the first is made at once (its errors are the scene's), the others
  // when a step is first asked of them.
  using MakePlugin = std::function<std::unique_ptr<PilePlugin>(const Eigen::Isometry3d&)>;
  StandsPlugin(std::vector<Eigen::Isometry3d> stands, MakePlugin make);

  std::vector<planner::PluginObject> objects() const override;
  std::vector<planner::PluginFact> initial_facts() const override;
  // merge_stand_answers of the stands' answers, asked in turn until one is feasible with no
  // conditions.
  planner::StepAnnotation check_safe_step(const planner::SafeStepQuery& query) override;
  planner::StepAnnotation check_step(const planner::StepQuery& query) override;
  // Each stand checks, in parallel as its plugin does, the steps no earlier stand can do.
  void prepare(const std::vector<planner::StepQuery>& plain,
               const std::vector<planner::SafeStepQuery>& safe) override;

  std::size_t ik_solves() const;  // over all stands

 private:
  PilePlugin& at(std::size_t i);
  template <class Ask>
  planner::StepAnnotation choose(Ask ask);

  std::vector<Eigen::Isometry3d> stands_;
  MakePlugin make_;
  std::vector<std::unique_ptr<PilePlugin>> plugins_;  // null: not made yet
};

// One answer from the stands' answers to a step (answers[i] from stands[i]; fewer answers than
// stands when the last is feasible with no conditions): the first stand's answer that is feasible
// with no conditions; else the feasible one with the fewest conditions (the earlier stand on a
// tie), with the other stands' feasible answers as its alternatives, but for those that need
// all that a kept way needs; else the first stand's refusal. With more than one stand, each
// way's details say where it is taken from: "stand": {"index": i, "base": [x, y, z, yaw]}.
planner::StepAnnotation merge_stand_answers(std::vector<planner::StepAnnotation> answers,
                                            const std::vector<Eigen::Isometry3d>& stands);

// The stand a plan step's details name ("stand".base), nullopt when they name none (the
// robot's own base) or are no JSON object.
std::optional<Eigen::Isometry3d> step_stand(const std::string& details);

}  // namespace pileplan::grounding
