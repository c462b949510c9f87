// Debug output of perception: a coloured segmentation cloud and one image per view.
#include "pileplan/grounding/perception_debug.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "pileplan/error.h"
#include "png_writer.h"

namespace pileplan::grounding {

namespace {

constexpr std::array<std::uint8_t, 3> kTableColour{110, 110, 110};
constexpr std::array<std::uint8_t, 3> kOtherColour{45, 45, 45};
constexpr std::array<std::uint8_t, 3> kOutline{255, 255, 255};

// Per point: the colour and the segment label (index + 1; 0 = none).
struct PointColours {
  std::vector<std::array<std::uint8_t, 3>> colours;
  std::vector<std::uint32_t> labels;
};

PointColours colour_points(const PerceptionResult& r) {
  PointColours c;
  c.colours.assign(r.cloud.size(), kOtherColour);
  c.labels.assign(r.cloud.size(), 0);
  // Table inliers are indices of the cloud the plane was found in, which has the same indices.
  for (std::size_t i : r.table.inliers)
    if (i < c.colours.size()) c.colours[i] = kTableColour;
  for (std::size_t s = 0; s < r.segments.size(); ++s)
    for (std::size_t i : r.segments[s].segment.indices) {
      if (i >= c.colours.size()) continue;
      c.colours[i] = segment_colour(s);
      c.labels[i] = static_cast<std::uint32_t>(s + 1);
    }
  return c;
}

class Projector {
 public:
  Projector(const DebugView& v)
      : camera_from_world_(v.camera_in_world.inverse()), k_(v.intrinsics) {}
  // Pixel and depth of a world point; false behind the camera.
  bool project(const Eigen::Vector3d& world, int& u, int& v, double& depth) const {
    const Eigen::Vector3d p = camera_from_world_ * world;
    if (!(p.z() > 1e-6)) return false;
    const double fu = k_.fx * p.x() / p.z() + k_.cx, fv = k_.fy * p.y() / p.z() + k_.cy;
    if (!std::isfinite(fu) || !std::isfinite(fv) || std::abs(fu) > 1e6 || std::abs(fv) > 1e6)
      return false;
    u = static_cast<int>(std::lround(fu));
    v = static_cast<int>(std::lround(fv));
    depth = p.z();
    return true;
  }
  const CameraIntrinsics& intrinsics() const { return k_; }

 private:
  Eigen::Isometry3d camera_from_world_;
  CameraIntrinsics k_;
};

void draw_segment(RgbImage& img, const Projector& cam, const Eigen::Vector3d& a,
                  const Eigen::Vector3d& b) {
  constexpr int kSteps = 200;
  for (int s = 0; s <= kSteps; ++s) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(s) / kSteps);
    int u = 0, v = 0;
    double d = 0;
    if (!cam.project(p, u, v, d)) continue;
    for (int du = 0; du <= 1; ++du)
      for (int dv = 0; dv <= 1; ++dv) img.set(u + du, v + dv, kOutline.data());
  }
}

void draw_circle(RgbImage& img, const Projector& cam, const Eigen::Isometry3d& frame, double r,
                 double z, int axis_a, int axis_b) {
  constexpr int kSides = 48;
  for (int i = 0; i < kSides; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), q = Eigen::Vector3d::Zero();
    const double t0 = 2 * M_PI * i / kSides, t1 = 2 * M_PI * (i + 1) / kSides;
    p[axis_a] = r * std::cos(t0);
    p[axis_b] = r * std::sin(t0);
    q[axis_a] = r * std::cos(t1);
    q[axis_b] = r * std::sin(t1);
    const int axis_c = 3 - axis_a - axis_b;
    p[axis_c] = q[axis_c] = z;
    draw_segment(img, cam, frame * p, frame * q);
  }
}

