// The mechanisms of a pull-out at T_peak (core/anchorage/anchorage_mechanisms.hpp) as the
// pull reads them at every row and reports them: the sites from its deck, the row's
// mechanisms combined over the ranks, the result attributes and the report's lines.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/anchorage/anchorage_mechanisms.hpp"
#include "core/system/engine.hpp"
#include "io/deck/pullout_deck.hpp"

namespace geospar::drivers {

// The sheet's laid path and chain, the front wall and the cover's base of a pull-out.
core::MechanismSites mechanism_sites(const io::PulloutSpec& spec, const core::SystemState& state);

// The mechanisms of the present state: the lip read by the sheet's owner, then each
// rank's pairs summed. Collective.
core::Mechanisms row_mechanisms(const core::Engine& engine, const core::MechanismSites& sites);

// The mechanisms at T_peak (means over its window) and what they say, as result
// attributes "pullout.mechanisms.*".
std::vector<std::pair<std::string, std::string>> mechanism_attributes(const core::Mechanisms& m,
                                                                      const core::MechanismReadouts& r, double t_peak);

// The report's lines of the mechanisms at T_peak, the last one key=value.
void print_mechanisms(const core::Mechanisms& m, const core::MechanismReadouts& r, double t_peak,
                      const core::AnchorageGeometry& g);

}  // namespace geospar::drivers
