// Writing an 8-bit RGB image as PNG (libpng), for perception's debug images.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pileplan::grounding {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes per pixel

  RgbImage(int w, int h, std::uint8_t grey) : width(w), height(h), rgb(3 * w * h, grey) {}
  void set(int u, int v, const std::uint8_t* c) {
    if (u < 0 || v < 0 || u >= width || v >= height) return;
    std::uint8_t* p = &rgb[3 * (static_cast<std::size_t>(v) * width + u)];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
};

// Writes beside `path` and renames; throws pileplan::Error naming the file on failure.
void write_png(const RgbImage& image, const std::string& path);

}  // namespace pileplan::grounding
