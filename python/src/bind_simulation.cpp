// The physics simulation (Bullet): piles made by physics, removal ground truth, and plans
// executed in a closed loop with falls counted.

#include "bindings.h"
#include "pileplan/grounding/closed_loop.h"
#include "pileplan/grounding/pile_generator.h"
#include "pileplan/grounding/removal_truth.h"
#include "pileplan/grounding/robot_placement.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/planner/pddl.h"

namespace pileplan::python {

void init_simulation(py::module_& m) {
  m.def(
      "generate_pile",
      [](const std::string& kind, int objects, std::uint64_t seed) {
        const auto k = grounding::pile_kind_from_string(kind);
        if (!k)
          argument_error("kind", "unknown pile kind \"" + kind +
                                     "\" (random, stack, tower, lean, overhang, tent)");
        grounding::PileParams p;
        p.kind = *k;
        p.objects = objects;
        p.seed = seed;
        p.validate();
        py::gil_scoped_release release;
        return grounding::generate_pile(p).scene;
      },
      py::arg("kind") = "random", py::arg("objects") = grounding::PileParams{}.objects,
      py::arg("seed") = 1,
      "A pile made by physics (as `pileplan sim pile`): objects dropped onto the table and "
      "settled; the same seed gives the same pile.");

  m.def(
      "removal_truth",
      [](const grounding::Scene& scene) {
        py::gil_scoped_release release;
        return grounding::removal_truth(scene, {}, "<scene>").truth;
      },
      py::arg("scene"),
      "Support ground truth by simulation (as `pileplan sim truth`): X supports Y when Y "
      "moves once X is removed.");

  m.def(
      "_run_closed_loop",
      [](const std::string& domain_in, const grounding::Scene& scene, const PyRobot& robot,
         const std::string& goal, const std::string& strategy, bool ud, const std::string& search,
         int max_replans, std::optional<double> time_limit, std::vector<double> robot_pose,
         const std::string& hip, bool explain_falls, bool clear_with_pushes, bool walk_around,
         const py::kwargs& kw) {
        grounding::ClosedLoopOptions lo;
        lo.explain_falls = explain_falls;
        if (clear_with_pushes) lo.planning.clear_left_out.clear();
        lo.execution.support = support_params(strategy, ud, kw);
        if (robot_pose.size() != 4) argument_error("robot_pose", "expected (x, y, z, yaw)");
        lo.planning.ik.hip = grounding::hip_mode_from_string(hip);
        lo.planning.base_in_world =
            grounding::robot_pose(robot_pose[0], robot_pose[1], robot_pose[2], robot_pose[3]);
        if (walk_around)
          lo.planning.other_stands = grounding::other_stands(
              scene, lo.planning.base_in_world, robot.model, robot.config, lo.planning.ik);
        lo.planning.goal = goal;
        lo.planning.clear = goal.empty();
        lo.search.search = search;
        if (max_replans < 0) argument_error("max_replans", "must not be negative");
        lo.max_replans = max_replans;
        if (time_limit) {
          if (!(*time_limit > 0)) argument_error("time_limit", "must be positive");
          lo.time_limit_seconds = *time_limit;
        }
        py::gil_scoped_release release;
        const auto [text, source] = pddl_text(domain_in, "<domain>");
        const planner::Domain domain = planner::parse_domain(text, source);
        return grounding::closed_loop_to_json(
            grounding::run_closed_loop(domain, scene, robot.model, robot.config, lo));
      },
      py::arg("domain"), py::arg("scene"), py::arg("robot"), py::arg("goal"), py::arg("strategy"),
      py::arg("ud"), py::arg("search"), py::arg("max_replans"), py::arg("time_limit"),
      py::arg("robot_pose"), py::arg("hip"), py::arg("explain_falls"), py::arg("clear_with_pushes"),
      py::arg("walk_around"));
  m.attr("DEFAULT_MAX_REPLANS") = grounding::ClosedLoopOptions::kDefaultMaxReplans;
}

}  // namespace pileplan::python
