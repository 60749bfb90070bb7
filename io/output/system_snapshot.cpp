// Filling snapshot and time-series columns from the state of a SystemState.
#include "io/output/system_snapshot.hpp"

#include <algorithm>

#include "core/sheets/element_forces.hpp"

namespace geospar::io {

const SnapshotTable& SystemSnapshot::discs(const core::SystemState& s) {
  const std::size_t n = s.owned_discs();
  gid_.resize(n);
  body_gid_.resize(n);
  material_.resize(n);
  contacts_.assign(n, 0);
  bonds_intact_.assign(n, 0);
  bonds_broken_.assign(n, 0);
  position_.resize(2 * n);
  velocity_.resize(2 * n);
  radius_.resize(n);
  force_.resize(2 * n);
  torque_.resize(n);
  const auto& rows = s.disc_rows();
  const auto& wall_pairs = s.wall_pairs();
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(s.discs.body[i]);
    const core::Vec2& v = s.discs.v[i];
    gid_[i] = s.discs.gid[i];
    body_gid_[i] = s.bodies.gid[k];
    material_[i] = s.discs.material[i];
    position_[2 * i] = s.discs.x[i].x();
    position_[2 * i + 1] = s.discs.x[i].y();
    velocity_[2 * i] = v.x();
    velocity_[2 * i + 1] = v.y();
    radius_[i] = s.discs.radius[i];
    force_[2 * i] = s.bodies.force[k].x();
    force_[2 * i + 1] = s.bodies.force[k].y();
    torque_[i] = s.bodies.torque[k];
    for (auto e = static_cast<std::size_t>(rows.begin[i]); e < static_cast<std::size_t>(rows.begin[i + 1]); ++e) {
      contacts_[i] += rows.touching[e];
      bonds_intact_[i] += rows.history[e].bond == core::BondState::intact;
      bonds_broken_[i] += rows.history[e].bond == core::BondState::broken;
    }
    for (auto w = wall_pairs.begin[i]; w < wall_pairs.begin[i + 1]; ++w)
      contacts_[i] += wall_pairs.touching[static_cast<std::size_t>(w)];
  }
  table_.entity = "discs";
  table_.position_column = "position";
  table_.segments.clear();
  table_.cell_entity.clear();
  table_.cell_columns.clear();
  table_.real = {{"position", position_, 2, "m"},
                 {"velocity", velocity_, 2, "m/s"},
                 {"radius", radius_, 1, "m"},
                 {"force", force_, 2, "N/m"},
                 {"torque", torque_, 1, "N"}};
  table_.integer = {{"gid", gid_},
                    {"body", body_gid_},
                    {"material", material_},
                    {"contacts", contacts_},
                    {"bonds_intact", bonds_intact_},
                    {"bonds_broken", bonds_broken_}};
  return table_;
}

namespace {

void put2(std::vector<double>& out, const core::Vec2& v) {
  out.push_back(v.x());
  out.push_back(v.y());
}

}  // namespace

const SnapshotTable& SystemSnapshot::sheet_nodes(const core::SystemState& s) {
  const core::SheetStore& sh = s.sheets;
  node_gid_.clear();
  node_chain_.clear();
  node_position_.clear();
  node_velocity_.clear();
  node_force_.clear();
  node_reaction_.clear();
  segments_.clear();
  for (const core::SheetChain& c : sh.chains) {
    if (!c.owned) continue;
    const auto first_row = static_cast<std::int64_t>(node_gid_.size());
    for (auto q = static_cast<std::size_t>(c.node_begin); q < static_cast<std::size_t>(c.node_end); ++q) {
      node_gid_.push_back(sh.node_gid[q]);
      node_chain_.push_back(c.gid);
      put2(node_position_, sh.x[q]);
      put2(node_velocity_, sh.v[q]);
      put2(node_force_, sh.contact_force[q]);
      put2(node_reaction_, sh.reaction[q]);
    }
    // XDMF: the elements as segments between this rank's node rows, coloured by the
    // element rows written next in the same order.
    for (std::int64_t k = 0; k + 1 < c.node_end - c.node_begin; ++k) {
      segments_.push_back(first_row + k);
      segments_.push_back(first_row + k + 1);
    }
  }
  table_.entity = "sheet_nodes";
  table_.position_column = "position";
  table_.real = {{"position", node_position_, 2, "m"},
                 {"velocity", node_velocity_, 2, "m/s"},
                 {"contact_force", node_force_, 2, "N/m"},
                 {"reaction", node_reaction_, 2, "N/m"}};
  table_.integer = {{"gid", node_gid_}, {"chain", node_chain_}};
  table_.segments = segments_;
  table_.cell_entity = "sheet_elements";
  table_.cell_columns = {"tension", "strain"};
  return table_;
}

const SnapshotTable& SystemSnapshot::sheet_elements(const core::SystemState& s) {
  const core::SheetStore& sh = s.sheets;
  element_gid_.clear();
  element_chain_.clear();
  element_position_.clear();
  tension_.clear();
  strain_.clear();
  for (const core::SheetChain& c : sh.chains) {
    if (!c.owned) continue;
    for (auto e = static_cast<std::size_t>(c.element_begin); e < static_cast<std::size_t>(c.element_end); ++e) {
      const auto q = static_cast<std::size_t>(sh.element_node[e]);
      element_gid_.push_back(sh.element_gid[e]);
      element_chain_.push_back(c.gid);
      put2(element_position_, 0.5 * (sh.x[q] + sh.x[q + 1]));
      tension_.push_back(sh.tension[e]);
      strain_.push_back(sh.strain[e]);
    }
  }
  table_.entity = "sheet_elements";
  table_.position_column = "position";
  table_.real = {{"position", element_position_, 2, "m"}, {"tension", tension_, 1, "N/m"}, {"strain", strain_, 1, "1"}};
  table_.integer = {{"gid", element_gid_}, {"chain", element_chain_}};
  table_.segments.clear();
  table_.cell_entity.clear();
  table_.cell_columns.clear();
  return table_;
}

void SystemSnapshot::write(OutputFile& out, const core::SystemState& s) {
  out.write_snapshot(s.step_index(), s.time(), discs(s));
  if (s.sheets.chains.empty()) return;
  out.write_snapshot(s.step_index(), s.time(), sheet_nodes(s));
  out.write_snapshot(s.step_index(), s.time(), sheet_elements(s));
}

}  // namespace geospar::io
