// pileplan view: an interactive 3D page (one self-contained HTML file, three.js inlined) of a
// scene, its support graph, a plan's steps and a point cloud (docs/drawing.md).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/scene_viewer.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph_io.h"

namespace pileplan::cli {

void register_view(CLI::App& app, CommandTable& table, const CloudLoader& load_cloud) {
  struct Options {
    std::string scene, output, graph, plan, cloud, cloud_frame = "auto", title;
    std::vector<double> robot_pose{0, 0, 0, 0};
    std::size_t max_points = grounding::SceneViewerOptions{}.max_cloud_points;
    grounding::SupportParams params;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "An interactive 3D view (one HTML file, works offline): the scene, its support edges, a "
      "plan's steps, a point cloud");
  sub->add_option("SCENE", o->scene, "scene file (JSON)")->required();
  sub->add_option("-o,--output", o->output, "the HTML file to write")->required();
  sub->add_option("--graph", o->graph,
                  "support graph (JSON, as `pileplan support --format json` writes it); "
                  "default: the analysis with the support options below");
  add_support_options(sub, o->params);
  sub->add_option("--plan", o->plan,
                  "a plan of the scene (JSON, as `pileplan plan --scene ... --format json` "
                  "writes it): a slider through its steps");
  sub->add_option("--cloud", o->cloud, "a point cloud to show (PCD or PLY)");
  sub->add_option("--cloud-frame", o->cloud_frame,
                  "the cloud's frame: camera (moved by the scene's camera_pose, as `pileplan "
                  "perceive` writes it), world (drawn as given), auto (camera when the scene "
                  "has a camera_pose)")
      ->check(CLI::IsMember({"auto", "camera", "world"}))
      ->capture_default_str();
  sub->add_option("--max-points", o->max_points,
                  "at most this many cloud points in the page (every k-th point)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{5000000}))
      ->capture_default_str();
  sub->add_option("--robot-pose", o->robot_pose,
                  "the robot base in the scene, x y z yaw: the first view stands on its side")
      ->expected(4)
      ->delimiter(' ');
  sub->add_option("--title", o->title, "the page's title (default: the scene file's name)");
  table.add(sub, [o, load_cloud]() {
    using namespace grounding;
    for (double x : o->robot_pose)
      if (!std::isfinite(x))
        throw CLI::ValidationError("--robot-pose", "expected four finite numbers \"x y z yaw\"");
    const Scene scene = load_scene(o->scene);
    SceneViewerOptions v;
    v.title = o->title.empty()
                  ? "pileplan view: " + std::filesystem::path(o->scene).filename().string()
                  : o->title;
    v.robot_base =
        robot_pose(o->robot_pose[0], o->robot_pose[1], o->robot_pose[2], o->robot_pose[3]);
    // The arrows cross the contacts of the analysis also when --graph gives the labels.
    SupportResult analysis = analyse_support(scene, o->params);
    v.contacts = std::move(analysis.contacts);
    if (o->graph.empty()) {
      v.graph = std::move(analysis.graph);
      v.graph_source = o->scene;
    } else {
      v.graph = load_support_graph(o->graph);
      v.graph_source = o->graph;
    }
    if (!o->plan.empty()) {
      v.plan = load_scene_plan_json(o->plan);
      v.plan_source = o->plan;
    }
    if (!o->cloud.empty()) {
      if (!load_cloud)  // main() hands `view --cloud` to pileplan-perceive, which reads clouds
        throw Error(SourceLocation{o->cloud, 0, 0, ""},
                    "this program cannot read point clouds; run pileplan view");
      const bool camera =
          o->cloud_frame == "camera" || (o->cloud_frame == "auto" && scene.camera_pose.has_value());
      if (camera && !scene.camera_pose)
        throw Error(SourceLocation{o->scene, 0, 0, "camera_pose"},
                    "--cloud-frame camera needs the scene's camera pose, which it lacks");
      PointCloud cloud;
      std::tie(cloud.points, cloud.colours) = load_cloud(o->cloud);
      cloud.width = static_cast<int>(cloud.points.size());
      v.cloud = thin_cloud(
          cloud_in_world(cloud, camera ? scene.camera_pose : std::optional<Pose>{}), o->max_points);
    }
    write_scene_viewer(scene, v, o->output);
    const std::size_t steps = v.plan.size();
    std::cout << o->output << ": " << scene.objects.size() << " objects, "
              << (v.graph ? v.graph->edges().size() : 0) << " support edges, " << steps
              << (steps == 1 ? " step" : " steps");
    if (!o->cloud.empty()) std::cout << ", " << v.cloud.points.size() << " cloud points";
    std::cout << "\n";
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pileplan::cli
