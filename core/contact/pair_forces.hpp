// Evaluates the contact law on every candidate pair of the Verlet lists, writing
// each pair's force and torques into the pair arrays (owner-writes: no two threads
// write the same entry, so any thread count gives the same bits). Separated pairs
// without an intact bond get zero force and lose their history.
#pragma once

#include "core/contact/contact_table.hpp"
#include "core/grid/contact_pairs.hpp"

namespace geospar::core {

// Pairs [first, last) of the list (the interior pairs, or those with a ghost).
void compute_disc_pair_forces(const BodyStore& bodies, const DiscStore& discs, const ContactTable& table, double dt,
                              DiscPairs& pairs, std::size_t first, std::size_t last);

// Walls have infinite mass: m_eff is the body's mass; their velocity enters v_rel.
void compute_wall_pair_forces(const BodyStore& bodies, const DiscStore& discs, const WallStore& walls,
                              const ContactTable& table, double dt, WallPairs& pairs);

}  // namespace geospar::core
