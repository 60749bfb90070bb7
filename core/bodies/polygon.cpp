// Simple-polygon geometry: shoelace area, even–odd inclusion, edge distances,
// Green's-theorem area below a level and a validity check.
#include "core/bodies/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace geospar::core {

namespace {

// Signed area: > 0 for counter-clockwise vertices.
double signed_area(const Polygon& polygon) {
  const std::vector<Vec2>& v = polygon.vertices;
  double twice = 0.0;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) twice += cross(v[i], v[(i + 1) % n]);
  return 0.5 * twice;
}

double distance_to_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Sign of cross(b − a, c − a): +1 when c lies left of a→b, −1 right, 0 collinear.
int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double z = cross(b - a, c - a);
  return (z > 0.0) - (z < 0.0);
}

// Whether c, collinear with a and b, lies on the closed segment ab.
bool within(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
         c.y() <= std::max(a.y(), b.y());
}

// Whether the closed segments ab and cd share a point.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = orientation(a, b, c);
  const int o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a);
  const int o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) || (o3 == 0 && within(c, d, a)) ||
         (o4 == 0 && within(c, d, b));
}

}  // namespace

double polygon_area(const Polygon& polygon) { return std::abs(signed_area(polygon)); }

bool polygon_contains(const Polygon& polygon, const Vec2& p) {
  const std::vector<Vec2>& v = polygon.vertices;
  bool inside = false;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % n];
    if (orientation(a, b, p) == 0 && within(a, b, p)) return false;
    // Half-open rule in y: an edge counts when p.y lies in [min y, max y), so a
    // vertex on the ray is counted once.
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x > p.x()) inside = !inside;
    }
  }
  return inside;
}

double distance_to_boundary(const Polygon& polygon, const Vec2& p) {
  const std::vector<Vec2>& v = polygon.vertices;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = v.size(); i < n; ++i) best = std::min(best, distance_to_segment(v[i], v[(i + 1) % n], p));
  return best;
}

double polygon_area_below(const Polygon& polygon, double level) {
  const std::vector<Vec2>& v = polygon.vertices;
  double integral = 0.0;  // ∮ x dy over the edge parts with y ≤ level
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    Vec2 p = v[i];
    Vec2 q = v[(i + 1) % n];
    if (p.y() > level && q.y() > level) continue;
    // Move the end above the level onto it (the edge is then not horizontal).
    if (p.y() > level) p = q + (level - q.y()) / (p.y() - q.y()) * (p - q);
    if (q.y() > level) q = p + (level - p.y()) / (q.y() - p.y()) * (q - p);
    integral += 0.5 * (p.x() + q.x()) * (q.y() - p.y());
  }
  // ∮ x dy is +area for counter-clockwise boundaries, −area for clockwise ones.
  return signed_area(polygon) >= 0.0 ? integral : -integral;
}

void polygon_bounds(const Polygon& polygon, Vec2& lo, Vec2& hi) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  lo = Vec2(inf, inf);
  hi = Vec2(-inf, -inf);
  for (const Vec2& p : polygon.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

std::string polygon_problem(const Polygon& polygon) {
  const std::vector<Vec2>& v = polygon.vertices;
  const std::size_t n = v.size();
  std::ostringstream msg;
  if (n < 3) {
    msg << "a polygon needs at least 3 vertices, this one has " << n;
    return msg.str();
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i].x()) || !std::isfinite(v[i].y())) {
      msg << "vertex " << i << " (" << v[i].x() << ", " << v[i].y() << ") is not finite";
      return msg.str();
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (v[i] == v[j]) {
        msg << "vertices " << i << " and " << j << " are the same point (" << v[i].x() << ", " << v[i].y() << ")";
        return msg.str();
      }
  // Edge i runs from vertex i to vertex i + 1.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec2& c = v[j];
      const Vec2& d = v[(j + 1) % n];
      const bool next = j == i + 1;            // shares vertex i + 1 = j
      const bool previous = (j + 1) % n == i;  // shares vertex i
      bool bad = false;
      // Neighbours a → b → d (or c → a → b) fold back when the far end of one lies
      // on the ray from the shared vertex along the other.
      if (next)
        bad = orientation(a, b, d) == 0 && (a - b).dot(d - b) > 0.0;
      else if (previous)
        bad = orientation(c, d, b) == 0 && (c - d).dot(b - d) > 0.0;
      else
        bad = segments_meet(a, b, c, d);
      if (bad) {
        msg << "edges " << i << "–" << (i + 1) % n << " and " << j << "–" << (j + 1) % n
            << " cross or overlap: the polygon is not simple";
        return msg.str();
      }
    }
  }
  Vec2 lo;
  Vec2 hi;
  polygon_bounds(polygon, lo, hi);
  const double area = polygon_area(polygon);
  if (!(area > 1e-12 * (hi - lo).squaredNorm())) {
    msg << "the polygon has zero area (" << area << " m²)";
    return msg.str();
  }
  return "";
}

}  // namespace geospar::core
