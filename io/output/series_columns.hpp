// The time-series columns, as one table: each column's name, unit and how its value is
// read from the state and the global diagnostics (core::Engine::diagnostics, which
// reduces over the ranks). The header, the units and every row come from this table;
// a driver's own columns (the biaxial box stresses) are appended to it. Adding a column
// of what the state or the diagnostics hold is one entry in series_columns.cpp; a new
// quantity summed over the ranks is, besides, one entry of core::DiagnosticSums (its
// kind decides the reduction: exact sum, count or per-chain max) and its accumulation
// in SystemState::diagnostic_sums.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/system/system_state.hpp"

namespace geospar::io {

struct SeriesColumn {
  std::string name;
  std::string unit;
  std::function<double(const core::SystemState&, const core::Diagnostics&)> read;
};

// The columns of a system: the global ones, then per wall (force, stress, position),
// then, with sheets, the sheet contacts and per chain its pull tension at the pulled
// node (0 without one), that node's position (the first node's without one), the
// largest element tension, the head element's tension, the interface's resistance,
// normal force and sliding fraction. Walls and chains are those of `system` now
// (their number does not change during a run loop).
std::vector<SeriesColumn> series_columns(const core::SystemState& system);

std::vector<std::string> column_names(const std::vector<SeriesColumn>& columns);
std::vector<std::string> column_units(const std::vector<SeriesColumn>& columns);
void column_row(const std::vector<SeriesColumn>& columns, const core::SystemState& system,
                const core::Diagnostics& global, std::vector<double>& row);

}  // namespace geospar::io
