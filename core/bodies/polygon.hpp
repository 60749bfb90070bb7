// Simple polygons for insertion regions (boxes, trenches): area, inclusion, distance
// to the boundary, area below a level and a check that a polygon is usable.
#pragma once

#include <string>
#include <vector>

#include "core/storage/vec2.hpp"

namespace geospar::core {

// A simple polygon, vertices in either orientation, closed implicitly (the last
// vertex joins the first). polygon_problem says whether it is usable; the other
// functions assume it is.
struct Polygon {
  std::vector<Vec2> vertices;  // m
};

// |Σ cross(v_i, v_{i+1})| / 2 (shoelace), > 0 whatever the orientation.
double polygon_area(const Polygon& polygon);

// Whether p lies strictly inside (even–odd rule on a horizontal ray); false on an edge.
bool polygon_contains(const Polygon& polygon, const Vec2& p);

// Distance from p to the nearest point of any edge, m (inside or outside).
double distance_to_boundary(const Polygon& polygon, const Vec2& p);

// Area of polygon ∩ {y ≤ level}, m², for any simple polygon (convex or not). By
// Green's theorem the area is |∮ x dy| over the boundary of the clipped polygon; the
// pieces of that boundary on the line y = level have dy = 0, so the sum runs over
// the parts of the edges with y ≤ level only: Σ (x_p + x_q)/2 · (y_q − y_p).
double polygon_area_below(const Polygon& polygon, double level);

// Smallest axis-aligned box holding the vertices.
void polygon_bounds(const Polygon& polygon, Vec2& lo, Vec2& hi);

// "" when the polygon is usable, else a sentence naming the first problem found, in
// this order: fewer than 3 vertices, a vertex that is not finite, a repeated vertex,
// two edges that cross or touch (other than neighbours at their shared vertex) or
// neighbours that fold back on each other, zero area (below 1e-12 of the squared
// diagonal of its bounds). O(n²) in the number of vertices.
std::string polygon_problem(const Polygon& polygon);

}  // namespace geospar::core
