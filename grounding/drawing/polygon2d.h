// Small plane geometry on picture coordinates: hulls, clipping, areas.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pileplan::grounding {

using Polygon2 = std::vector<Eigen::Vector2d>;

// Convex hull, counter-clockwise in a y-up frame (Andrew's monotone chain); collinear points
// dropped.
Polygon2 convex_hull(Polygon2 points);

// The part of convex `subject` inside convex `clip` (both with the same orientation as
// convex_hull gives).
Polygon2 clip_convex(const Polygon2& subject, const Polygon2& clip);

double signed_area(const Polygon2& polygon);
Eigen::Vector2d centroid(const Polygon2& polygon);  // area centroid; vertex mean when degenerate

}  // namespace pileplan::grounding