void outline(RgbImage& img, const Projector& cam, const Object& o) {
  const Eigen::Isometry3d pose = o.pose();
  switch (o.shape) {
    case ShapeType::kBox: {
      const Eigen::Vector3d h = o.extents / 2;
      auto corner = [&](int c) {
        return pose * Eigen::Vector3d((c & 1 ? 1 : -1) * h.x(), (c & 2 ? 1 : -1) * h.y(),
                                      (c & 4 ? 1 : -1) * h.z());
      };
      for (int c = 0; c < 8; ++c)
        for (int bit : {1, 2, 4})
          if (!(c & bit)) draw_segment(img, cam, corner(c), corner(c | bit));
      break;
    }
    case ShapeType::kCylinder:
      for (double z : {-o.height / 2, o.height / 2}) draw_circle(img, cam, pose, o.radius, z, 0, 1);
      for (int k = 0; k < 4; ++k) {
        const double t = M_PI / 2 * k;
        const Eigen::Vector3d side(o.radius * std::cos(t), o.radius * std::sin(t), 0);
        draw_segment(img, cam, pose * (side - Eigen::Vector3d(0, 0, o.height / 2)),
                     pose * (side + Eigen::Vector3d(0, 0, o.height / 2)));
      }
      break;
    case ShapeType::kSphere:
      draw_circle(img, cam, pose, o.radius, 0, 0, 1);
      draw_circle(img, cam, pose, o.radius, 0, 1, 2);
      draw_circle(img, cam, pose, o.radius, 0, 0, 2);
      break;
  }
}

RgbImage render_view(const PerceptionResult& r, const PointColours& c, const DebugView& view) {
  const Projector cam(view);
  const CameraIntrinsics& k = cam.intrinsics();
  RgbImage img(k.width, k.height, 0);
  std::vector<double> depth(static_cast<std::size_t>(k.width) * k.height,
                            std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < r.cloud.size(); ++i) {
    const Eigen::Vector3f& p = r.cloud.points[i];
    if (!p.allFinite()) continue;
    int u = 0, v = 0;
    double d = 0;
    if (!cam.project(p.cast<double>(), u, v, d)) continue;
    if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
    double& zbuf = depth[static_cast<std::size_t>(v) * k.width + u];
    if (d >= zbuf) continue;
    zbuf = d;
    img.set(u, v, c.colours[i].data());
  }
  for (const PerceivedSegment& s : r.segments)
    if (s.fitted) outline(img, cam, s.shape.object);
  return img;
}

}  // namespace

std::array<std::uint8_t, 3> segment_colour(std::size_t i) {
  // Hues spaced by the golden angle, full saturation: neighbours in index look different.
  const double h = std::fmod(0.1 + 0.618033988749895 * static_cast<double>(i), 1.0) * 6;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double v = 1.0, s = 0.85;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double rgb[3];
  switch (sector) {
    case 0:
      rgb[0] = v, rgb[1] = t, rgb[2] = p;
      break;
    case 1:
      rgb[0] = q, rgb[1] = v, rgb[2] = p;
      break;
    case 2:
      rgb[0] = p, rgb[1] = v, rgb[2] = t;
      break;
    case 3:
      rgb[0] = p, rgb[1] = q, rgb[2] = v;
      break;
    case 4:
      rgb[0] = t, rgb[1] = p, rgb[2] = v;
      break;
    default:
      rgb[0] = v, rgb[1] = p, rgb[2] = q;
      break;
  }
  return {static_cast<std::uint8_t>(std::lround(rgb[0] * 255)),
          static_cast<std::uint8_t>(std::lround(rgb[1] * 255)),
          static_cast<std::uint8_t>(std::lround(rgb[2] * 255))};
}

std::vector<std::string> write_perception_debug(const PerceptionResult& result,
                                                const std::vector<DebugView>& views,
                                                const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error(SourceLocation{dir, 0, 0, ""}, "cannot create the debug folder");
  std::vector<std::string> written;
  const PointColours c = colour_points(result);

  PointCloud coloured = result.cloud;
  coloured.colours = c.colours;
  coloured.labels = c.labels;
  const std::string cloud_path = (std::filesystem::path(dir) / "segments.pcd").string();
  save_point_cloud(coloured, cloud_path);
  written.push_back(cloud_path);

  for (const DebugView& v : views) {
    const std::string path = (std::filesystem::path(dir) / (v.name + ".png")).string();
    write_png(render_view(result, c, v), path);
    written.push_back(path);
  }
  return written;
}

}  // namespace pileplan::grounding
