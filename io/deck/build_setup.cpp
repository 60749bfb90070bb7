// The one builder: a checked RunSpec → the core::SystemState an engine takes over.
#include <algorithm>
#include <iterator>

#include "io/deck/run_spec.hpp"
#include "io/deck/sample_placement.hpp"
#include "io/deck/sheet_deck.hpp"
#include "io/deck/skin_check.hpp"

namespace geospar::io {

namespace {

// Appends the walls of `specs` (gids from next_gid); their length_between resolved among
// every wall built so far (the first of a name).
void add_walls(const std::vector<WallSpec>& specs, core::WallStore& walls, std::int64_t& next_gid) {
  const std::size_t first = walls.size();
  for (const WallSpec& spec : specs) {
    core::Wall w = spec.wall;
    w.gid = next_gid++;
    walls.push_back(w);
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (!specs[i].length_between) continue;
    std::int64_t gids[2];
    for (int k = 0; k < 2; ++k) {
      const std::string& name = (*specs[i].length_between)[static_cast<std::size_t>(k)];
      const auto it = std::find_if(walls.begin(), walls.end(), [&](const core::Wall& w) { return w.name == name; });
      if (it == walls.end()) throw std::logic_error("wall '" + specs[i].wall.name + "': no wall '" + name + "'");
      gids[k] = it->gid;
    }
    walls[first + i].length_from = gids[0];
    walls[first + i].length_to = gids[1];
  }
  core::update_spanned_lengths(walls);
}

}  // namespace

Setup build_setup(const RunSpec& spec) {
  Setup setup;
  core::SystemState& s = setup.state;
  s.params = spec.params;
  s.table = spec.table;
  std::int64_t next_gid = 1;  // walls first, then bodies: one gid space
  add_walls(spec.walls, s.walls, next_gid);
  add_sheets(spec.sheets, s.sheets);
  setup.samples = spec.samples;
  add_edge_walls(setup.samples, s.walls, next_gid);
  for (const core::LatticeFill& f : spec.lattices)
    next_gid += core::lattice_fill(f, next_gid, s.table, s.bodies, s.discs);
  place_samples(setup.samples, s, next_gid);
  check_skin(spec, setup.samples);
  add_walls(spec.box_walls, s.walls, next_gid);
  // Walls placed after a sample wait until it is prepared (Engine::place_walls).
  const auto waiting =
      std::stable_partition(s.walls.begin(), s.walls.end(), [](const core::Wall& w) { return w.placed_after.empty(); });
  s.waiting_walls.assign(std::make_move_iterator(waiting), std::make_move_iterator(s.walls.end()));
  s.walls.erase(waiting, s.walls.end());
  return setup;
}

}  // namespace geospar::io
