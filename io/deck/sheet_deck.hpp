// The [[sheets]] deck section: geosynthetic sheets laid along polylines (DESIGN §2.6).
//   [[sheets]]
//   name = "geotextile"            (default "sheet<k>")
//   material = "sheet"             a material with wall = true (no density); the
//                                  grain–sheet law, with the interface friction δ, is
//                                  the [[contacts]] entry of (grain material, sheet material)
//   points = [[x0, y0], [x1, y1], …]
//   element_length = 0.02          m, the largest element length
//   stiffness_kN_m = 500.0         J, tension per unit width per unit strain (or `stiffness` in N/m)
//   areal_mass = 0.5               kg/m²
//   thickness = 0.002              m (default 0): grains touch at half of it from the line
//   mass_scale = 1.0               ≥ 1: node masses × this (dynamic relaxation; logged)
//   local_damping = 0.0            Cundall's α on its nodes, [0, 1) (default: the run's α, logged)
//   fixed_nodes = [0, -1]          node indices along the chain held fixed (negative: from the end)
//   held_while_preparing = false   true: every other node too is held in place while the
//                                  samples are prepared (the sheet keeps its laid shape), then free
//   [sheets.pull]                  optional: the pulled head
//   node = 0                       its index along the chain (negative: from the end)
//   velocity = [-0.001, 0.0]       m/s; the node is held fixed until the samples are prepared
//   start_after = 0.0              s: and for this long after (consolidation under a load)
// Node gids start at 0 in deck order, one gid space for every sheet.
#pragma once

#include <vector>

#include "core/system/system_state.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/deck/run_spec.hpp"

namespace geospar::io {

// What a generated sheet (the pull-out's) takes from its geometry rather than from its
// table: its name, polyline, the sample it is laid after and its pulled head.
struct GeneratedSheet {
  std::string name;
  std::vector<core::Vec2> points;
  std::string laid_after;
  SheetLayout::Pull pull;
};

// Reads one [[sheets]] table (index: its place among the sheets, for the default name),
// or, with `generated`, a table of a sheet's other keys (the pull-out's [sheet]).
// Throws DeckError naming file, line and key.
SheetLayout read_sheet(const DeckTable& t, std::size_t index, const core::ContactTable& table,
                       const GeneratedSheet* generated = nullptr);
std::vector<SheetLayout> read_sheets(const DeckTable& root, const core::ContactTable& table);

// The builder's part: lays the sheets (chain gids their index, node gids from 0 in order).
void add_sheets(const std::vector<SheetLayout>& sheets, core::SheetStore& store);

}  // namespace geospar::io
