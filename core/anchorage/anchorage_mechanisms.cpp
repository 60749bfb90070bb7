// The mechanisms of a pull-out read from the state (anchorage_mechanisms.hpp).
#include "core/anchorage/anchorage_mechanisms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace geospar::core {

namespace {

// Squared distance from p to the segment [a, b].
double squared_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).squaredNorm();
}

}  // namespace

std::size_t sheet_part(const SheetStore& sheets, std::size_t e, const std::vector<Vec2>& path) {
  const auto q = static_cast<std::size_t>(sheets.element_node[e]);
  const Vec2 mid = 0.5 * (sheets.x[q] + sheets.x[q + 1]);
  std::size_t part = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    if (const double d = squared_distance(mid, path[k], path[k + 1]); d < nearest) {
      nearest = d;
      part = k;
    }
  return part;
}

double lip_node_gid(const SheetStore& sheets, const MechanismSites& sites) {
  const SheetChain& chain = sheets.chains[sites.chain];
  if (!chain.owned) return -std::numeric_limits<double>::infinity();
  for (auto e = static_cast<std::size_t>(chain.element_begin); e < static_cast<std::size_t>(chain.element_end); ++e)
    if (sheet_part(sheets, e, sites.path) > 0)
      return static_cast<double>(sheets.node_gid[static_cast<std::size_t>(sheets.element_node[e])]);
  return std::numeric_limits<double>::infinity();
}

MechanismSums mechanism_sums(const SheetStore& sheets, const SheetPairs& sheet_pairs, const DiscStore& discs,
                             const WallPairs& wall_pairs, const MechanismSites& sites, double lip_gid) {
  using S = MechanismSums;
  MechanismSums sums;
  for (std::size_t p = 0; p < sheet_pairs.size(); ++p) {
    const auto e = static_cast<std::size_t>(sheet_pairs.element[p]);
    if (!sheet_pairs.touching[p] || static_cast<std::size_t>(sheets.element_chain[e]) != sites.chain) continue;
    const auto q = static_cast<std::size_t>(sheets.element_node[e]);
    const double s = sheet_pairs.geometry[p].s;
    const std::size_t element_part = sheet_part(sheets, e, sites.path);
    for (const auto& [node, weight] : {std::pair{q, 1.0 - s}, std::pair{q + 1, s}}) {
      const auto gid = static_cast<double>(sheets.node_gid[node]);
      if (gid == lip_gid || weight == 0.0) continue;  // the bend's
      const std::size_t part = gid < lip_gid ? 0 : std::max<std::size_t>(element_part, 1);
      const Vec2 along = (sites.path[part + 1] - sites.path[part]).normalized();
      const Vec2 left(-along.y(), along.x());
      const Vec2 f = weight * sheet_pairs.force[p];
      const bool upper = sheet_pairs.geometry[p].normal.dot(left) > 0.0;
      const double resistance = -f.dot(along), normal = (upper ? 1.0 : -1.0) * f.dot(left);
      switch (part) {
        case 0:
          sums.exact[upper ? S::upper_resistance : S::lower_resistance].add(resistance);
          sums.exact[upper ? S::upper_normal : S::lower_normal].add(normal);
          break;
        case 1:
          sums.exact[S::near_leg_resistance].add(resistance);
          sums.exact[S::near_leg_normal].add(normal);
          break;
        default:
          sums.exact[S::far_leg_resistance].add(resistance);
          sums.exact[S::far_leg_normal].add(normal);
          break;
      }
    }
  }
  for (std::size_t p = 0; p < wall_pairs.size(); ++p) {
    const auto i = static_cast<std::size_t>(wall_pairs.disc[p]);
    if (wall_pairs.touching[p] && static_cast<std::size_t>(wall_pairs.wall[p]) == sites.front_wall &&
        discs.x[i].y() > sites.cover_base)
      sums.exact[S::front_wall_on_cover].add(wall_pairs.force[p].x());
  }
  const SheetChain& chain = sheets.chains[sites.chain];
  sums.lip.fill(-std::numeric_limits<double>::infinity());
  if (chain.owned) {
    sums.lip = {0.0, 0.0};
    for (auto e = static_cast<std::size_t>(chain.element_begin) + 1; e < static_cast<std::size_t>(chain.element_end);
         ++e)
      if (static_cast<double>(sheets.node_gid[static_cast<std::size_t>(sheets.element_node[e])]) == lip_gid) {
        sums.lip = {sheets.tension[e - 1], sheets.tension[e]};
        break;
      }
  }
  return sums;
}

Mechanisms combined_mechanisms(const MechanismSums& combined) {
  using S = MechanismSums;
  const auto& x = combined.exact;
  Mechanisms m;
  m.upper_resistance = x[S::upper_resistance].value();
  m.lower_resistance = x[S::lower_resistance].value();
  m.upper_normal = x[S::upper_normal].value();
  m.lower_normal = x[S::lower_normal].value();
  m.lip_tension_runout = combined.lip[0];
  m.lip_tension_trench = combined.lip[1];
  m.near_leg_normal = x[S::near_leg_normal].value();
  m.near_leg_resistance = x[S::near_leg_resistance].value();
  m.far_leg_normal = x[S::far_leg_normal].value();
  m.far_leg_resistance = x[S::far_leg_resistance].value();
  m.front_wall_on_cover = x[S::front_wall_on_cover].value();
  return m;
}

std::vector<double> mechanism_values(const Mechanisms& m) {
  std::vector<double> values;
  for (const auto field : mechanism_fields) values.push_back(m.*field);
  return values;
}

Mechanisms mechanisms_from_values(const std::vector<double>& values) {
  Mechanisms m;
  auto next = values.begin();
  for (const auto field : mechanism_fields) m.*field = *next++;
  return m;
}

MechanismReadouts read_mechanisms(const Mechanisms& m, const AnchorageGeometry& g, const SoilStresses& soil,
                                  double tan_delta, double head_angle) {
  MechanismReadouts r;
  r.face_estimate = (soil.unit_weight * g.cover_height + soil.surcharge) * g.runout_length * tan_delta;
  r.lip_ratio = g.has_trench() && m.lip_tension_trench > 0.0 ? m.lip_tension_runout / m.lip_tension_trench : 0.0;
  r.lip_gain_estimate = std::exp(lip_bend_angle(g) * tan_delta);
  r.assumed_leg_pressure = assumed_leg_pressure(g, soil);
  if (g.has_trench()) {
    const double leg =
        g.shape == AnchorageShape::l_shaped ? g.trench_depth : std::hypot(g.trench_depth, 0.5 * g.trench_width);
    const double sigma_mid = soil.unit_weight * (g.cover_height + 0.5 * g.trench_depth) + soil.surcharge;
    r.leg_pressure = {m.near_leg_normal / (2.0 * leg * sigma_mid), m.far_leg_normal / (2.0 * leg * sigma_mid)};
  }
  const double resistance = m.upper_resistance + m.lower_resistance + m.near_leg_resistance + m.far_leg_resistance;
  const double normal = m.upper_normal + m.lower_normal + m.near_leg_normal + m.far_leg_normal;
  r.mobilised_friction = normal > 0.0 ? resistance / normal : 0.0;
  r.components_sum =
      m.upper_resistance + m.lower_resistance + r.lip_ratio * (m.near_leg_resistance + m.far_leg_resistance);
  r.restated = frictional_capacity(g, soil, r.mobilised_friction, r.leg_pressure, head_angle);
  return r;
}

}  // namespace geospar::core
