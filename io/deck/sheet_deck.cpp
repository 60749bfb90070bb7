// Reading [[sheets]] tables into sheet layouts, and laying them as chains of spar elements.
#include "io/deck/sheet_deck.hpp"

#include <cmath>
#include <stdexcept>

#include "io/deck/deck_limits.hpp"

namespace geospar::io {

namespace {

constexpr double kN = 1.0e3;

// A node index along a chain of `nodes` nodes: k ≥ 0 from the start, k < 0 from the end.
std::size_t node_index(const DeckTable& t, const std::string& key, double k, std::size_t nodes) {
  const auto n = static_cast<double>(nodes);
  if (k != static_cast<double>(static_cast<long long>(k)) || k >= n || k < -n)
    throw t.error(key, "node indices are integers in [-" + std::to_string(nodes) + ", " + std::to_string(nodes - 1) +
                           "] (this sheet has " + std::to_string(nodes) + " nodes; negative counts from the end)");
  return static_cast<std::size_t>(k < 0 ? k + n : k);
}

}  // namespace

SheetLayout read_sheet(const DeckTable& t, std::size_t index, const core::ContactTable& table,
                       const GeneratedSheet* generated) {
  SheetLayout layout;
  core::SheetSpec& spec = layout.sheet;
  spec.name =
      generated ? generated->name : t.string_or("name", "sheet" + std::to_string(index), "the sheet's name in outputs");
  const std::string material = t.string("material", "the sheet's material (a material with wall = true)");
  spec.material = table.find(material);
  if (spec.material < 0) throw t.error("material", "unknown material '" + material + "'");
  if (table.density(spec.material) != 0.0)
    throw t.error("material", "a sheet needs a material without density (wall = true): its mass is areal_mass");
  layout.points = generated ? generated->points : t.points("points", "the sheet's polyline [[x, y], …] in m");
  spec.element_length = t.real("element_length", Range::positive(), "the largest element length in m");
  spec.stiffness = t.real_unit("stiffness", "kN_m", kN, Range::positive_at_most(limits::sheet_stiffness),
                               "the tensile stiffness J in N/m");
  spec.areal_mass =
      t.real("areal_mass", Range::positive_at_most(limits::areal_mass), "the sheet's mass per unit area in kg/m²");
  spec.thickness = t.real_or("thickness", 0.0, Range::closed(0.0, spec.element_length),
                             "the sheet's thickness in m, at most element_length");
  spec.mass_scale = t.real_or("mass_scale", 1.0, {1.0, 1e308, false, false}, "the node mass scale factor, ≥ 1");
  spec.local_damping = t.real_opt("local_damping", {0.0, 1.0, false, true},
                                  "Cundall's α on the sheet's nodes in [0, 1) (default: the run's)");
  double elements = 0.0;  // as add_sheet cuts the polyline
  for (std::size_t k = 1; k < layout.points.size(); ++k)
    elements += std::ceil((layout.points[k] - layout.points[k - 1]).norm() / spec.element_length);
  if (elements + 1.0 > limits::sheet_nodes)
    throw t.error("element_length", "the sheet would have " + limits::text(elements + 1.0) + " nodes, more than " +
                                        limits::text(limits::sheet_nodes) +
                                        ": the points or element_length are a mistake");
  // The polyline and the spec are checked by laying the chain once, alone.
  std::size_t nodes = 0;
  try {
    core::SheetStore alone;
    const std::size_t chain = core::add_sheet(alone, layout.points, spec, 0, 0);
    nodes = static_cast<std::size_t>(alone.chains[chain].node_end - alone.chains[chain].node_begin);
  } catch (const std::invalid_argument& e) {
    throw t.error("points", e.what());
  }
  if (generated) {
    layout.pull = generated->pull;
    layout.laid_after = generated->laid_after;
    return layout;
  }
  if (t.has("fixed_nodes"))
    for (const double k : t.reals("fixed_nodes", "node indices held fixed (negative: from the end)"))
      layout.fixed_nodes.push_back(node_index(t, "fixed_nodes", k, nodes));
  if (const auto pull = t.table_opt("pull")) {
    SheetLayout::Pull p;
    const double k = pull->real("node", Range{}, "the pulled node's index along the chain (negative: from the end)");
    p.node = node_index(*pull, "node", k, nodes);
    p.velocity = pull->vec2("velocity", "the pull velocity [vx, vy] in m/s");
    if (!(p.velocity.norm() > 0.0)) throw pull->error("velocity", "the pull velocity must not be zero");
    if (!(p.velocity.norm() <= limits::speed))
      throw pull->error("velocity", "a sheet is pulled at most at " + limits::text(limits::speed) + " m/s");
    p.start_after = pull->real_or("start_after", 0.0, Range::non_negative(),
                                  "the time in s from the end of sample preparation to the pull's start");
    p.free_across =
        pull->boolean_or("free_across", false, "the pulled node follows the soil across the pull direction");
    layout.pull = p;
  }
  if (t.has("laid_after"))
    layout.laid_after = t.string("laid_after", "the sample after whose preparation the sheet is laid (held till then)");
  layout.held_while_preparing =
      t.boolean_or("held_while_preparing", false, "hold every node in place until the samples are prepared");
  return layout;
}

std::vector<SheetLayout> read_sheets(const DeckTable& root, const core::ContactTable& table) {
  std::vector<SheetLayout> sheets;
  for (const DeckTable& t : root.array_of_tables("sheets")) sheets.push_back(read_sheet(t, sheets.size(), table));
  return sheets;
}

void add_sheets(const std::vector<SheetLayout>& sheets, core::SheetStore& s) {
  std::int64_t next_node_gid = 0;
  for (const SheetLayout& layout : sheets) {
    const std::size_t chain =
        core::add_sheet(s, layout.points, layout.sheet, static_cast<std::int64_t>(s.chains.size()), next_node_gid);
    const core::SheetChain& c = s.chains[chain];
    const auto begin = static_cast<std::size_t>(c.node_begin);
    next_node_gid += c.node_end - c.node_begin;
    for (const std::size_t k : layout.fixed_nodes) s.motion[begin + k] = core::NodeMotion::fixed;
    if (layout.pull) {
      const std::size_t q = begin + layout.pull->node;
      s.motion[q] = core::NodeMotion::fixed;  // held until the samples are prepared
      s.drive_velocity[q] = layout.pull->velocity;
      s.drive_start[q] = layout.pull->start_after;
      s.chains[chain].pull_free_across = layout.pull->free_across;
    }
    if (layout.laid_after) {
      s.chains[chain].laid = false;
      s.chains[chain].laid_after = *layout.laid_after;
    }
    if (layout.held_while_preparing || !s.chains[chain].laid)
      for (auto q = begin; q < static_cast<std::size_t>(s.chains[chain].node_end); ++q)
        if (s.motion[q] == core::NodeMotion::free) s.motion[q] = core::NodeMotion::held;
  }
}

}  // namespace geospar::io
