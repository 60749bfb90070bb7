// The Verlet skin against the grains a spec makes: wide enough for every bond to break
// before its discs leave the lists, and no wider than the grains need.
#pragma once

#include <vector>

#include "io/deck/run_spec.hpp"

namespace geospar::io {

// Throws DeckError at the skin (RunSpec::skin_where) when it is wider than twice the
// largest grain's diameter (every grain within it is a neighbour: a skin of the box's
// size makes every pair one, and the lists would not fit), or when a bond of a cohesive
// pair could stretch to half of it before it breaks (Rn/kn = Cn·d/kn, d the pair's
// largest possible bond diameter: the lists would lose the bond). `samples` are placed
// (their largest disc radius known); the lattices are the spec's.
void check_skin(const RunSpec& spec, const std::vector<SampleSpec>& samples);

}  // namespace geospar::io
