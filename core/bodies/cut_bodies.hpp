// Cutting rigid bodies: some of their discs taken away (a trench dug through the grains
// that straddle its face), the rest kept as the body. A body keeps its gid; what is left
// of it is a rigid body of its own mass properties (add_body.hpp). Owned bodies only: the
// stores hold no ghosts.
#pragma once

#include <cstdint>
#include <vector>

#include "core/contact/contact_table.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::core {

struct CutCount {
  std::int64_t removed = 0;  // bodies that lost every disc, dropped
  std::int64_t cut = 0;      // bodies that lost some of their discs
};

// Takes away the discs d with drop[d] != 0. A body left with no disc is dropped; a body
// left with some is made again from them: mass, centroid and inertia of their union
// (mass_properties), θ = 0 and each disc's offset its world centre minus the new
// centroid, the velocity of the new centroid v + ω × (x_new − x_old), the same ω. The
// order of the bodies and of the discs kept is kept. Throws std::invalid_argument when
// drop does not have one entry per disc.
CutCount cut_bodies(BodyStore& bodies, DiscStore& discs, const std::vector<char>& drop, const ContactTable& table);

}  // namespace geospar::core
