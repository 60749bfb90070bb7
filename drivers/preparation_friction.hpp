// The search of a soil sample's preparation friction (DESIGN §2.1): a gravity deposit,
// or a servo compaction, is the looser the higher the friction its grains slide at while
// they fall or are pressed together, so the friction that gives the soil's porosity is
// found by preparing the sample again from the same start (the same grains inserted by
// the same seed) at the next friction this search proposes, until its bulk porosity lies
// within io::porosity_tolerance of the soil's.
#pragma once

#include <optional>
#include <vector>

namespace geospar::drivers {

struct FrictionTrial {
  double friction = 0.0;  // the preparation friction angle of the sample, rad
  double porosity = 0.0;  // the bulk porosity it reached
};

// The next friction angle to try after `trials` (in the order made, at least one), for
// a sample whose porosity must reach `target`, at most `cap` (the grains' contact
// friction). With trials on both sides of the target: the secant through the two
// closest that straddle it, kept a tenth of their interval inside it (their midpoint
// when noise has put the denser one at the higher friction). With trials on one side
// only: half the lowest friction (all too loose) or twice the highest (all too dense);
// from two trials on which n rises with φ, the secant through the two nearest the
// target, extrapolated to it but no further than half (twice) the nearest's friction.
// At most `cap`; std::nullopt when the proposal is a friction already tried (too dense
// at the cap).
std::optional<double> next_friction(const std::vector<FrictionTrial>& trials, double target, double cap);

// The trial nearest the target (the first of equals).
const FrictionTrial& best_trial(const std::vector<FrictionTrial>& trials, double target);

}  // namespace geospar::drivers
