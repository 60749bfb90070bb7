// Critical time-step estimate (DESIGN §2.4): dt_crit = min over bodies of
// sqrt(m/K) and sqrt(I/K_θ), K = Σ kn and K_θ = Σ ks·l² over the body's contacts
// (l the arm from the centroid to the contact point). A body with no contact is
// counted as if it had one contact of the stiffest pair its material can form,
// at an arm of its largest disc radius, so a loose packing at the start of a
// deposition still gets a finite, conservative estimate. Sheet contacts count as
// contacts of the body (their kn, the stiffest ks at the arm).
#pragma once

#include "core/contact/contact_table.hpp"
#include "core/grid/contact_pairs.hpp"
#include "core/sheets/sheet_pairs.hpp"

namespace geospar::core {

double critical_time_step(const BodyStore& bodies, const DiscStore& discs, const DiscPairs& pairs,
                          const WallPairs& wall_pairs, const SheetPairs& sheet_pairs, const ContactTable& table,
                          std::size_t owned_bodies);

}  // namespace geospar::core
