// Creating a rigid body from its discs: mass, centroid and inertia summed over the
// discs with the parallel-axis theorem (DESIGN §2.1). Plane strain, per metre:
// a disc has m = ρ·π·r² and I = m·r²/2. Overlap areas of overlapping discs are NOT
// removed (each disc counts whole); the soil issue documents its choice for clusters.
#pragma once

#include <cstdint>
#include <span>

#include "core/contact/contact_table.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::core {

struct DiscSpec {
  std::int64_t gid = 0;
  Vec2 centre = Vec2::Zero();  // world position, m
  double radius = 0.0;         // m
  int material = 0;            // row of the contact table (its density is used)
};

struct BodyMassProperties {
  double mass = 0.0;            // kg/m
  Vec2 centroid = Vec2::Zero(); // m
  double inertia = 0.0;         // kg·m²/m about the centroid
};

BodyMassProperties mass_properties(std::span<const DiscSpec> discs, const ContactTable& table);

// Appends a body at rest with the given discs; returns its index. Discs are
// appended after the existing ones (bodies must be added before any reorder).
std::int32_t add_body(BodyStore& bodies, DiscStore& discs, std::int64_t gid, std::span<const DiscSpec> specs,
                      const ContactTable& table);

}  // namespace geospar::core
