// Whether a noisy curve y(x), sampled at non-decreasing x, has passed its peak (the end
// of a pull-out: its tension against head displacement). The curve's moving mean ȳ over
// a window of x (MovingMeanPeak) has passed its peak ȳ_max when it has stayed below it by
// a margin over a further distance of x:
//   ȳ(x') < (1 − margin)·ȳ_max  for every sample x' in [x_fall, x],  x − x_fall ≥ distance,
// x_fall the first sample of that stretch (a sample whose mean comes back to within the
// margin of ȳ_max, or a new ȳ_max, starts it again). Once passed it stays passed.
#pragma once

#include <optional>

#include "core/diagnostics/moving_mean_peak.hpp"
#include "core/storage/byte_archive.hpp"

namespace geospar::core {

struct PeakPassedCriterion {
  double window = 0.0;    // the moving mean's width of x
  double margin = 0.0;    // the fall below ȳ_max, a fraction in (0, 1)
  double distance = 0.0;  // the further x over which the mean stays that far below
};

class PeakPassed {
 public:
  explicit PeakPassed(const PeakPassedCriterion& criterion);

  // Pre: x no smaller than the last sample's. Returns passed().
  bool add(double x, double y);

  bool passed() const { return passed_at_.has_value(); }
  double passed_at() const { return *passed_at_; }  // the x that decided it; pre: passed()
  double fell_at() const { return *fell_at_; }      // x_fall of that decision; pre: passed()
  const MovingMeanPeak& peak() const { return peak_; }

  // Its state, saved and read back (a checkpoint); restore throws ArchiveError for a
  // stream that does not read back.
  void save(ByteWriter& out) const;
  void restore(ByteReader& in);

 private:
  // Every saved field but the moving mean's, in one order (save, restore).
  template <class Self, class Visit>
  static void visit_saved(Self& self, Visit&& visit);

  PeakPassedCriterion criterion_;
  MovingMeanPeak peak_;
  std::optional<double> fell_at_;    // x_fall of the present stretch below the margin
  std::optional<double> passed_at_;  // set once passed
};

}  // namespace geospar::core
