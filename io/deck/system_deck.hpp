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
// read into an io::RunSpec (run_spec.hpp), which build_setup turns into the system.
// Every key is documented in io/deck/README.md ("Shared tables").
#pragma once

#include <string>

#include "io/deck/deck_reader.hpp"
#include "io/deck/run_spec.hpp"

namespace geospar::io {

// steps_required: false for tests that end by their own criterion (biaxial), where
// [run] steps is not a key.
RunControl read_run_control(const DeckTable& root, bool steps_required = true);

// The optional [parallel] table.
parallel::DecompositionParams read_decomposition(const DeckTable& root);

// Reads the shared sections of a deck of `kind` (its `kind` key must say so) into a
// spec: title, [run], [physics], materials and contacts, walls, sheets, samples,
// lattices, [parallel]. Throws DeckError for any bad value, naming file, line and key.
RunSpec read_run_spec(const DeckTable& root, const std::string& kind);

// The checks across sections, once a driver added what it makes (its walls, samples,
// sheets): walls removed and sheets laid after a sample name one, the samples' regions
// and the lattices lie on the discs' side of every line wall, the sheets lie in the soil
// (no farther from the box of the grains' regions than its size), the deck makes
// something, every pair of materials has a contact law. Throws DeckError.
void check_run_spec(const DeckTable& root, const RunSpec& spec);

}  // namespace geospar::io
