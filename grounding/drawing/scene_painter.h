// Paints a scene picture on a Cairo context: the one drawing path behind every output format.
// Only a pointer to Cairo's context crosses this header, so Cairo's headers stay in the .cpp.
#pragma once

#include "pileplan/grounding/scene_drawing.h"

using cairo_t = struct _cairo;

namespace pileplan::grounding {

// Paints on `cr`, whose user space is the picture's pixels (options.width x options.height).
// Checks the options as picture_camera() does.
void paint_scene(cairo_t* cr, const Scene& scene, const SceneDrawingOptions& options);

}  // namespace pileplan::grounding
