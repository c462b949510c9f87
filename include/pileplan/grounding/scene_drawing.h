// Pictures of scenes: every object a shaded solid in its own colour, seen from a perspective
// camera, with overlays for plan storyboards (hand targets, what fell, what was removed, a
// title). One drawing code for `pileplan draw` and for the storyboards of executed plans
// (docs/drawing.md). Cairo stays inside the library's sources.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pileplan/grounding/drawing_camera.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

// A colour with components in [0, 1].
struct Rgb {
  double r = 0, g = 0, b = 0;
};

// The colour of object `index`: static objects grey; the others take the k-th colour of a
// fixed palette of distinct hues, k counting the non-static objects before `index`, so that a
// scene keeps its colours as long as its objects keep their order. Faces are this colour
// times their shading (the hue stays).
Rgb object_colour(const Scene& scene, int index);
Rgb background_colour();

enum class HandRole { kActing, kSecuring };
Rgb hand_colour(HandRole role);
Rgb fell_colour();
// Support edges in the paper's colours: certain black, unknown blue, uncertain red (dashed).
Rgb edge_colour(SupportLabel label);
// The mark of an edge that differs from the truth (missed, or not in the truth).
Rgb mismatch_colour();

// Compared with ground truth: an edge of the truth that the hypothesis lacks (drawn in the
// truth's panel), or one of the hypothesis that the truth lacks.
enum class EdgeMark { kNone, kMissed, kFalse };

// A support edge drawn as an arrow from inside the supporter, through the contact region, into
// the supported object.
struct DrawnEdge {
  int from = 0, to = 0;  // object indices: `from` supports `to`
  SupportLabel label = SupportLabel::kCertain;
  std::optional<double> support_ratio;  // UD's r_s, written beside the edge
  EdgeMark mark = EdgeMark::kNone;
  // Centre of the objects' contact region [world]; none: halfway between their centres.
  std::optional<Eigen::Vector3d> contact;
};

// The edges of `graph` (vertices named by object ids) over `scene`, with the centres of the
// contact regions in `contacts` (analyse_support's). Throws pileplan::Error naming `source`
// and the vertex (objects[i]) when the graph names an object that the scene lacks; a hand
// ("left", "right": a corrected graph's holder) is left out.
std::vector<DrawnEdge> drawn_edges(const Scene& scene, const SupportGraph& graph,
                                   const std::vector<ContactPair>& contacts,
                                   const std::string& source = "");
// Where the edge's arrow starts and ends (world): from inside the supporter, through the contact
// centre, into the supported object, at most 5 cm into each; a static supporter (a table, its
// centre far to the side) is entered straight against the supported object. The pictures and
// the viewer draw the same arrows.
std::pair<Eigen::Vector3d, Eigen::Vector3d> edge_arrow(const Scene& scene, const DrawnEdge& edge);

// A hand's target as an arrow that ends at the target position, coming along the approach
// direction, labelled with the hand ("left", "right") and its role.
struct HandMarker {
  Hand hand = Hand::kRight;
  HandRole role = HandRole::kActing;
  HandTarget target;
};

struct SceneDrawingOptions {
  int width = 960;
  int height = 720;
  // Without a camera: default_camera(scene, robot_base, width / height, default_view, hidden,
  // the hand markers' arrows).
  std::optional<DrawingCamera> camera;
  Eigen::Isometry3d robot_base = Eigen::Isometry3d::Identity();
  DefaultViewParams default_view;

  bool labels = false;  // each object's id on a visible part of it
  std::string title;    // one line at the top; empty: none

  // Object indices into the scene. Storyboards pass the whole scene at every step (poses as
  // they are after the step) so that each object keeps its colour.
  std::vector<int> hidden;       // not drawn (gone in an earlier step)
  std::vector<int> removed;      // faded ghost at its pose in the scene (gone in this step)
  std::vector<int> fallen;       // outlined in fell_colour() (fell in this step)
  std::vector<int> highlighted;  // outlined in the acting hand's colour (acted on)
  std::vector<HandMarker> hands;
  std::vector<DrawnEdge> edges;  // support edges, over the objects
  // A perceived cloud drawn under the shapes (world frame), the shapes then half transparent.
  std::vector<Eigen::Vector3f> cloud;
  std::vector<std::array<std::uint8_t, 3>> cloud_colours;  // per point, or empty: grey
  bool legend = true;  // a key to the overlays that the picture uses (none without overlays)
};

// The camera the picture uses: options.camera, or the default view of the scene and the hand
// markers. Storyboards take it once from their first step and pass it to every step, so that
// the view stays put while objects leave. Throws pileplan::Error for a size outside
// 16..8192 px, an index out of range, an invalid camera or a camera inside an object.
DrawingCamera picture_camera(const Scene& scene, const SceneDrawingOptions& options);

// The picture as PNG bytes. Deterministic: the same input gives the same bytes. Throws
// pileplan::Error as picture_camera() does.
std::vector<std::uint8_t> render_scene_png(const Scene& scene, const SceneDrawingOptions& options);

enum class PictureFormat { kPng, kSvg, kPdf };
// From a file name's extension (.png, .svg, .pdf, any case); throws pileplan::Error naming the
// file for another one.
PictureFormat picture_format_for(const std::string& path);

// One picture of several panels side by side (e.g. the hypothesis and the truth), each drawn
// with its own options (its width and height; the picture is as high as the highest). SVG keeps
// text searchable: every object is a group `<g id="object-ID">` with a `<title>` and its label
// as `<text>`, every edge a `<g class="edge">` with a `<title>` ("a supports b: uncertain").
std::vector<std::uint8_t> render_scene_picture(const Scene& scene,
                                               const std::vector<SceneDrawingOptions>& panels,
                                               PictureFormat format);
// Writes it beside `path` and renames it; the format from the extension. Throws
// pileplan::Error naming the file.
void write_scene_picture(const Scene& scene, const std::vector<SceneDrawingOptions>& panels,
                         const std::string& path);
// The same in the given format, whatever the name says (storyboards write step_001.png, ...).
void write_scene_picture(const Scene& scene, const std::vector<SceneDrawingOptions>& panels,
                         const std::string& path, PictureFormat format);

// Writes the picture to `path` beside its final name and renames it, so a failure never leaves
// half a file. Throws pileplan::Error naming the file when it cannot be written.
void write_scene_png(const Scene& scene, const SceneDrawingOptions& options,
                     const std::string& path);

// The title of a storyboard picture, e.g.
// "step 3: lift box_2 (right), left secures box_4 — box_7 fell".
struct StepSummary {
  int step = 0;
  std::string action;  // "lift", "push", "put-away", ...
  std::string object;
  std::optional<Hand> acting;
  std::optional<Hand> securing;  // safe steps
  std::string secured;
  std::vector<std::string> fallen;
  std::string note;  // appended after a dash, e.g. "blocked: box_12 above cyl_5"
};
std::string step_title(const StepSummary& step);

}  // namespace pileplan::grounding
