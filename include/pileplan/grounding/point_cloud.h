// Point clouds as perception reads them: plain storage without PCL types, so that callers and
// tests need no PCL header. Loading goes through PCL's I/O (PCD and PLY).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pileplan::grounding {

struct PointCloud {
  // Organised clouds (height > 1) keep every pixel, NaN coordinates marking invalid ones, so
  // that point index = v * width + u. Unorganised clouds (height == 1) hold only finite points.
  int width = 0;
  int height = 1;
  std::vector<Eigen::Vector3f> points;               // metres, in the sensor's (or world) frame
  std::vector<std::array<std::uint8_t, 3>> colours;  // r, g, b; empty when the file has none
  std::vector<std::uint32_t> labels;                 // per point; empty when the file has none

  bool organised() const { return height > 1; }
  bool has_colours() const { return !colours.empty(); }
  bool has_labels() const { return !labels.empty(); }
  std::size_t size() const { return points.size(); }
  std::size_t finite_count() const;
};

// Reads a PCD (any PCL data encoding: ascii, binary, binary_compressed) or PLY file. Accepts the
// fields x y z, optionally rgb or rgba, optionally label (as written by PCL or by
// `pileplan render`). Unorganised input drops non-finite points. Throws pileplan::Error naming
// the file for a missing/unreadable file, a file without x y z, an empty cloud or a cloud
// without a single finite point.
PointCloud load_point_cloud(const std::string& path);

// Writes an unorganised or organised cloud as binary PCD with fields x y z rgb (colours, when
// present) and label (when present), via PCL. Used for debug output.
void save_point_cloud(const PointCloud& cloud, const std::string& path);

}  // namespace pileplan::grounding
