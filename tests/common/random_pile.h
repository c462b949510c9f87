// Seeded random piles on a table: columns of stacked boxes and cylinders, some capped with a
// sphere, close enough that neighbouring columns touch at times. For tests and benchmarks.
#pragma once

#include <cmath>
#include <random>
#include <string>

#include "pileplan/grounding/scene.h"

namespace pileplan::test {

inline grounding::Scene random_pile(int num_objects, unsigned seed) {
  using grounding::Object;
  using grounding::ShapeType;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };

  grounding::Scene scene;
  const int columns = std::max(1, (num_objects - 1 + 2) / 3);
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(columns))));
  const double spacing = 0.11;
  Object table;
  table.id = "table";
  table.extents = {side * spacing + 0.2, side * spacing + 0.2, 0.04};
  table.position = {0, 0, -0.02};
  table.is_static = true;
  scene.objects.push_back(table);

  int made = 1, column = 0;
  while (made < num_objects) {
    const double cx = (column % side - (side - 1) / 2.0) * spacing;
    const double cy = (column / side - (side - 1) / 2.0) * spacing;
    ++column;
    double top = 0;
    const int height = 1 + static_cast<int>(unit(rng) * 4);
    for (int level = 0; level < height && made < num_objects; ++level, ++made) {
      Object o;
      o.id = "o";
      o.id += std::to_string(made);  // not "o" + s: GCC 12 warns falsely (-Wrestrict)
      const double kind = unit(rng);
      const double x = cx + uniform(-0.015, 0.015), y = cy + uniform(-0.015, 0.015);
      if (kind < 0.7) {
        o.shape = ShapeType::kBox;
        o.extents = {uniform(0.05, 0.1), uniform(0.05, 0.1), uniform(0.03, 0.08)};
        o.orientation =
            Eigen::Quaterniond(Eigen::AngleAxisd(uniform(-0.3, 0.3), Eigen::Vector3d::UnitZ()));
        o.position = {x, y, top + o.extents.z() / 2};
        top += o.extents.z();
      } else if (kind < 0.9 || level + 1 < height) {
        o.shape = ShapeType::kCylinder;
        o.radius = uniform(0.025, 0.045);
        o.height = uniform(0.04, 0.1);
        o.position = {x, y, top + o.height / 2};
        top += o.height;
      } else {
        o.shape = ShapeType::kSphere;
        o.radius = uniform(0.02, 0.04);
        o.position = {x, y, top + o.radius};
        top += 2 * o.radius;
      }
      scene.objects.push_back(o);
    }
  }
  return scene;
}

}  // namespace pileplan::test
