// The state one contact carries from step to step (and across list rebuilds and
// migrations, keyed by gid pair): the stored shear force and the state of its bond.
#pragma once

#include <cstdint>

namespace geospar::core {

// Local cohesion (DESIGN §2.3): a bond is made on a touching contact when cohesion
// is activated; it breaks for good. A broken contact stays "broken" while it keeps
// touching (snapshots show it), and forgets everything once it separates.
enum class BondState : std::uint8_t { none = 0, intact = 1, broken = 2 };

// The shear force is a scalar along the contact's tangent t = ẑ×n (n from a to b, or
// from the wall or sheet to the disc): in 2D the tangent line turns with n, and the
// scalar is the same whichever side of a disc pair evaluates it (n and t both change
// sign), so both copies of a contact hold the same bits.
struct ContactHistory {
  double shear = 0.0;  // stored elastic shear force on b along t (on the disc for walls and sheets), N/m
  BondState bond = BondState::none;
};
static_assert(sizeof(ContactHistory) == 16, "a contact's history is two words");

}  // namespace geospar::core
