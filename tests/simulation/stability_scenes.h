// The scenes that a pile at rest must survive: a two-box stack, a plank on two pillars, a board
// leaning on a wall. Every one stands on the example scenes' table (top at z = 0.8 m), with
// objects placed exactly touching. For the stability tests and the settings benchmark.
#pragma once

#include <cmath>
#include <string>

#include "pileplan/grounding/scene.h"

namespace pileplan::test {

inline grounding::Object sim_box(const std::string& id, Eigen::Vector3d extents,
                                 Eigen::Vector3d position, bool is_static = false) {
  grounding::Object o;
  o.id = id;
  o.shape = grounding::ShapeType::kBox;
  o.extents = extents;
  o.position = position;
  o.is_static = is_static;
  return o;
}

inline grounding::Scene sim_table_scene() {
  grounding::Scene s;
  s.objects.push_back(sim_box("table", {0.8, 1.2, 0.04}, {0.8, 0, 0.78}, true));
  return s;
}

inline grounding::Scene two_box_stack() {
  grounding::Scene s = sim_table_scene();
  s.objects.push_back(sim_box("lower", {0.2, 0.15, 0.1}, {0.6, 0, 0.85}));
  s.objects.push_back(sim_box("upper", {0.12, 0.1, 0.08}, {0.6, 0.01, 0.94}));
  return s;
}

inline grounding::Scene plank_on_pillars() {
  grounding::Scene s = sim_table_scene();
  s.objects.push_back(sim_box("pillar_1", {0.06, 0.06, 0.15}, {0.6, -0.1, 0.875}));
  s.objects.push_back(sim_box("pillar_2", {0.06, 0.06, 0.15}, {0.6, 0.1, 0.875}));
  s.objects.push_back(sim_box("plank", {0.08, 0.3, 0.02}, {0.6, 0, 0.96}));
  return s;
}

// A board of 25 x 20 x 1.5 cm stands on its lower edge and leans 20 degrees from vertical
// against a static wall; it needs friction at its foot only (mu >= tan(20°)/2 = 0.18).
inline grounding::Scene board_leaning_on_wall() {
  grounding::Scene s = sim_table_scene();
  const double wall_face = 0.7, tilt = 20 * M_PI / 180, length = 0.25, thick = 0.015;
  s.objects.push_back(sim_box("wall", {0.04, 0.4, 0.3}, {wall_face + 0.02, 0, 0.95}, true));
  grounding::Object board = sim_box("board", {thick, 0.2, length}, {0, 0, 0});
  board.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()));
  // Lowest corner on the table top, the upper outer corner on the wall's face.
  const double cx = wall_face - length / 2 * std::sin(tilt) - thick / 2 * std::cos(tilt);
  const double cz = 0.8 + length / 2 * std::cos(tilt) + thick / 2 * std::sin(tilt);
  board.position = {cx, 0, cz};
  s.objects.push_back(board);
  return s;
}

}  // namespace pileplan::test
