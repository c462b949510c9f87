#include "pileplan/grounding/plan_storyboard.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "file_output.h"
#include "pileplan/error.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene_viewer.h"
#include "pileplan/grounding/storyboard.h"

namespace pileplan::grounding {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string index_page(const std::vector<PlanStoryboardPage>& pages) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<title>pileplan storyboard</title>\n<style>\n"
       "body { font-family: 'DejaVu Sans', sans-serif; margin: 2em; color: #222; }\n"
       "section { margin-bottom: 2.5em; }\n"
       "h2 { font-size: 1.1em; margin: 0 0 0.3em 0; }\n"
       "p { margin: 0 0 0.6em 0; }\n"
       "img { max-width: 100%; border: 1px solid #ccc; }\n"
       ".safe h2 { color: #c2185b; }\n"
       "</style>\n</head>\n<body>\n<h1>Plan storyboard</h1>\n<ol>\n";
  for (const auto& p : pages)
    s << "<li><a href=\"#" << p.picture.substr(0, p.picture.size() - 4) << "\">"
      << markup_escape(p.title) << "</a></li>\n";
  s << "</ol>\n";
  for (const auto& p : pages) {
    const bool safe = p.text.find("safe bimanual step") != std::string::npos;
    s << "<section id=\"" << p.picture.substr(0, p.picture.size() - 4) << "\""
      << (safe ? " class=\"safe\"" : "") << ">\n<h2>" << markup_escape(p.title) << "</h2>\n<p>"
      << markup_escape(p.text) << "</p>\n<img src=\"" << p.picture << "\" alt=\""
      << markup_escape(p.title) << "\">\n</section>\n";
  }
  s << "</body>\n</html>\n";
  return s.str();
}

}  // namespace

std::vector<PlanStoryboardPage> write_plan_storyboard(const Scene& scene,
                                                      const std::vector<ScenePlanStep>& steps,
                                                      const Eigen::Isometry3d& base_in_world,
                                                      const std::string& directory,
                                                      const SceneDrawingOptions& options) {
  // The viewer's reading of the plan: objects and hands by name, the safe steps' poses, each
  // checked and named by its field.
  const std::vector<ViewerStep> read = viewer_steps(scene, steps);
  SceneDrawingOptions o = options;
  o.labels = true;
  Storyboard board(scene, directory, o);
  Scene pile = scene;  // what is still on the table
  std::vector<PlanStoryboardPage> pages;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const ScenePlanStep& step = steps[k];
    const ViewerStep& v = read[k + 1];
    StoryboardStep page;
    page.summary = v.summary;
    page.object = v.summary.object;
    for (const ViewerHand& h : v.hands)
      (h.role == HandRole::kActing ? page.acting_target : page.securing_target) = h.target;
    std::string text = step.ipc();
    if (step.safe) {
      std::string supporter = step.supporter;
      for (const Object& obj : scene.objects)
        if (lower(obj.id) == lower(step.supporter)) supporter = obj.id;
      if (scene.find(supporter) >= 0) page.doubted_edge = {supporter, v.summary.secured};
      text += ": safe bimanual step — the " + step.acting_hand + " hand acts, the " +
              step.securing_hand + " hand secures " + v.summary.secured + ", which " + supporter +
              " may support (uncertain edge, red dashed)";
      const auto d = nlohmann::json::parse(step.details, nullptr, false);
      if (d.is_object() && d.contains("ik") && d["ik"].contains("feasible") &&
          d["ik"]["feasible"].is_boolean())
        text += std::string("; bimanual IK ") +
                (d["ik"]["feasible"].get<bool>() ? "feasible" : "infeasible");
    } else if (v.acted >= 0 && v.summary.acting &&
               (step.action == "lift" || step.action == "push")) {
      // Plain steps carry no poses: the acting hand's pre-pose as the plugin would place it.
      const Object& obj = scene.objects[static_cast<std::size_t>(v.acted)];
      const Approach a = step.action == "lift" ? Approach::kFromAbove : Approach::kFromFront;
      page.acting_target = pre_pose(target_pose(obj, a, base_in_world));
      text += ": the " + std::string(to_string(*v.summary.acting)) + " hand " +
              (step.action == "lift" ? "lifts " : "pushes ") + obj.id;
    }
    // A lifted object leaves the pile: a ghost on this page, gone after it.
    if (step.action == "lift" && v.acted >= 0) {
      const int at = pile.find(v.summary.object);
      if (at >= 0) pile.objects.erase(pile.objects.begin() + at);
    }
    page.scene_after = pile;
    const std::string path = board.add(page);
    pages.push_back(
        {std::filesystem::path(path).filename().string(), step_title(page.summary), text});
  }
  write_file_beside((std::filesystem::path(directory) / "index.html").string(), index_page(pages));
  return pages;
}

}  // namespace pileplan::grounding
