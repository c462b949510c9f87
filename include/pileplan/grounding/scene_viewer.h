// The interactive 3D viewer: one self-contained HTML page (three.js inlined, no network at view
// time) that shows a scene as shaded solids in the colours of the PNG pictures, the ids as
// labels, the support edges in the paper's colours, a point cloud, and a slider through a plan
// (what earlier steps put away is gone; on safe steps the two hands are markers). What
// `pileplan view` writes (docs/drawing.md). Plain data in, text out: no CLI here.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pileplan/grounding/drawing_camera.h"
#include "pileplan/grounding/point_cloud.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_drawing.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

// A support edge as the viewer draws it: the pictures' arrow (edge_arrow in scene_drawing.h),
// moved a little aside when the reverse edge is drawn too.
struct ViewerEdge {
  int from = 0, to = 0;  // object indices: `from` supports `to`
  SupportLabel label = SupportLabel::kCertain;
  std::optional<double> support_ratio;
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero();
};

// The edges of `graph` (vertices named by object ids) over `scene`, in the graph's (from, to)
// order; `contacts` as analyse_support gives them (may be empty). Throws pileplan::Error as
// drawn_edges() does.
std::vector<ViewerEdge> viewer_edges(const Scene& scene, const SupportGraph& graph,
                                     const std::vector<ContactPair>& contacts,
                                     const std::string& graph_source = "");

// One position of the step slider. Position 0 is the scene before the plan; position k >= 1
// is plan step k about to run: the objects that steps 1..k-1 put away (`put-away`) are gone,
// those lifted and not yet put away are faded (held), the object acted on is outlined in the
// acting hand's colour, and a safe step shows both hands at the poses its details give (the
// acting hand's pre-pose, the securing hand's secure pose).
struct ViewerHand {
  Hand hand = Hand::kRight;
  HandRole role = HandRole::kActing;
  HandTarget target;
};
struct ViewerStep {
  StepSummary summary;    // the step (hands, object, secured); position 0: empty
  std::string title;      // step_title(summary); position 0: "initial scene, N steps"
  std::vector<int> gone;  // object indices, sorted
  std::vector<int> held;  // object indices, sorted
  int acted = -1;         // object index or -1
  std::vector<ViewerHand> hands;
};

// The slider's positions for `plan` over `scene` (plan.size() + 1 of them). Plan names match
// scene ids without regard to case (the planner writes them in lower case). Throws
// pileplan::Error naming `plan_source` and the field (steps[k].arguments[i], steps[k].secured,
// steps[k].details.secure_pose.position, ...) for a name that is neither an object of the
// scene nor a hand, or a pose that is not three finite numbers.
std::vector<ViewerStep> viewer_steps(const Scene& scene, const std::vector<ScenePlanStep>& plan,
                                     const std::string& plan_source = "");

// Points to draw, in the world frame.
struct ViewerCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::array<std::uint8_t, 3>> colours;  // per point, or empty: one grey
};

// The finite points of `cloud` moved into the world by `sensor_in_world` (perception's clouds
// are in the camera frame and its scenes carry the camera's pose, Scene::camera_pose); none: the
// points are in the world already.
ViewerCloud cloud_in_world(const PointCloud& cloud, const std::optional<Pose>& sensor_in_world);

// Every k-th point of `cloud`, k the smallest that leaves at most `max_points` (0: none).
ViewerCloud thin_cloud(const ViewerCloud& cloud, std::size_t max_points);

struct SceneViewerOptions {
  std::string title;  // the page's title and heading; empty: "pileplan view"
  std::optional<SupportGraph> graph;
  std::vector<ContactPair> contacts;      // where the graph's arrows cross (analyse_support's)
  std::string graph_source, plan_source;  // names in error messages
  std::vector<ScenePlanStep> plan;
  ViewerCloud cloud;
  // At most this many points go into the page (thin_cloud); 0: none.
  std::size_t max_cloud_points = 100000;
  // The initial view; none: default_camera(scene, robot_base) for a 4:3 window.
  std::optional<DrawingCamera> camera;
  Eigen::Isometry3d robot_base = Eigen::Isometry3d::Identity();
};

// The page. Deterministic: the same input gives the same bytes. Throws pileplan::Error as
// viewer_edges() and viewer_steps() do, and for an invalid camera.
std::string scene_viewer_html(const Scene& scene, const SceneViewerOptions& options);

// Writes the page to `path` beside its final name and renames it, so a failure never leaves
// half a file. Throws pileplan::Error naming the file when it cannot be written.
void write_scene_viewer(const Scene& scene, const SceneViewerOptions& options,
                        const std::string& path);

// The three.js release the page inlines ("0.170.0").
const char* viewer_three_version();

}  // namespace pileplan::grounding
