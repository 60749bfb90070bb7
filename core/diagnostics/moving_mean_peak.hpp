// The peak of a noisy curve y(x) sampled at non-decreasing x (a biaxial test's deviator
// against axial strain, a pull-out's tension against head displacement): the largest
// mean of y over a window of x of a given width,
//   ȳ(k) = mean of y_i over the samples i with x_i ≥ x_k − w, once x_k − x_0 ≥ w
// (the first window spans the whole width), with the raw maximum beside it. The sums are
// exact (ExactSum), so the mean of a window does not depend on how it was reached.
#pragma once

#include <cstddef>
#include <deque>
#include <utility>

#include "core/diagnostics/exact_sum.hpp"
#include "core/storage/byte_archive.hpp"

namespace geospar::core {

class MovingMeanPeak {
 public:
  explicit MovingMeanPeak(double width) : width_(width) {}

  // Pre: x no smaller than the last sample's.
  void add(double x, double y);

  // True once the samples span the width (so that peak() is a mean over a full window).
  bool has_peak() const { return has_peak_; }
  double peak() const { return peak_; }      // the largest window mean
  double peak_x() const { return peak_x_; }  // the middle of that window, (x_first + x_last) / 2
  // The mean of the window ending at the last sample; meaningful once has_peak().
  double mean() const { return sum_.value() / static_cast<double>(window_.size()); }
  double raw_peak() const { return raw_peak_; }
  double raw_peak_x() const { return raw_peak_x_; }
  std::size_t samples() const { return samples_; }
  double last_x() const { return window_.back().first; }  // the last sample's x; pre: samples() > 0

  // Its samples so far, saved and read back (a checkpoint); restore throws ArchiveError
  // for a stream that does not read back.
  void save(ByteWriter& out) const;
  void restore(ByteReader& in);

 private:
  double width_;
  std::deque<std::pair<double, double>> window_;  // (x, y) of the samples in the window
  ExactSum sum_;                                  // Σ y over the window
  bool has_peak_ = false;
  double peak_ = 0.0, peak_x_ = 0.0;
  double raw_peak_ = 0.0, raw_peak_x_ = 0.0;
  std::size_t samples_ = 0;
};

}  // namespace geospar::core
