// The state one contact carries from step to step (and across list rebuilds and
// migrations, keyed by gid pair): the stored shear force and the state of its bond.
#pragma once

#include <cstdint>

#include "core/storage/vec2.hpp"

namespace geospar::core {

// Local cohesion (DESIGN §2.3): a bond is made on a touching contact when cohesion
// is activated; it breaks for good. A broken contact stays "broken" while it keeps
// touching (snapshots show it), and forgets everything once it separates.
enum class BondState : std::uint8_t { none = 0, intact = 1, broken = 2 };

struct ContactHistory {
  PackedVec2 shear = PackedVec2::Zero();  // stored elastic shear force on b (on the disc for walls), N/m
  BondState bond = BondState::none;
};
static_assert(sizeof(ContactHistory) == 24, "a contact's history is three words");

}  // namespace geospar::core
