// The next preparation friction of a sample's search (preparation_friction.hpp).
#include "drivers/preparation_friction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geospar::drivers {

std::optional<double> next_friction(const std::vector<FrictionTrial>& trials, double target, double cap) {
  if (trials.empty()) throw std::logic_error("next_friction: no trial yet");
  const FrictionTrial* dense = nullptr;  // too dense at the highest friction
  const FrictionTrial* loose = nullptr;  // too loose at the lowest friction
  for (const FrictionTrial& t : trials) {
    if (t.porosity < target && (!dense || t.friction > dense->friction)) dense = &t;
    if (t.porosity >= target && (!loose || t.friction < loose->friction)) loose = &t;
  }
  double next = 0.0;
  if (dense && loose) {
    if (dense->friction >= loose->friction) {
      next = 0.5 * (dense->friction + loose->friction);
    } else {
      // n(φ) linear between the two: n = target at φ.
      const double span = loose->friction - dense->friction;
      const double share = (target - dense->porosity) / (loose->porosity - dense->porosity);
      next = dense->friction + std::clamp(share, 0.1, 0.9) * span;
    }
  } else {
    // One side only: the extreme trial halved (too loose) or doubled (too dense), or,
    // from two trials that give a rising n(φ), the secant through the two nearest the
    // target extrapolated, kept within that halving or doubling of the nearest.
    const FrictionTrial& extreme = loose ? *loose : *dense;
    const double step = loose ? 0.5 : 2.0;
    next = step * extreme.friction;
    std::vector<FrictionTrial> nearest = trials;
    std::sort(nearest.begin(), nearest.end(), [target](const FrictionTrial& a, const FrictionTrial& b) {
      return std::abs(a.porosity - target) < std::abs(b.porosity - target);
    });
    if (nearest.size() >= 2 && nearest[0].friction != nearest[1].friction) {
      const double slope = (nearest[0].porosity - nearest[1].porosity) / (nearest[0].friction - nearest[1].friction);
      if (slope > 0.0) {
        const double secant = nearest[0].friction + (target - nearest[0].porosity) / slope;
        const double bound = step * nearest[0].friction;
        next = loose ? std::max(secant, bound) : std::min(secant, bound);
      }
    }
    next = std::min(next, cap);
  }
  for (const FrictionTrial& t : trials)
    if (t.friction == next) return std::nullopt;
  return next;
}

const FrictionTrial& best_trial(const std::vector<FrictionTrial>& trials, double target) {
  if (trials.empty()) throw std::logic_error("best_trial: no trial");
  const FrictionTrial* best = &trials.front();
  for (const FrictionTrial& t : trials)
    if (std::abs(t.porosity - target) < std::abs(best->porosity - target)) best = &t;
  return *best;
}

}  // namespace geospar::drivers
