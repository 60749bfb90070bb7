// Filling snapshot and time-series columns from the state of a DemSystem.
#include "io/output/system_snapshot.hpp"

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
  return names;
}

std::vector<std::string> series_units(const core::DemSystem& s) {
  std::vector<std::string> units = {"s", "1", "J/m", "J/m", "1", "1", "1", "1", "1", "1", "1"};
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    for (const char* unit : {"N/m", "N/m", "Pa", "m", "m"}) units.push_back(unit);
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
}

}  // namespace geospar::io
