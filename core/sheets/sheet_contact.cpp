// Disc–element contact geometry with the joint and side rules.
#include "core/sheets/sheet_contact.hpp"

#include <cmath>

namespace geospar::core {

namespace {

Vec2 left_normal(const Vec2& d) { return Vec2(-d.y(), d.x()); }

}  // namespace

double element_parameter(const SheetStore& s, std::size_t e, const Vec2& x) {
  const auto q = static_cast<std::size_t>(s.element_node[e]);
  const Vec2 d = s.x[q + 1] - s.x[q];
  const double l2 = d.squaredNorm();
  return l2 > 0.0 ? (x - s.x[q]).dot(d) / l2 : 0.0;
}

int side_of(const SheetStore& s, std::size_t e, const Vec2& x) {
  const auto q = static_cast<std::size_t>(s.element_node[e]);
  return left_normal(s.x[q + 1] - s.x[q]).dot(x - s.x[q]) >= 0.0 ? 1 : -1;
}

SheetContactGeometry sheet_contact_geometry(const SheetStore& s, std::size_t e, const Vec2& x, double r, int side) {
  SheetContactGeometry g;
  const SheetChain& chain = s.chain_of_element(e);
  const bool first = s.element_gid[e] == chain.first_node_gid;
  const bool last = s.element_gid[e] == chain.last_element_gid();
  const double u = element_parameter(s, e, x);
  if (u < 0.0)
    g.handled = first || element_parameter(s, adjacent_element(s, e, -1), x) < 0.0;
  else if (u < 1.0 || (u == 1.0 && last))
    g.handled = true;
  else
    g.handled = last || element_parameter(s, adjacent_element(s, e, +1), x) < 0.0;
  if (!g.handled) return g;

  const auto q = static_cast<std::size_t>(s.element_node[e]);
  const Vec2 p0 = s.x[q], p1 = s.x[q + 1];
  const Vec2 d = p1 - p0;
  const double l = d.norm();
  const double h = chain.half_thickness;
  g.s = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
  const Vec2 n_left = l > 0.0 ? Vec2(left_normal(d) / l) : Vec2(Vec2::UnitY());
  const double distance = n_left.dot(x - p0);  // signed, left positive
  if (u >= 0.0 && u <= 1.0) {
    g.normal = static_cast<double>(side) * n_left;
    g.overlap = r + h - static_cast<double>(side) * distance;
    return g;
  }
  const Vec2 node = u < 0.0 ? p0 : p1;
  const Vec2 away = x - node;
  const double dist = away.norm();
  g.normal = dist > 0.0 ? Vec2(away / dist) : Vec2(static_cast<double>(side) * n_left);
  g.overlap = r + h - dist;
  g.at_node = true;
  return g;
}

}  // namespace geospar::core
