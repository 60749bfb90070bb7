// One rank's DEM state and the physics phases of its step: bodies, discs, walls,
// sheets, the contact table and the Verlet lists. Knows nothing of ranks: bodies
// [0, owned_bodies) are owned, the rest are ghosts that a Domain appends and keeps up
// to date (forward). Sheets: a rank advances the chains it owns and holds ghost pieces
// of the others near its cells (sheet_store.hpp); it adds its owned discs' contacts
// into exact per-node sums, the Domain adds the ghost nodes' sums into their owners'
// and sends the advanced nodes back to the ghosts.
//
// Before a run a SystemState is the set-up (a deck reader fills it); core::Engine
// (engine.hpp) then owns it, calls the phases in the one order of its step, and is
// the only writer: drivers read it through Engine::state().
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/contact/contact_table.hpp"
#include "core/contact/pair_forces.hpp"
#include "core/diagnostics/exact_sum.hpp"
#include "core/grid/cell_grid.hpp"
#include "core/grid/contact_pairs.hpp"
#include "core/sheets/element_forces.hpp"
#include "core/sheets/sheet_pairs.hpp"
#include "core/sheets/sheet_store.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"
#include "core/walls/wall_store.hpp"

namespace geospar::core {

struct SystemParams {
  Vec2 gravity = Vec2(0.0, -9.81);  // m/s²
  double local_damping = 0.0;       // Cundall α ∈ [0, 1)
  double skin = 0.0;                // Verlet skin, m (> 0)
  double dt = 0.0;                  // time step, s
  // The disc-row kernel (pair_forces.hpp): the same bits either way; tests run both.
  RowKernel row_kernel = best_row_kernel();
};

// How a chain's interface with the grains is loaded: the sum of the normal forces of
// its grain contacts (both faces) and the share of them that slide (at the Coulomb
// limit |Ft| = tan δ·Fn, within 10⁻⁹). Under an overburden σv on both faces of a flat
// sheet of length L the normal sum is 2·σv·L, and the grains resist a pull along it
// with tan δ·(that sum) when every contact slides (DESIGN §2.6).
struct SheetInterface {
  double normal_force = 0.0;      // N/m
  double sliding_fraction = 0.0;  // of the touching contacts; 0 without contacts
};

// Global measures of the state; sums are exact (order-independent).
struct Diagnostics {
  double kinetic_energy = 0.0;      // translational + rotational, J/m
  double elastic_energy = 0.0;      // Σ ½kn·δ² + |Fs|²/(2ks) over contacts at the current positions, J/m
  std::int64_t disc_contacts = 0;   // touching disc–disc pairs (bonded pairs apart included)
  std::int64_t wall_contacts = 0;   // touching disc–wall pairs
  std::int64_t sheet_contacts = 0;  // touching disc–element pairs
  std::int64_t discs = 0;
  std::int64_t bodies = 0;
  double contacts_per_disc = 0.0;  // 2·disc_contacts / discs (as LAMMPS contact/atom)
  double coordination = 0.0;       // mean contacts per body, 2·disc_contacts / bodies
  // Unbalanced-force ratio (as Yade's unbalancedForce): mean over bodies of
  // |Σ contact forces + m·g| (undamped) over the mean contact force magnitude;
  // → 0 at static equilibrium; +∞ when there is no contact.
  double unbalanced_force = 0.0;
  std::int64_t bonds_intact = 0;
  std::int64_t bonds_broken = 0;           // bonds made at activation that are no longer intact
  std::vector<SheetReadout> sheets;        // one per chain
  std::vector<SheetInterface> interfaces;  // one per chain
};

// One rank's share of the diagnostics: every body and contact counted on exactly one
// rank (a disc pair on the rank owning its lower-gid disc), so a Domain sums these over
// ranks (exact and count entries element-wise, readouts by max) and finish_diagnostics
// derives the Diagnostics. A new summed quantity is one more enum entry here.
struct DiagnosticSums {
  enum Exact : std::size_t {
    kinetic_energy,  // J/m
    elastic_energy,  // J/m
    body_unbalance,  // Σ |contact resultant + m·g| over bodies, N/m
    contact_force,   // Σ |f| over touching contacts, N/m
    exact_entries
  };
  enum Count : std::size_t { disc_contacts, wall_contacts, sheet_contacts, discs, bodies, bonds_intact, count_entries };
  std::array<ExactSum, exact_entries> exact{};
  std::array<std::int64_t, count_entries> count{};
  std::vector<SheetReadout> sheets;  // one per chain: the owner's, all fields −∞ on other ranks (combine by max)
  // One per chain, over this rank's grain–element contacts (each on its disc's owner):
  // combine by sums.
  std::vector<ExactSum> interface_normal;        // Σ Fn, N/m
  std::vector<std::int64_t> interface_contacts;  // touching contacts
  std::vector<std::int64_t> interface_sliding;   // of them, at the Coulomb limit
};
// bonds_created: the global number of bonds made at activation.
Diagnostics finish_diagnostics(const DiagnosticSums& sums, std::int64_t bonds_created);

// This rank's share of a cohesion activation: bonds made on pairs whose lower-gid
// disc is owned, and the largest gap Rn/kn at which one of them breaks in tension.
struct BondActivation {
  std::int64_t bonds = 0;
  double max_break_gap = 0.0;  // m
};

// Throws std::invalid_argument when a bond could stretch beyond half the skin before
// breaking: the Verlet lists would then lose an intact bond.
void check_bond_gap(double max_break_gap, double skin);

class SystemState {
 public:
  BodyStore bodies;
  DiscStore discs;
  WallStore walls;
  WallStore waiting_walls;  // placed when the sample they wait for is prepared (Wall::placed_after)
  SheetStore sheets;
  ContactTable table;
  SystemParams params;
  std::size_t owned_bodies = 0;    // bodies [0, owned_bodies) are owned (the Domain keeps it)
  std::int64_t bonds_created = 0;  // global number of bonds made by cohesion activations

