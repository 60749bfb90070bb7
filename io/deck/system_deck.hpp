// The deck sections every kind of run shares, read into a core::SystemState:
//   [run]           steps, dt or safety, output intervals
//   [physics]       gravity, local damping, Verlet skin
//   [[materials]]   name, density (discs) or wall = true
//   [[contacts]]    pair = [a, b], kn, ks, friction, viscous damping (no mixing rule)
//   [[walls]]       line or segment, material, motion fixed | kinematic | servo
//   [[sheets]]      geosynthetic sheets along polylines (sheet_deck.hpp)
//   [[lattice]]     rectangles filled with single-disc bodies
//   [[sample]]      soil samples of two-disc clusters in polygons (sample_deck.hpp)
//   [cohesion]      the bond model of local cohesion (strength | mohr-coulomb)
//   [parallel]      load balancing of the cell decomposition (optional)
// Every key is documented in README.md ("Deck format").
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/system/system_state.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/deck/sample_deck.hpp"
#include "parallel/domain/mpi_domain.hpp"

namespace geospar::io {

struct RunControl {
  std::int64_t steps = 0;           // steps run after the samples are prepared
  std::optional<double> dt;         // s; when absent: safety × critical estimate
  double safety = 0.3;              // fraction of the critical time step
  std::int64_t snapshot_every = 0;  // steps between snapshots (0: first and last only)
  std::int64_t series_every = 100;  // steps between time-series rows
  // [run.until]: the run also stops at a time-series row where the unbalanced-force
  // ratio is below this ("settle until").
  std::optional<double> until_unbalanced_force;
};

// steps_required: false for tests that end by their own criterion (biaxial), where
// [run] steps is not a key.
RunControl read_run_control(const DeckTable& root, bool steps_required = true);

// The optional [parallel] table.
parallel::DecompositionParams read_decomposition(const DeckTable& root);

// Fills materials, contact table, walls and bodies of `system`, and its params
// except dt; the samples' first clusters are placed (their preparation is the
// driver's). Gids: walls (the deck's, then the samples' edges), lattices, samples.
// Throws DeckError for any bad value, naming file, line and key.
void read_system(const DeckTable& root, core::SystemState& system, std::vector<SampleSpec>& samples);

}  // namespace geospar::io
