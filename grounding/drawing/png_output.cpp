// Scene pictures as PNG: the one-panel case of picture_output.cpp.
#include "pileplan/grounding/scene_drawing.h"

namespace pileplan::grounding {

std::vector<std::uint8_t> render_scene_png(const Scene& scene, const SceneDrawingOptions& options) {
  return render_scene_picture(scene, {options}, PictureFormat::kPng);
}

void write_scene_png(const Scene& scene, const SceneDrawingOptions& options,
                     const std::string& path) {
  write_scene_picture(scene, {options}, path, PictureFormat::kPng);
}

}  // namespace pileplan::grounding
