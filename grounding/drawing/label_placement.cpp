#include "label_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pileplan::grounding {

namespace {

bool inside_convex(const Polygon2& poly, const Eigen::Vector2d& p) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    if ((b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x()) < 0) return false;
  }
  return true;
}

// Chamfer distance (in cells, 3-4 weights / 3) from each cell of `mask` to the nearest cell
// outside it; cells beyond the grid count as outside.
std::vector<double> clearance(const std::vector<bool>& mask, int cols, int rows) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> d(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) d[i] = mask[i] ? kInf : 0;
  auto at = [&](int x, int y) -> double {
    if (x < 0 || y < 0 || x >= cols || y >= rows) return 0;
    return d[static_cast<std::size_t>(y) * cols + x];
  };
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      double& v = d[static_cast<std::size_t>(y) * cols + x];
      if (v == 0) continue;
      v = std::min(
          {v, at(x - 1, y) + 3, at(x, y - 1) + 3, at(x - 1, y - 1) + 4, at(x + 1, y - 1) + 4});
    }
  for (int y = rows - 1; y >= 0; --y)
    for (int x = cols - 1; x >= 0; --x) {
      double& v = d[static_cast<std::size_t>(y) * cols + x];
      if (v == 0) continue;
      v = std::min(
          {v, at(x + 1, y) + 3, at(x, y + 1) + 3, at(x + 1, y + 1) + 4, at(x - 1, y + 1) + 4});
    }
  for (double& v : d) v /= 3;
  return d;
}

Eigen::AlignedBox2d box_at(const Eigen::Vector2d& centre, const Eigen::Vector2d& size) {
  return {centre - size / 2, centre + size / 2};
}

bool overlaps(const Eigen::AlignedBox2d& a, const std::vector<Eigen::AlignedBox2d>& others) {
  for (const Eigen::AlignedBox2d& b : others)
    if (!a.intersection(b).isEmpty() && a.intersection(b).volume() > 0) return true;
  return false;
}

}  // namespace

std::vector<int> visible_owner(const std::vector<ProjectedObject>& objects,
                               const CameraProjection& camera, int step, int& cols, int& rows) {
  cols = (camera.width() + step - 1) / step;
  rows = (camera.height() + step - 1) / step;
  std::vector<int> owner(static_cast<std::size_t>(cols) * rows, -1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const Eigen::Vector2d p((x + 0.5) * step, (y + 0.5) * step);
      const Eigen::Vector3d dir = camera.ray(p);
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < static_cast<int>(objects.size()); ++k) {
        const ProjectedObject& o = objects[k];
        if (!o.in_view() || !o.bounds.contains(p) || !inside_convex(o.outline, p)) continue;
        const auto t = ray_entry(o.mesh, camera.eye(), dir);
        if (t && *t < best) {
          best = *t;
          owner[static_cast<std::size_t>(y) * cols + x] = k;
        }
      }
    }
  return owner;
}

std::vector<std::optional<Eigen::Vector2d>> place_labels(
    const std::vector<ProjectedObject>& objects, const std::vector<Eigen::Vector2d>& sizes,
    const CameraProjection& camera, const std::vector<Eigen::AlignedBox2d>& reserved) {
  const int n = static_cast<int>(objects.size());
  std::vector<std::optional<Eigen::Vector2d>> result(n);
  const int step = std::max(2, std::min(camera.width(), camera.height()) / 240);
  int cols = 0, rows = 0;
  const std::vector<int> owner = visible_owner(objects, camera, step, cols, rows);

  struct Candidate {
    double score;
    Eigen::Vector2d centre;
  };
  std::vector<std::vector<Candidate>> candidates(n);
  for (int k = 0; k < n; ++k) {
    std::vector<bool> mask(owner.size());
    bool any = false;
    for (std::size_t c = 0; c < owner.size(); ++c) any |= (mask[c] = owner[c] == k);
    if (!any) continue;
    const std::vector<double> clear = clearance(mask, cols, rows);
    const Eigen::Vector2d want =
        camera.project(objects[k].centre).value_or(objects[k].bounds.center());
    // Deep enough to hold the label's height, then as much of its width as the part allows,
    // then near the projected centre.
    const double need = sizes[k].y() / 2 + 2, wide = sizes[k].x() / 2 + 2;
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * cols + x;
        if (!mask[c]) continue;
        const Eigen::Vector2d p((x + 0.5) * step, (y + 0.5) * step);
        const double depth = clear[c] * step;
        candidates[k].push_back(
            {std::min(depth, need) * 1e4 + std::min(depth, wide) * 1e2 - (p - want).norm(), p});
      }
    std::stable_sort(candidates[k].begin(), candidates[k].end(),
                     [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  }

  // The objects with the least visible area first: they have the fewest places.
  std::vector<int> order;
  for (int k = 0; k < n; ++k)
    if (!candidates[k].empty()) order.push_back(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return candidates[a].size() < candidates[b].size(); });
  std::vector<Eigen::AlignedBox2d> taken = reserved;
  const Eigen::Vector2d picture(camera.width(), camera.height());
  for (int k : order) {
    auto fit = [&](Eigen::Vector2d c) {  // keep the box inside the picture
      const Eigen::Vector2d half = sizes[k] / 2;
      for (int i = 0; i < 2; ++i)
        c[i] = std::clamp(c[i], half[i] + 1, std::max(half[i] + 1, picture[i] - half[i] - 1));
      return c;
    };
    std::optional<Eigen::Vector2d> chosen;
    for (const Candidate& cand : candidates[k]) {
      const Eigen::Vector2d c = fit(cand.centre);
      if (!overlaps(box_at(c, sizes[k]), taken)) {
        chosen = c;
        break;
      }
    }
    if (!chosen) chosen = fit(candidates[k].front().centre);
    taken.push_back(box_at(*chosen, sizes[k]));
    result[k] = chosen;
  }
  return result;
}

}  // namespace pileplan::grounding
