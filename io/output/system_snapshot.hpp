// The columns of a disc snapshot (and the sheets' snapshot), taken from a SystemState.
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

}  // namespace geospar::io
