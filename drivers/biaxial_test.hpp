// The biaxial test's spec (drivers/biaxial_test.cpp): the deck read once into a RunSpec
// and the test's own [biaxial] table; a spec runs as it is or changed (the calibration
// sets σ3, the seed and the contact parameters on copies of one spec).
#pragma once

#include <string>

#include "drivers/commands.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/deck/run_spec.hpp"

namespace geospar::drivers {

struct BiaxialSpec {
  double sigma3 = 0.0;              // confining stress, Pa
  double strain_rate = 1.0;         // axial strain rate, 1/s
  double axial_strain_limit = 0.1;  // the test stops there
  double peak_window = 0.005;       // axial strain over which the deviator is averaged for its peak
  core::ServoParams servo;          // the four walls' gains and speed cap (their target: σ3)
  int wall_material = 0;            // of the four walls
};

struct BiaxialDeck {
  io::RunSpec run;       // the shared sections (one [[sample]], the rectangle; no walls)
  BiaxialSpec biaxial;   // [biaxial]
  std::string resolved;  // the resolved deck, the record of the run
  // The key of its preparation (preparation_deck_text): the biaxial table's keys too, since
  // the box's servo walls, in the prepared state, have its σ3.
  std::string preparation_deck;
};

// Reads a deck of kind "biaxial" (every key checked). Throws DeckError.
BiaxialDeck read_biaxial_deck(io::Deck& deck);

// Runs the test of a spec (the four walls around its sample made from it); options give
// the output, --quiet, --check and the deck path of messages. Returns as biaxial_test.
int run_biaxial(const RunOptions& options, const parallel::Communicator& mpi, const BiaxialDeck& spec,
                BiaxialResult* result = nullptr);

}  // namespace geospar::drivers
