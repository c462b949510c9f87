// Reads back the PNGs that the drawing code writes (decoded with Cairo), to test their pixels.
#pragma once

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pileplan::test {

struct Pixel {
  int r = 0, g = 0, b = 0;
};

class Picture {
 public:
  explicit Picture(const std::vector<std::uint8_t>& png) {
    struct Reader {
      const std::vector<std::uint8_t>* data;
      std::size_t at = 0;
    } reader{&png};
    cairo_surface_t* s = cairo_image_surface_create_from_png_stream(
        [](void* closure, unsigned char* out, unsigned int length) {
          auto* r = static_cast<Reader*>(closure);
          if (r->at + length > r->data->size()) return CAIRO_STATUS_READ_ERROR;
          std::memcpy(out, r->data->data() + r->at, length);
          r->at += length;
          return CAIRO_STATUS_SUCCESS;
        },
        &reader);
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(s);
      throw std::runtime_error("not a PNG");
    }
    width_ = cairo_image_surface_get_width(s);
    height_ = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* d = cairo_image_surface_get_data(s);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        std::uint32_t v;
        std::memcpy(&v, d + y * stride + 4 * x, 4);
        pixels_.push_back({int((v >> 16) & 0xff), int((v >> 8) & 0xff), int(v & 0xff)});
      }
    cairo_surface_destroy(s);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  Pixel at(int x, int y) const { return pixels_.at(static_cast<std::size_t>(y) * width_ + x); }
  Pixel at(double x, double y) const { return at(static_cast<int>(x), static_cast<int>(y)); }
  const std::vector<Pixel>& pixels() const { return pixels_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<Pixel> pixels_;
};

// Hue in degrees, saturation in [0, 1] (HSV).
inline double hue(double r, double g, double b) {
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), c = mx - mn;
  if (c <= 0) return 0;
  double h = mx == r ? std::fmod((g - b) / c, 6.0) : mx == g ? (b - r) / c + 2 : (r - g) / c + 4;
  h *= 60;
  return h < 0 ? h + 360 : h;
}
inline double saturation(double r, double g, double b) {
  const double mx = std::max({r, g, b});
  return mx <= 0 ? 0 : (mx - std::min({r, g, b})) / mx;
}
inline double hue_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360 - d);
}
inline double hue(const Pixel& p) {
  return hue(p.r, p.g, p.b);
}
inline double saturation(const Pixel& p) {
  return saturation(p.r, p.g, p.b);
}

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace pileplan::test
