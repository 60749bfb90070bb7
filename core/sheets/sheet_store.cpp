// Laying out sheets along polylines.
#include "core/sheets/sheet_store.hpp"

#include <cmath>
#include <stdexcept>

namespace geospar::core {

namespace {

void check_spec(const SheetSpec& s) {
  const std::string who = "sheet '" + s.name + "': ";
  if (!(s.stiffness > 0.0)) throw std::invalid_argument(who + "the tensile stiffness J must be > 0");
  if (!(s.areal_mass > 0.0)) throw std::invalid_argument(who + "the areal mass must be > 0");
  if (!(s.thickness >= 0.0)) throw std::invalid_argument(who + "the thickness must be ≥ 0");
  if (!(s.element_length > 0.0)) throw std::invalid_argument(who + "the element length must be > 0");
  if (!(s.mass_scale >= 1.0)) throw std::invalid_argument(who + "the mass scale must be ≥ 1");
}

}  // namespace

std::size_t add_sheet(SheetStore& sheets, const std::vector<Vec2>& polyline, const SheetSpec& spec,
                      std::int64_t chain_gid, std::int64_t first_node_gid) {
  check_spec(spec);
  if (polyline.size() < 2) throw std::invalid_argument("sheet '" + spec.name + "': give two or more points");
  // Node positions along the polyline.
  std::vector<Vec2> points{polyline.front()};
  for (std::size_t k = 1; k < polyline.size(); ++k) {
    const Vec2 a = polyline[k - 1], b = polyline[k];
    const double length = (b - a).norm();
    if (!(length > 0.0))
      throw std::invalid_argument("sheet '" + spec.name + "': points " + std::to_string(k - 1) + " and " +
                                  std::to_string(k) + " coincide");
    const auto pieces = static_cast<int>(std::ceil(length / spec.element_length * (1.0 - 1e-12)));
    for (int i = 1; i <= pieces; ++i) points.push_back(i == pieces ? b : a + (b - a) * (double(i) / pieces));
  }

  SheetChain chain;
  chain.gid = chain_gid;
  chain.name = spec.name;
  chain.node_begin = static_cast<std::int32_t>(sheets.nodes());
  chain.node_end = chain.node_begin + static_cast<std::int32_t>(points.size());
  chain.element_begin = static_cast<std::int32_t>(sheets.elements());
  chain.material = spec.material;
  chain.stiffness = spec.stiffness;
  chain.half_thickness = 0.5 * spec.thickness;
  chain.mass_scale = spec.mass_scale;
  const auto index = static_cast<std::int32_t>(sheets.chains.size());

  for (std::size_t q = 0; q < points.size(); ++q) {
    const double before = q > 0 ? (points[q] - points[q - 1]).norm() : 0.0;
    const double after = q + 1 < points.size() ? (points[q + 1] - points[q]).norm() : 0.0;
    sheets.node_gid.push_back(first_node_gid + static_cast<std::int64_t>(q));
    sheets.node_chain.push_back(index);
    sheets.x.push_back(points[q]);
    sheets.v.push_back(Vec2::Zero());
    sheets.mass.push_back(spec.mass_scale * spec.areal_mass * 0.5 * (before + after));
    sheets.motion.push_back(NodeMotion::free);
    sheets.drive_velocity.push_back(Vec2::Zero());
    sheets.drive_start.push_back(0.0);
    sheets.contact_force.push_back(Vec2::Zero());
    sheets.force.push_back(Vec2::Zero());
    sheets.reaction.push_back(Vec2::Zero());
    sheets.contact_stiffness.push_back(0.0);
    if (q + 1 == points.size()) continue;
    sheets.element_gid.push_back(first_node_gid + static_cast<std::int64_t>(q));
    sheets.element_node.push_back(chain.node_begin + static_cast<std::int32_t>(q));
    sheets.element_chain.push_back(index);
    sheets.rest_length.push_back(after);
    sheets.strain.push_back(0.0);
    sheets.tension.push_back(0.0);
  }
  sheets.chains.push_back(chain);
  return static_cast<std::size_t>(index);
}

}  // namespace geospar::core
