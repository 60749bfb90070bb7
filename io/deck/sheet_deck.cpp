// Reading [[sheets]] tables into chains of spar elements.
#include "io/deck/sheet_deck.hpp"

#include <stdexcept>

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

void read_sheets(const DeckTable& root, core::SystemState& s) {
  std::int64_t next_node_gid = 0;
  for (const DeckTable& t : root.array_of_tables("sheets")) {
    core::SheetSpec spec;
    spec.name = t.string_or("name", "sheet" + std::to_string(s.sheets.chains.size()), "the sheet's name in outputs");
    const std::string material = t.string("material", "the sheet's material (a material with wall = true)");
    spec.material = s.table.find(material);
    if (spec.material < 0) throw t.error("material", "unknown material '" + material + "'");
    if (s.table.density(spec.material) != 0.0)
      throw t.error("material", "a sheet needs a material without density (wall = true): its mass is areal_mass");
    const std::vector<core::Vec2> points = t.points("points", "the sheet's polyline [[x, y], …] in m");
    spec.element_length = t.real("element_length", Range::positive(), "the largest element length in m");
    spec.stiffness = t.real_unit("stiffness", "kN_m", kN, Range::positive(), "the tensile stiffness J in N/m");
    spec.areal_mass = t.real("areal_mass", Range::positive(), "the sheet's mass per unit area in kg/m²");
    spec.thickness = t.real_or("thickness", 0.0, Range::non_negative(), "the sheet's thickness in m");
    spec.mass_scale = t.real_or("mass_scale", 1.0, {1.0, 1e308, false, false}, "the node mass scale factor, ≥ 1");
    spec.local_damping = t.real_opt("local_damping", {0.0, 1.0, false, true},
                                    "Cundall's α on the sheet's nodes in [0, 1) (default: the run's)");
    std::size_t chain = 0;
    try {
      chain = core::add_sheet(s.sheets, points, spec, static_cast<std::int64_t>(s.sheets.chains.size()), next_node_gid);
    } catch (const std::invalid_argument& e) {
      throw t.error("points", e.what());
    }
    const core::SheetChain& c = s.sheets.chains[chain];
    const auto nodes = static_cast<std::size_t>(c.node_end - c.node_begin);
    next_node_gid += static_cast<std::int64_t>(nodes);
    if (t.has("fixed_nodes"))
      for (const double k : t.reals("fixed_nodes", "node indices held fixed (negative: from the end)"))
        s.sheets.motion[static_cast<std::size_t>(c.node_begin) + node_index(t, "fixed_nodes", k, nodes)] =
            core::NodeMotion::fixed;
    if (const auto pull = t.table_opt("pull")) {
      const double k = pull->real("node", Range{}, "the pulled node's index along the chain (negative: from the end)");
      const std::size_t q = static_cast<std::size_t>(c.node_begin) + node_index(*pull, "node", k, nodes);
      const core::Vec2 v = pull->vec2("velocity", "the pull velocity [vx, vy] in m/s");
      if (!(v.norm() > 0.0)) throw pull->error("velocity", "the pull velocity must not be zero");
      s.sheets.motion[q] = core::NodeMotion::fixed;  // held until the samples are prepared
      s.sheets.drive_velocity[q] = v;
      s.sheets.drive_start[q] = pull->real_or("start_after", 0.0, Range::non_negative(),
                                              "the time in s from the end of sample preparation to the pull's start");
      s.sheets.chains[chain].pull_free_across =
          pull->boolean_or("free_across", false, "the pulled node follows the soil across the pull direction");
    }
    if (t.has("laid_after")) {
      core::SheetChain& laid = s.sheets.chains[chain];
      laid.laid = false;
      laid.laid_after = t.string("laid_after", "the sample after whose preparation the sheet is laid (held till then)");
    }
    if (t.boolean_or("held_while_preparing", false, "hold every node in place until the samples are prepared") ||
        !c.laid)
      for (auto q = static_cast<std::size_t>(c.node_begin); q < static_cast<std::size_t>(c.node_end); ++q)
        if (s.sheets.motion[q] == core::NodeMotion::free) s.sheets.motion[q] = core::NodeMotion::held;
  }
}

}  // namespace geospar::io
