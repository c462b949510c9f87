// Paints a scene picture on a Cairo context: the one drawing path behind every output format.
// Only a pointer to Cairo's context crosses this header, so Cairo's headers stay in the .cpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pileplan/grounding/scene_drawing.h"
#include "polygon2d.h"

using cairo_t = struct _cairo;

namespace pileplan::grounding {

// What a picture shows where, for formats that carry more than pixels (SVG: searchable text,
// groups named by object ids). Picture coordinates of the panel.
struct PaintedItem {
  std::string id;                           // object id, or "a->b" for an edge
  std::string title;                        // the tooltip text
  Polygon2 outline;                         // objects: the silhouette; edges: the arrow's two ends
  std::optional<Eigen::Vector2d> label_at;  // centre of the label drawn for it
  double font_size = 0;
};
struct PaintedScene {
  std::vector<PaintedItem> objects, edges;
  std::string title;
};

// Paints on `cr`, whose user space is the picture's pixels (options.width x options.height).
// Checks the options as picture_camera() does. `painted` (may be null) receives what went where.
void paint_scene(cairo_t* cr, const Scene& scene, const SceneDrawingOptions& options,
                 PaintedScene* painted = nullptr);

}  // namespace pileplan::grounding
