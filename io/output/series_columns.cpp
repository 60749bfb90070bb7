// The table of time-series columns.
#include "io/output/series_columns.hpp"

namespace geospar::io {

namespace {

using core::Diagnostics;
using core::SystemState;

double count(std::int64_t n) { return static_cast<double>(n); }

}  // namespace

std::vector<SeriesColumn> series_columns(const SystemState& system) {
  std::vector<SeriesColumn> c = {
      {"time", "s", [](const SystemState& s, const Diagnostics&) { return s.time(); }},
      {"step", "1", [](const SystemState& s, const Diagnostics&) { return count(s.step_index()); }},
      {"kinetic_energy", "J/m", [](const SystemState&, const Diagnostics& d) { return d.kinetic_energy; }},
      {"elastic_energy", "J/m", [](const SystemState&, const Diagnostics& d) { return d.elastic_energy; }},
      {"disc_contacts", "1", [](const SystemState&, const Diagnostics& d) { return count(d.disc_contacts); }},
      {"wall_contacts", "1", [](const SystemState&, const Diagnostics& d) { return count(d.wall_contacts); }},
      {"contacts_per_disc", "1", [](const SystemState&, const Diagnostics& d) { return d.contacts_per_disc; }},
      {"coordination", "1", [](const SystemState&, const Diagnostics& d) { return d.coordination; }},
      {"unbalanced_force", "1", [](const SystemState&, const Diagnostics& d) { return d.unbalanced_force; }},
      {"bonds_intact", "1", [](const SystemState&, const Diagnostics& d) { return count(d.bonds_intact); }},
      {"bonds_broken", "1", [](const SystemState&, const Diagnostics& d) { return count(d.bonds_broken); }},
  };
  // Walls are the same on every rank: read from the state (their resultants are global).
  struct WallField {
    const char* suffix;
    const char* unit;
    double (*read)(const core::Wall&);
  };
  static constexpr WallField wall_fields[] = {
      {".fx", "N/m", [](const core::Wall& w) { return w.force.x(); }},
      {".fy", "N/m", [](const core::Wall& w) { return w.force.y(); }},
      {".stress", "Pa", [](const core::Wall& w) { return w.normal_stress(); }},
      {".x", "m", [](const core::Wall& w) { return w.a.x(); }},
      {".y", "m", [](const core::Wall& w) { return w.a.y(); }},
  };
  for (std::size_t w = 0; w < system.walls.size(); ++w)
    for (const WallField& f : wall_fields)
      c.push_back({system.walls[w].name + f.suffix, f.unit,
                   [w, read = f.read](const SystemState& s, const Diagnostics&) { return read(s.walls[w]); }});
  if (system.sheets.chains.empty()) return c;

  c.push_back(
      {"sheet_contacts", "1", [](const SystemState&, const Diagnostics& d) { return count(d.sheet_contacts); }});
  // Chains are read by their owners into the diagnostics.
  struct ChainField {
    const char* suffix;
    const char* unit;
    double (*read)(const core::SheetReadout&, const core::SheetInterface&);
  };
  using R = core::SheetReadout;
  using I = core::SheetInterface;
  static constexpr ChainField chain_fields[] = {
      {".pull_tension", "N/m", [](const R& r, const I&) { return r.pull_tension; }},
      {".head_x", "m", [](const R& r, const I&) { return r.head_x; }},
      {".head_y", "m", [](const R& r, const I&) { return r.head_y; }},
      {".max_tension", "N/m", [](const R& r, const I&) { return r.max_tension; }},
      {".head_element_tension", "N/m", [](const R& r, const I&) { return r.head_element_tension; }},
      {".interface_resistance", "N/m", [](const R& r, const I&) { return r.interface_resistance; }},
      {".interface_normal", "N/m", [](const R&, const I& i) { return i.normal_force; }},
      {".sliding_fraction", "1", [](const R&, const I& i) { return i.sliding_fraction; }},
  };
  for (std::size_t k = 0; k < system.sheets.chains.size(); ++k)
    for (const ChainField& f : chain_fields)
      c.push_back({system.sheets.chains[k].name + f.suffix, f.unit,
                   [k, read = f.read](const SystemState&, const Diagnostics& d) {
                     return read(d.sheets[k], d.interfaces[k]);
                   }});
  return c;
}

std::vector<std::string> column_names(const std::vector<SeriesColumn>& columns) {
  std::vector<std::string> names;
  for (const SeriesColumn& c : columns) names.push_back(c.name);
  return names;
}

std::vector<std::string> column_units(const std::vector<SeriesColumn>& columns) {
  std::vector<std::string> units;
  for (const SeriesColumn& c : columns) units.push_back(c.unit);
  return units;
}

void column_row(const std::vector<SeriesColumn>& columns, const SystemState& system, const Diagnostics& global,
                std::vector<double>& row) {
  row.clear();
  for (const SeriesColumn& c : columns) row.push_back(c.read(system, global));
}

}  // namespace geospar::io
