#include "pileplan/grounding/storyboard.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "pileplan/error.h"

namespace pileplan::grounding {

Storyboard::Storyboard(const Scene& initial, const std::string& directory,
                       const SceneDrawingOptions& options)
    : initial_(initial), directory_(directory), options_(options), previous_(initial) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory))
    throw Error(directory + ": cannot make the storyboard directory" +
                (ec ? " (" + ec.message() + ")" : ""));
}

SceneDrawingOptions Storyboard::page_options(const StoryboardStep& step, Scene& drawn) const {
  SceneDrawingOptions o = options_;
  // Every object of the first scene, so that each keeps its colour: at its pose after the step,
  // where it was before the step when it left in this one, hidden when it left earlier.
  drawn = initial_;
  for (std::size_t i = 0; i < drawn.objects.size(); ++i) {
    Object& d = drawn.objects[i];
    const int after = step.scene_after.find(d.id), before = previous_.find(d.id);
    if (after >= 0) {
      d.position = step.scene_after.objects[static_cast<std::size_t>(after)].position;
      d.orientation = step.scene_after.objects[static_cast<std::size_t>(after)].orientation;
    } else if (before >= 0) {
      d.position = previous_.objects[static_cast<std::size_t>(before)].position;
      d.orientation = previous_.objects[static_cast<std::size_t>(before)].orientation;
      o.removed.push_back(static_cast<int>(i));
    } else {
      o.hidden.push_back(static_cast<int>(i));
    }
    // The object acted on, whether it stays or leaves in this step (then a ghost, outlined).
    if (d.id == step.object && (after >= 0 || before >= 0))
      o.highlighted.push_back(static_cast<int>(i));
    for (const auto& f : step.summary.fallen)  // a ghost, too, when it fell off the table
      if (f == d.id) o.fallen.push_back(static_cast<int>(i));
  }
  if (step.acting_target && step.summary.acting)
    o.hands.push_back({*step.summary.acting, HandRole::kActing, *step.acting_target});
  if (step.securing_target && step.summary.securing)
    o.hands.push_back({*step.summary.securing, HandRole::kSecuring, *step.securing_target});
  if (step.doubted_edge) {
    const int a = drawn.find(step.doubted_edge->first), b = drawn.find(step.doubted_edge->second);
    if (a >= 0 && b >= 0 && a != b) {
      DrawnEdge e;
      e.from = a;
      e.to = b;
      e.label = SupportLabel::kUncertain;
      o.edges.push_back(e);
    }
  }
  o.title = step_title(step.summary);
  return o;
}

std::string Storyboard::add(const StoryboardStep& step) {
  Scene drawn;
  SceneDrawingOptions o = page_options(step, drawn);
  // The view of the first page, kept: the camera does not follow objects as they leave.
  if (!options_.camera) options_.camera = picture_camera(initial_, o);
  o.camera = options_.camera;
  char name[32];
  std::snprintf(name, sizeof name, "step_%03d.png", ++pages_);
  const std::string path = (std::filesystem::path(directory_) / name).string();
  write_scene_png(drawn, o, path);
  previous_ = step.scene_after;
  return path;
}

}  // namespace pileplan::grounding
