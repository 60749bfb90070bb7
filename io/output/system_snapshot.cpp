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
  const auto& pairs = s.disc_pairs();
  const auto& wall_pairs = s.wall_pairs();
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(s.discs.body[i]);
    const core::Vec2 v = s.bodies.v[k] + core::cross(s.bodies.omega[k], s.discs.x[i] - s.bodies.x[k]);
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
    for (auto e = pairs.begin[i]; e < pairs.begin[i + 1]; ++e) {
      const auto p = static_cast<std::size_t>(pairs.incidence[static_cast<std::size_t>(e)] >> 1);
      contacts_[i] += pairs.touching[p];
      bonds_intact_[i] += pairs.history[p].bond == core::BondState::intact;
      bonds_broken_[i] += pairs.history[p].bond == core::BondState::broken;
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

std::vector<std::string> series_names(const core::SystemState& s) {
  std::vector<std::string> names = {"time",
                                    "step",
                                    "kinetic_energy",
                                    "elastic_energy",
                                    "disc_contacts",
                                    "wall_contacts",
                                    "contacts_per_disc",
                                    "coordination",
                                    "unbalanced_force",
                                    "bonds_intact",
                                    "bonds_broken"};
  for (const core::Wall& w : s.walls)
    for (const char* field : {".fx", ".fy", ".stress", ".x", ".y"}) names.push_back(w.name + field);
  if (!s.sheets.chains.empty()) names.push_back("sheet_contacts");
  for (const core::SheetChain& c : s.sheets.chains)
    for (const char* field : {".pull_tension", ".head_x", ".head_y", ".max_tension", ".head_element_tension",
                              ".interface_resistance", ".interface_normal", ".sliding_fraction"})
      names.push_back(c.name + field);
  return names;
}

std::vector<std::string> series_units(const core::SystemState& s) {
  std::vector<std::string> units = {"s", "1", "J/m", "J/m", "1", "1", "1", "1", "1", "1", "1"};
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    for (const char* unit : {"N/m", "N/m", "Pa", "m", "m"}) units.push_back(unit);
  if (!s.sheets.chains.empty()) units.push_back("1");
  for (std::size_t c = 0; c < s.sheets.chains.size(); ++c)
    for (const char* unit : {"N/m", "m", "m", "N/m", "N/m", "N/m", "N/m", "1"}) units.push_back(unit);
  return units;
}

void series_row(const core::SystemState& s, const core::Diagnostics& d, std::vector<double>& row) {
  row = {s.time(),
         static_cast<double>(s.step_index()),
         d.kinetic_energy,
         d.elastic_energy,
         static_cast<double>(d.disc_contacts),
         static_cast<double>(d.wall_contacts),
         d.contacts_per_disc,
         d.coordination,
         d.unbalanced_force,
         static_cast<double>(d.bonds_intact),
         static_cast<double>(d.bonds_broken)};
  for (const core::Wall& w : s.walls) {
    row.push_back(w.force.x());
    row.push_back(w.force.y());
    row.push_back(w.normal_stress());
    row.push_back(w.a.x());
    row.push_back(w.a.y());
  }
  if (!s.sheets.chains.empty()) row.push_back(static_cast<double>(d.sheet_contacts));
  for (std::size_t c = 0; c < d.sheets.size(); ++c) {
    const core::SheetReadout& r = d.sheets[c];
    row.push_back(r.pull_tension);
    row.push_back(r.head_x);
    row.push_back(r.head_y);
    row.push_back(r.max_tension);
    row.push_back(r.head_element_tension);
    row.push_back(r.interface_resistance);
    row.push_back(d.interfaces[c].normal_force);
    row.push_back(d.interfaces[c].sliding_fraction);
  }
}

}  // namespace geospar::io
