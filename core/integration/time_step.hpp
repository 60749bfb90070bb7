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

double critical_time_step(const BodyStore& bodies, const DiscStore& discs, const DiscRows& rows,
                          const WallPairs& wall_pairs, const SheetPairs& sheet_pairs, const ContactTable& table,
                          std::size_t owned_bodies);

// The kinetic energy above which a run is diverging: that of bodies (and sheet nodes) of
// total mass `mass` (kg/m) all moving at the speed that crosses half the Verlet skin in one step,
//   E = ½·mass·(skin / (2·dt))²   (J/m).
// Beyond it the mean body outruns the lists: every step rebuilds them and contacts are
// missed, and the energy grows without bound.
inline double kinetic_energy_ceiling(double mass, double skin, double dt) {
  const double speed = skin / (2.0 * dt);
  return 0.5 * mass * speed * speed;
}

}  // namespace geospar::core
