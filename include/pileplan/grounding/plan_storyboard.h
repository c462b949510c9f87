// Storyboards of plans before they run (`pileplan plan --scene ... --storyboard DIR`): one
// picture per step and an index page. The plan says nothing of where objects go, so a lifted
// object leaves the pile (a ghost in its step, gone after it) and the rest stay where the scene
// has them. Safe steps show the acting hand's pre-pose and the securing hand's pose (as the IK
// checked them) and the uncertain edge that made the step safe.
#pragma once

#include <string>
#include <vector>

#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_drawing.h"
#include "pileplan/grounding/scene_planning.h"

namespace pileplan::grounding {

struct PlanStoryboardPage {
  std::string picture;  // file name inside the directory: step_001.png, ...
  std::string title;    // the picture's title line
  std::string text;     // what the step does, for the index page
};

// Writes DIR/step_001.png, ... and DIR/index.html (the steps in order with their text and
// pictures). Plan step names are the plan's (lower-case scene ids). Throws pileplan::Error
// naming the directory or the file when it cannot be written, or the step when it names an
// object the scene lacks (nothing half written: each file is written beside its name).
std::vector<PlanStoryboardPage> write_plan_storyboard(const Scene& scene,
                                                      const std::vector<ScenePlanStep>& steps,
                                                      const Eigen::Isometry3d& base_in_world,
                                                      const std::string& directory,
                                                      const SceneDrawingOptions& options = {});

}  // namespace pileplan::grounding
