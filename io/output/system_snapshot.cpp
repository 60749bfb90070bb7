// Filling snapshot and time-series columns from the state of a DemSystem.
#include "io/output/system_snapshot.hpp"

#include <algorithm>

#include "core/sheets/element_forces.hpp"

namespace geospar::io {

const SnapshotTable& SystemSnapshot::discs(const core::DemSystem& s) {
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

// The pulled node of a chain, or its first node.
std::size_t head_node(const core::SheetStore& sheets, const core::SheetChain& c) {
  for (std::int32_t n = c.node_begin; n < c.node_end; ++n)
    if (sheets.drive_velocity[static_cast<std::size_t>(n)] != core::Vec2::Zero()) return static_cast<std::size_t>(n);
  return static_cast<std::size_t>(c.node_begin);
}

template <class T>
void put2(std::vector<T>& out, std::size_t i, const core::Vec2& v) {
  out[2 * i] = v.x();
  out[2 * i + 1] = v.y();
}

}  // namespace

const SnapshotTable& SystemSnapshot::sheet_nodes(const core::DemSystem& s, bool writer) {
  const core::SheetStore& sh = s.sheets;
  const std::size_t n = writer ? sh.nodes() : 0;
  node_gid_.resize(n);
  node_chain_.resize(n);
  node_position_.resize(2 * n);
  node_velocity_.resize(2 * n);
  node_force_.resize(2 * n);
  node_reaction_.resize(2 * n);
  for (std::size_t q = 0; q < n; ++q) {
    node_gid_[q] = sh.node_gid[q];
    node_chain_[q] = sh.chains[static_cast<std::size_t>(sh.node_chain[q])].gid;
    put2(node_position_, q, sh.x[q]);
    put2(node_velocity_, q, sh.v[q]);
    put2(node_force_, q, sh.contact_force[q]);
    put2(node_reaction_, q, sh.reaction[q]);
  }
  table_.entity = "sheet_nodes";
  table_.position_column = "position";
  table_.real = {{"position", node_position_, 2, "m"},
                 {"velocity", node_velocity_, 2, "m/s"},
                 {"contact_force", node_force_, 2, "N/m"},
                 {"reaction", node_reaction_, 2, "N/m"}};
  table_.integer = {{"gid", node_gid_}, {"chain", node_chain_}};
  // XDMF: the elements as segments between node rows (the writer's rows are in node
  // order), coloured by the element snapshot written next with the same index.
  segments_.clear();
  if (writer)
    for (std::size_t e = 0; e < sh.elements(); ++e) {
      segments_.push_back(sh.element_node[e]);
      segments_.push_back(sh.element_node[e] + 1);
    }
  table_.segments = segments_;
  table_.cell_entity = "sheet_elements";
  table_.cell_columns = {"tension", "strain"};
  return table_;
}

const SnapshotTable& SystemSnapshot::sheet_elements(const core::DemSystem& s, bool writer) {
  const core::SheetStore& sh = s.sheets;
  const std::size_t n = writer ? sh.elements() : 0;
  element_gid_.resize(n);
  element_chain_.resize(n);
  element_position_.resize(2 * n);
  tension_.resize(n);
  strain_.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    const auto q = static_cast<std::size_t>(sh.element_node[e]);
    element_gid_[e] = sh.element_gid[e];
    element_chain_[e] = sh.chain_of_element(e).gid;
    put2(element_position_, e, 0.5 * (sh.x[q] + sh.x[q + 1]));
    tension_[e] = sh.tension[e];
    strain_[e] = sh.strain[e];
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

void SystemSnapshot::write(OutputFile& out, const core::DemSystem& s, bool sheet_writer) {
  out.write_snapshot(s.step_index(), s.time(), discs(s));
  if (s.sheets.chains.empty()) return;
  out.write_snapshot(s.step_index(), s.time(), sheet_nodes(s, sheet_writer));
  out.write_snapshot(s.step_index(), s.time(), sheet_elements(s, sheet_writer));
}

std::vector<std::string> series_names(const core::DemSystem& s) {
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
    for (const char* field : {".pull_tension", ".head_x", ".head_y", ".max_tension"}) names.push_back(c.name + field);
  return names;
}

std::vector<std::string> series_units(const core::DemSystem& s) {
  std::vector<std::string> units = {"s", "1", "J/m", "J/m", "1", "1", "1", "1", "1", "1", "1"};
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    for (const char* unit : {"N/m", "N/m", "Pa", "m", "m"}) units.push_back(unit);
  if (!s.sheets.chains.empty()) units.push_back("1");
  for (std::size_t c = 0; c < s.sheets.chains.size(); ++c)
    for (const char* unit : {"N/m", "m", "m", "N/m"}) units.push_back(unit);
  return units;
}

void series_row(const core::DemSystem& s, const core::Diagnostics& d, std::vector<double>& row) {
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
  for (const core::SheetChain& c : s.sheets.chains) {
    const std::size_t head = head_node(s.sheets, c);
    double largest = 0.0;
    for (std::int32_t e = c.element_begin; e < c.element_end(); ++e)
      largest = std::max(largest, s.sheets.tension[static_cast<std::size_t>(e)]);
    row.push_back(core::pull_tension(s.sheets, head));
    row.push_back(s.sheets.x[head].x());
    row.push_back(s.sheets.x[head].y());
    row.push_back(largest);
  }
}

}  // namespace geospar::io
