// The deck sections every kind of run shares, read into a core::DemSystem:
//   [run]           steps, dt or safety, output intervals
//   [physics]       gravity, local damping, Verlet skin
//   [[materials]]   name, density (discs) or wall = true
//   [[contacts]]    pair = [a, b], kn, ks, friction, viscous damping (no mixing rule)
//   [[walls]]       line or segment, material, motion fixed | kinematic | servo
//   [[lattice]]     rectangles filled with single-disc bodies
//   [parallel]      load balancing of the cell decomposition (optional)
// Every key is documented in README.md ("Deck format").
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/system/dem_system.hpp"
#include "io/deck/deck_reader.hpp"
#include "parallel/domain/parallel_system.hpp"

namespace geospar::io {

struct RunControl {
  std::int64_t steps = 0;          // the run stops when the step counter reaches this
  std::optional<double> dt;        // s; when absent: safety × critical estimate
  double safety = 0.3;             // fraction of the critical time step
  std::int64_t snapshot_every = 0; // steps between snapshots (0: first and last only)
  std::int64_t series_every = 100; // steps between time-series rows
};

RunControl read_run_control(const DeckTable& root);

// The optional [parallel] table.
parallel::DecompositionParams read_decomposition(const DeckTable& root);

// Fills materials, contact table, walls and bodies of `system`, and its params
// except dt. Throws DeckError for any bad value, naming file, line and key.
void read_system(const DeckTable& root, core::DemSystem& system);

}  // namespace geospar::io
