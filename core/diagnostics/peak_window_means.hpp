// Further quantities of a noisy curve's samples averaged over the window of its peak: the
// mechanisms of a pull-out at T_peak. Each added sample joins a window kept by
// MovingMeanPeak's rule (the samples i with x_i ≥ x_k − w, the oldest dropped while the
// rest still span w), so its means are over the very samples whose mean of y is the
// peak. Whenever the peak moves, the means of that window are kept: once the samples
// span the width, at each new largest window mean; before that (the peak is then the raw
// maximum of a sample), the values of the sample of each new raw maximum. Sums are exact.
#pragma once

#include <cstddef>
#include <deque>
#include <span>
#include <vector>

#include "core/diagnostics/exact_sum.hpp"
#include "core/diagnostics/moving_mean_peak.hpp"
#include "core/storage/byte_archive.hpp"

namespace geospar::core {

class PeakWindowMeans {
 public:
  PeakWindowMeans(double width, std::size_t count);

  // The values of the sample at x that `peak` has just taken (peak.add(x, y) called
  // first, with the same width). Pre: values.size() == count.
  void add(double x, std::span<const double> values, const MovingMeanPeak& peak);

  // The values' means over the peak's window (all 0 before any sample).
  const std::vector<double>& at_peak() const { return at_peak_; }

  // Its state, saved and read back (a checkpoint); restore throws ArchiveError for a
  // stream that does not read back.
  void save(ByteWriter& out) const;
  void restore(ByteReader& in);

 private:
  double width_;
  std::size_t count_;
  std::deque<double> x_;                    // the window's samples' x
  std::deque<std::vector<double>> values_;  // and their values
  std::vector<ExactSum> sums_;              // Σ over the window, per value
  std::vector<double> at_peak_;             // the means kept at the peak
  // The peak as last seen: whether it was a window mean, and its value and x.
  bool seen_ = false, seen_window_ = false;
  double seen_peak_ = 0.0, seen_x_ = 0.0;
};

}  // namespace geospar::core
