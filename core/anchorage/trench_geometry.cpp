// Polygons and polylines of the anchorage test (trench_geometry.hpp).
#include "core/anchorage/trench_geometry.hpp"

#include <cmath>
#include <stdexcept>

namespace geospar::core {

AnchorageShape anchorage_shape(const std::string& keyword) {
  if (keyword == "runout") return AnchorageShape::runout;
  if (keyword == "L") return AnchorageShape::l_shaped;
  if (keyword == "V") return AnchorageShape::v_shaped;
  throw std::invalid_argument("unknown anchorage shape '" + keyword + "' (runout, L or V)");
}

std::string anchorage_keyword(AnchorageShape shape) {
  switch (shape) {
    case AnchorageShape::runout:
      return "runout";
    case AnchorageShape::l_shaped:
      return "L";
    case AnchorageShape::v_shaped:
      return "V";
  }
  return "";
}

std::string geometry_problem(const AnchorageGeometry& g) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(g.runout_length)) return "the run-out length L must be positive";
  if (!positive(g.cover_height)) return "the cover height H must be positive";
  if (!positive(g.back_length)) return "the box must extend behind the anchorage (back_length > 0)";
  if (!positive(g.base_depth)) return "the foundation must extend below the anchorage (base_depth > 0)";
  if (g.has_trench() && !(positive(g.trench_depth) && positive(g.trench_width)))
    return "a trench needs a positive depth D and width B";
  return "";
}

std::vector<Vec2> trench_outline(const AnchorageGeometry& g) {
  const double L = g.runout_length, B = g.trench_width, D = g.trench_depth, s = g.surface();
  switch (g.shape) {
    case AnchorageShape::runout:
      return {};
    case AnchorageShape::l_shaped:
      return {{L, s}, {L, s - D}, {L + B, s - D}, {L + B, s}};
    case AnchorageShape::v_shaped:
      return {{L, s}, {L + 0.5 * B, s - D}, {L + B, s}};
  }
  return {};
}

Polygon box_region(const AnchorageGeometry& g, double top) {
  const double W = g.box_length();
  Polygon p;
  p.vertices = {{0.0, 0.0}, {W, 0.0}, {W, top}, {0.0, top}};
  return p;
}

Polygon trench_cut(const AnchorageGeometry& g, double top) {
  Polygon p;
  const std::vector<Vec2> trench = trench_outline(g);
  if (trench.empty()) return p;
  // Counter-clockwise: down from above the near top corner, along the faces, up over the far one.
  p.vertices.emplace_back(trench.front().x(), top);
  for (const Vec2& v : trench)
    if (v.y() < top) p.vertices.push_back(v);
  p.vertices.emplace_back(trench.back().x(), top);
  return p;
}

Polygon foundation_region(const AnchorageGeometry& g, double top) {
  const double W = g.box_length();
  Polygon p;
  p.vertices = {{0.0, 0.0}, {W, 0.0}, {W, top}};
  const std::vector<Vec2> trench = trench_outline(g);
  if (!trench.empty()) {  // counter-clockwise: the trench from its far top corner back to the near one
    p.vertices.emplace_back(trench.back().x(), top);
    for (auto v = trench.rbegin(); v != trench.rend(); ++v) p.vertices.push_back(*v);
    p.vertices.emplace_back(trench.front().x(), top);
  }
  p.vertices.emplace_back(0.0, top);
  // Drop vertices that repeat their predecessor (top == s puts the trench corners there).
  std::vector<Vec2> distinct;
  for (const Vec2& v : p.vertices)
    if (distinct.empty() || (v - distinct.back()).norm() > 0.0) distinct.push_back(v);
  p.vertices = distinct;
  return p;
}

namespace {

// The intersection of the lines p + t·u and q + t·w (not parallel).
Vec2 intersect(const Vec2& p, const Vec2& u, const Vec2& q, const Vec2& w) {
  const double cross = u.x() * w.y() - u.y() * w.x();
  const Vec2 d = q - p;
  const double t = (d.x() * w.y() - d.y() * w.x()) / cross;
  return p + t * u;
}

// The line the sheet follows: the run-out's surface from the front wall, then the
// trench's faces (L: the near face down to the bottom; V: both faces).
std::vector<Vec2> sheet_line(const AnchorageGeometry& g) {
  std::vector<Vec2> line = {{0.0, g.surface()}, {g.runout_length, g.surface()}};
  const std::vector<Vec2> trench = trench_outline(g);
  if (g.shape == AnchorageShape::l_shaped) line.push_back(trench[1]);  // down the near face only
  if (g.shape == AnchorageShape::v_shaped) line.insert(line.end(), trench.begin() + 1, trench.end());
  return line;
}

}  // namespace

std::vector<Vec2> offset_polyline(const std::vector<Vec2>& line, double offset) {
  const std::size_t n = line.size();
  std::vector<Vec2> dir(n - 1), shift(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    dir[k] = (line[k + 1] - line[k]).normalized();
    shift[k] = offset * Vec2(-dir[k].y(), dir[k].x());
  }
  std::vector<Vec2> moved = {line[0] + shift[0]};
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double cross = dir[k - 1].x() * dir[k].y() - dir[k - 1].y() * dir[k].x();
    moved.push_back(std::abs(cross) < 1e-12
                        ? Vec2(line[k] + shift[k])
                        : intersect(line[k - 1] + shift[k - 1], dir[k - 1], line[k] + shift[k], dir[k]));
  }
  moved.push_back(line[n - 1] + shift[n - 2]);
  return moved;
}

Polygon trench_backfill_region(const AnchorageGeometry& g, double top, double clearance) {
  Polygon p;
  const std::vector<Vec2> trench = trench_outline(g);
  if (trench.empty()) return p;
  p.vertices = offset_polyline(trench, clearance);  // down the near face, up the far one
  p.vertices.insert(p.vertices.end(), {{p.vertices.back().x(), top}, {p.vertices.front().x(), top}});
  return p;
}

Polygon cover_region(const AnchorageGeometry& g, double top, double clearance) {
  const double W = g.box_length(), bottom = g.surface() + clearance;
  Polygon p;
  p.vertices = {{0.0, bottom}, {W, bottom}, {W, top}, {0.0, top}};
  return p;
}

std::vector<Vec2> sheet_path(const AnchorageGeometry& g, double offset) {
  std::vector<Vec2> moved = offset_polyline(sheet_line(g), offset);
  if (moved.size() > 2) {  // off the trench bottom (L) or the surface (V)
    const Vec2 d = (moved[moved.size() - 1] - moved[moved.size() - 2]).normalized();
    moved.back() -= offset * d;
  }
  return moved;
}

std::vector<std::pair<Vec2, Vec2>> trench_faces(const AnchorageGeometry& g) {
  const std::vector<Vec2> trench = trench_outline(g);
  std::vector<std::pair<Vec2, Vec2>> faces;
  for (std::size_t k = 0; k + 1 < trench.size(); ++k)
    if (!(trench[k].y() == trench[k + 1].y())) faces.emplace_back(trench[k], trench[k + 1]);  // not the L's bottom
  return faces;
}

}  // namespace geospar::core
