// Filling a rectangle with single-disc bodies on a square lattice, radii uniform in
// [r_min, r_max] and centres jittered: the generic deposition set-up (and the peer
// benchmark's bed). Random numbers come from std::mt19937_64 turned into doubles
// explicitly, so a seed gives the same bed with every standard library.
#pragma once

#include <cstdint>

#include "core/contact/contact_table.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::core {

struct LatticeFill {
  Vec2 lower = Vec2::Zero();  // first lattice point (centre of the first disc), m
  Vec2 upper = Vec2::Zero();  // no centre beyond this corner, m
  double spacing = 0.0;       // lattice spacing, m
  double radius_min = 0.0;    // m
  double radius_max = 0.0;    // m
  double jitter_x = 0.0;      // centres moved in x by a uniform amount in [−jitter, jitter], m
  std::uint64_t seed = 1;
  int material = 0;
};

// Appends one body per lattice point, gids first_gid, first_gid + 1, … (body and disc
// share the gid). Radii are drawn first for all discs, then the jitters, row by row.
// Returns the number of bodies added.
std::int64_t lattice_fill(const LatticeFill& fill, std::int64_t first_gid, const ContactTable& table, BodyStore& bodies,
                          DiscStore& discs);

// Uniform double in [0, 1) from a 64-bit engine, independent of the standard library.
double uniform01(std::uint64_t bits);

}  // namespace geospar::core
