// The columns of a disc snapshot and of the time series, taken from a SystemState.
// Owns its buffers so repeated snapshots allocate nothing after the first.
#pragma once

#include <string>
#include <vector>

#include "core/system/system_state.hpp"
#include "io/output/output_file.hpp"

namespace geospar::io {

class SystemSnapshot {
 public:
  // Rows of the owned discs: gid, body gid, position, velocity (of the disc centre),
  // radius, material, force and torque of its body, coordination (touching contacts),
  // and its contacts whose bond is intact and broken (a broken one while it still touches).
  const SnapshotTable& discs(const core::SystemState& system);
  // Rows of the sheet nodes (gid, chain, position, velocity, contact force, reaction;
  // in the XDMF the elements as lines between them, with their tension and strain)
  // and elements (gid, chain, midpoint position, tension, strain) of the chains this
  // rank owns.
  const SnapshotTable& sheet_nodes(const core::SystemState& system);
  const SnapshotTable& sheet_elements(const core::SystemState& system);

  // Collective: the discs' snapshot, and the sheets' when the system has sheets.
  void write(OutputFile& out, const core::SystemState& system);

 private:
  SnapshotTable table_;
  std::vector<std::int64_t> node_gid_, node_chain_, element_gid_, element_chain_, segments_;
  std::vector<double> node_position_, node_velocity_, node_force_, node_reaction_, element_position_, tension_, strain_;
  std::vector<std::int64_t> gid_, body_gid_, material_, contacts_, bonds_intact_, bonds_broken_;
  std::vector<double> position_, velocity_, radius_, force_, torque_;
};

// Time-series columns of a system: names, units, and one row of values from the
// global diagnostics (walls are the same on every rank, sheets read by their owner
// into the diagnostics). Per sheet: the
// pull tension at its pulled node (0 without one), that node's position (the first
// node's without one) and the largest element tension.
std::vector<std::string> series_names(const core::SystemState& system);
std::vector<std::string> series_units(const core::SystemState& system);
void series_row(const core::SystemState& system, const core::Diagnostics& global, std::vector<double>& row);

}  // namespace geospar::io
