// One rank's DEM state and its time step: bodies, discs, walls, the contact table
// and the Verlet lists, advanced by the leap-frog scheme. Knows nothing of ranks;
// the parallel layer wraps it with migrate / halo verbs.
#pragma once

#include <cstdint>
#include <vector>

#include "core/contact/contact_table.hpp"
#include "core/diagnostics/exact_sum.hpp"
#include "core/grid/cell_grid.hpp"
#include "core/grid/contact_pairs.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"
#include "core/walls/wall_store.hpp"

namespace geospar::core {

struct SystemParams {
  Vec2 gravity = Vec2(0.0, -9.81);  // m/s²
  double local_damping = 0.0;       // Cundall α ∈ [0, 1)
  double skin = 0.0;                // Verlet skin, m (> 0)
  double dt = 0.0;                  // time step, s
};

// Global measures of the state; sums are exact (order-independent).
struct Diagnostics {
  double kinetic_energy = 0.0;     // translational + rotational, J/m
  double elastic_energy = 0.0;     // Σ ½kn·δ² + |Fs|²/(2ks) over contacts at the current positions, J/m
  std::int64_t disc_contacts = 0;  // touching disc–disc pairs
  std::int64_t wall_contacts = 0;  // touching disc–wall pairs
  double contacts_per_disc = 0.0;  // 2·disc_contacts / discs (as LAMMPS contact/atom)
};

class DemSystem {
 public:
  BodyStore bodies;
  DiscStore discs;
  WallStore walls;
  ContactTable table;
  SystemParams params;

  // Builds the first lists and evaluates the contacts of the initial state (no
  // motion), so critical_time_step() sees them. Call once after set-up.
  void prepare();

  // One leap-frog step: rebuild lists when a disc (or wall) moved more than half
  // the skin → contact forces → body forces → integrate → place discs → walls.
  void step();

  double critical_time_step() const;
  Diagnostics diagnostics() const;

  std::int64_t step_index() const { return step_; }
  double time() const { return time_; }
  std::int64_t list_builds() const { return builds_; }
  const DiscPairs& disc_pairs() const { return pairs_; }
  const WallPairs& wall_pairs() const { return wall_pairs_; }
  double max_disc_radius() const;

 private:
  void rebuild();
  void sort_bodies_by_cell();
  void compute_forces();
  void update_walls();

  CellGrid grid_;
  ContactPairBuilder builder_;
  DiscPairs pairs_;
  WallPairs wall_pairs_;
  std::vector<Vec2> disc_at_build_;   // disc positions at the last build
  std::vector<Vec2> wall_at_build_;   // wall anchor points at the last build
  std::vector<std::int32_t> keys_;    // scratch: cell of each body or disc
  std::vector<std::int32_t> order_;   // scratch: permutation
  std::vector<std::int32_t> disc_order_;
  std::vector<char> scratch_;
  std::vector<ExactSum> wall_sums_;  // scratch: x, y, Σkn per wall
  double max_disc_move2_ = 0.0;       // largest squared disc displacement since the build
  std::int64_t step_ = 0;
  std::int64_t builds_ = 0;
  double time_ = 0.0;
};

}  // namespace geospar::core
