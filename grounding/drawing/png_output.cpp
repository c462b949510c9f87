// Scene pictures as PNG: an image surface painted by the scene painter, encoded by Cairo.
#include <cairo.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "pileplan/error.h"
#include "pileplan/grounding/scene_drawing.h"
#include "scene_painter.h"

namespace pileplan::grounding {

namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(closure);
  out->insert(out->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::vector<std::uint8_t> render_scene_png(const Scene& scene, const SceneDrawingOptions& options) {
  picture_camera(scene, options);  // before allocating a surface of the asked size
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, options.width, options.height),
      cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(std::string("scene drawing: cannot create the picture: ") +
                cairo_status_to_string(cairo_surface_status(surface.get())));
  {
    const std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                                cairo_destroy);
    paint_scene(cr.get(), scene, options);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
      throw Error(std::string("scene drawing: ") + cairo_status_to_string(cairo_status(cr.get())));
  }
  cairo_surface_flush(surface.get());
  std::vector<std::uint8_t> png;
  const cairo_status_t st = cairo_surface_write_to_png_stream(surface.get(), append, &png);
  if (st != CAIRO_STATUS_SUCCESS)
    throw Error(std::string("scene drawing: PNG encoding failed: ") + cairo_status_to_string(st));
  return png;
}

void write_scene_png(const Scene& scene, const SceneDrawingOptions& options,
                     const std::string& path) {
  const std::vector<std::uint8_t> png = render_scene_png(scene, options);
  // Beside the final name (same file system, so rename is atomic), unique per process.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  auto fail = [&](const std::string& what, int err) {
    std::remove(tmp.c_str());
    throw Error(SourceLocation{path, 0, 0, ""}, what + ": " + std::strerror(err));
  };
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail("cannot open file for writing", errno);
  const bool written = std::fwrite(png.data(), 1, png.size(), f) == png.size();
  const int write_errno = errno;
  if (std::fclose(f) != 0 || !written) fail("cannot write file", written ? errno : write_errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot write file", errno);
}

}  // namespace pileplan::grounding