  // ---- changes of state between steps (sample preparation); owned and ghost bodies alike ----
  // Bodies with gid in [gid_first, gid_last) grow by `factor` in every length about
  // their centroid: radii and offsets × f, mass × f², inertia × f⁴. The growth of
  // the farthest disc surface counts as motion for the list rebuild check.
  void scale_bodies(double factor, std::int64_t gid_first, std::int64_t gid_last);
  // Mass and inertia × factor (a new solid density) for gids in [gid_first, gid_last).
  void scale_density(double factor, std::int64_t gid_first, std::int64_t gid_last);
  // The discs of the bodies with gid in [gid_first, gid_last), owned and ghosts, take
  // `material` (a row of the table with the same density: masses do not change).
  void set_disc_material(int material, std::int64_t gid_first, std::int64_t gid_last);

  // ---- phases, in the order Engine::step calls them (the Domain's verbs between them) ----
  // Largest displacement of an owned disc, and of a wall or sheet node, since the last
  // build: the lists are stale when 2·disc ≥ skin or disc + wall ≥ skin.
  double max_disc_move() const;
  double max_wall_move() const;
  std::int64_t farthest_moved_disc() const;  // gid of the owned disc that moved most since the build
  bool lists_stale(double disc_move, double wall_move) const {
    return 2.0 * disc_move >= params.skin || disc_move + wall_move >= params.skin;
  }
  // Rebuild, part 1: keep the histories of touching contacts by gid pair.
  void remember_contacts();
  ContactPairBuilder& pair_builder() { return builder_; }  // the remembered histories (migration)
  SheetPairBuilder& sheet_pair_builder() { return sheet_builder_; }
  // Rebuild, part 2: sort owned bodies by cell when many have drifted from that order
  // (ghosts must have been dropped).
  void sort_owned_bodies();
  // Rebuild, part 3: place every disc from its body, bin owned and ghost discs, build
  // the lists and their pair dashpots.
  void build_lists();
  // The pairs' dashpots from the current masses and table (after a change of either).
  void refresh_pair_dashpots();
  void drop_ghosts();  // forget every ghost (before migration)

