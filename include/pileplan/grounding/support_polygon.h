// Support polygons for uncertainty detection (paper Sec. III-C, Fig. 4), computed with CGAL.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// A convex polygon in the ground plane (x, y), counter-clockwise.
using GroundPolygon = std::vector<Eigen::Vector2d>;

// P_A: the convex hull of the object projected along gravity. Round outlines (cylinder caps,
// the sphere's silhouette) are regular polygons of `sides` vertices inscribed in the circle.
GroundPolygon ground_projection(const Object& object, int sides);

double polygon_area(const GroundPolygon& polygon);

// The support polygon P_s: the convex hull of the intersections P_A ∩ P_C over the supporters C.
GroundPolygon support_polygon(const Object& object, const std::vector<const Object*>& supporters,
                              int sides);

// r_s = area(P_s) / area(P_A), in [0, 1] (eq. 3).
double support_area_ratio(const Object& object, const std::vector<const Object*>& supporters,
                          int sides);

}  // namespace pileplan::grounding
