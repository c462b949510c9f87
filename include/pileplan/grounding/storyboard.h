// Storyboards of executed plans: one picture per step, every object in its own colour at its
// pose after the step, the object taken away this step as a faded ghost where it was, what fell
// outlined, the hands' targets as arrows, a title that says what happened. The view is fixed by
// the first step (a camera in front of the robot), so that a person can flip through the pages.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pileplan/grounding/scene_drawing.h"

namespace pileplan::grounding {

// What a storyboard needs of one executed step (the simulation's step record, as plain data).
struct StoryboardStep {
  StepSummary summary;  // its title
  std::string object;   // the object the acting hand acted on
  Scene scene_after;    // the objects still in the world, at their poses after the step
  std::optional<HandTarget> acting_target, securing_target;
  // The uncertain edge (supporter, secured) that made a safe step safe, drawn red dashed.
  std::optional<std::pair<std::string, std::string>> doubted_edge;
};

class Storyboard {
 public:
  // `initial`: the scene before the first step (its objects' order gives their colours).
  // Pictures go to `directory` (created if missing) as step_001.png, step_002.png, ...
  // Throws pileplan::Error naming the directory when it cannot be made.
  Storyboard(const Scene& initial, const std::string& directory,
             const SceneDrawingOptions& options = {});
  // Draws and writes the next step's picture; returns its path. Throws pileplan::Error naming
  // the file when it cannot be written (nothing half written).
  std::string add(const StoryboardStep& step);
  // The options of the picture `step` would get (camera fixed by the first step).
  SceneDrawingOptions page_options(const StoryboardStep& step, Scene& drawn) const;

 private:
  Scene initial_;
  std::string directory_;
  SceneDrawingOptions options_;
  Scene previous_;  // poses before the next step
  int pages_ = 0;
};

}  // namespace pileplan::grounding