  // Contact forces of the rows of the interior discs, of the wall pairs and of the sheet
  // pairs (no ghost needed), then of the rows with a ghost partner (after the forward halo).
  void compute_interior_forces();
  void compute_ghost_forces();
  // Every pair's contact history (disc rows, wall pairs, sheet pairs), copied out and put
  // back: a force evaluation that must leave them as they were.
  struct PairHistories {
    std::vector<ContactHistory> rows, walls, sheets;
  };
  PairHistories pair_histories() const { return {rows_.history, wall_pairs_.history, sheet_pairs_.history}; }
  void restore_pair_histories(PairHistories h) {
    rows_.history = std::move(h.rows);
    wall_pairs_.history = std::move(h.walls);
    sheet_pairs_.history = std::move(h.sheets);
  }
  // Wall resultants: this rank's exact partial sums (per wall: fx, fy, Σkn, contacts),
  // then the global sums set on every wall.
  static constexpr std::size_t wall_sum_count = 4;
  void wall_partial_sums(std::vector<ExactSum>& sums) const;
  void set_wall_sums(std::span<const ExactSum> sums);
  // Sheet node contact sums: this rank's exact partial sums (3 per node held: fx, fy,
  // Σ ξ·kn), to which the parallel layer adds the other ranks' shares of the owned
  // nodes; then set on the nodes (a ghost node's keeps only this rank's share).
  static constexpr std::size_t node_sum_count = 3;
  std::vector<ExactSum>& sheet_node_sums() { return node_sums_; }
  void set_sheet_sums(std::span<const ExactSum> sums);
  // Σ forces in canonical order, local damping, leap-frog, owned discs placed; then
  // the sheets: element tensions, node forces, node leap-frog (after set_sheet_sums).
  void integrate_owned();
  void place_ghost_discs();  // after a forward update of ghost bodies
  void move_walls();         // kinematic and servo walls (servo uses the global wall sums)
  void advance_clock();      // step counter and time
  // The clock of a saved state read back (state_archive.hpp).
  void restore_clock(std::int64_t step, double time) {
    step_ = step;
    time_ = time;
  }

  DiagnosticSums diagnostic_sums() const;
  BondActivation mark_bonds();        // the activation's phase: bonds made here, not yet counted
  double critical_time_step() const;  // this rank's owned bodies and owned sheet nodes

  std::int64_t step_index() const { return step_; }
  double time() const { return time_; }
  std::int64_t list_builds() const { return builds_; }
  const DiscRows& disc_rows() const { return rows_; }
  const WallPairs& wall_pairs() const { return wall_pairs_; }
  const SheetPairs& sheet_pairs() const { return sheet_pairs_; }
  std::size_t owned_discs() const {
    return owned_bodies < bodies.size() ? static_cast<std::size_t>(bodies.disc_begin[owned_bodies]) : discs.size();
  }
  double max_disc_radius() const;  // over the discs this rank holds

 private:
  CellGrid grid_;
  ContactPairBuilder builder_;
  DiscRows rows_;
  WallPairs wall_pairs_;
  SheetPairBuilder sheet_builder_;
  SheetPairs sheet_pairs_;
  std::vector<ExactSum> node_sums_;  // node_sum_count per sheet node, this rank's contacts
  std::vector<Vec2> node_at_build_;  // sheet node positions at the last build
  std::vector<Vec2> disc_at_build_;  // disc positions at the last build
  std::vector<Vec2> wall_at_build_;  // wall anchor points at the last build
  std::vector<std::int32_t> keys_;   // scratch: cell of each body or disc
  std::vector<std::int32_t> disc_order_;
  std::vector<char> scratch_;
  std::vector<ExactSum> wall_sums_;  // scratch: wall_sum_count per wall
  double max_disc_move2_ = 0.0;      // largest squared owned-disc displacement since the build
  double growth_move_ = 0.0;         // largest disc surface displacement by growth since the build, m
  std::int64_t step_ = 0;
  std::int64_t builds_ = 0;
  double time_ = 0.0;
};

}  // namespace geospar::core
